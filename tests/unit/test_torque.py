"""Shaft torque and hydro-mechanical efficiency (issue 11 item 5): each viscous torque against
an independent computation (a finite-difference film, quadrature, the Reynolds film field,
a simulated path of contact), and the power balance of an LP point."""

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

import gearpump as gp
from gearpump.loads import torque as tq

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
LP_PUMP = str(EXAMPLES / "ch3_table6.toml")
INDUSTRIAL = str(EXAMPLES / "industrial_8cc.toml")


# ----------------------------------------------------------------------------- closed forms

def _film(viscosity, wall_speed, h, length, dp, n=2001):
    """Plane film solved by finite differences: mu u'' = dp/dx, u(0) = U (the moving wall),
    u(h) = 0; returns y, u."""
    y = np.linspace(0.0, h, n)
    dy = y[1] - y[0]
    a = np.zeros((n, n))
    rhs = np.full(n, dp / length / viscosity * dy * dy)
    for i in range(1, n - 1):
        a[i, i - 1:i + 2] = (1.0, -2.0, 1.0)
    a[0, 0] = a[-1, -1] = 1.0
    rhs[0], rhs[-1] = wall_speed, 0.0
    from scipy.linalg import solve_banded

    ab = np.zeros((3, n))
    ab[0, 1:] = np.diag(a, 1)
    ab[1] = np.diag(a)
    ab[2, :-1] = np.diag(a, -1)
    return y, solve_banded((1, 1), ab, rhs)


@pytest.mark.parametrize("dp", [0.0, 28e5, -5e5])
def test_wall_force_against_a_finite_difference_film(dp):
    mu, u, h, length, width = 0.018, 3.0, 20e-6, 1.2e-3, 7.5e-3
    y, vel = _film(mu, u, h, length, dp)
    shear_at_wall = -mu * (-3 * vel[0] + 4 * vel[1] - vel[2]) / (2 * (y[1] - y[0]))
    couette, share = tq.couette_poiseuille_wall_force(mu, u, h, length, width, dp)
    assert couette + share == pytest.approx(shear_at_wall * length * width, rel=1e-6)
    # the energy of the film: wall power = dissipation + pressure work on the flow
    q = np.trapezoid(vel, y) * width                     # forward (with the wall) [m^3/s]
    dissipation = mu * np.trapezoid(np.gradient(vel, y) ** 2, y) * length * width
    assert u * (couette + share) == pytest.approx(dissipation + q * dp, rel=1e-5, abs=1e-12)


def test_polar_moment_of_polygons():
    ang = np.linspace(0, 2 * np.pi, 20001)[:-1]
    r = 0.013
    circle = r * np.column_stack([np.cos(ang), np.sin(ang)])
    assert tq.polygon_polar_moment(circle) == pytest.approx(np.pi * r ** 4 / 2, rel=1e-7)
    a, d = 0.004, 0.02            # square of side a centred at (d, 0): J = a^4/6 + a^2 d^2
    square = np.array([[d - a / 2, -a / 2], [d + a / 2, -a / 2], [d + a / 2, a / 2],
                       [d - a / 2, a / 2]])
    assert tq.polygon_polar_moment(square[::-1]) == pytest.approx(a ** 4 / 6 + a ** 2 * d ** 2,
                                                                  rel=1e-12)


def test_gear_face_moment_against_grid_quadrature():
    """J of a gear face (tooth spaces open, the bore removed) against a midpoint rule on a
    polar grid with a point-in-outline test."""
    from matplotlib.path import Path as MPath

    from gearpump.geometry.outline import gear_outline
    from gearpump.studies.geometry import gear_pair_from_input

    pair = gear_pair_from_input(gp.load_pump(INDUSTRIAL).gears)
    r_in = 0.011
    j = tq.face_polar_moment(pair, 0, r_in)
    outline = MPath(gear_outline(pair, 0))
    nr, nt = 250, 1500
    r = r_in + (np.arange(nr) + 0.5) * (pair.tip_radius[0] - r_in) / nr
    t = (np.arange(nt) + 0.5) * 2 * np.pi / nt
    rr, tt = np.meshgrid(r, t, indexing="ij")
    inside = outline.contains_points(np.column_stack([(rr * np.cos(tt)).ravel(),
                                                      (rr * np.sin(tt)).ravel()]))
    d_a = (pair.tip_radius[0] - r_in) / nr * 2 * np.pi / nt * rr.ravel()
    grid = float(np.sum(inside * rr.ravel() ** 2 * d_a))
    assert j == pytest.approx(grid, rel=2e-3)
    disc = lambda ro: np.pi * (ro ** 4 - r_in ** 4) / 2  # noqa: E731
    assert disc(pair.root_radius[0]) < j < disc(pair.tip_radius[0])


