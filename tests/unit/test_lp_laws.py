"""The branch laws as the LP network uses them: coefficients as built against their closed
forms, single-node networks against the orifice law, flow directions, the trapped-volume
peak against an independent ODE, and its independence of lp.transition_reynolds."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from gearpump.config import load_pump_file
from gearpump.fluid.density_kernel import density
from gearpump.fluid.flow_laws import gap_flows, opening_flows
from gearpump.kinematics.mesh_frame import build_templates
from gearpump.lp.integrator import Branches, Fluid, StepControl, integrate_cycle
from gearpump.lp.mesh_cells import throat_radius
from gearpump.lp.network import LINEAR_KINDS, ORIFICE_KINDS, _mesh_resistance
from gearpump.lp.postprocess import branch_flows, summarise
from gearpump.numerics.hydraulic_network import BlockLayout
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import lp_problem, solve_lp

EXAMPLE = "examples/ch3_table6.toml"
COARSE = 'kinematics.angular_step="1 deg"'


@pytest.fixture(scope="module")
def pump():
    return load_pump_file(EXAMPLE, [COARSE])


@pytest.fixture(scope="module")
def problem(pump):
    return lp_problem(pump)


@pytest.fixture(scope="module")
def solution(pump):
    return solve_lp(pump, sequencing=False)


# --- coefficients as built ----------------------------------------------------------------------

def test_lateral_and_tip_coefficients_are_the_closed_forms(pump, problem):
    """Lateral: two faces, w = r_a - r_f, L = mid-height tooth thickness, drag
    2 h omega (r_a^2 - r_f^2)/4; tip: w = b, L = sealed land, drag b h omega r_a / 2 x the
    sealed share, from the leading space (a) to the trailing one (b) in the gear frame."""
    net, tables = problem.network, problem.tables
    pair = gear_pair_from_input(pump.gears)
    mu, h_lat = problem.oil.viscosity, pump.casing.lateral_clearance
    omega = (pump.operating.speed, pump.operating.speed * pair.teeth[0] / pair.teeth[1])
    kinds = net.linear_kind[0]
    b_col = net.linear_b[0]
    z1 = net.z1
    seen = {"tip": 0, "lateral": 0, "sealed": 0}
    for c in range(net.linear_g.shape[1]):
        if LINEAR_KINDS[kinds[c]] not in ("tip", "lateral"):
            continue                   # the drain paths: tests/unit/test_lp_paths.py
        gear = 0 if b_col[c] % net.cvs_per_slice < z1 else 1
        ra, rf = pair.tip_radius[gear], pair.root_radius[gear]
        g, q0 = net.linear_g[:-1, c], net.linear_q0[:-1, c]
        if LINEAR_KINDS[kinds[c]] == "lateral":
            g_ref = 2 * (ra - rf) * h_lat ** 3 / (12 * mu * tables.mid_thickness[gear])
            q_ref = 2 * 0.5 * h_lat * omega[gear] * (ra ** 2 - rf ** 2) / 2
            np.testing.assert_allclose(g, g_ref, rtol=1e-12)
            np.testing.assert_allclose(q0, q_ref, rtol=1e-12)
        else:
            h = pump.casing.radial_clearance[gear]
            q_local = b_col[c] % net.cvs_per_slice
            sealed = tables.tip_sealed[:, q_local]
            on = g > 0
            seen["sealed"] += int(on.any())
            np.testing.assert_allclose(g[on], pair.facewidth * h ** 3 / (12 * mu * sealed[on]),
                                       rtol=1e-12)
            share = sealed[on] / tables.tip_land[gear]
            np.testing.assert_allclose(q0[on], 0.5 * pair.facewidth * h * omega[gear] * ra
                                       * share, rtol=1e-12)
            assert np.all(q0 >= 0.0)
        seen[LINEAR_KINDS[kinds[c]]] += 1
    assert seen["tip"] == seen["lateral"] == net.z1 + net.z2
    assert seen["sealed"] > (net.z1 + net.z2) // 2   # most teeth seal under the bore


def test_mesh_and_groove_resistances_are_the_film_laws(pump, problem):
    """Throats: R = 12 mu (3 pi/8) sqrt(2 R_e) / (b h0^2.5), R_e floored at h0; interfaces:
    a slit, R = 32 mu / (pi s^2 b); relief-groove overlaps: a slit of the space width at
    mid height across each of the two plates; ports keep the regularised orifice (R = 0)."""
    net, tables = problem.network, problem.tables
    pair = gear_pair_from_input(pump.gears)
    mu, b = problem.oil.viscosity, pair.facewidth
    n = tables.n_steps
    kinds = [ORIFICE_KINDS[k] for k in net.orifice_kind[0]]
    mesh_cols = [c for c, k in enumerate(kinds) if k == "mesh"]
    assert len(mesh_cols) == tables.link_a.shape[1]
    w, r_e, lk = tables.link_width, tables.link_radius, tables.link_kind
    live = tables.link_a >= 0
    h0 = np.where(live, w, 1.0)
    throat = 12 * mu * (3 * math.pi / 8) * np.sqrt(2 * np.maximum(r_e, h0)) / (b * h0 ** 2.5)
    slit = 32 * mu / (math.pi * h0 ** 2 * b)
    expect = np.where(live, np.where(lk == 0, throat, slit), 0.0)
    got = net.orifice_r[:n][:, mesh_cols]
    assert np.any((lk == 0) & live) and np.any((lk == 1) & live)
    np.testing.assert_allclose(got, expect, rtol=1e-12)
    # throat radii: positive and below the larger involute radius of curvature at the tip
    rho_tip = math.sqrt(pair.tip_radius[0] ** 2 - pair.base_radius[0] ** 2)
    assert np.all(r_e[(lk == 0) & live] > 0) and np.all(r_e <= rho_tip)
    z1, z2 = tables.teeth
    for c, kind in enumerate(kinds):
        if kind.startswith("port") or kind in ("line", "load"):
            assert not np.any(net.orifice_r[:, c])
        if kind.startswith("groove"):
            q = net.orifice_a[0, c] if net.orifice_a[0, c] >= 0 else np.max(net.orifice_a[:, c])
            g = 0 if q % net.cvs_per_slice < z1 else 1
            rm = 0.5 * (pair.tip_radius[g] + pair.root_radius[g])
            edge = 2 * math.pi * rm / (z1, z2)[g] - tables.mid_thickness[g]
            area = net.orifice_k[:n, c] / (pump.lp.discharge_coefficients.groove
                                            * math.sqrt(2 / problem.oil.density))
            on = area > 0
            s = area[on] / 2 / edge                        # two plates: two slits in parallel
            np.testing.assert_allclose(net.orifice_r[:n, c][on],
                                       32 * mu / (math.pi * s ** 2 * 2 * edge), rtol=1e-10)


def test_throat_radius_at_the_pitch_point_is_the_line_of_action_distance(pump):
    """At the pitch point the flanks' radii of curvature are r_w sin(alpha_wt), the
    distances from the tangent points of the line of action (Litvin & Fuentes §10.3)."""
    pair = gear_pair_from_input(pump.gears)
    rw, alpha = pair.operating_pitch_radius, pair.operating_pressure_angle
    point = np.array([rw[0], 0.0])
    rho = [rw[0] * math.sin(alpha), rw[1] * math.sin(alpha)]
    assert throat_radius(pair, (point, point)) == pytest.approx(rho[0] * rho[1] / sum(rho),
                                                                rel=1e-9)
    # below the base circle (the fillet) the involute value is 0 and R_e with it
    assert throat_radius(pair, (np.array([0.9 * pair.base_radius[0], 0.0]), point)) == 0.0


def test_involute_radius_of_curvature_matches_the_generated_flank(pump):
    """sqrt(r^2 - r_b^2) against the circumradius of three points of the generated flank."""
    pair = gear_pair_from_input(pump.gears)
    flank = build_templates(pair).flank_upper[0]
    r = np.hypot(flank[:, 0], flank[:, 1])
    rb, ra = pair.base_radius[0], pair.tip_radius[0]
    checked = 0
    for i in range(3, len(flank) - 3):
        if not (rb * 1.02 < r[i] < ra * 0.97):
            continue
        a, b, c = flank[i - 3], flank[i], flank[i + 3]
        area2 = abs((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]))
        if area2 == 0.0:
            continue
        circum = (np.linalg.norm(b - a) * np.linalg.norm(c - b) * np.linalg.norm(c - a)
                  / (2 * area2))
        assert circum == pytest.approx(math.sqrt(r[i] ** 2 - rb ** 2), rel=0.03)
        checked += 1
    assert checked > 10


def test_a_sharp_throat_keeps_a_film_of_its_own_size():
    """R_e is floored at h0: a throat end at a corner (R_e = 0) is not a free orifice."""
    w = np.array([[20e-6, 20e-6, 0.0]])
    radius = np.array([[0.0, 5e-3, 0.0]])
    kind = np.array([[0, 0, 0]])
    r = _mesh_resistance(w, radius, kind, 7.5e-3, 0.018)
    film = 12 * 0.018 * (3 * math.pi / 8) / (7.5e-3 * 20e-6 ** 2.5)
    np.testing.assert_allclose(r[0, :2], film * np.sqrt(2 * np.array([20e-6, 5e-3])),
                               rtol=1e-12)
    assert r[0, 2] == 0.0


# --- single-node networks ------------------------------------------------------------------------

def _squeezed_node(k, dpt, r, q_disp=2e-5, n=400, omega=300.0):
    """One node whose volume shrinks at the displacement flow ``q_disp`` [m^3/s] through one
    orifice column to a boundary at 1 bar; returns the last pressure drop [Pa]."""
    p0 = 1e5
    law = np.array([0.0, 860.0, p0, 1.6e9, 0.0, 500.0, 500.0])
    step = 0.5 / n                                        # half a radian over the cycle
    v0 = 2e-6
    theta = np.arange(n + 1) * step
    vol = (v0 - q_disp * theta / omega)[:, None]
    one_i = lambda v: np.full((n + 1, 1), v, dtype=np.int64)   # noqa: E731
    one_f = lambda v: np.full((n + 1, 1), float(v))            # noqa: E731
    branches = Branches(vol, np.zeros((n, 1)), one_i(0), one_i(1), one_f(k), one_f(dpt),
                        one_i(-1), one_i(-1), one_f(0), one_f(0), one_f(r))
    layout = BlockLayout(np.array([0]), np.array([0]), np.array([[0]]), np.array([1]),
                         np.array([0]), np.zeros(0, dtype=np.int64))
    p = np.array([p0, p0])
    m1 = np.array([density(p0, law)[0] * v0])
    m2 = m1.copy()
    rec, flows = np.zeros((n, 1)), np.zeros((n, 1))
    _, failures, _ = integrate_cycle(p, m1, m2, False, np.array([p0]), branches, layout,
                                     Fluid(law, 860.0, 0.0, p0),
                                     StepControl(step, omega, 1e-6, 50, 2, 1e6), rec, flows)
    assert failures == 0
    return p[0] - p0, density(p[0], law)[0]


def test_single_node_orifice_delivers_cd_a_sqrt_2dp_over_rho():
    cd, area, rho, q = 0.62, 1.5e-6, 860.0, 2e-5
    k = cd * area * math.sqrt(2 / rho)
    dp, rho_node = _squeezed_node(k, 1.0, 0.0, q_disp=q)
    # steady state: the displaced volume flow leaves through the orifice; the mass flow is
    # rho(P_node) Q both ways, so Q = q_disp = C_d A sqrt(2 dp / rho_ref)
    assert cd * area * math.sqrt(2 * dp / rho) == pytest.approx(q, rel=1e-4)


def test_single_node_gap_orifice_obeys_the_series_law():
    cd, area, rho, q = 0.62, 1.5e-6, 860.0, 2e-5
    k = cd * area * math.sqrt(2 / rho)
    r = 2e10                      # R q = 4 bar, q^2/k^2 = 6.5 bar
    dp, _ = _squeezed_node(k, 1e9, r, q_disp=q)    # dpt is ignored where R > 0
    assert dp == pytest.approx(r * q + q * q / k ** 2, rel=1e-4)


# --- flow directions ----------------------------------------------------------------------------

def test_flows_run_down_the_pressure_difference(solution):
    sol = solution
    net = sol.network
    n = sol.tables.n_steps
    q_or, q_lin = branch_flows(sol)
    p_all = np.concatenate([sol.pressures, np.tile([sol.inlet_pressure, sol.inlet_pressure],
                                                   (n, 1))], axis=1)
    rows = np.arange(n)[:, None]
    oa, ob = net.orifice_a[:n], net.orifice_b[:n]
    live = oa >= 0
    dp = p_all[rows, np.where(live, oa, 0)] - p_all[rows, np.where(live, ob, 0)]
    assert np.all(np.sign(q_or[live]) == np.sign(dp[live]))
    assert np.all(q_or[~live] == 0.0)
    la, lb = net.linear_a[:n], net.linear_b[:n]
    lv = la >= 0
    dpl = p_all[rows, np.where(lv, la, 0)] - p_all[rows, np.where(lv, lb, 0)]
    poiseuille = q_lin - net.linear_q0[:n]
    big = lv & (np.abs(dpl) > 1.0)
    assert np.all(np.sign(poiseuille[big]) == np.sign(dpl[big]))
    # the pump delivers: flow into the outlet chamber from the spaces, and out of the load
    s = summarise(sol)
    assert s["flow_into_outlet"].mean() > 0 and s["mean_outlet_flow_m3_s"] > 0


# --- the trapped-volume peak ---------------------------------------------------------------------

def _single_cv_ode(sol, q):
    """Pressure of CV ``q`` over the cycle by scipy's Radau, the other nodes prescribed at
    the LP pressures (linear between frames), the CV's volume and branch tables as built,
    mass form with the V_var hand-over at the start of each frame interval. Written here,
    independently of the integrator: only the branch-law kernels are shared."""
    net, law, oil = sol.network, sol.oil.law, sol.oil
    n, h, omega = sol.tables.n_steps, sol.tables.step, sol.speed
    p_b = np.array([sol.inlet_pressure, sol.inlet_pressure])
    orifice_cols = np.flatnonzero(np.any((net.orifice_a == q) | (net.orifice_b == q), axis=0))
    linear_cols = np.flatnonzero(np.any((net.linear_a == q) | (net.linear_b == q), axis=0))

    def inflow(i, frac, p_q):
        p_all = np.concatenate([sol.pressures[i] + frac * (sol.pressures[i + 1]
                                                           - sol.pressures[i]), p_b])
        p_all[q] = p_q
        rho = np.array([density(x, law)[0] for x in p_all])
        total = 0.0
        a, b = net.orifice_a[i + 1, orifice_cols], net.orifice_b[i + 1, orifice_cols]
        ok = (a >= 0) & ((a == q) | (b == q))
        a, b, cols = a[ok], b[ok], orifice_cols[ok]
        flow = opening_flows(p_all[a], p_all[b], sol.orifice_k[i + 1, cols],
                             net.orifice_dpt[i + 1, cols], net.orifice_r[i + 1, cols])
        mdot = np.where(p_all[a] >= p_all[b], rho[a], rho[b]) * flow
        total += float(np.sum(np.where(b == q, mdot, -mdot)))
        a, b = net.linear_a[i + 1, linear_cols], net.linear_b[i + 1, linear_cols]
        ok = (a >= 0) & ((a == q) | (b == q))
        a, b, cols = a[ok], b[ok], linear_cols[ok]
        flow = gap_flows(p_all[a], p_all[b], net.linear_g[i + 1, cols], net.linear_q0[i + 1, cols],
                         oil.pressure_viscosity, oil.reference_pressure)
        mdot = np.where(flow >= 0, rho[a], rho[b]) * flow
        total += float(np.sum(np.where(b == q, mdot, -mdot)))
        return total / omega                              # dm/dtheta [kg/rad]

    def pressure_of(m, v):
        lo, hi = 1.0, 5e8
        for _ in range(80):                               # bisection on rho(p) v = m
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if density(mid, law)[0] * v < m else (lo, mid)
        return 0.5 * (lo + hi)

    p_q = sol.pressures[0, q]
    out = np.empty(n)
    for i in range(n - 1):
        out[i] = p_q
        v0 = net.volume[i, q] + net.jump[i, q]
        m = density(p_q, law)[0] * net.volume[i, q]
        if net.jump[i, q] != 0.0:
            hit = net.jump[i] != 0.0
            rho_bar = np.mean([density(x, law)[0] for x in sol.pressures[i, hit]])
            m += rho_bar * net.jump[i, q]
        dv = (net.volume[i + 1, q] - v0) / h

        def rhs(theta, y, i=i, v0=v0, dv=dv):
            frac = theta / h
            v = v0 + frac * dv * h
            return [inflow(i, frac, pressure_of(y[0], v))]

        res = solve_ivp(rhs, (0.0, h), [m], method="Radau", rtol=1e-9, atol=1e-14)
        p_q = pressure_of(res.y[0, -1], net.volume[i + 1, q])
    out[n - 1] = p_q
    return out


def test_trapped_peak_matches_an_independent_single_cv_ode(solution):
    sol = solution
    net = sol.network
    n_cv = net.n_slices * net.cvs_per_slice
    cv = sol.pressures[:, :n_cv]
    frame, q = np.unravel_index(np.argmax(cv), cv.shape)
    assert 0 < frame < sol.tables.n_steps - 1
    trace = _single_cv_ode(sol, q)
    lp_peak = cv[frame, q] - sol.inlet_pressure
    ode_peak = trace.max() - sol.inlet_pressure
    assert ode_peak == pytest.approx(lp_peak, rel=0.04)   # 2.7 % at 1 deg: BDF2 vs Radau
    assert abs(int(np.argmax(trace)) - frame) <= 1


def test_trapped_peak_does_not_depend_on_the_transition_reynolds_number():
    """The issue's measurement: 108 -> 237 bar between Re_t = 100 and 2000 with the
    regularised orifice in the mesh; the film laws leave it within 5 %."""
    peaks = []
    for re_t in (100, 2000):
        pump = load_pump_file(EXAMPLE, [COARSE, f"lp.transition_reynolds={re_t}"])
        peaks.append(summarise(solve_lp(pump, sequencing=False))["peak_pressure_pa"])
    assert abs(peaks[1] - peaks[0]) < 0.05 * peaks[0]
