"""``gearpump demo``: the main job on the example pumps, written to a report folder."""

from __future__ import annotations

from pathlib import Path

from gearpump.cli.common import show_progress
from gearpump.parallel import all_cores

DEMO_PUMPS = ("ch2_table1.toml", "ch3_table6.toml")


def example_path(name: str) -> Path:
    """Path of a shipped example pump file: package data, a real copy of ``examples/`` (the source)."""
    from importlib import resources

    return Path(str(resources.files("gearpump") / "data" / "examples" / name))


DEMO_DYNAMICS_PUMP = "ch2_table1.toml"


def _dynamics_section(out: Path, overrides) -> list[str]:
    """Short Chapter 2 speed sweep of the Table 1 pump: modes, Campbell, mesh and bearing RMS."""
    import numpy as np

    from gearpump.api import load_pump, run_dynamics, run_modal
    from gearpump.plotting import save_figure

    pump = load_pump(example_path(DEMO_DYNAMICS_PUMP), overrides=overrides)
    speeds = np.linspace(500, 6000, 23)
    pressures = pump.operating.inlet_pressure + np.array([10e5, 20e5, 30e5, 40e5])
    sweep = run_dynamics(pump, speeds, pressures, progress=show_progress())
    files = [sweep.save(out / "ch2_dynamics_sweep.nc")]
    modal = run_modal(pump, speeds_rpm=speeds)
    files.append(modal.save_json(out / "ch2_modal.json"))
    from gearpump.results.dynamics import plot_trap_comparison

    cases = {"none": run_dynamics(pump, speeds, pressures[1:2], trap="none")}
    for name in sorted(pump.dynamics.trap_cases):
        cases[name] = run_dynamics(pump, speeds, pressures[1:2], trap=name)
    figures = list(zip(sweep.figures(), ("ch2_mesh_force_rms.png", "ch2_bearing_force_rms.png")))
    figures.append((plot_trap_comparison(cases), "ch2_trap_cases.png"))
    figures += [(modal.plot_modes(), "ch2_mode_shapes.png"), (modal.plot_campbell(), "ch2_campbell.png")]
    for fig, name in figures:
        files.append(save_figure(fig, out / name, dpi=130))
    s = sweep.summary()
    rms = np.array(s["mesh_force_rms_n"])
    print(f"{pump.pump.name}: dynamics sweep {s['points']} points in {s['wall_time_s']:.2f} s")
    lines = [f"## Dynamics: {pump.pump.name}", "",
             f"- speed sweep 500-6000 rpm x 10/20/30/40 bar (gauge): {s['points']} points, "
             f"{s['converged_points']} at a periodic steady state, "
             f"{s['simulated_mesh_periods']} mesh periods in {s['wall_time_s']:.2f} s",
             f"- mesh-force RMS (harmonics 1-5): {rms.min():.1f} .. {rms.max():.1f} N",
             "- natural frequencies at the operating point: "
             + ", ".join(f"{f:.0f}" for f in modal.frequencies) + " Hz"]
    return lines + [f"- file: `{Path(p).name}`" for p in files] + [""]


DEMO_LP_PUMP = "ch3_table6.toml"


def _lp_section(out: Path, overrides) -> list[str]:
    """One LP operating point of the Table 6 pump: pressures, efficiency, ripple."""
    from gearpump.api import load_pump, run_lp

    pump = load_pump(example_path(DEMO_LP_PUMP), overrides=overrides)
    result = run_lp(pump, progress=show_progress(), workers=all_cores())
    files = [result.save(out / "ch3_lp.nc")]
    files += result.plot_files(out / "ch3_lp_pressures.png")
    d = result.summary()
    print(f"{pump.pump.name}: LP model eta_v {d['volumetric_efficiency']:.4f} in "
          f"{d['wall_time_s']:.2f} s")
    lines = [f"## LP fluid model: {pump.pump.name}", "",
             f"- operating point: {pump.operating.speed * 30 / 3.141592653589793:.0f} rpm, "
             f"{(pump.operating.outlet_pressure - pump.operating.inlet_pressure) / 1e5:.1f} bar",
             f"- volumetric efficiency: {d['volumetric_efficiency']:.5f}",
             f"- delivery flow: {d['mean_outlet_flow_m3_s'] * 6e4:.4f} L/min "
             f"(theoretical {d['theoretical_flow_m3_s'] * 6e4:.4f} L/min)",
             f"- outlet pressure ripple: {d['outlet_pressure_ripple_pa'] / 1e5:.3f} bar peak to "
             f"peak, fundamental {d['ripple_fundamental_hz']:.1f} Hz",
             f"- peak tooth-space pressure: {d['peak_pressure_pa'] / 1e5:.1f} bar",
             f"- periodic state after {d['cycles']} mesh cycles, mass balance error "
             f"{d['mass_balance_error']:.1e}, {d['wall_time_s']:.2f} s"]
    return lines + [f"- file: `{Path(p).name}`" for p in files] + [""]


DEMO_MAP_PUMP = "industrial_8cc.toml"
#: the demo map: the grid of Frosina et al. 2017's torque campaign (REAL-PUMPS.md), gauge
DEMO_MAP_SPEEDS_RPM = (1000.0, 1500.0, 2500.0)
DEMO_MAP_PRESSURES_BAR = (50.0, 150.0, 250.0)


