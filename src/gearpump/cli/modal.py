"""``gearpump modal FILE [--json] [--plot FILE.png]``: natural frequencies, mode shapes, mesh
participation of the linearised 6-DOF model, and a Campbell diagram."""

from __future__ import annotations

from gearpump.cli.common import add_pump_arguments, checked_outputs_then_pump, print_json_with_files


def register(subparsers):
    p = subparsers.add_parser("modal", help="modal analysis of the linearised dynamic model")
    add_pump_arguments(p)
    p.add_argument("--plot", metavar="FILE.png", help="mode shapes (FILE) and Campbell diagram")
    p.add_argument("--out", metavar="FILE.nc", help="save the modal data as NetCDF")
    p.set_defaults(run=run)


def run(args) -> int:
    from pathlib import Path

    from gearpump.api import run_modal
    from gearpump.plotting import save_figure

    pump = checked_outputs_then_pump(args, args.file)
    result = run_modal(pump)
    written = []
    if args.out:
        written.append(result.save(args.out))
    if args.plot:
        path = Path(args.plot)
        second = path.with_name(path.stem + "_campbell" + path.suffix)
        written.append(save_figure(result.plot_modes(), path))
        written.append(save_figure(result.plot_campbell(), second))
    d = result.summary()
    if args.json:
        return print_json_with_files(d, written)
    print(f"{d['pump']}: bearing load angles {d['bearing_load_angle_deg'][0]:.1f} / "
          f"{d['bearing_load_angle_deg'][1]:.1f} deg")
    for i, (f, part) in enumerate(zip(d["natural_frequencies_hz"], d["mesh_participation"])):
        print(f"  mode {i + 1}: {f:10.1f} Hz   mesh participation {part:.4f}")
    if d["complex_eigenvalues"]:
        print("  warning: the undamped model has complex eigenvalue pairs (circulatory bearing "
              "coupling, flutter without damping); frequencies are sqrt(|lambda|)/2pi")
    if d["non_positive_eigenvalues"]:
        print("  warning: a mode has no stiffness (0 Hz): check the bearing and shaft inputs")
    for p in written:
        print(f"  wrote {p}")
    return 0
