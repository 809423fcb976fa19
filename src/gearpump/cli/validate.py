"""``gearpump validate FILE TESTS.csv``: predicted against measured volumetric efficiency."""

from __future__ import annotations

from gearpump.cli.common import (
    add_pump_arguments,
    checked_outputs_then_pump,
    print_json_with_files,
    show_progress,
)
from gearpump.parallel import all_cores


def register(subparsers):
    p = subparsers.add_parser("validate", help="simulate each tested pump with its measured "
                                                "clearances and compare eta_v")
    add_pump_arguments(p)
    p.add_argument("tests", help="CSV of test results, units in the headers: sample, "
                                 "radial_clearance_1, radial_clearance_2, lateral_clearance, "
                                 "speed, delta_p, temperature, flow [, torque, "
                                 "volumetric_efficiency, derived_displacement, "
                                 "efficiency_basis = geometric (default) | derived]")
    p.add_argument("--micromotion", action="store_true", help="couple the gear micromotion")
    p.add_argument("--plot", metavar="FILE.png", help="parity plot (and FILE_conditions.png)")
    p.add_argument("--out", metavar="FILE.nc", help="save the comparison as NetCDF")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import run_validation

    pump = checked_outputs_then_pump(args, args.file)
    result = run_validation(pump, args.tests, micromotion=args.micromotion, workers=all_cores(),
                            progress=show_progress() and not args.json)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        written.extend(result.plot_files(args.plot))
    d = result.summary()
    if args.json:
        return print_json_with_files(d, written)
    print(f"{pump.pump.name}: {d['tests']} tests (efficiency basis: {d['efficiency_basis']})")
    print(f"  eta_v error (predicted - measured): mean {d['mean_error'] * 100:+.3f} pp, RMS "
          f"{d['rms_error'] * 100:.3f} pp, max {d['max_abs_error'] * 100:.3f} pp")
    for k, v in d["sensitivity_per_m"].items():
        print(f"  d eta_v / d {k}: {v * 1e-6 * 100:+.4f} pp per um")
    for path in written:
        print(f"  wrote {path}")
    return 0
