"""Entry point of the ``gearpump`` command.

Bad input prints one line ``error: KEY = VALUE: RULE`` and exits with status 2; no traceback
is ever shown to a user (set ``GEARPUMP_DEBUG=1`` to see one for an internal error). A fault of
the environment (an ``OSError``: a file that cannot be read or written, a full disk; memory
exhausted) is reported the same way, naming the path and the operating-system reason.

SIGTERM and SIGHUP end the run like Ctrl-C: as an exception in the main thread, so that every
``finally`` block runs (temporary ``.part`` files are removed, worker processes stopped), then
exit status 128 + the signal number.
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
from concurrent.futures import BrokenExecutor

from gearpump import __version__
from gearpump.cli import bearing, check, demo, dynamics, fit_drag, geometry, loads, lp, modal, validate
from gearpump.cli import cavitation as cavitation_command
from gearpump.cli import detect as detect_command
from gearpump.cli import map as map_command
from gearpump.cli import report as report_command
from gearpump.cli import serve as serve_command
from gearpump.cli import study as study_command
from gearpump.cli.common import max_time
from gearpump.errors import InputError, abbreviate

SUBCOMMANDS = (check, geometry, modal, dynamics, fit_drag, lp, loads, bearing, validate, map_command,
               cavitation_command, detect_command, study_command, report_command, serve_command,
               demo)


class OneLineParser(argparse.ArgumentParser):
    """argparse that reports a bad command line as the standing one-line refusal (exit 2)
    instead of a usage block."""

    def error(self, message):  # noqa: D102 - argparse hook
        print(f"error: {abbreviate(self.prog)}: {abbreviate(message, 400)} "
              f"(see '{self.prog} --help')", file=sys.stderr)
        raise SystemExit(2)


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="gearpump", description="Performance of external gear pumps.")
    parser.add_argument("--version", action="version", version=f"gearpump {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=OneLineParser)
    for module in SUBCOMMANDS:
        module.register(sub)
    for name, command in sub.choices.items():
        if name in ("cavitation", "study"):  # their actions take --max-time themselves
            continue
        command.add_argument("--max-time", type=max_time, default=None, metavar="SECONDS",
                             help="stop with a refusal (exit 2) instead of running longer than "
                                  "this wall time (default: no limit)")
    return parser


class Terminated(BaseException):
    """The run received SIGTERM or SIGHUP (raised in the main thread by the handler)."""

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


def _raise_terminated(signum, frame):
    raise Terminated(signum)


@contextlib.contextmanager
def _terminate_as_exception():
    """Turn SIGTERM/SIGHUP into :class:`Terminated` for the enclosed run (main thread only)."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = {}
    for signum in (signal.SIGTERM, getattr(signal, "SIGHUP", None)):
        if signum is not None:
            previous[signum] = signal.signal(signum, _raise_terminated)
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)


def _os_error_line(exc: OSError) -> str:
    where = exc.filename if exc.filename is not None else "operating system"
    reason = exc.strerror or str(exc) or type(exc).__name__
    return f"error: {abbreviate(str(where))}: {abbreviate(reason, 200)}"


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
    from gearpump.studies.inputs import CLI_FLAGS, PUMP_KEYS, edge_keys

    try:
        # a refusal of the core names the pump-file key or the flag the user can change
        with (_terminate_as_exception(), edge_keys({**PUMP_KEYS, **CLI_FLAGS}),
              time_budget(getattr(args, "max_time", None))):
            return int(args.run(args) or 0)
    except InputError as exc:
        print(f"error: {exc.one_line()}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Terminated as exc:
        print(f"terminated by signal {exc.signum}", file=sys.stderr)
        return 128 + exc.signum
    except OSError as exc:  # the environment, not the input: a file, a folder, the disk
        if os.environ.get("GEARPUMP_DEBUG"):
            raise
        print(_os_error_line(exc), file=sys.stderr)
        return 2
    except BrokenExecutor:
        print("error: worker process: a worker died during the run (killed by the system, "
              "often for memory); rerun with a coarser kinematics.angular_step or fewer points",
              file=sys.stderr)
        return 2
    except MemoryError:
        print("error: memory: the run needs more memory than is available; use a coarser "
              "kinematics.angular_step or fewer points", file=sys.stderr)
        return 2
    except Exception as exc:  # never a traceback for users
        if os.environ.get("GEARPUMP_DEBUG"):
            raise
        print(f"gearpump: internal error: {type(exc).__name__}: {exc} "
              f"(set GEARPUMP_DEBUG=1 for details; please report it)", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
