"""``gearpump dynamics FILE --speeds 500:6000:56 --pressures 10,20,30,40bar [--trap none|W|M|T]
--out sweep.nc [--json] [--plot FILE.png]``: Chapter 2 speed x pressure sweep."""

from __future__ import annotations

import numpy as np

from gearpump.cli.common import (
    add_pump_arguments,
    checked_outputs_then_pump,
    print_json_with_files,
    show_progress,
)
from gearpump.errors import InputError

#: most speeds, outlet pressures and operating points one sweep may ask for [-]
MAX_SPEEDS = 5000
MAX_PRESSURES = 200
MAX_POINTS = 20000

_SPEEDS_FORM = "must be start:stop:count in rpm (e.g. 500:6000:56) or one speed (e.g. 3000)"


def parse_speeds(text: str) -> np.ndarray:
    """``start:stop:count`` in rpm, or one speed; an optional unit suffix 'rpm' is accepted."""
    raw = text.strip().removesuffix("rpm").strip()
    if not raw:
        raise InputError("--speeds", text, "is empty; " + _SPEEDS_FORM)
    parts = raw.split(":")
    if len(parts) == 1:
        parts = [parts[0], parts[0], "1"]
    if len(parts) != 3 or not all(part.strip() for part in parts):
        raise InputError("--speeds", text, _SPEEDS_FORM)
    try:
        start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise InputError("--speeds", text, _SPEEDS_FORM) from None
    if not (np.isfinite(start) and np.isfinite(stop)) or start <= 0 or stop < start or count < 1:
        raise InputError("--speeds", text, "needs finite 0 < start <= stop and count >= 1")
    if count > MAX_SPEEDS:
        raise InputError("--speeds", text, f"asks for {count} speeds; at most {MAX_SPEEDS} per sweep")
    if count == 1 and stop != start:
        raise InputError("--speeds", text, "one point needs start = stop (e.g. 3000:3000:1)")
    if stop > 30000:
        raise InputError("--speeds", text, "speeds must be at most 30000 rpm")
    return np.linspace(start, stop, count)


def parse_pressures(text: str) -> np.ndarray:
    """Comma-separated outlet pressures; a unit written on the last (or every) value applies to
    the plain numbers, e.g. ``10,20,30,40bar`` or ``1MPa,2MPa``. Absolute, like the pump file."""
    from gearpump.config.units import parse_quantity

    items = [s.strip() for s in text.split(",")]
    if not any(items):
        raise InputError("--pressures", text, 'needs values with a unit, e.g. "10,20,30,40bar"')
    if not all(items):
        raise InputError("--pressures", text, 'has an empty item; write e.g. "10,20,30bar"')
    if len(items) > MAX_PRESSURES:
        raise InputError("--pressures", text,
                         f"lists {len(items)} pressures; at most {MAX_PRESSURES} per sweep")
    last = items[-1]
    num_end = 0
    while num_end < len(last) and (last[num_end].isdigit() or last[num_end] in ".eE+-"):
        num_end += 1
    unit = last[num_end:].strip()
    out = []
    for s in items:
        value = s
        try:
            float(s)
            value = f"{s} {unit}" if unit else s
        except ValueError:
            pass
        out.append(parse_quantity("--pressures", value, "Pa"))
    arr = np.array(out)
    if not np.all(np.isfinite(arr)):
        raise InputError("--pressures", text, "outlet pressures must be finite")
    if np.any(arr <= 0):
        raise InputError("--pressures", text, "outlet pressures (absolute) must be > 0")
    if np.any(arr > 2000e5):
        raise InputError("--pressures", text, "outlet pressures must be at most 2000 bar")
    return arr


def register(subparsers):
    p = subparsers.add_parser("dynamics", help="Chapter 2 nonlinear dynamics: speed x pressure sweep")
    add_pump_arguments(p)
    p.add_argument("--speeds", default=None, metavar="START:STOP:COUNT",
                   help="driving speeds in rpm (default: the pump's speed)")
    p.add_argument("--pressures", default=None, metavar="P1,P2,...UNIT",
                   help='absolute outlet pressures, e.g. "10,20,30,40bar" (default: the pump\'s)')
    p.add_argument("--trap", default=None, help="trapped pressure: none or a trap case (W, M, T)")
    p.add_argument("--out", metavar="FILE.nc", help="save the sweep as NetCDF")
    p.add_argument("--plot", metavar="FILE.png", help="mesh-force figure (FILE) and bearing forces")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.studies.dynamics import run_sweep

    pump = checked_outputs_then_pump(args, args.file)
    op = pump.operating
    given_speeds, given_pressures = args.speeds is not None, args.pressures is not None
    speeds = parse_speeds(args.speeds) if given_speeds else np.array([op.speed * 60 / (2 * np.pi)])
    pressures = parse_pressures(args.pressures) if given_pressures else np.array([op.outlet_pressure])
    if speeds.size * pressures.size > MAX_POINTS:
        raise InputError("--speeds", args.speeds, f"with {pressures.size} pressures makes "
                         f"{speeds.size * pressures.size} points; at most {MAX_POINTS} per sweep")
    if np.any(pressures <= pump.operating.inlet_pressure):
        shown = args.pressures if args.pressures else f"{op.outlet_pressure / 1e5:.6g} bar (pump file)"
        raise InputError("--pressures", shown, "outlet pressures (absolute) must exceed the inlet "
                         f"pressure {pump.operating.inlet_pressure / 1e5:.5g} bar")
    result = run_sweep(pump, speeds, pressures, trap=args.trap,
                       progress=show_progress() and not args.json,
                       speed_key="--speeds" if given_speeds else "operating.speed",
                       trap_key="--trap")
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(_plot(result, args.plot))
    s = result.summary()
    if args.json:
        return print_json_with_files(s, written)
    print(f"{s['pump']}: {s['points']} points, {s['converged_points']} converged, "
          f"{s['simulated_mesh_periods']} mesh periods in {s['wall_time_s']:.2f} s")
    ds = result.dataset
    for i, p in enumerate(ds["outlet_pressure"].values):
        rms = ds["mesh_force_rms"].values[i]
        j = int(np.argmax(rms))
        print(f"  P_out {p / 1e5:8.4g} bar: mesh-force RMS {rms.min():.1f} .. {rms.max():.1f} N "
              f"(max at {ds['speed'].values[j]:.0f} rpm)")
    for p in written:
        print(f"  wrote {p}")
    return 0


def _plot(result, path):
    from pathlib import Path

    from gearpump.plotting import save_figure

    path = Path(path)
    names = [path, path.with_name(path.stem + "_bearings" + path.suffix)]
    return [save_figure(fig, name) for fig, name in zip(result.plot(), names)]
