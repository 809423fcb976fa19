"""Dynamic model checks aimed at bugs that once survived the suite (issue 9, item 5): the mesh
damping against the eigenvalues and a free decay, back-side contact against the scipy
reference and the static torque balance, the dynamic backlash against the tooth
thicknesses, the drag torque against the drag law."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import curve_fit

from gearpump.config import load_pump_file
from gearpump.dynamics.excitation import force_table
from gearpump.dynamics.model import DynamicModel, postprocess, stable_steps
from gearpump.dynamics.reference import reference_response
from gearpump.dynamics.response import simulate_setups
from gearpump.loads.drag import drag_coefficient_from_tests, drag_law
from gearpump.numerics.clearance_rk4 import simulate_to_periodic
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.inputs import dynamics_inputs, trapped_law

ROOT = Path(__file__).resolve().parents[2]
CH2 = ROOT / "examples" / "ch2_table1.toml"
RPM = 2 * math.pi / 60
ZETA = 0.07


def model_for(*overrides):
    pump = load_pump_file(CH2, list(overrides))
    return pump, DynamicModel(dynamics_inputs(pump), gear_pair_from_input(pump.gears), n_table=256)


def ch2_law():
    """The trapped-pressure law of the Table 1 pump file."""
    return trapped_law(load_pump_file(CH2, []))


@pytest.fixture(scope="module")
def ch2():
    return model_for(f"dynamics.mesh_damping_ratio={ZETA}")


def _first_order(m, c, k):
    return np.block([[np.zeros_like(m), np.eye(len(m))],
                     [-np.linalg.solve(m, k), -np.linalg.solve(m, c)]])


# --- mesh damping -----------------------------------------------------------------------

def test_torsional_mesh_mode_has_the_input_damping_ratio(ch2):
    # gears on rigid bearings, no input shaft: J1 th1'' = -r1 F, J2 th2'' = r2 F with
    # F = k_m d + c_m d', d = r1 th1 - r2 th2  =>  m_e d'' + c_m d' + k_m d = 0, whose damping
    # ratio is the input one by definition: c_m = 2 zeta sqrt(k_m m_e), m_e^-1 = r1^2/J1 + r2^2/J2
    _, model = ch2
    p = dataclasses.replace(model.params, shaft_stiffness=0.0, shaft_damping=0.0)
    m, c, k = p.linear_matrices(2000 * RPM, (0.0, 0.0))
    rot = [2, 5]
    lam = np.linalg.eigvals(_first_order(m[np.ix_(rot, rot)], c[np.ix_(rot, rot)],
                                         k[np.ix_(rot, rot)]))
    osc = lam[np.abs(lam.imag) > 0]
    assert len(osc) == 2
    (j1, j2), (r1, r2) = p.inertias, p.base_radii
    omega_n = math.sqrt(p.mesh_stiffness * (r1 * r1 / j1 + r2 * r2 / j2))
    np.testing.assert_allclose(np.abs(osc), omega_n, rtol=1e-9)
    np.testing.assert_allclose(-osc.real / np.abs(osc), ZETA, rtol=1e-9)


def _mesh_share(p, k, phi):
    """Share of the mesh strain energy k_m (w.phi)^2 / phi^H K phi of each column [-]."""
    energy = np.real(np.einsum("ji,jk,ki->i", phi.conj(), k, phi))
    mesh = p.mesh_stiffness * np.abs(p.mesh_vector @ phi) ** 2
    return np.where(energy > 0, mesh / np.where(energy > 0, energy, 1.0), 0.0)


def _stiff_undamped_bearings(p, ratio=1e3):
    """Isotropic bearings ``ratio`` times stiffer than the mesh, without damping (no circulatory
    cross-coupling either, which would move damping between the modes), no input shaft."""
    zero, unit = ((0.0, 0.0), (0.0, 0.0)), ((1.0, 0.0), (0.0, 1.0))
    return dataclasses.replace(p, bearing_xx=ratio * p.mesh_stiffness, damping_pattern=(zero, zero),
                               stiffness_pattern=(unit, unit), shaft_stiffness=0.0,
                               shaft_damping=0.0)


def test_full_model_mesh_mode_damping_from_its_eigenvalues(ch2):
    # the same mode in the 6-DOF model on stiff, undamped bearings: the mode carrying the mesh
    # strain energy has the input damping ratio; the mesh damper also acts on the bearing
    # modes through the translations, which moves O(w_mesh^2 / w_bearing^2) of it away
    # (0.3 % with k_b = 1e3 k_m, 3e-5 with 1e5 k_m)
    _, model = ch2
    p = _stiff_undamped_bearings(model.params, ratio=1e5)
    m, c, k = p.linear_matrices(2000 * RPM, (-math.pi / 2, math.pi / 2))
    lam, vec = np.linalg.eig(_first_order(m, c, k))
    mesh = lam[_mesh_share(p, k, vec[:6]) > 0.95]
    assert len(mesh) == 2            # one conjugate pair
    np.testing.assert_allclose(-mesh.real / np.abs(mesh), ZETA, rtol=2e-4)


def test_free_decay_of_the_compiled_model_gives_the_log_decrement(ch2):
    # the compiled RK4 integrator, released from the mesh mode shape without excitation: the
    # relative displacement decays as exp(-zeta w_n t) cos(w_d t) (gap 0: linear element)
    _, model = ch2
    p = _stiff_undamped_bearings(model.params)
    m, c, k = p.linear_matrices(2000 * RPM, (-math.pi / 2, math.pi / 2), in_contact=False)
    k_mesh = k + p.mesh_stiffness * np.outer(p.mesh_vector, p.mesh_vector)
    lam, vec = np.linalg.eig(np.linalg.solve(m, k_mesh))
    i = int(np.argmax(_mesh_share(p, k_mesh, vec.real)))
    mode, wn = vec[:, i].real, math.sqrt(lam[i].real)
    n_cycles, per_cycle = 10, 2000
    window = n_cycles * 2 * math.pi / wn
    steps = max(stable_steps(m, c + p.mesh_damping * np.outer(p.mesh_vector, p.mesh_vector),
                             k_mesh, window), n_cycles * per_cycle)
    samples = n_cycles * 100
    steps = samples * math.ceil(steps / samples)
    q0 = 1e-6 * mode / (p.mesh_vector @ mode)
    _, _, _, delta, _, _ = simulate_to_periodic(
        np.linalg.inv(m), c, k, p.mesh_vector, p.mesh_stiffness, p.mesh_damping, 0.0,
        np.zeros((8, 6)), window, steps, samples, q0, np.zeros(6), 1, 1e-9, 0.0)
    t = np.arange(samples) * window / samples

    def decay(t, a, sigma, wd, phase):
        return a * np.exp(-sigma * t) * np.cos(wd * t + phase)

    (a, sigma, wd, _), _ = curve_fit(decay, t, delta, p0=(1e-6, ZETA * wn, wn, 0.0))
    assert sigma / math.hypot(sigma, wd) == pytest.approx(ZETA, rel=5e-3)
    assert a == pytest.approx(1e-6, rel=0.02)


# --- back-side contact and backlash -------------------------------------------------------

def _static_contact(model, torque2):
    """Relative displacement and mesh force [m, N] at rest under a constant torque on the
    driven gear in its own sense of rotation (positive: gear 2 drives gear 1 backwards,
    onto the back flanks), integrated by the compiled model until nothing moves."""
    s = model.setup(2000 * RPM, 3.01325e5, ch2_law())
    p = model.params
    table = np.zeros((8, 6))
    table[:, 5] = torque2
    _, _, fm, delta, _, converged = simulate_to_periodic(
        s.minv, s.c_bear, s.k_bear, p.mesh_vector, p.mesh_stiffness, p.mesh_damping,
        p.half_backlash, table, s.period, s.steps, 128, np.zeros(6), np.zeros(6), 4000, 1e-10,
        0.0)
    assert converged
    return delta[-1], fm[-1]


def test_reversed_torque_loads_the_back_flank(ch2):
    # driven-gear torque balance at rest: T2 + r2 F_m = 0. A torque turning gear 2 forwards
    # (T2 > 0) makes F_m < 0: back-side contact, F_m = k_m (delta + b), so
    # delta = -b - T2 / (k_m r_b2); a braking torque gives delta = b + |T2| / (k_m r_b2)
    _, model = ch2
    p = model.params
    r2, km, b = p.base_radii[1], p.mesh_stiffness, p.half_backlash
    torque = 5.0
    d_back, f_back = _static_contact(model, torque)
    d_drive, f_drive = _static_contact(model, -torque)
    assert f_back == pytest.approx(-torque / r2, rel=1e-6)
    assert f_drive == pytest.approx(torque / r2, rel=1e-6)
    assert d_back == pytest.approx(-b - torque / (km * r2), rel=1e-6)
    assert d_drive == pytest.approx(b + torque / (km * r2), rel=1e-6)
    # the travel from one flank to the other is the full backlash plus both deflections
    assert d_drive - d_back == pytest.approx(2 * b + 2 * torque / (km * r2), rel=1e-6)


def test_dynamic_backlash_equals_the_backlash_of_the_tooth_thicknesses(ch2):
    # independent of the geometry module: nominal (unthinned) transverse thicknesses of the
    # input profile shifts at the operating pitch circle of the operating centre distance,
    # j_wt = 2 pi r_w1 / z1 - s_w1 - s_w2, along the line of action j_bt = j_wt cos(alpha_wt)
    pump, model = ch2
    g = pump.gears
    z, mn, alpha = g.teeth, g.normal_module, g.normal_pressure_angle
    a = model.pair.center_distance
    r = [0.5 * mn * zi for zi in z]
    rb = [ri * math.cos(alpha) for ri in r]
    alpha_w = math.acos((rb[0] + rb[1]) / a)
    rw = [rbi / math.cos(alpha_w) for rbi in rb]

    def inv(x):
        return math.tan(x) - x

    s = [mn * (math.pi / 2 + 2 * xi * math.tan(alpha)) for xi in g.profile_shift]
    s_w = [2 * rw[i] * (s[i] / (2 * r[i]) + inv(alpha) - inv(alpha_w)) for i in (0, 1)]
    j_bt = (2 * math.pi * rw[0] / z[0] - s_w[0] - s_w[1]) * math.cos(alpha_w)
    assert 2 * model.params.half_backlash == pytest.approx(j_bt, rel=1e-6)
    assert j_bt == pytest.approx(g.backlash, rel=1e-6)  # spur: the normal backlash asked for


def _rippled(backlash):
    """2000 rpm, 2 bar rise, and a torque ripple of 2 N m on the driven gear at the mesh
    frequency, larger than the mean drive torque (1.0 N m): the teeth separate."""
    pump, model = model_for("dynamics.mesh_damping_ratio=0.2", f'gears.backlash="{backlash}"')
    s = model.setup(2000 * RPM, 3.01325e5, trapped_law(pump))
    table = s.table.copy()
    table[:, 5] += 2.0 * np.cos(2 * math.pi * np.arange(len(table)) / len(table))
    return model, dataclasses.replace(s, table=table)


@pytest.fixture(scope="module")
def back_impact():
    # 2 um backlash: the teeth cross the gap and hit the back flanks once per mesh period
    model, s = _rippled("2 um")
    mine = simulate_setups(model, [s])[0]
    q, v, fm, delta, _ = reference_response(s, model.params, n_periods=mine["periods"])
    return model, s, mine, postprocess(s, model.params, q, v, fm, delta)


def test_back_side_impacts_agree_with_the_reference_integrator(back_impact):
    model, _, mine, ref = back_impact
    assert mine["converged"]
    assert mine["back_contact_fraction"] > 0.1       # the case does reach the back flank
    assert mine["back_contact_fraction"] == pytest.approx(ref["back_contact_fraction"], abs=2 / 128)
    assert mine["contact_loss_fraction"] == pytest.approx(ref["contact_loss_fraction"], abs=2 / 128)
    assert mine["impacts_per_period"] == ref["impacts_per_period"] == 2
    assert mine["mesh_force_rms"] == pytest.approx(ref["mesh_force_rms"], rel=0.01)
    np.testing.assert_allclose(mine["bearing_force_rms"], ref["bearing_force_rms"], rtol=0.01)
    np.testing.assert_allclose(mine["mesh_force"], ref["mesh_force"],
                               atol=0.02 * np.ptp(ref["mesh_force"]))


def test_separation_depends_on_the_backlash(back_impact):
    # the same excitation with five times the backlash: the wider gap is crossed less often,
    # so back-flank contact shrinks and free flight grows
    _, _, narrow, _ = back_impact
    model, s = _rippled("10 um")
    wide = simulate_setups(model, [s])[0]
    assert wide["converged"]
    assert 0 < wide["back_contact_fraction"] < 0.6 * narrow["back_contact_fraction"]
    assert wide["contact_loss_fraction"] > 1.5 * narrow["contact_loss_fraction"]


def test_back_side_force_pushes_the_flanks_apart(back_impact):
    # on the back flank the mesh force is compressive the other way (F_m < 0) and grows with
    # the penetration -(delta + b); in the gap it vanishes
    model, _, mine, _ = back_impact
    b = model.params.half_backlash
    fm, delta = mine["mesh_force"], mine["dte"]
    back = delta < -b
    assert np.all(fm[back] < 0) and np.all(fm[delta > b] > 0)
    assert np.all(fm[np.abs(delta) <= b] == 0.0)
    q, v = mine["state"]
    p = model.params
    rate = v @ p.mesh_vector
    np.testing.assert_allclose(fm[back], p.mesh_stiffness * (delta[back] + b)
                               + p.mesh_damping * rate[back], rtol=1e-9)
    # mean mesh force still carries the mean driven-gear torque (periodic: no net momentum)
    f = model.setup(2000 * RPM, 3.01325e5, ch2_law()).table
    assert fm.mean() == pytest.approx(-f[:, 5].mean() / model.params.base_radii[1], rel=0.02)


# --- drag torque ---------------------------------------------------------------------------

@pytest.mark.parametrize("rpm", [500.0, 1500.0, 3000.0, 6000.0])
def test_drag_torque_follows_the_drag_law(rpm):
    # thesis Eqns 16, 18: T_d = c(w) r_b^2 w with c from loads.drag (N s/m): [N m]
    pump, model = model_for('dynamics.drag_a1="4000 N*s/m"', "dynamics.drag_a2=0.9",
                            'dynamics.drag_a3="2 N*s/m"', "gears.teeth=[13, 17]",
                            "gears.profile_shift=[0.1, 0.0]")
    p = model.params
    w1 = rpm * RPM
    w2 = w1 * 13 / 17
    expected = [drag_law(w, 4000.0, 0.9, 2.0) * r * r * w for w, r in zip((w1, w2), p.base_radii)]
    np.testing.assert_allclose(p.drag_torques(w1), expected, rtol=1e-12)
    # the force table carries them against the rotation of each gear
    zero = force_table(model.tables, p, w1, 0.0, 0.0)
    np.testing.assert_allclose(zero[:, [2, 5]], -np.array(expected)[None, :] * np.ones((len(zero), 2)),
                               rtol=1e-12)


@pytest.mark.parametrize("rpm", [800.0, 4000.0])
def test_drag_torques_invert_through_eqn17(rpm):
    # equal gears (one c for both): Eqn 17 solved for c from the power that the model's drag
    # torques absorb, T_e w = T_d1 w1 + T_d2 w2 at dP = 0, returns the law's c
    _, model = model_for('dynamics.drag_a1="4000 N*s/m"', "dynamics.drag_a2=0.9")
    p = model.params
    w1, w2 = p.speeds(rpm * RPM)
    t1, t2 = p.drag_torques(w1)
    c = drag_coefficient_from_tests((t1 * w1 + t2 * w2) / w1, w1, 0.0, 0.0, p.base_radii,
                                    p.teeth)
    assert c == pytest.approx(drag_law(w1, 4000.0, 0.9, p.drag[2]), rel=1e-12)


def test_drag_torque_scales_with_the_square_of_the_radius(ch2):
    # dimensional check of T = c r^2 w: at fixed c and w, doubling r quadruples the torque
    _, model = ch2
    p = model.params
    big = dataclasses.replace(p, base_radii=tuple(2 * r for r in p.base_radii))
    np.testing.assert_allclose(big.drag_torques(300.0), 4 * np.array(p.drag_torques(300.0)),
                               rtol=1e-12)