def test_face_couette_torque_is_the_quadrature_of_the_shear():
    mu, w, h, ri, ro = 0.025, 157.0, 8e-6, 0.011, 0.018
    closed = tq.face_couette_torque(mu, w, h, np.pi * (ro ** 4 - ri ** 4) / 2)
    numeric, _ = quad(lambda r: mu * w * r / h * r * 2 * np.pi * r, ri, ro)
    assert closed == pytest.approx(numeric, rel=1e-10)


def test_journal_friction_petroff_limit_and_couette_quadrature():
    mu, w, r, length, c = 0.025, 157.0, 0.011, 0.022, 15e-6
    petroff = 2 * np.pi * mu * w * r ** 3 * length / c
    assert tq.journal_friction_torque(mu, w, r, length, c, 0.0, 0.0) == pytest.approx(petroff)
    eps = 0.7
    couette, _ = quad(lambda th: mu * w * r / (c * (1 + eps * np.cos(th))) * r * length * r,
                      0, 2 * np.pi)
    assert tq.journal_friction_torque(mu, w, r, length, c, eps, 0.0) == pytest.approx(couette,
                                                                                      rel=1e-9)


def test_journal_friction_poiseuille_share_from_the_reynolds_film():
    """e F_t / 2 equals (1/2) int h dp/dtheta dA / R over the finite-difference film."""
    from gearpump.bearings.reynolds import film_force, film_pressure

    eps, ld = 0.6, 1.0
    theta, zeta, p = film_pressure(eps, ld)
    _, ft = film_force(eps, ld)
    h = 1.0 + eps * np.cos(theta)
    dth = theta[1] - theta[0]
    dpdth = (np.roll(p, -1, axis=0) - np.roll(p, 1, axis=0)) / (2 * dth)
    w_z = np.full(len(zeta), zeta[1] - zeta[0])
    w_z[[0, -1]] *= 0.5
    # dimensionless: scale mu w R^3 L / C^2 on p; torque share / (scale C) = eps Ft / 2
    share = 0.5 * float(np.sum(h[:, None] * dpdth * w_z[None, :]) * dth * 0.5)
    assert abs(share) == pytest.approx(0.5 * eps * abs(ft), rel=2e-2)


def test_bearing_point_matches_the_bearing_model():
    d, length, c, mu, w, load = 0.022, 0.022, 15e-6, 0.025, 157.0, 3000.0
    eps, ft, limit = tq.bearing_operating_point(d, length, c, mu, w, load)
    ref = gp.run_bearing(diameter=d, length=length, radial_clearance=c, viscosity=mu,
                         speed_rpm=w * 60 / (2 * np.pi), load=load).summary()
    assert not limit
    assert eps == pytest.approx(ref["eccentricity_ratio"], abs=1e-6)
    assert abs(ft) == pytest.approx(load * math.sin(math.radians(ref["attitude_angle_deg"])),
                                    rel=1e-5)
    eps, _, limit = tq.bearing_operating_point(d, length, c, mu, 5.0, 1e5)
    assert limit and eps == tq.MAX_BEARING_ECCENTRICITY


def test_mesh_loss_factor_against_a_simulated_path_of_contact():
    """Ohlendorf's H_v against the mean of mu F_i v_slide,i / P over a mesh cycle, the load
    carried by one pair in single contact and shared equally in double contact."""
    from gearpump.studies.geometry import gear_pair_from_input

    pair = gear_pair_from_input(gp.load_pump(INDUSTRIAL).replace({"gears.teeth": [12, 15]}).gears)
    poc, pb = pair.path_of_contact, pair.base_pitch
    s_a, s_p, s_d = poc["s_A"], poc["s_P"], poc["s_D"]
    h_v = tq.mesh_loss_factor(pair.teeth, (s_d - s_p) / pb, (s_p - s_a) / pb)
    z1, z2 = pair.teeth
    w1, w2 = 1.0, z1 / z2
    total = 0.0
    starts = np.linspace(0, pb, 20000, endpoint=False)
    for s0 in starts:
        s = s_a + s0 + pb * np.arange(-3, 4)
        s = s[(s >= s_a) & (s <= s_d)]
        total += np.sum(np.abs(s - s_p) * (w1 + w2)) / len(s)       # mu = 1, F = 1 shared
    mean_loss = total / len(starts)
    power = pair.base_radius[0] * w1
    assert h_v == pytest.approx(mean_loss / power, rel=1e-3)


