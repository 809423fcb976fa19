"""``gearpump geometry FILE``: exact geometry and kinematics over a revolution."""

from __future__ import annotations

import math

from gearpump.cli.common import (
    add_pump_arguments,
    checked_outputs_then_pump,
    print_json_with_files,
    show_progress,
)


def register(subparsers):
    p = subparsers.add_parser("geometry",
                              help="gear-pair geometry, tooth-space volumes, kinematic flow")
    add_pump_arguments(p)
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the gear pair (FILE) and the kinematics (FILE_kinematics)")
    p.add_argument("--out", metavar="FILE.nc", help="save the kinematics as NetCDF")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import run_geometry

    pump = checked_outputs_then_pump(args, args.file)
    result = run_geometry(pump, progress=show_progress() and not args.json)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    if args.json:
        return print_json_with_files(result.summary(), written)
    d = result.summary()
    print(f"{pump.pump.name}")
    print(f"  displacement (tooth-space volumes) {d['displacement_m3_per_rev'] * 1e6:.6f} cm^3/rev")
    print(f"  displacement (closed form)         "
          f"{d['displacement_closed_form_m3_per_rev'] * 1e6:.6f} cm^3/rev")
    print(f"  flow irregularity                  {d['flow_irregularity']:.5f}")
    print(f"  trapped volume min / max           {d['trapped_volume_min_m3'] * 1e9:.4f} / "
          f"{d['trapped_volume_max_m3'] * 1e9:.4f} mm^3")
    print(f"  transverse contact ratio           {d['transverse_contact_ratio']:.6f}")
    print(f"  operating pressure angle           {d['operating_pressure_angle_deg']:.6f} deg")
    print(f"  angular step                       {math.degrees(d['angular_step_rad']):.5f} deg")
    for w in result.warnings:
        print(f"  warning: {w}")
    for p in written:
        print(f"  wrote {p}")
    return 0
