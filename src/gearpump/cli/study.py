"""``gearpump study run|status|collect|optimise STUDY.toml`` (issue 14): any pump-file key
swept or sampled, on a local pool or a Dask cluster, through a resumable result store."""

from __future__ import annotations

from pathlib import Path

from gearpump.cli.common import check_output_path, max_time, print_json, show_progress
from gearpump.errors import InputError
from gearpump.parallel import all_cores

#: the Python API's argument names -> this command's flags
_FLAGS = {"workers": "--workers", "scheduler": "--scheduler", "store": "--store"}


def _common(p, workers: bool = True) -> None:
    p.add_argument("study", help="study file (TOML, units on every value)")
    p.add_argument("--store", metavar="DIR", default=None,
                   help="result store folder (default: the study's store, "
                        "<study stem>.store beside the study file)")
    if workers:
        p.add_argument("--workers", type=int, default=None, metavar="N",
                       help="worker processes (default: all cores)")
        p.add_argument("--scheduler", default=None, metavar="local|tcp://HOST:PORT",
                       help="run on Dask: 'local' starts a LocalCluster of --workers processes, "
                            "an address joins a running scheduler (default: a local process "
                            "pool)")
    p.add_argument("--json", action="store_true", help="machine-readable output (SI keys)")
    p.add_argument("--max-time", type=max_time, default=None, metavar="SECONDS",
                   help="stop with a refusal (exit 2) instead of running longer than this "
                        "wall time (default: no limit); finished points stay in the store")


def register(subparsers):
    group = subparsers.add_parser(
        "study", help="studies at scale: run, status, collect, optimise (grid, Monte Carlo, "
                      "Sobol, Morris, optuna) through a resumable store")
    sub = group.add_subparsers(dest="study_command", metavar="ACTION", parser_class=type(group))
    r = sub.add_parser("run", help="run the points the store lacks (resumes by default)")
    _common(r)
    mode = r.add_mutually_exclusive_group()
    mode.add_argument("--resume", action="store_true", default=True,
                      help="compute only the missing points (the default)")
    mode.add_argument("--fresh", action="store_true", help="forget the stored points first")
    r.add_argument("--retry-failed", action="store_true", help="run the failed points again")
    r.set_defaults(run=run_run)
    s = sub.add_parser("status", help="done / failed / missing points")
    _common(s, workers=False)
    s.set_defaults(run=run_status)
    c = sub.add_parser("collect", help="one xarray Dataset on the study's dimensions, with "
                                       "quantiles or sensitivity indices")
    _common(c, workers=False)
    c.add_argument("--out", metavar="FILE.nc", help="write the Dataset (NetCDF, or .json)")
    c.add_argument("--plot", metavar="DIR", help="write the figures (PNG) into this folder")
    c.set_defaults(run=run_collect)
    o = sub.add_parser("optimise", help="the [optimise] problem: Pareto front and best pumps")
    _common(o)
    o.add_argument("--out", metavar="FILE.nc", help="write the trials (NetCDF, or .json)")
    o.add_argument("--plot", metavar="FILE.png", help="the Pareto-front figure")
    o.add_argument("--pumps", metavar="DIR", help="write best.toml and front-NN.toml here")
    o.set_defaults(run=run_optimise)
    group.set_defaults(run=None)


def _workers(args) -> int:
    if args.workers is None:
        return all_cores()
    if not 1 <= args.workers <= 1024:
        raise InputError("--workers", args.workers, "must lie in [1, 1024]")
    return args.workers


def _load(args):
    from gearpump.api_study import load_study

    return load_study(args.study)


class _Flags:
    """Show an API refusal under this command's flags."""

    def __enter__(self):
        return self

    def __exit__(self, kind, exc, tb):
        if isinstance(exc, InputError) and exc.key in _FLAGS:
            raise type(exc)(_FLAGS[exc.key], exc.value, exc.rule) from None
        return False


def run_run(args) -> int:
    from gearpump.api_study import run_study

    study = _load(args)
    with _Flags():
        report = run_study(study, workers=_workers(args), scheduler=args.scheduler,
                           store=args.store, fresh=args.fresh, retry_failed=args.retry_failed,
                           progress=show_progress() and not args.json)
    out = {"study": study.name, "points": report.total, "reused": report.reused,
           "run": report.executed, "done": report.done, "failed": report.failed,
           "backend": report.backend, "wall_time_s": report.wall_time_s,
           "store": str(Path(args.store).expanduser().resolve() if args.store else study.store)}
    if args.json:
        print_json(out)
        return 0
    print(f"{study.name}: {report.total} points, {report.reused} from the store, "
          f"{report.executed} run ({report.done} done, {report.failed} failed) on "
          f"{report.backend} in {report.wall_time_s:.1f} s")
    print(f"  store {out['store']}")
    return 0


def run_status(args) -> int:
    from gearpump.api_study import study_status

    study = _load(args)
    with _Flags():
        status = study_status(study, store=args.store)
    if args.json:
        print_json(status.to_dict())
        return 0
    print(f"{study.name}: {status.total} points: {status.done} done, {status.failed} failed, "
          f"{status.missing} missing")
    for point, error in status.errors:
        print(f"  failed {point}: {error}")
    return 0


def run_collect(args) -> int:
    from gearpump.api_study import collect_study

    if args.out:
        check_output_path("--out", args.out)
    study = _load(args)
    with _Flags():
        result = collect_study(study, store=args.store)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    summary = result.summary()
    if args.json:
        print_json({**summary, "files": [str(p) for p in written]})
        return 0
    print(f"{summary['study']}: {summary['points']} points: {summary['done']} done, "
          f"{summary['failed']} failed, {summary['missing']} missing")
    for name, entry in summary["outputs"].items():
        if entry.get("n"):
            q = entry.get("quantiles")
            spread = (f", 5/50/95 %: {q['q05']:.6g} / {q['q50']:.6g} / {q['q95']:.6g}"
                      if q else "")
            print(f"  {name} [{entry['units']}]: {entry['min']:.6g} .. {entry['max']:.6g}"
                  f"{spread}")
    for field in ("sobol_first", "sobol_total", "morris_mu_star"):
        for output, values in summary.get(field, {}).items():
            shown = ", ".join(f"{k}: {'-' if v is None else f'{v:.3g}'}" for k, v in values.items())
            print(f"  {field} of {output}: {shown}")
    for path in written:
        print(f"  wrote {path}")
    return 0


def run_optimise(args) -> int:
    from gearpump.api_study import optimise_study, write_best_pumps

    if args.out:
        check_output_path("--out", args.out)
    study = _load(args)
    if study.optimise is None:
        raise InputError("STUDY", args.study, "has no [optimise] table")
    with _Flags():
        result = optimise_study(study, workers=_workers(args), scheduler=args.scheduler,
                                store=args.store, progress=show_progress() and not args.json)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    if args.pumps:
        written.extend(write_best_pumps(study, result, args.pumps))
    summary = result.summary()
    if args.json:
        print_json({**summary, "files": [str(p) for p in written]})
        return 0
    print(f"{summary['study']}: {summary['trials']} trials ({summary['failed_trials']} failed), "
          f"{summary['points_run']} points run, {summary['points_reused']} from the store; "
          f"{len(summary['front'])} on the front")
    best = summary["best"]
    if best:
        params = ", ".join(f"{k} = {v:.6g}" for k, v in best["parameters"].items())
        objs = ", ".join(f"{k} = {v:.6g}" for k, v in best["objectives"].items())
        print(f"  best trial {best['trial']}: {params}: {objs}")
    for path in written:
        print(f"  wrote {path}")
    return 0
