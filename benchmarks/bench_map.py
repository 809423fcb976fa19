"""Benchmark of the efficiency map (issue 11, "Speed"): the 8 x 6 map of
``examples/industrial_8cc.toml`` at 0.5 deg (500-4000 rpm x 10-250 bar), target <= 60 s on
two cores.

1. ``gearpump.run_map(..., workers=2)``: the tables built (or read) once, the points in chains
   along the speeds (each point started from the one before), the chains on two processes.
2. A straightforward serial loop in the same process: ``gearpump.run_lp`` at every point in
   turn, each from its cold start (its own coarse-grid pre-run), workers = 1.

The tables are in the cache for both (a first, untimed point builds them). The two must give
the same eta_v, eta_hm and torque within the periodic tolerance (checked, 5e-4 relative).

Run:  python benchmarks/bench_map.py [--repeats 1] [--step "0.5 deg"] [--workers 2]
Prints the median of the repeats (the machine is shared and noisy: quote its load).
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import time
from pathlib import Path

import numpy as np

import gearpump as gp

ROOT = Path(__file__).resolve().parents[1]
SPEEDS = np.linspace(500.0, 4000.0, 8)
PRESSURES_BAR = np.array([10.0, 50.0, 100.0, 150.0, 200.0, 250.0])     # absolute, as the CLI


def serial_loop(pump, speeds, pressures) -> np.ndarray:
    """(eta_v, eta_hm, torque) of every point, speed-major, one cold run_lp after another."""
    out = []
    for n in speeds:
        for p in pressures:
            s = gp.run_lp(pump.replace({"operating.speed": f"{n} rpm",
                                        "operating.outlet_pressure": float(p)})).summary()
            out.append((s["volumetric_efficiency"], s["hydromechanical_efficiency"],
                        s["shaft_torque_nm"]))
    return np.array(out).reshape(len(speeds), len(pressures), 3)


def _cpu() -> float:
    """CPU seconds of this process and of its finished child processes (the map's workers)."""
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--step", default="0.5 deg")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--no-serial", action="store_true", help="time the map only")
    args = ap.parse_args()
    pump = gp.load_pump(ROOT / "examples" / "industrial_8cc.toml",
                        [f'kinematics.angular_step="{args.step}"'])
    pressures = PRESSURES_BAR * 1e5
    t = time.perf_counter()
    gp.run_lp(pump, workers=args.workers)                 # tables into the cache, untimed
    print(f"tables and first point (untimed): {time.perf_counter() - t:.1f} s; "
          f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores")
    times, cpu, result = [], [], None
    for _ in range(args.repeats):
        t, c = time.perf_counter(), _cpu()
        result = gp.run_map(pump, SPEEDS, pressures, workers=args.workers)
        times.append(time.perf_counter() - t)
        cpu.append(_cpu() - c)
    s = result.summary()
    grid = np.stack([np.array(s["volumetric_efficiency"]), np.array(s["hydromechanical_efficiency"]),
                     np.array(s["shaft_torque_nm"])], axis=-1)
    t_map = statistics.median(times)
    print(f"map 8 x 6 at {args.step} on {args.workers} processes: median {t_map:.1f} s "
          f"(runs {', '.join(f'{v:.1f}' for v in times)}; target 60 s); "
          f"load average {os.getloadavg()[0]:.2f}")
    print(f"  CPU time of the map (this process + its workers): {statistics.median(cpu):.1f} s, "
          f"so {statistics.median(cpu) / args.workers:.1f} s of wall time on {args.workers} idle cores")
    print("eta_hm at 1500 rpm-ish row:", np.round(grid[2, :, 1], 4).tolist())
    if args.no_serial:
        return
    t, c = time.perf_counter(), _cpu()
    ref = serial_loop(pump, SPEEDS, pressures)
    t_ref, c_ref = time.perf_counter() - t, _cpu() - c
    err = float(np.max(np.abs(grid - ref) / np.abs(ref)))
    print(f"serial loop of run_lp: {t_ref:.1f} s; ratio {t_ref / t_map:.2f}; "
          f"largest relative difference {err:.1e}; load average {os.getloadavg()[0]:.2f}")
    print(f"  CPU time of the serial loop: {c_ref:.1f} s (ratio of CPU times "
          f"{c_ref / statistics.median(cpu):.2f})")
    assert err < 5e-4, err


if __name__ == "__main__":
    main()
