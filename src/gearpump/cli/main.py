"""Entry point of the ``gearpump`` command.

Bad input prints one line ``error: KEY = VALUE: RULE`` and exits with status 2; no traceback
is ever shown to a user (set ``GEARPUMP_DEBUG=1`` to see one for an internal error).
"""

from __future__ import annotations

import argparse
import os
import sys

from gearpump import __version__
from gearpump.cli import bearing, check, demo, dynamics, fit_drag, geometry, loads, lp, modal, validate
from gearpump.errors import InputError, abbreviate

SUBCOMMANDS = (check, geometry, modal, dynamics, fit_drag, lp, loads, bearing, validate, demo)


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad command line as the standing one-line refusal (exit 2)
    instead of a usage block."""

    def error(self, message):  # noqa: D102 - argparse hook
        print(f"error: {abbreviate(self.prog)}: {abbreviate(message, 400)} "
              f"(see '{self.prog} --help')", file=sys.stderr)
        raise SystemExit(2)


def _max_time(text: str) -> float:
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number of seconds")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="gearpump", description="Performance of external gear pumps.")
    parser.add_argument("--version", action="version", version=f"gearpump {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module in SUBCOMMANDS:
        module.register(sub)
    for command in sub.choices.values():
        command.add_argument("--max-time", type=_max_time, default=None, metavar="SECONDS",
                             help="stop with a refusal (exit 2) instead of running longer than "
                                  "this wall time (default: no limit)")
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # --help, --version, or the one-line refusal of OneLineParser
        return exc.code if isinstance(exc.code, int) else 2
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    from gearpump.budget import time_budget

    try:
        with time_budget(getattr(args, "max_time", None)):
            return int(args.run(args) or 0)
    except InputError as exc:
        print(f"error: {exc.one_line()}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # never a traceback for users
        if os.environ.get("GEARPUMP_DEBUG"):
            raise
        print(f"gearpump: internal error: {type(exc).__name__}: {exc} "
              f"(set GEARPUMP_DEBUG=1 for details; please report it)", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
