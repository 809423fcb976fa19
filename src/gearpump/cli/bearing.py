"""``gearpump bearing``: one finite plain journal bearing under a steady load."""

from __future__ import annotations

from gearpump.cli.common import print_json

_OPTIONS = (("diameter", "m", "journal diameter D, e.g. \"20 mm\""),
            ("length", "m", "bearing length L, e.g. \"20 mm\""),
            ("radial_clearance", "m", "radial clearance C, e.g. \"20 um\""),
            ("viscosity", "Pa*s", "dynamic viscosity mu, e.g. \"18 mPa*s\""),
            ("speed", "rad/s", "journal speed, e.g. \"3000 rpm\""),
            ("load", "N", "steady load W, e.g. \"2 kN\""))


def register(subparsers):
    p = subparsers.add_parser("bearing", help="finite plain journal bearing: eccentricity, "
                                              "attitude, film thickness, stiffness, damping")
    for name, _unit, text in _OPTIONS:
        p.add_argument("--" + name.replace("_", "-"), dest=name, required=True, metavar="VALUE",
                       help=text + "; a unit is required")
    p.add_argument("--json", action="store_true", help="machine-readable output (SI keys)")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import solve_journal_bearing
    from gearpump.config.units import parse_quantity

    keys = {name: "--" + name.replace("_", "-") for name, _unit, _text in _OPTIONS}
    shown = {name: getattr(args, name) for name in keys}
    values = {name: parse_quantity(keys[name], shown[name], unit) for name, unit, _ in _OPTIONS}
    result = solve_journal_bearing(values, shown, keys)
    bearing = result.bearing
    d = result.summary()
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