def test_shaft_torque_is_the_power_balance_of_unequal_gears():
    teeth = (12, 15)
    w1 = 150.0
    w2 = w1 * teeth[0] / teeth[1]
    t1, t2, loss = 3.0, 5.0, 0.02
    t = tq.shaft_torque(t1, t2, teeth, loss)
    assert t * w1 == pytest.approx(t1 * w1 + t2 * w2 * (1 + loss), rel=1e-14)


def test_drag_torque_closes_the_thesis_power_balance():
    """Eqn 17: T_e w1 - dP Q_th = T_d1 w1 + T_d2 w2, with c from the tests themselves."""
    from gearpump.loads.drag import drag_coefficient_from_tests

    radii, teeth, w1 = (0.02, 0.024), (12, 15), 180.0
    c = float(drag_coefficient_from_tests(2.5, w1, 50e5, 1.2e-4, radii, teeth))
    w = (w1, w1 * teeth[0] / teeth[1])
    t1 = tq.drag_torque(c, 0.0, 0.0, w[0], w[0], radii[0])      # a1 w^-0 = c, a3 = 0
    t2 = tq.drag_torque(c, 0.0, 0.0, w[0], w[1], radii[1])
    assert t1 * w[0] + t2 * w[1] == pytest.approx(2.5 * w1 - 50e5 * 1.2e-4, rel=1e-12)


def test_hydromechanical_efficiency_iso_4409():
    assert tq.hydromechanical_efficiency(44e-6, 250e5, 181.52) == pytest.approx(0.9645, abs=1e-3)


# ----------------------------------------------------------------------------- an LP point

@pytest.fixture(scope="module")
def table6(cache):
    pump = gp.load_pump(LP_PUMP, ['kinematics.angular_step="0.5 deg"'])
    return pump, gp.run_lp(pump)


def _enthalpy(sol):
    """h(p) = int_{p_in}^p dp'/rho(p') [J/kg] of the solver's density law, by the trapezoid
    rule on a fine grid (the specific enthalpy of a barotropic oil)."""
    from gearpump.fluid.density_kernel import density

    lo = min(float(sol.pressures.min()), sol.inlet_pressure) - 1.0
    hi = max(float(sol.pressures.max()), sol.outlet_pressure) + 1.0
    grid = np.linspace(lo, hi, 20001)
    inv = np.array([1.0 / density(p, sol.oil.law)[0] for p in grid])
    h = np.concatenate([[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(grid))])
    h -= np.interp(sol.inlet_pressure, grid, h)
    return lambda p: np.interp(p, grid, h)


def _division_work(lp, d=1e-6):
    """Mean power [W] of the CV pressures on the moving mesh throats, sum of
    sigma_l (p_a - p_b): sigma_l = int U.n ds the area a throat line sweeps per second into
    its b side, from the throat geometry itself (the shortest lines between facing teeth of
    gearpump.lp.mesh_cells, differenced over +-d rad), not from the CV tables."""
    from gearpump.kinematics.analysis import with_minimum_backlash
    from gearpump.kinematics.mesh_frame import build_templates
    from gearpump.lp.mesh_cells import _throat_lines, adjacent_tooth_pairs
    from gearpump.studies.geometry import gear_pair_from_input
    from gearpump.studies.inputs import table_inputs

    sol, tab = lp.solution, lp.solution.tables
    assert sol.network.n_slices == 1
    pair = with_minimum_backlash(gear_pair_from_input(lp.pump.gears))
    tpl = build_templates(pair, flank_points=table_inputs(lp.pump).flank_points)

    def lines(t):
        return {(k, j): c for k, j, w, c in _throat_lines(tpl, t, adjacent_tooth_pairs(tpl, t))
                if w > 2 * tpl.seal_radius}

    power = np.zeros(tab.n_steps)
    for i in range(tab.n_steps):
        t = i * tab.step
        now, before, after = lines(t), lines(t - d), lines(t + d)
        for key, c in now.items():
            width = float(np.hypot(*(c[1] - c[0])))
            col = np.flatnonzero((tab.link_kind[i] == 0) & (tab.link_a[i] >= 0)
                                 & (np.abs(tab.link_width[i] - width) <= 1e-12 * width))
            if len(col) != 1 or key not in before or key not in after:
                continue          # a cut with one CV on both sides, or one just opening
            a, b = tab.link_a[i, col[0]], tab.link_b[i, col[0]]
            along = (c[1] - c[0]) / width
            normal = np.array([-along[1], along[0]])          # points to the a side
            speed = ((after[key] - before[key]) / (2 * d)).mean(axis=0)   # [m/rad]
            sigma = width * float(speed @ normal) * sol.network.slice_width[0] * sol.speed
            power[i] += sigma * (sol.pressures[i, a] - sol.pressures[i, b])
    return float(power.mean())


