"""``gearpump map FILE --speeds 500:4000:8 --pressures 10,50,100,150,200,250bar
[--viscosities 20,30,40mPa*s] [--out map.nc] [--plot map.png] [--json]``: efficiency map."""

from __future__ import annotations

import numpy as np

from gearpump.cli.common import (
    add_pump_arguments,
    checked_outputs_then_pump,
    flag_names,
    print_json_with_files,
    show_progress,
)
from gearpump.cli.dynamics import parse_pressures, parse_speeds
from gearpump.errors import InputError
from gearpump.parallel import all_cores


def parse_viscosities(text: str) -> np.ndarray:
    """Comma-separated dynamic viscosities with a unit on the last (or every) value, e.g.
    ``20,30,40mPa*s``; SI [Pa s]."""
    from gearpump.config.units import parse_quantity

    items = [s.strip() for s in text.split(",")]
    if not all(items):
        raise InputError("--viscosities", text, 'needs values with a unit, e.g. "20,30,40mPa*s"')
    last = items[-1]
    end = 0
    while end < len(last) and (last[end].isdigit() or last[end] in ".eE+-"):
        end += 1
    unit = last[end:].strip()
    if not unit:
        raise InputError("--viscosities", text, 'needs a unit, e.g. "20,30,40mPa*s"')
    out = []
    for s in items:
        try:
            float(s)
            s = f"{s} {unit}"
        except ValueError:
            pass
        out.append(parse_quantity("--viscosities", s, "Pa*s"))
    return np.array(out, dtype=float)


def register(subparsers):
    p = subparsers.add_parser(
        "map", help="efficiency map: eta_v, eta_hm, eta_t and shaft torque over speed x pressure")
    add_pump_arguments(p)
    p.add_argument("--speeds", required=True, metavar="START:STOP:COUNT",
                   help="driving speeds in rpm, e.g. 500:4000:8")
    p.add_argument("--pressures", required=True, metavar="P1,P2,...UNIT",
                   help='absolute outlet pressures, as for dynamics, e.g. "10,50,100,150,200,250bar"')
    p.add_argument("--viscosities", default=None, metavar="MU1,MU2,...UNIT",
                   help='dynamic viscosities of a constant-property oil, a third axis, '
                        'e.g. "20,30,40mPa*s"')
    p.add_argument("--out", metavar="FILE.nc", help="save the map as NetCDF")
    p.add_argument("--plot", metavar="FILE.png",
                   help="eta_t contours over speed x pressure, eta_v and eta_hm against pressure")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import run_map

    pump = checked_outputs_then_pump(args, args.file)
    speeds = parse_speeds(args.speeds)
    outlet = parse_pressures(args.pressures)       # absolute, as --pressures of dynamics
    if np.any(outlet <= pump.operating.inlet_pressure):
        raise InputError("--pressures", args.pressures, "outlet pressures (absolute) must exceed "
                         f"the inlet pressure {pump.operating.inlet_pressure / 1e5:.5g} bar")
    viscosities = parse_viscosities(args.viscosities) if args.viscosities else None
    with flag_names(speeds_rpm="--speeds", outlet_pressures_pa="--pressures",
                    viscosities="--viscosities"):
        result = run_map(pump, speeds, outlet, viscosities, workers=all_cores(),
                         progress=show_progress() and not args.json)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    s = result.summary()
    if args.json:
        return print_json_with_files(s, written)
    print(f"{pump.pump.name}: {len(s['speeds_rpm'])} speeds x {len(s['outlet_pressures_pa'])} "
          f"pressures in {s['wall_time_s']:.1f} s")
    eta_t = np.asarray(s["overall_efficiency"])
    eta_v = np.asarray(s["volumetric_efficiency"])
    eta_hm = np.asarray(s["hydromechanical_efficiency"])
    if eta_t.ndim == 3:
        eta_t, eta_v, eta_hm = eta_t[..., 0], eta_v[..., 0], eta_hm[..., 0]
    print("  speed [rpm]  dp [bar]   eta_v    eta_hm   eta_t")
    for i, n in enumerate(s["speeds_rpm"]):
        for j, p in enumerate(s["outlet_pressures_pa"]):
            print(f"  {n:10.0f}  {(p - s['inlet_pressure_pa']) / 1e5:8.1f}  {eta_v[i, j]:.4f}  "
                  f"{eta_hm[i, j]:.4f}  {eta_t[i, j]:.4f}")
    for path in written:
        print(f"  wrote {path}")
    return 0
