"""LP leakage paths of issue 11 (item 1, the path tests of item 8): face-to-drain, bearings,
the tip-land clearance layer.

Every expected value comes from an independent computation: quadrature of the radial and
axial film resistances (not the closed forms the network uses), the lab-frame Couette drag
of the tip gap, and the node balance of the solved pressures. Runs use the Table 6 example
pump at 1 deg, about a second each. Conductances are ~1e-13 m^3/(s Pa): every comparison
sets ``abs=0`` (pytest.approx's default absolute tolerance of 1e-12 would pass anything).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.integrate import quad

from gearpump.config import load_pump_file
from gearpump.errors import InputError
from gearpump.lp.network import LINEAR_KINDS
from gearpump.lp.postprocess import branch_flows, summarise
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import lp_problem, solve_lp

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "ch3_table6.toml"
COARSE = 'kinematics.angular_step="1 deg"'


def pump_at(*overrides):
    return load_pump_file(EXAMPLE, [COARSE, *overrides])


def columns(net, kind):
    return np.flatnonzero(net.linear_kind[0] == LINEAR_KINDS.index(kind))


_SOLS: dict = {}


def solved(*overrides):
    if overrides not in _SOLS:
        _SOLS[overrides] = solve_lp(pump_at(*overrides))
    return _SOLS[overrides]


# ------------------------------------------------------------------ conductances as built


def radial_disk_conductance(h, mu, r_in, r_out):
    """One whole face by quadrature: dp/dr = -12 mu Q / (2 pi r h^3) integrated from the
    bore to the root circle (no logarithm written)."""
    resistance, _ = quad(lambda r: 12.0 * mu / (2.0 * math.pi * r * h ** 3), r_in, r_out)
    return 1.0 / resistance


def eccentric_annulus_conductance(d, length, c, mu, eps):
    """One bushing by quadrature of the axial Poiseuille flow round the film
    h = C (1 + eps cos theta): Q = (R dp / (12 mu L)) int h^3 dtheta."""
    integral, _ = quad(lambda t: (c * (1.0 + eps * math.cos(t))) ** 3, 0.0, 2.0 * math.pi)
    return 0.5 * d * integral / (12.0 * mu * length)


def test_face_paths_sum_to_the_parallel_disk_law_per_face():
    pump = pump_at()
    prob = lp_problem(pump)
    net = prob.network
    pair = gear_pair_from_input(pump.gears)
    h, mu = pump.casing.lateral_clearance, prob.oil.viscosity
    cols = columns(net, "face_drain")
    z1, z2 = pump.gears.teeth
    assert cols.size == z1 + z2                      # one branch per space (both faces)
    a, b, g = net.linear_a[0, cols], net.linear_b[0, cols], net.linear_g[:, cols]
    assert np.all(g == g[:1])                        # constant over the cycle
    r_s = 0.5 * pump.bearings.diameter               # default shaft diameter
    for gear, (lo, hi) in enumerate(((0, z1), (z1, z1 + z2))):
        mine = (a >= lo) & (a < hi)
        assert np.all(b[mine] == net.bore_nodes[gear])
        per_face = g[0, mine].sum() / 2.0
        expected = radial_disk_conductance(h, mu, r_s, pair.root_radius[gear])
        assert per_face == pytest.approx(expected, rel=1e-9, abs=0.0)
        assert np.all(net.linear_q0[:, cols][:, mine] == 0.0)   # no radial shear flow


def test_face_paths_follow_the_shaft_diameter_key():
    pump = pump_at('gears.shaft_diameter="8 mm"')
    net = lp_problem(pump).network
    pair = gear_pair_from_input(pump.gears)
    cols = columns(net, "face_drain")
    g = net.linear_g[0, cols][:pump.gears.teeth[0]].sum() / 2.0
    expected = radial_disk_conductance(pump.casing.lateral_clearance, lp_problem(pump).oil.viscosity,
                                       4e-3, pair.root_radius[0])
    assert g == pytest.approx(expected, rel=1e-9, abs=0.0)


@pytest.mark.parametrize("eps", [0.0, 0.4, 0.8])
def test_bearing_paths_are_two_eccentric_bushings(eps):
    pump = pump_at()
    n = lp_problem(pump).tables.n_steps
    c = pump.bearings.radial_clearance
    # gear 1 at eccentricity eps along +x, gear 2 at eps/2 along a skew direction
    ecc = np.zeros((n, 2, 2))
    ecc[:, 0, 0] = eps * c
    ecc[:, 1, :] = 0.5 * eps * c * np.array([0.6, -0.8])
    prob = lp_problem(pump, eccentricity=ecc)
    net = prob.network
    cols = columns(net, "bearing")
    assert cols.size == 2
    brg, mu = pump.bearings, prob.oil.viscosity
    for gear, e in enumerate((eps, 0.5 * eps)):
        col = cols[gear]
        assert net.linear_a[0, col] == net.bore_nodes[gear]
        assert net.linear_b[0, col] == net.inlet_node                # inlet drain
        expected = 2 * eccentric_annulus_conductance(brg.diameter, brg.length, c, mu, e)
        assert net.linear_g[:, col] == pytest.approx(expected, rel=1e-9, abs=0.0)
        assert np.all(net.linear_q0[:, col] == 0.0)


def test_without_bushings_the_face_paths_drain_straight_to_the_inlet():
    pump = pump_at()
    pump = pump.model_copy(update={"bearings": None,
                                   "gears": pump.gears.model_copy(update={"shaft_diameter": 0.012})})
    net = lp_problem(pump).network
    assert net.bore_nodes == ()
    assert columns(net, "bearing").size == 0
    cols = columns(net, "face_drain")
    assert np.all(net.linear_b[0, cols] == net.inlet_node)


def test_no_shaft_and_no_bearings_means_no_drain_paths():
    pump = pump_at().model_copy(update={"bearings": None})
    net = lp_problem(pump).network
    assert columns(net, "face_drain").size == 0 and net.bore_nodes == ()


# ------------------------------------------------------------------ flows in the solved run


def test_flows_run_from_the_high_pressure_spaces_to_the_drain():
    sol = solved()
    net = sol.network
    _, q_lin = branch_flows(sol)
    p = sol.pressures
    p_in = sol.inlet_pressure
    for gear, bore in enumerate(net.bore_nodes):
        # the bore sits between the inlet and the outlet pressure
        assert np.all(p[:, bore] > p_in) and np.all(p[:, bore] < sol.outlet_pressure)
        # every bearing carries oil from the bore to the drain
        col = columns(net, "bearing")[gear]
        assert np.all(q_lin[:, col] > 0)
    cols = columns(net, "face_drain")
    a, b = net.linear_a[0, cols], net.linear_b[0, cols]
    dp = p[:, a] - p[:, b]
    q = q_lin[:, cols]
    big = np.abs(dp) > 1e3
    assert np.all(np.sign(q[big]) == np.sign(dp[big]))   # downhill, spaces -> bore when higher
    # the spaces near the outlet feed the bore, those open to the inlet take from it
    assert q.max() > 0 > q.min()
    assert q_lin[:, cols].sum(axis=1).mean() > 0


def test_bore_nodes_balance_their_face_inflow_and_bearing_outflow():
    """Mean over the cycle: the mass the faces bring to a bore node leaves through its
    bushings (the node's storage is periodic); densities rho_0 exp((p - p_in)/K) of the
    upstream end of each branch (constant-modulus oil of the example)."""
    sol = solved()
    net = sol.network
    _, q_lin = branch_flows(sol)
    oil = pump_at().oil
    p = sol.pressures

    def rho(x):
        return oil.density * np.exp((x - sol.inlet_pressure) / oil.bulk_modulus)

    cols = columns(net, "face_drain")
    for gear, bore in enumerate(net.bore_nodes):
        mine = cols[net.linear_b[0, cols] == bore]
        q = q_lin[:, mine]
        upstream = np.where(q >= 0, p[:, net.linear_a[0, mine]], p[:, [bore]])
        into = (rho(upstream) * q).sum(axis=1).mean()
        out = (rho(p[:, bore]) * q_lin[:, columns(net, "bearing")[gear]]).mean()
        assert out == pytest.approx(into, rel=1e-6, abs=0.0)


def test_bearing_flow_is_the_axial_law_at_the_solved_pressures():
    sol = solved()
    net = sol.network
    _, q_lin = branch_flows(sol)
    pump = pump_at()
    brg = pump.bearings
    g = 2 * eccentric_annulus_conductance(brg.diameter, brg.length, brg.radial_clearance,
                                          sol.oil.viscosity, 0.0)
    for gear, bore in enumerate(net.bore_nodes):
        expected = g * (sol.pressures[:, bore] - sol.inlet_pressure)   # alpha = 0 here
        got = q_lin[:, columns(net, "bearing")[gear]]
        assert got == pytest.approx(expected, rel=1e-9, abs=0.0)


def test_external_drain_at_the_inlet_pressure_is_the_inlet_drain():
    inlet = summarise(solved())
    ext = summarise(solved('casing.drain="external"', 'casing.drain_pressure="1.01325 bar"'))
    assert ext["flow_ratio_geometric"] == pytest.approx(inlet["flow_ratio_geometric"],
                                                         rel=1e-12)


def test_external_drain_pressure_sets_the_far_end_of_the_bushings():
    """A drain at 11 bar: the bushing flow is g (p_bore - p_drain) and less oil is lost than
    with the inlet drain."""
    over = ('casing.drain="external"', 'casing.drain_pressure="11.01325 bar"')
    sol = solved(*over)
    net = sol.network
    _, q_lin = branch_flows(sol)
    brg = pump_at().bearings
    g = 2 * eccentric_annulus_conductance(brg.diameter, brg.length, brg.radial_clearance,
                                          sol.oil.viscosity, 0.0)
    for gear, bore in enumerate(net.bore_nodes):
        expected = g * (sol.pressures[:, bore] - 11.01325e5)
        got = q_lin[:, columns(net, "bearing")[gear]]
        assert got == pytest.approx(expected, rel=1e-9, abs=0.0)
        assert sol.pressures[:, bore].mean() > solved().pressures[:, bore].mean()
    assert (summarise(sol)["flow_ratio_geometric"]
            > summarise(solved())["flow_ratio_geometric"])


# ------------------------------------------------------------------ tip-land layer


@pytest.mark.parametrize("radial", ["20 um", "40 um"])
def test_zero_pressure_flow_ratio_carries_the_whole_tip_drag(radial):
    """At dp -> 0, everything else sealed (lateral 0.2 um, stiff oil), the delivery is the
    kinematic displacement flow plus the lab-frame Couette drag of the tip gap, 1/2 b h u
    per gear (u = omega r_a): Q/Q_th = 1 + sum_g b h_g omega_g r_a,g / (2 Q_th)."""
    pump = pump_at('operating.outlet_pressure="1.01325 bar"', f'casing.radial_clearance="{radial}"',
                   'casing.lateral_clearance="0.2 um"', 'oil.bulk_modulus="1600 GPa"')
    s = summarise(solve_lp(pump))
    pair = gear_pair_from_input(pump.gears)
    z1, z2 = pump.gears.teeth
    omega = (pump.operating.speed, pump.operating.speed * z1 / z2)
    q_th = s["theoretical_flow_m3_s"]      # the closed-form displacement x speed
    drag = sum(0.5 * pair.facewidth * h * w * ra for h, w, ra in
               zip(pump.casing.radial_clearance, omega, pair.tip_radius))
    assert s["flow_ratio_geometric"] == pytest.approx(1.0 + drag / q_th, abs=1e-3)


# ------------------------------------------------------------------ keys


@pytest.mark.parametrize("overrides, key", [
    (['casing.drain="external"'], "casing.drain_pressure"),
    (['casing.drain_pressure="2 bar"'], "casing.drain_pressure"),
    (['casing.drain="tank"'], "casing.drain"),
    (['casing.drain="external"', 'casing.drain_pressure="0 bar"'], "casing.drain_pressure"),
    (['gears.shaft_diameter="15 mm"'], "gears.shaft_diameter"),
    (['gears.shaft_diameter="-1 mm"'], "gears.shaft_diameter"),
])
def test_drain_keys_are_refused_with_the_key_named(overrides, key):
    with pytest.raises(InputError) as info:
        pump_at(*overrides)
    assert info.value.key == key


def test_a_bearing_wider_than_the_roots_is_refused_by_the_lp_model_only():
    """bearings.diameter is the default shaft diameter: the LP model refuses one outside the
    root circles (16 mm > 2 r_f = 14.7 mm), the schema does not (older files stay valid for
    check, geometry, bearing), and a given shaft diameter lifts the refusal."""
    pump = pump_at('bearings.diameter="16 mm"')
    with pytest.raises(InputError) as info:
        lp_problem(pump)
    assert info.value.key == "bearings.diameter"
    net = lp_problem(pump_at('bearings.diameter="16 mm"', 'gears.shaft_diameter="12 mm"')).network
    assert columns(net, "face_drain").size == sum(pump.gears.teeth)


# ------------------------------------------------------------------ slope of delivery


def network_slope(sol):
    """dQ_delivery/d(P_out) [m^3/(s Pa)] of the quasi-static network: at every frame the
    Laplacian of the branch conductances (laminar g; orifices linearised at the solved
    pressures) is solved for the pressure response to a unit rise of the delivery pressure
    (inlet fixed), and the line branch's flow response is averaged over the cycle."""
    net = sol.network
    n_st = net.n_states
    boundary = np.array([sol.inlet_pressure, sol.outlet_pressure])
    slopes = []
    for i in range(sol.tables.n_steps):
        p = np.concatenate([sol.pressures[i], boundary])
        lap = np.zeros((n_st + 2, n_st + 2))

        def join(a, b, g, lap=lap):
            lap[a, a] += g
            lap[b, b] += g
            lap[a, b] -= g
            lap[b, a] -= g

        for c in range(net.orifice_a.shape[1]):
            a, b, k = net.orifice_a[i, c], net.orifice_b[i, c], sol.orifice_k[i, c]
            if a >= 0 and k > 0:
                dp = p[a] - p[b]
                t2 = net.orifice_dpt[i, c] ** 2
                s = dp * dp + t2
                join(a, b, k * (0.5 * dp * dp + t2) / (s * s ** 0.25))
        for c in range(net.linear_a.shape[1]):
            if net.linear_a[i, c] >= 0:
                join(net.linear_a[i, c], net.linear_b[i, c], net.linear_g[i, c])
        phi = np.linalg.solve(lap[:n_st, :n_st], -lap[:n_st, n_st:] @ np.array([0.0, 1.0]))
        a, b = net.orifice_a[i, net.line_column], net.orifice_b[i, net.line_column]
        slopes.append(-lap[a, b] * (phi[net.outlet_node] - 1.0))
    return float(np.mean(slopes))


def test_delivery_slope_is_the_network_conductance_of_the_paths():
    """Linear regime (4 and 8 bar gauge, stiff oil, prescribed delivery pressure): the
    slope of the time-integrated delivery against pressure equals the quasi-static slope
    of the conductance network, and the part the drain paths add is the drain paths'
    share of that network (runs with and without the bushings and shaft)."""
    stiff = ('oil.bulk_modulus="1600 GPa"', 'lp.delivery="pressure"')
    model, network = {}, {}
    for drains in (True, False):
        q = []
        for bar in (4, 8):
            pump = pump_at(*stiff, f'operating.outlet_pressure="{bar + 1.01325} bar"')
            if not drains:
                pump = pump.model_copy(update={"bearings": None})
            sol = solve_lp(pump)
            q.append(summarise(sol)["mean_outlet_flow_m3_s"])
            network[drains] = network_slope(sol)
        model[drains] = (q[1] - q[0]) / 4e5
    assert model[True] == pytest.approx(network[True], rel=0.05, abs=0.0)
    assert model[False] == pytest.approx(network[False], rel=0.05, abs=0.0)
    added = model[True] - model[False]
    assert added < 0
    assert added == pytest.approx(network[True] - network[False], rel=0.02, abs=0.0)
