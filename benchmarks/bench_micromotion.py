"""Benchmark of the coupled LP / loads / bearings solution (issue #5).

1. One operating point of ``examples/ch3_table6.toml`` at 0.1 deg: ``run_micromotion``
   (coarse 1 deg coupling, then Anderson-accelerated fine iterations), median over the
   repeats, against a straightforward reference: under-relaxed (1/2) fixed-point iteration
   on the fine grid from centred gears, with the same tolerance, run once.
2. A 16-point map (1500/2250/3020/4000 rpm x 10/20/28/40 bar) with the micromotion, point by
   point in one process (``--workers N``: N processes): for each point the iterations, the
   residual and the wall time; a point that does not converge is a ConvergenceError and is
   counted as such.

Run:  python benchmarks/bench_micromotion.py [--repeats 3] [--skip-reference] [--step "1 deg"]
      [--workers 1]
"""

from __future__ import annotations

import argparse
import math
import statistics
import time
from pathlib import Path

import numpy as np

from gearpump.config import load_pump_file
from gearpump.errors import ConvergenceError
from gearpump.fluid.properties import oil_state
from gearpump.parallel import all_cores
from gearpump.studies import micromotion as mm
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import solve_lp
from gearpump.studies.validation import pump_for

ROOT = Path(__file__).resolve().parents[1]


def reference(pump, max_iterations=60):
    """Plain under-relaxed fixed point on the fine grid (no coarse start, no acceleration)."""
    pair = gear_pair_from_input(pump.gears)
    oil = oil_state(pump.oil, pump.operating.temperature, pump.operating.inlet_pressure)
    omega = pump.operating.speed
    speeds = (omega, omega * pair.teeth[0] / pair.teeth[1])
    sol = solve_lp(pump, workers=all_cores())
    ecc = np.zeros((sol.tables.n_steps, 2, 2))
    for it in range(1, max_iterations + 1):
        new, _ = mm._positions(sol, pair, pump, speeds, oil.viscosity)
        residual = mm._rms_change(new, ecc)
        if residual < pump.lp.micromotion_tolerance:
            return sol, it, residual
        ecc = ecc + 0.5 * (new - ecc)
        sol = solve_lp(pump, initial=sol.pressures[0].copy(), initial_load=sol.load_k,
                       eccentricity=ecc)
    return sol, max_iterations, residual


def map_point(pump):
    """(iterations, residual [m], wall [s], eta_v) of one map point, or None if refused."""
    t0 = time.perf_counter()
    try:
        res = mm.run_micromotion(pump)
    except ConvergenceError:
        return None
    return (res.iterations, res.residual, time.perf_counter() - t0,
            res.result.to_dict()["volumetric_efficiency"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--pump", default=str(ROOT / "examples" / "ch3_table6.toml"))
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-reference", action="store_true")
    parser.add_argument("--step", default=None, help='angular step, e.g. "1 deg" (default: '
                                                     "the pump file's)")
    parser.add_argument("--workers", type=int, default=1)
    args = parser.parse_args()
    overrides = [] if args.step is None else [f'kinematics.angular_step="{args.step}"']
    pump = load_pump_file(args.pump, overrides)
    mm.run_micromotion(pump)                    # compile, fill the table cache
    times = []
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        res = mm.run_micromotion(pump)
        times.append(time.perf_counter() - t0)
    d = res.result.to_dict()
    t_pkg = statistics.median(times)
    print(f"coupled point, 0.1 deg: median {t_pkg:.2f} s over {args.repeats} "
          f"(min {min(times):.2f}, max {max(times):.2f}); {res.iterations} iterations, residual "
          f"{res.residual:.2e} m; eta_v {d['volumetric_efficiency']:.6f} (centred "
          f"{d['volumetric_efficiency_centred']:.6f})")
    if not args.skip_reference:
        t0 = time.perf_counter()
        sol, its, residual = reference(pump)
        t_ref = time.perf_counter() - t0
        print(f"  straightforward fixed point: {t_ref:.1f} s, {its} iterations, residual "
              f"{residual:.2e} m -> ratio {t_ref / t_pkg:.1f}x")
    points = [pump_for(pump, pump.casing.radial_clearance, pump.casing.lateral_clearance,
                       rpm * math.pi / 30, bar * 1e5, pump.operating.temperature)
              for rpm in (1500, 2250, 3020, 4000) for bar in (10, 20, 28, 40)]
    t0 = time.perf_counter()
    if args.workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            rows = list(pool.map(map_point, points))
    else:
        rows = [map_point(p) for p in points]
    t_map = time.perf_counter() - t0
    done = [r for r in rows if r is not None]
    for p, r in zip(points, rows):
        rpm, bar = p.operating.speed * 30 / math.pi, (p.operating.outlet_pressure
                                                      - p.operating.inlet_pressure) / 1e5
        print(f"  {rpm:6.0f} rpm {bar:4.0f} bar: " + ("REFUSED (no convergence)" if r is None else
              f"{r[0]:2d} iterations, residual {r[1] * 1e6:.3f} um, {r[2]:.1f} s, eta_v {r[3]:.5f}"))
    print(f"16-point map with micromotion, {args.workers} worker(s): {t_map:.1f} s; "
          f"{len(done)}/16 converged; iterations {min(r[0] for r in done)}..{max(r[0] for r in done)}")

if __name__ == "__main__":
    main()
