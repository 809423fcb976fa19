"""``gearpump report PUMP.toml [--analyses geometry,lp,loads] [--study STUDY.toml] --out
report.html [--json]``: one self-contained HTML report (issue 15 item 1)."""

from __future__ import annotations

import sys
import time

from gearpump.cli.common import (
    add_pump_arguments,
    check_output_path,
    flag_names,
    load_pump,
    print_json,
)


def register(subparsers):
    p = subparsers.add_parser(
        "report", help="one self-contained HTML report: inputs, figures, key results, sources")
    add_pump_arguments(p)
    p.add_argument("--analyses", default=None, metavar="A,B,...",
                   help="comma-separated, among geometry, modal, dynamics, lp, loads, map "
                        "(default geometry,lp,loads, and modal when the pump's [dynamics] "
                        "section works)")
    p.add_argument("--study", default=None, metavar="STUDY.toml",
                   help="add the collected result of a study (its done points; nothing is run)")
    p.add_argument("--out", required=True, metavar="FILE.html", help="the report file")
    p.set_defaults(run=run)


def run(args) -> int:
    import shlex

    from gearpump.parallel import all_cores
    from gearpump.report.build import build_report, check_analyses

    start = time.perf_counter()
    with flag_names(analyses="--analyses"):
        analyses = None if args.analyses is None else check_analyses(args.analyses.split(","))
    check_output_path("--out", args.out)
    pump = load_pump(args.file, args.overrides)
    study = None
    if args.study:
        from gearpump.api_study import load_study

        study = load_study(args.study)
    command = "gearpump " + " ".join(shlex.quote(a) for a in sys.argv[1:]) if sys.argv[1:] else ""
    doc = build_report(pump, analyses=analyses, study=study, command=command,
                       progress=sys.stderr.isatty() and not args.json, workers=all_cores())
    path = doc.save(args.out)
    if args.json:
        print_json({"file": str(path), "sections": [s.id for s in doc.sections],
                    "figures": doc.figure_count, "pump_hash": doc.pump_hash,
                    "wall_time_s": time.perf_counter() - start})
        return 0
    for s in doc.sections:
        state = f"error: {s.error}" if s.error else f"{len(s.figures)} figures"
        print(f"  {s.id}: {state}")
    print(f"report written to {path}")
    return 0
