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
from gearpump.errors import InputError

SUBCOMMANDS = (check, geometry, modal, dynamics, fit_drag, lp, loads, bearing, validate, demo)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gearpump", description="Performance of external gear pumps.")
    parser.add_argument("--version", action="version", version=f"gearpump {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in SUBCOMMANDS:
        module.register(sub)
    return parser


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "run", None):
        parser.print_help()
        return 2
    try:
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
