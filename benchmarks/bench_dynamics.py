"""Benchmark of the Chapter 2 dynamic model (issue #3).

1. Per simulated mesh period: the package's compiled RK4 against a straightforward
   ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6, Python right-hand side) implementation of
   the same equations (gearpump.dynamics.reference), on the same operating points, started from
   the same state and run for the same number of periods; their harmonic RMS must agree
   within 1 %.
2. The full sweep of the issue: 56 speeds x 4 pressures (both cores, numba threads).

Run:  python benchmarks/bench_dynamics.py [--repeats 3]
Prints medians over the repeats (the machine is shared and noisy).
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numba
import numpy as np

from gearpump.config import load_pump_file
from gearpump.dynamics.model import postprocess
from gearpump.dynamics.reference import reference_response
from gearpump.dynamics.response import simulate_setups
from gearpump.studies.dynamics import build_model, run_sweep
from gearpump.studies.inputs import trapped_law

ROOT = Path(__file__).resolve().parents[1]
RPM = 2 * math.pi / 60


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pump", default=str(ROOT / "examples" / "ch2_table1.toml"))
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    pump = load_pump_file(args.pump)
    model = build_model(pump)
    law = trapped_law(pump)
    points = [(rpm, 31.01325e5) for rpm in (1500, 3000, 4500, 6000)]
    setups = [model.setup(rpm * RPM, p, law) for rpm, p in points]
    simulate_setups(model, setups)  # compile / warm up
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        mine = simulate_setups(model, setups)
        times.append(time.perf_counter() - t0)
    periods = sum(r["periods"] for r in mine)
    t_pkg = statistics.median(times) / periods
    numba.set_num_threads(1)  # the honest per-core comparison with the single-threaded reference
    times1 = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        simulate_setups(model, setups)
        times1.append(time.perf_counter() - t0)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    t_pkg1 = statistics.median(times1) / periods
    ref_time, ref_periods, worst = 0.0, 0, 0.0
    for s, r in zip(setups, mine):
        t0 = time.perf_counter()
        q, v, fm, d, calls = reference_response(s, model.params, n_periods=r["periods"])
        ref_time += time.perf_counter() - t0
        ref_periods += r["periods"]
        ref = postprocess(s, model.params, q, v, fm, d)
        diff = abs(ref["mesh_force_rms"] / r["mesh_force_rms"] - 1)
        diff_b = np.max(np.abs(ref["bearing_force_rms"] / r["bearing_force_rms"] - 1))
        worst = max(worst, diff, diff_b)
        print(f"  {s.speed / RPM:6.0f} rpm: {r['periods']:3d} periods, mesh-force RMS package "
              f"{r['mesh_force_rms']:.3f} N, reference {ref['mesh_force_rms']:.3f} N "
              f"(diff {diff:.2e}; bearings {diff_b:.2e}); reference RHS calls {calls}")
    t_ref = ref_time / ref_periods
    print(f"per simulated mesh period: package {t_pkg1 * 1e6:.1f} us on one thread, "
          f"{t_pkg * 1e6:.1f} us on {numba.config.NUMBA_NUM_THREADS} threads (medians of "
          f"{args.repeats}); reference solve_ivp {t_ref * 1e3:.2f} ms (one thread)")
    print(f"speed-up per mesh period: {t_ref / t_pkg1:.0f}x single-thread, {t_ref / t_pkg:.0f}x "
          f"with threads; worst harmonic-RMS difference {worst * 100:.3f} %")

    speeds = np.linspace(500, 6000, 56)
    pressures = np.array([10, 20, 30, 40]) * 1e5
    sweep_times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        res = run_sweep(pump, speeds, pressures)
        sweep_times.append(time.perf_counter() - t0)
    s = res.summary()
    print(f"full sweep 56 speeds x 4 pressures: median {statistics.median(sweep_times):.2f} s "
          f"over {args.repeats} runs (min {min(sweep_times):.2f}, max {max(sweep_times):.2f}); "
          f"{s['simulated_mesh_periods']} mesh periods, {s['converged_points']}/{s['points']} converged")


if __name__ == "__main__":
    main()
