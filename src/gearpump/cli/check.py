"""``gearpump check FILE``: validate a pump file, report derived quantities and warnings."""

from __future__ import annotations

import math

from gearpump.cli.common import add_pump_arguments, load_pump, print_json


def register(subparsers):
    p = subparsers.add_parser("check", help="validate a pump file and report derived values")
    add_pump_arguments(p)
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import check_pump

    pump = load_pump(args.file, args.overrides)
    report = check_pump(pump)
    if args.json:
        print_json(report.to_dict())
        return 0
    g = report.pair
    mm = 1e3
    print(f"{pump.pump.name}: OK ({pump.source})")
    print(f"  teeth                      {g.teeth[0]} / {g.teeth[1]}")
    print(f"  centre distance            {g.center_distance * mm:.6f} mm "
          f"(tight mesh {g.tight_mesh_center_distance * mm:.6f} mm)")
    print(f"  operating pressure angle   {math.degrees(g.operating_pressure_angle):.6f} deg")
    print(f"  pitch / base radius        {g.pitch_radius[0] * mm:.6f} / {g.base_radius[0] * mm:.6f} mm"
          f"  |  {g.pitch_radius[1] * mm:.6f} / {g.base_radius[1] * mm:.6f} mm")
    print(f"  tip / root radius          {g.tip_radius[0] * mm:.6f} / {g.root_radius[0] * mm:.6f} mm"
          f"  |  {g.tip_radius[1] * mm:.6f} / {g.root_radius[1] * mm:.6f} mm")
    print(f"  contact ratio (transverse) {g.transverse_contact_ratio:.6f}"
          f"   overlap {g.overlap_ratio:.6f}")
    print(f"  form / involute start      {g.form_radius[0] * mm:.6f} mm ({_roll(g, 0)})"
          f"  |  {g.form_radius[1] * mm:.6f} mm ({_roll(g, 1)})")
    if any(g.undercut):
        print(f"  undercut                   {_yes(g.undercut[0])} / {_yes(g.undercut[1])}:"
              f" contact ratio {g.nominal_transverse_contact_ratio:.6f} nominal, loss "
              f"{g.contact_ratio_undercut_loss:.6f}")
    print(f"  normal backlash            {g.normal_backlash * 1e6:.3f} um")
    print(f"  tip-to-root clearance      {g.tip_to_root_clearance[0] * mm:.4f} / "
          f"{g.tip_to_root_clearance[1] * mm:.4f} mm")
    print(f"  displacement (closed form) {report.displacement_closed_form * 1e6:.6f} cm^3/rev")
    for w in report.warnings:
        print(f"  warning: {w}")
    return 0


def _roll(pair, gear: int) -> str:
    return f"roll angle {math.degrees(pair.involute_start_roll_angle[gear]):.4f} deg"


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"
