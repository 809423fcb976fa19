"""``gearpump lp FILE``: the lumped-parameter fluid model at the pump's operating point."""

from __future__ import annotations

import sys

from gearpump.cli.common import (
    add_pump_arguments,
    checked_outputs_then_pump,
    print_json_with_files,
    show_progress,
)
from gearpump.parallel import all_cores


def register(subparsers):
    p = subparsers.add_parser(
        "lp", help="LP fluid model: tooth-space pressures, volumetric efficiency, ripple")
    add_pump_arguments(p)
    p.add_argument("--plot", metavar="FILE.png",
                   help="tooth-space pressure vs angle for both gears, and the delivery ripple "
                        "with its spectrum; the loss budget's bar chart beside it "
                        "(FILE_budget.png)")
    p.add_argument("--out", metavar="FILE.nc", help="save the result as NetCDF")
    p.add_argument("--micromotion", action="store_true",
                   help="couple the LP model with the gear-centre motion on the journal "
                        "bearings ([bearings] section) and the tip clearances")
    p.add_argument("--no-cache", action="store_true",
                   help="recompute the geometry tables instead of reading the cache")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import run_lp, run_micromotion
    from gearpump.results.lp import run_summary_lines

    pump = checked_outputs_then_pump(args, args.file)
    if show_progress() and not args.json:
        from gearpump.studies.lp import lp_budget

        b = lp_budget(pump)
        print(f"LP budget: at most {b['max_cycles']} mesh cycles of {b['table_frames']} "
              f"frames, {b['max_newton_iterations']:.3g} Newton iterations", file=sys.stderr)
    if args.micromotion:
        result = run_micromotion(pump, progress=show_progress() and not args.json,
                                 use_cache=not args.no_cache, workers=all_cores())
    else:
        result = run_lp(pump, progress=show_progress() and not args.json,
                        use_cache=not args.no_cache, workers=all_cores())
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    if args.json:
        return print_json_with_files(result.summary(), written)
    print(pump.pump.name)
    for line in run_summary_lines(result):
        print(line)
    for path in written:
        print(f"  wrote {path}")
    return 0