def _map_section(out: Path, overrides) -> list[str]:
    """Efficiency map of the industrial 8 cm^3/rev example at 0.5 deg on a 3 x 3 grid."""
    import numpy as np

    from gearpump.api import load_pump, run_map

    pump = load_pump(example_path(DEMO_MAP_PUMP),
                     overrides=['kinematics.angular_step="0.5 deg"', *overrides])
    outlet = pump.operating.inlet_pressure + 1e5 * np.array(DEMO_MAP_PRESSURES_BAR)
    result = run_map(pump, DEMO_MAP_SPEEDS_RPM, outlet, workers=all_cores(),
                     progress=show_progress())
    files = [result.save(out / "industrial_map.nc")]
    files += result.plot_files(out / "industrial_map.png")
    s = result.summary()
    print(f"{pump.pump.name}: efficiency map of {len(s['speeds_rpm']) * len(outlet)} points in "
          f"{s['wall_time_s']:.1f} s")
    lines = [f"## Efficiency map: {pump.pump.name}", "",
             f"- LP model at {np.degrees(pump.kinematics.angular_step):g} deg, "
             f"{len(s['speeds_rpm'])} speeds x {len(outlet)} pressures in {s['wall_time_s']:.1f} s",
             "", "| speed [rpm] | dp [bar] | eta_v | eta_hm | eta_t | shaft torque [N m] |",
             "|---|---|---|---|---|---|"]
    for i, n in enumerate(s["speeds_rpm"]):
        for j, dp in enumerate(DEMO_MAP_PRESSURES_BAR):
            lines.append(f"| {n:.0f} | {dp:.0f} | {s['volumetric_efficiency'][i][j]:.4f} | "
                         f"{s['hydromechanical_efficiency'][i][j]:.4f} | "
                         f"{s['overall_efficiency'][i][j]:.4f} | {s['shaft_torque_nm'][i][j]:.2f} |")
    lines += ["", "Measured on a 44 cm³/rev pump at the same points (Frosina et al. 2017, "
              "REAL-PUMPS.md): η_hm 0.92-0.97 at 1000 rpm, 0.88-0.97 at 1500, 0.86-0.94 at 2500.",
              ""]
    return lines + [f"- file: `{Path(p).name}`" for p in files] + [""]


def write_demo_report(out: Path, overrides) -> Path:
    """Write ``out/index.html``: the HTML report of the LP example pump (geometry, lp, loads)."""
    from gearpump.api import load_pump
    from gearpump.report.build import build_report

    pump = load_pump(example_path(DEMO_LP_PUMP), overrides=overrides)
    command = "gearpump demo" + "".join(f" --set {o}" for o in overrides)
    doc = build_report(pump, analyses=("geometry", "lp", "loads"), command=command,
                       workers=all_cores())
    path = doc.save(out / "index.html")
    print(f"{pump.pump.name}: HTML report with {doc.figure_count} figures in "
          f"{doc.wall_time_s:.1f} s")
    return path


def register(subparsers):
    p = subparsers.add_parser("demo", help="run the example pumps and write a report folder")
    p.add_argument("--out", default="gearpump-report", metavar="DIR",
                   help="report folder (default: ./gearpump-report)")
    p.add_argument("--set", dest="overrides", action="append", default=[],
                   metavar="KEY=VALUE", help="override a key of every example pump")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import load_pump, run_geometry
    from gearpump.errors import InputError
    from gearpump.results.io import write_text_atomic

    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise InputError("--out", str(out), "exists and is not a folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError("--out", str(out), f"cannot create the report folder: {exc.strerror}") from None
    lines = ["# gearpump demo report", ""]
    for name in DEMO_PUMPS:
        pump = load_pump(example_path(name), overrides=args.overrides)
        stem = Path(name).stem
        result = run_geometry(pump, progress=show_progress())
        files = [result.save(out / f"{stem}_kinematics.nc"),
                 result.save_json(out / f"{stem}_geometry.json")]
        files += result.plot_files(out / f"{stem}_gear_pair.png")
        d = result.summary()
        lines += [f"## {pump.pump.name} ({name})", "",
                  f"- displacement (tooth-space volumes): {d['displacement_m3_per_rev'] * 1e6:.6f} cm³/rev",
                  f"- displacement (closed form): "
                  f"{d['displacement_closed_form_m3_per_rev'] * 1e6:.6f} cm³/rev",
                  f"- flow irregularity: {d['flow_irregularity']:.5f}",
                  f"- transverse contact ratio: {d['transverse_contact_ratio']:.6f}",
                  f"- trapped volume min/max: {d['trapped_volume_min_m3'] * 1e9:.4f} / "
                  f"{d['trapped_volume_max_m3'] * 1e9:.4f} mm³"]
        lines += [f"- warning: {w}" for w in result.warnings]
        lines += [f"- file: `{p.name}`" for p in files] + [""]
        print(f"{pump.pump.name}: displacement {d['displacement_m3_per_rev'] * 1e6:.4f} cm^3/rev")
    lines += _dynamics_section(out, args.overrides)
    lines += _lp_section(out, args.overrides)
    lines += _map_section(out, args.overrides)
    report = write_demo_report(out, args.overrides)
    lines += ["## HTML report", "", f"- file: `{report.name}` (geometry, LP model and loads of "
              f"{DEMO_LP_PUMP}, figures embedded)", ""]
    write_text_atomic(out / "report.md", "\n".join(lines) + "\n")
    print(f"report written to {out.resolve()}")
    return 0
