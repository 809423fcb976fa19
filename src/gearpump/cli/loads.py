"""``gearpump loads FILE``: pressure force and torque on both gears from the LP pressures."""

from __future__ import annotations

from gearpump.cli.common import (
    add_pump_arguments,
    checked_outputs_then_pump,
    print_json_with_files,
    show_progress,
)
from gearpump.parallel import all_cores


def register(subparsers):
    p = subparsers.add_parser("loads", help="pressure force and torque on both gears (CM, PM1, PM2)")
    add_pump_arguments(p)
    p.add_argument("--method", choices=("CM", "PM1", "PM2"), default="CM",
                   help="CM: current method (CV pressures on their own flanks); PM1: the mesh "
                        "ignored; PM2: the mesh only while two contacts trap a volume "
                        "(thesis §3.4.4)")
    p.add_argument("--plot", metavar="FILE.png", help="force, direction and torque vs angle "
                                                       "(the other methods dashed, dotted)")
    p.add_argument("--out", metavar="FILE.nc", help="save the loads as NetCDF")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import LOAD_METHODS, run_loads, run_lp
    from gearpump.errors import InputError

    pump = checked_outputs_then_pump(args, args.file)
    lp = run_lp(pump, progress=show_progress() and not args.json, workers=all_cores())
    result = run_loads(lp, method=args.method)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        others = []
        for m in LOAD_METHODS:
            if m != args.method:
                try:
                    others.append(run_loads(lp, method=m))
                except InputError:      # outside its validity range: left out of the plot
                    pass
        written.extend(result.plot_files(args.plot, others=tuple(others)))
    d = result.summary()
    if args.json:
        return print_json_with_files(d, written)
    print(f"{pump.pump.name}: pressure loads ({d['method']})")
    for g in (0, 1):
        fx, fy = d["mean_force_n"][g]
        print(f"  gear {g + 1}: mean force ({fx:.2f}, {fy:.2f}) N, max |F| "
              f"{d['max_force_magnitude_n'][g]:.2f} N, mean torque {d['mean_torque_nm'][g]:.4f} N m")
    for path in written:
        print(f"  wrote {path}")
    return 0
