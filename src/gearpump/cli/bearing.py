"""``gearpump bearing``: one finite plain journal bearing under a steady load."""

from __future__ import annotations

import math

from gearpump.cli.common import print_json
from gearpump.errors import InputError

_OPTIONS = (("diameter", "m", "journal diameter D, e.g. \"20 mm\""),
            ("length", "m", "bearing length L, e.g. \"20 mm\""),
            ("radial_clearance", "m", "radial clearance C, e.g. \"20 um\""),
            ("viscosity", "Pa*s", "dynamic viscosity mu, e.g. \"18 mPa*s\""),
            ("speed", "rad/s", "journal speed, e.g. \"3000 rpm\""),
            ("load", "N", "steady load W, e.g. \"2 kN\""))


#: plausible ranges of the SI inputs (low, high, as shown in the message)
_BOUNDS = {"diameter": (1e-3, 2.0, "[1 mm, 2 m]"),
           "viscosity": (1e-4, 100.0, "[0.1, 1e5] mPa*s"),
           "speed": (2 * math.pi / 60, 30000 * 2 * math.pi / 60, "[1, 30000] rpm"),
           "load": (0.0, 1e8, "(0, 100] MN")}


def register(subparsers):
    p = subparsers.add_parser("bearing", help="finite plain journal bearing: eccentricity, "
                                              "attitude, film thickness, stiffness, damping")
    for name, _unit, text in _OPTIONS:
        p.add_argument("--" + name.replace("_", "-"), dest=name, required=True, metavar="VALUE",
                       help=text + "; a unit is required")
    p.add_argument("--json", action="store_true", help="machine-readable output (SI keys)")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.bearings.journal import JournalBearing, solve_bearing
    from gearpump.config.units import parse_quantity

    values = {}
    for name, unit, _text in _OPTIONS:
        key = "--" + name.replace("_", "-")
        value = parse_quantity(key, getattr(args, name), unit)
        if not (math.isfinite(value) and value > 0):
            raise InputError(key, getattr(args, name), "must be > 0")
        values[name] = value
    for name, (low, high, shown) in _BOUNDS.items():
        if not low <= values[name] <= high:
            raise InputError("--" + name.replace("_", "-"), getattr(args, name), f"must lie in {shown}")
    if values["radial_clearance"] >= 0.05 * values["diameter"]:
        raise InputError("--radial-clearance", args.radial_clearance,
                         "must be below 5 % of the diameter (a thin film)")
    if values["radial_clearance"] < 1e-5 * values["diameter"]:
        raise InputError("--radial-clearance", args.radial_clearance,
                         "must be at least 1e-5 x the diameter")
    ratio = values["length"] / values["diameter"]
    if not 0.05 <= ratio <= 5.0:
        raise InputError("--length", args.length, f"L/D = {ratio:.4g} must lie in [0.05, 5] (the "
                         "range of the Reynolds solver and of its corrected closed forms)")
    bearing = JournalBearing(values["diameter"], values["length"], values["radial_clearance"],
                             values["viscosity"])
    try:
        result = solve_bearing(bearing, values["speed"], values["load"])
    except ValueError:
        raise InputError("--load", args.load, "is too high for this bearing: the film would "
                         "need an eccentricity ratio above 0.985; raise the speed, the size "
                         "or the viscosity") from None
    d = result.to_dict()
    if args.json:
        print_json(d)
        return 0
    print(f"journal bearing D = {bearing.diameter * 1e3:.4g} mm, L/D = "
          f"{bearing.length / bearing.diameter:.4g}, C = {bearing.radial_clearance * 1e6:.4g} um")
    print(f"  eccentricity ratio   {d['eccentricity_ratio']:.5f}")
    print(f"  attitude angle       {d['attitude_angle_deg']:.3f} deg")
    print(f"  min film thickness   {d['min_film_thickness_m'] * 1e6:.4f} um")
    print(f"  Sommerfeld number    {d['sommerfeld_number']:.5g}")
    k, c = d["stiffness_n_per_m"], d["damping_ns_per_m"]
    print(f"  stiffness [N/m]      [[{k[0][0]:.4e}, {k[0][1]:.4e}], [{k[1][0]:.4e}, {k[1][1]:.4e}]]")
    print(f"  damping [N s/m]      [[{c[0][0]:.4e}, {c[0][1]:.4e}], [{c[1][0]:.4e}, {c[1][1]:.4e}]]")
    print(f"  frame: {d['frame']}")
    return 0
