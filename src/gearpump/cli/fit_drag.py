"""``gearpump fit-drag TESTS.csv --pump FILE [--json] [--plot FILE.png]``: drag-torque
regression of thesis Eqns 16-18 from performance tests (figure like thesis Fig. 8)."""

from __future__ import annotations

from gearpump.cli.common import checked_outputs_then_pump, print_json_with_files


def register(subparsers):
    p = subparsers.add_parser("fit-drag", help="fit the drag law c = a1 w^-a2 + a3 to tests")
    p.add_argument("tests", help="CSV: speed [rpm], delta_p [bar], torque [N*m], and optionally "
                                 "flow [L/min] with volumetric_efficiency [-]")
    p.add_argument("--pump", required=True, help="pump file (base radii, displacement)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE")
    p.add_argument("--json", action="store_true")
    p.add_argument("--plot", metavar="FILE.png", help="c against speed with the fit (thesis Fig. 8)")
    p.set_defaults(run=run)


def run(args) -> int:
    from gearpump.api import fit_drag
    from gearpump.plotting import save_figure

    pump = checked_outputs_then_pump(args, args.pump)
    result = fit_drag(pump, args.tests)
    fit = result.fit
    written = []
    if args.plot:
        written.append(save_figure(result.plot(), args.plot))
    if args.json:
        return print_json_with_files(result.summary(), written)
    print(f"{pump.pump.name}: drag law from {fit.n_points} tests ({result.source})")
    print(f"  a1 = {fit.a1:.6g} +- {fit.stderr[0]:.2g} N s/m")
    print(f"  a2 = {fit.a2:.6g} +- {fit.stderr[1]:.2g}")
    print(f"  a3 = {fit.a3:.6g} +- {fit.stderr[2]:.2g} N s/m")
    print(f"  R^2 = {fit.r_squared:.5f}, residual RMS {fit.residual_rms:.4g} N s/m")
    print("  pump-file lines:")
    print(f'    drag_a1 = "{fit.a1:.6g} N*s/m"')
    print(f"    drag_a2 = {fit.a2:.6g}")
    print(f'    drag_a3 = "{fit.a3:.6g} N*s/m"')
    for p in written:
        print(f"  wrote {p}")
    return 0
