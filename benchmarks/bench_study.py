"""Benchmark of the study runner and store (issue 14): the per-point overhead.

The study is ``--points`` points of ``analysis = "none"`` (validated, hashed, recorded; nothing
computed), so the time is the runner's and the store's alone. Timed (median over ``--repeats``,
each from an empty store):

- ``gp.run_study`` on the local pool of ``--workers`` processes (target <= 20 ms per point);
- ``gp.run_study`` on a Dask ``LocalCluster`` of ``--workers`` processes, its start included
  (target <= 50 ms per point);
- in this process (``workers=1``);
- a straightforward reference in this process: for each point, validate the pump
  (``PumpInput.replace``), hash it, and write one NetCDF file per point with xarray (the store
  a first version would write).

The expansion (validation and hashing of every point, done once before any run) is timed
apart and included in each ``run_study`` time.

Run:  python benchmarks/bench_study.py [--points 400] [--workers 2] [--repeats 3] [--skip-dask]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import statistics
import tempfile
import time
from pathlib import Path

import gearpump as gp

PUMP = Path(__file__).resolve().parents[1] / "examples" / "ch3_table6.toml"


def study_file(folder: Path, points: int) -> Path:
    path = folder / "overhead.toml"
    path.write_text(f'[study]\nname = "overhead"\npump = "{PUMP}"\nanalysis = "none"\n'
                    f'[grid]\n"operating.speed" = {{ start = "1000 rpm", stop = "6000 rpm", '
                    f'num = {points} }}\n')
    return path


def reference(study, folder: Path) -> float:
    """Validate, hash and write one NetCDF file per point, in turn."""
    import xarray as xr

    from gearpump.studies.study_points import base_pump

    start = time.perf_counter()
    pump = base_pump(study)
    axis = study.grid[0]
    folder.mkdir(parents=True, exist_ok=True)
    for value in axis.values:
        point = pump.replace({axis.key: value})
        key = hashlib.sha256(point.model_dump_json().encode()).hexdigest()
        xr.Dataset({"speed": ((), float(value))}, attrs={"key": key, "status": "done",
                                                         "outputs": json.dumps({})}
                   ).to_netcdf(folder / f"{key}.nc", engine="h5netcdf")
    return time.perf_counter() - start


def timed(study, folder: Path, **kw) -> float:
    store = folder / "store"
    shutil.rmtree(store, ignore_errors=True)
    start = time.perf_counter()
    report = gp.run_study(study, store=store, **kw)
    elapsed = time.perf_counter() - start
    assert report.done == report.total, report
    return elapsed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=400)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--skip-dask", action="store_true")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="gearpump-bench-study-") as tmp:
        folder = Path(tmp)
        study = gp.load_study(study_file(folder, args.points))
        from gearpump.studies.study_points import expand_points

        start = time.perf_counter()
        expand_points(study)
        expansion = time.perf_counter() - start
        rows = {}
        rows["local pool"] = [timed(study, folder, workers=args.workers)
                              for _ in range(args.repeats)]
        rows["in process"] = [timed(study, folder, workers=1) for _ in range(args.repeats)]
        if not args.skip_dask:
            rows["Dask LocalCluster"] = [timed(study, folder, workers=args.workers,
                                               scheduler="local") for _ in range(args.repeats)]
        rows["reference (NetCDF per point)"] = [
            reference(study, folder / f"ref{i}") for i in range(args.repeats)]
    n = args.points
    print(f"{n} points of analysis 'none', {args.workers} workers, median of {args.repeats}; "
          f"expansion (validate + hash every point) {expansion / n * 1e3:.2f} ms/point")
    ref = statistics.median(rows["reference (NetCDF per point)"])
    for name, times in rows.items():
        med = statistics.median(times)
        print(f"  {name:<30} {med:7.2f} s  {med / n * 1e3:7.2f} ms/point  "
              f"reference / this = {ref / med:5.2f}")


if __name__ == "__main__":
    main()