def _power_terms(lp):
    """Hydraulic power out and every dissipation of the LP point, from the branch flows
    (not from the torques), in the terms of the exact energy identity of the network
    (docs/torque.md, "Energy balance: the exact identity") [W]:

    - ``hydraulic``: the enthalpy flux into the circuit, mean of mdot_line (h(p_o) - h(p_in));
      ``hydraulic_iso``: Q_e (p_out - p_in), the ISO 4409 figure;
    - ``throttling``: mdot (h_a - h_b) over the orifices inside the pump (ports, grooves,
      mesh), less ``division``, the work of the pressures on the moving throat lines;
    - ``poiseuille``: mdot (h_a - h_b) of the gap branches less the drag flows' pressure work
      q0 (p_a - p_b), which the moving walls do (the Poiseuille shares of the torques);
    - ``couette``: mu U^2/h over the tip lands under the bore and both faces of each gear;
    - ``bearings``: the bearings' friction power."""
    from gearpump.fluid.density_kernel import density
    from gearpump.lp.network import ORIFICE_KINDS
    from gearpump.lp.postprocess import branch_flows
    from gearpump.studies.efficiency import torque_inputs
    from gearpump.studies.geometry import gear_pair_from_input

    sol, pump = lp.solution, lp.pump
    net, n = sol.network, sol.tables.n_steps
    q_or, q_lin = branch_flows(sol)
    end = sol.inlet_pressure if net.line_node >= 0 else sol.outlet_pressure
    p_all = np.concatenate([sol.pressures, np.tile([sol.inlet_pressure, end], (n, 1))], axis=1)
    rows = np.arange(n)[:, None]
    h = _enthalpy(sol)
    rho = np.vectorize(lambda p: density(p, sol.oil.law)[0])

    def ends(a, b):
        ok = a >= 0
        return ok, p_all[rows, np.where(ok, a, 0)], p_all[rows, np.where(ok, b, 0)]

    ok, pa, pb = ends(net.orifice_a[:n], net.orifice_b[:n])
    m_or = np.where(ok, rho(np.maximum(pa, pb)) * q_or, 0.0)        # [kg/s], a -> b
    work_or = (m_or * (h(pa) - h(pb))).mean(axis=0)
    outside = np.isin(net.orifice_kind[0], [ORIFICE_KINDS.index("line"), ORIFICE_KINDS.index("load")])
    ok, pa, pb = ends(net.linear_a[:n], net.linear_b[:n])
    m_lin = np.where(ok, rho(np.where(q_lin >= 0, pa, pb)) * q_lin, 0.0)
    drag_work = float((np.where(ok, net.linear_q0[:n], 0.0) * (pa - pb)).sum(axis=1).mean())
    poiseuille = float((m_lin * (h(pa) - h(pb))).mean(axis=0).sum()) - drag_work
    pair = gear_pair_from_input(pump.gears)
    ti = torque_inputs(pump, sol, pair)
    z1, z2 = pair.teeth
    w = (sol.speed, sol.speed * z1 / z2)
    sealed = sol.tables.tip_sealed[:n]
    couette = 0.0
    for g, cols in ((0, slice(0, z1)), (1, slice(z1, z1 + z2))):
        u = w[g] * pair.tip_radius[g]
        couette += (ti.viscosity * u * u * pair.facewidth * sealed[:, cols].sum(axis=1).mean()
                    / ti.radial_clearance[g])
        # face: int mu (w r)^2 / h dA over both faces, by the grid-checked polygon moment
        couette += 2 * ti.viscosity * w[g] ** 2 * tq.face_polar_moment(
            pair, g, ti.face_inner_radius[g]) / ti.lateral_clearance
    # bushings: the bearing model's own solution (gp.run_bearing) under half the mean load
    # of each gear (pressure + mesh force of the CM loads), its friction power
    from gearpump.loads.pressure_methods import gear_loads

    loads = gear_loads(sol, pair, "CM")
    force = loads["force"].mean(axis=0) + loads["mesh_force"].mean(axis=0)
    brg = pump.bearings
    bearings = 0.0
    for g in (0, 1):
        load = 0.5 * float(np.hypot(*force[g]))
        b = gp.run_bearing(diameter=brg.diameter, length=brg.length,
                           radial_clearance=brg.radial_clearance, viscosity=ti.viscosity,
                           speed_rpm=w[g] * 60 / (2 * np.pi), load=load).summary()
        eps, phi = b["eccentricity_ratio"], math.radians(b["attitude_angle_deg"])
        r = brg.diameter / 2
        one = (2 * np.pi * ti.viscosity * w[g] * r ** 3 * brg.length
               / (brg.radial_clearance * math.sqrt(1 - eps ** 2))
               + 0.5 * eps * brg.radial_clearance * load * math.sin(phi))
        bearings += 2 * one * w[g]
    s = lp.summary()
    division = _division_work(lp)
    p_o = sol.pressures[:, net.outlet_node]
    return {"hydraulic": float((m_or[:, net.line_column] * h(p_o)).mean()),
            "hydraulic_iso": s["mean_outlet_flow_m3_s"] * (sol.outlet_pressure - sol.inlet_pressure),
            "throttling": float(work_or[~outside].sum()) - division, "division": division,
            "poiseuille": poiseuille, "couette": couette, "bearings": bearings, "omega": w}


