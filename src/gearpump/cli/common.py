"""Shared CLI plumbing: pump-file loading with ``--set`` overrides, JSON output, progress."""

from __future__ import annotations

import contextlib
import json
import math
import sys

from gearpump.errors import InputError


def add_pump_arguments(parser, file_required: bool = True):
    if file_required:
        parser.add_argument("file", help="pump file (TOML, units on every dimensional value)")
    parser.add_argument("--set", dest="overrides", action="append", default=[],
                        metavar="KEY=VALUE",
                        help="override a pump-file key, e.g. --set gears.facewidth=\"30 mm\" "
                             "(the value is a TOML literal, else a string); repeatable")
    parser.add_argument("--json", action="store_true", help="machine-readable output (SI keys)")


def load_pump(path, overrides):
    from gearpump.api import load_pump as load

    return load(path, overrides=overrides)


def _finite(obj, key="result"):
    """Replace NaN/inf by JSON null, so that no NaN is ever emitted (a quantity that does not
    exist, such as a flank gap when no tooth is in mesh, becomes null)."""
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, dict):
        return {k: _finite(v, k) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_finite(v, key) for v in obj]
    return obj


def print_json_with_files(data: dict, written) -> int:
    """Print ``data`` as JSON with the list of files the command wrote; return exit code 0."""
    print_json({**data, "files": [str(p) for p in written]})
    return 0


def print_json(data: dict):
    clean = _finite(data)
    sys.stdout.write(json.dumps(clean, indent=2, allow_nan=False) + "\n")


def check_output_path(key: str, path) -> None:
    """Refuse, before any computation, an output file that cannot be written: a directory, a
    device, FIFO or socket, a read-only file, a symbolic link to anything but a regular file, a
    missing folder or one that takes no new file (:func:`gearpump.results.io.probe_target`)."""
    from pathlib import Path

    from gearpump.results.io import declare_output, probe_target

    if not path:
        return
    p = Path(path)
    if not p.name or p.name.startswith(".") and p.suffix == "":
        raise InputError(key, str(path), "needs a file name")
    probe_target(key, p)
    declare_output(key, p)


def check_plot_path(path) -> None:
    """A figure path must end in .png, .svg or .pdf."""
    from pathlib import Path

    if path and (Path(path).suffix.lower() not in (".png", ".svg", ".pdf") or Path(path).stem == ""):
        raise InputError("--plot", path, "must be a file name ending in .png, .svg or .pdf")


def checked_outputs_then_pump(args, pump_path):
    """Refuse unusable ``--plot``/``--out`` paths before any work, then load the pump file."""
    plot, out = getattr(args, "plot", None), getattr(args, "out", None)
    check_plot_path(plot)
    check_output_path("--out", out)
    check_output_path("--plot", plot)
    return load_pump(pump_path, args.overrides)


@contextlib.contextmanager
def flag_names(**flags):
    """Re-raise a refusal of the Python API under the CLI's names: ``flag_names(speeds_rpm=
    "--speeds")`` turns ``speeds_rpm = ...: rule`` into ``--speeds = ...: rule``."""
    try:
        yield
    except InputError as exc:
        if exc.key in flags:
            raise type(exc)(flags[exc.key], exc.value, exc.rule) from None
        raise


def show_progress() -> bool:
    return sys.stderr.isatty()


__all__ = ["InputError", "add_pump_arguments", "load_pump", "print_json", "show_progress"]


def max_time(text: str) -> float:
    """The ``--max-time`` argument: a positive number of seconds (argparse type)."""
    import argparse

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of seconds") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"{text!r} is not a positive number of seconds")
    return value