#: shaft power = hydraulic power + every dissipation, to this fraction of the shaft power
#: (docs/torque.md, "Energy balance: the exact identity": measured -4.6e-4 at this point,
#: -8.7e-4 at 10 bar, -2.1e-4 at 100 bar)
ENERGY_CLOSURE = 1e-3

def _closure(lp) -> float:
    """(shaft power - hydraulic power - dissipation) / shaft power of an LP result."""
    terms = _power_terms(lp)
    per = gp.run_efficiency(lp)
    shaft = per["shaft_torque_nm"] * terms["omega"][0]
    assert lp.summary()["shaft_torque_nm"] == per["shaft_torque_nm"]
    assert terms["bearings"] > 0 and terms["couette"] > 0
    dissipated = terms["throttling"] + terms["poiseuille"] + terms["couette"] + terms["bearings"]
    return (shaft - (terms["hydraulic"] + dissipated)) / shaft


def test_energy_closes(table6):
    """Shaft power = hydraulic power out + every dissipation."""
    _, lp = table6
    assert abs(_closure(lp)) <= ENERGY_CLOSURE


@pytest.mark.parametrize("gauge_bar", [10.0, 100.0])
def test_energy_closes_over_pressure(cache, gauge_bar):
    """The identity at 10 and 100 bar: the compressible terms (h against p/rho) grow with the
    pressure, the throat work does not."""
    pump = gp.load_pump(LP_PUMP, ['kinematics.angular_step="0.5 deg"',
                                  f'operating.outlet_pressure="{gauge_bar + 1.01325} bar"'])
    assert abs(_closure(gp.run_lp(pump))) <= ENERGY_CLOSURE


def test_energy_closes_with_unequal_gears(cache):
    """z = 12/14: the driven gear's torques reach the shaft through the gear ratio (a ratio
    inverted moves the balance by 15 %). At 0.25 deg (-1.2e-4): at 0.5 and 1 deg V_var
    transitions at consecutive frames leave -5.7e-3 and +3.1e-3 (docs/torque.md)."""
    pump = gp.load_pump(INDUSTRIAL, ['kinematics.angular_step="0.25 deg"', "gears.teeth=[12, 14]",
                                     'operating.outlet_pressure="51.01325 bar"'])
    lp = gp.run_lp(pump)
    assert abs(_closure(lp)) <= ENERGY_CLOSURE
    s = lp.summary()
    assert sum(s["torque_budget_nm"].values()) == pytest.approx(s["shaft_torque_nm"], rel=1e-12)
    lp.pump = pump.replace({"losses.mesh_friction_coefficient": 0.05})
    e = gp.run_efficiency(lp)
    assert e["torque_budget_nm"]["mesh_friction"] > 0
    assert sum(e["torque_budget_nm"].values()) == pytest.approx(e["shaft_torque_nm"], rel=1e-12)


def test_budget_sums_and_efficiencies(table6):
    pump, lp = table6
    s = lp.summary()
    budget = s["torque_budget_nm"]
    assert set(budget) == {"pressure", "tip_shear", "face_shear", "bearings", "mesh_friction",
                           "drag"}
    assert sum(budget.values()) == pytest.approx(s["shaft_torque_nm"], rel=1e-12)
    assert 0.0 < s["hydromechanical_efficiency"] < 1.0
    ideal = s["derived_displacement_m3_per_rev"] * (pump.operating.outlet_pressure
                                            - pump.operating.inlet_pressure) / (2 * np.pi)
    assert s["hydromechanical_efficiency"] == pytest.approx(ideal / s["shaft_torque_nm"])
    assert s["overall_efficiency"] == pytest.approx(s["volumetric_efficiency"]
                                                    * s["hydromechanical_efficiency"])
    assert budget["mesh_friction"] == 0.0 and budget["drag"] == 0.0
    for key in ("tip_shear", "face_shear", "bearings"):
        assert budget[key] > 0


def test_mesh_friction_and_drag_keys(table6, tmp_path):
    """losses.mesh_friction_coefficient adds mu H_v x the driven gear's torque; a named
    fit-drag result adds c r_b^2 omega per gear."""
    from gearpump.studies.efficiency import efficiency

    pump, lp = table6
    base = efficiency(lp)
    lp.pump = pump.replace({"losses.mesh_friction_coefficient": 0.06})
    try:
        with_mesh = efficiency(lp)
        fit = gp.fit_drag(pump, EXAMPLES / "drag_tests_synthetic.csv")
        fit.save(tmp_path / "drag.json")
        lp.pump = pump.replace({"losses.drag_fit": str(tmp_path / "drag.json")})
        with_drag = efficiency(lp)
    finally:
        lp.pump = pump
    from gearpump.studies.geometry import gear_pair_from_input

    pair = gear_pair_from_input(pump.gears)
    poc, pb = pair.path_of_contact, pair.base_pitch
    h_v = tq.mesh_loss_factor(pair.teeth, (poc["s_D"] - poc["s_P"]) / pb, (poc["s_P"] - poc["s_A"]) / pb)
    from gearpump.studies.efficiency import torque_inputs

    out = tq.torque_budget(lp.solution, pair, torque_inputs(pump, lp.solution, pair))
    driven = sum(out["per_gear"][k][1] for k in tq.BUDGET_KEYS)        # at gear 2 [N m]
    z1, z2 = pair.teeth
    expected_mesh = 0.06 * h_v * driven * z1 / z2
    assert with_mesh["torque_budget_nm"]["mesh_friction"] == pytest.approx(expected_mesh, rel=1e-12)
    gain = with_mesh["shaft_torque_nm"] - base["shaft_torque_nm"]
    assert gain == pytest.approx(expected_mesh, rel=1e-9)
    a = fit.summary()
    w = lp.solution.speed
    c = a["drag_a1_n_s_per_m"] * w ** -a["drag_a2"] + a["drag_a3_n_s_per_m"]
    expected = c * (pair.base_radius[0] ** 2 * w + pair.base_radius[1] ** 2 * w)   # equal gears
    assert with_drag["torque_budget_nm"]["drag"] == pytest.approx(expected, rel=1e-12)


def test_a_drag_fit_that_is_not_one_is_refused(table6, tmp_path):
    from gearpump.studies.efficiency import efficiency

    pump, lp = table6
    bad = tmp_path / "nothing.json"
    bad.write_text("{}")
    lp.pump = pump.replace({"losses.drag_fit": str(bad)})
    try:
        with pytest.raises(gp.InputError, match="losses.drag_fit"):
            efficiency(lp)
    finally:
        lp.pump = pump


def test_industrial_example_eta_hm_in_the_measured_range(cache):
    """REAL-PUMPS.md (Frosina et al. 2017, 44 cm^3/rev): eta_hm 0.86-0.97; at rated 250 bar
    and 1500 rpm the measured 0.965. The 8 cm^3/rev example there, at 0.5 deg."""
    pump = gp.load_pump(INDUSTRIAL, ['kinematics.angular_step="0.5 deg"'])
    lp = gp.run_lp(pump)
    s = lp.summary()
    assert abs(_closure(lp)) <= ENERGY_CLOSURE          # +4.9e-4 (docs/torque.md)
    assert 0.86 <= s["hydromechanical_efficiency"] <= 0.97
    assert 0.90 <= s["volumetric_efficiency"] <= 1.0
    assert not s["bearing_film_at_limit"]
