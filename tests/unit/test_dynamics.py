"""Chapter 2 dynamic model: modal analysis (thesis Table 2), linear limit, power balance,
backlash nonlinearity (jump phenomenon), step independence, agreement with solve_ivp."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg

from gearpump.config import load_pump_file
from gearpump.dynamics.linear import evaluate_periodic, linear_periodic_response, modal_analysis
from gearpump.dynamics.model import DynamicModel, harmonics, postprocess, true_rms
from gearpump.dynamics.reference import reference_response
from gearpump.dynamics.response import simulate_setups
from gearpump.loads.analytical import PressureZones, pressure_loads
from gearpump.numerics.clearance_rk4 import simulate_to_periodic
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.inputs import dynamics_inputs, trapped_law

ROOT = Path(__file__).resolve().parents[2]
CH2 = ROOT / "examples" / "ch2_table1.toml"
RPM = 2 * math.pi / 60
TABLE2 = np.array([357.0, 416.0, 1278.0, 1844.0, 2960.0, 13948.0])  # ascending


def model_for(*overrides):
    pump = load_pump_file(CH2, list(overrides))
    return pump, DynamicModel(dynamics_inputs(pump), gear_pair_from_input(pump.gears))


def test_table2_natural_frequencies_reproduced():
    # Table 1 data + k_xx/k_m = 0.1 (thesis); assumed: k_s = 3.75e4 N m/rad, load along the LOA
    pump, model = model_for()
    freq, shapes, part = modal_analysis(model.params, 2000 * RPM, (-math.pi / 2, math.pi / 2))
    np.testing.assert_allclose(freq, TABLE2, rtol=0.01)
    # the last mode carries the relative mesh displacement (thesis §2.4.1), the others hardly
    assert part[5] > 0.95 and np.all(part[:5] < 0.05)


def test_modal_against_generalised_eigensolver():
    pump, model = model_for()
    angles = (0.3, 2.1)
    freq, shapes, _ = modal_analysis(model.params, 3000 * RPM, angles)
    m, _, k = model.params.linear_matrices(3000 * RPM, angles)
    lam = np.sort(scipy.linalg.eigvals(k, m).real)
    np.testing.assert_allclose(freq, np.sqrt(lam) / (2 * math.pi), rtol=1e-10)
    for i in range(6):  # K phi = lambda M phi
        r = k @ shapes[:, i] - (2 * math.pi * freq[i]) ** 2 * m @ shapes[:, i]
        assert np.linalg.norm(r) < 1e-8 * np.linalg.norm(k @ shapes[:, i])


def test_pressure_torque_power_equals_hydraulic_power():
    # flow theorem: -(w1 Tp1 + w2 Tp2) = dP * Q, with the outlet closed at the older contact
    # while the trapped volume is at P_out ("none"): u runs over [u_B, u_D] = [u_D - p, u_D]
    pump, model = model_for()
    pair = model.pair
    zones = PressureZones(20e5, model.pressurizing_zone_angle, model.outlet_zone_angle)
    theta = (np.arange(20000) + 0.5) * pair.mesh_angular_pitch / 20000  # midpoint rule
    loads = pressure_loads(pair, zones, theta)
    w1 = 1.0
    w2 = pair.teeth[0] / pair.teeth[1]
    power = -(w1 * loads[:, 2] + w2 * (-loads[:, 5])).mean()
    poc = pair.path_of_contact
    p = pair.base_pitch
    u_s = poc["s_B"] - poc["s_P"]
    mean_u2 = u_s ** 2 + u_s * p + p ** 2 / 3
    (ra1, ra2), (rw1, rw2), b = pair.tip_radius, pair.operating_pitch_radius, pair.facewidth
    q = 0.5 * b * (w1 * (ra1 ** 2 - rw1 ** 2) + w2 * (ra2 ** 2 - rw2 ** 2) - (w1 + w2) * mean_u2)
    assert power == pytest.approx(20e5 * q, rel=2e-6)  # O(1/N) at the torque jump


@pytest.fixture(scope="module")
def linear_case():
    # strong mean load (drag a3) and damping keep the mesh in contact: the linear limit
    pump, model = model_for('dynamics.drag_a3="3e4 N*s/m"', "dynamics.mesh_damping_ratio=0.15")
    setup = model.setup(3000 * RPM, 21.01325e5, trapped_law(pump))
    res = simulate_setups(model, [setup])[0]
    return model, setup, res


def test_linear_limit_harmonics_equal_frequency_response(linear_case):
    model, setup, res = linear_case
    p = model.params
    assert res["contact_loss_fraction"] == 0.0 and res["converged"]
    m, c, k = p.linear_matrices(setup.speed, setup.load_angles)
    q_mean, coeff = linear_periodic_response(m, c, k, setup.table, setup.period, p.half_backlash,
                                             p.mesh_stiffness, p.mesh_vector, n_harmonics=200)
    t = np.arange(256) * setup.period / 256
    q, v = evaluate_periodic(q_mean, coeff, setup.period, t)
    fm = p.mesh_stiffness * (q @ p.mesh_vector - p.half_backlash) + p.mesh_damping * (v @ p.mesh_vector)
    np.testing.assert_allclose(res["mesh_force_harmonics"], harmonics(fm), rtol=5e-3)
    assert res["mesh_force_mean"] == pytest.approx(fm.mean(), rel=1e-4)


def test_input_power_balances_drag_and_pressure_work(linear_case):
    model, setup, res = linear_case
    p = model.params
    q, v = res["state"]
    w1, w2 = p.speeds(setup.speed)
    shaft_torque = -(p.shaft_stiffness * q[:, 2] + p.shaft_damping * v[:, 2])
    p_in = w1 * shaft_torque.mean()
    f = setup.table.mean(axis=0)  # f3 = Tp1 - Td1, f6 = Tp2 - Td2
    assert p_in == pytest.approx(-(w1 * f[2] + w2 * f[5]), rel=2e-3)


def test_result_does_not_depend_on_the_step():
    pump, model = model_for()
    for rpm in (1500, 4500):
        s = model.setup(rpm * RPM, 31.01325e5, trapped_law(pump, "M"))
        s2 = dataclasses.replace(s, steps=2 * s.steps)
        a, b = simulate_setups(model, [s, s2])
        assert a["mesh_force_rms"] == pytest.approx(b["mesh_force_rms"], rel=5e-3)
        np.testing.assert_allclose(a["bearing_force_rms"], b["bearing_force_rms"], rtol=5e-3)


def test_tolerance_does_not_change_the_result():
    pump, model = model_for()
    s = model.setup(3500 * RPM, 21.01325e5, trapped_law(pump))
    a = simulate_setups(model, [s])[0]
    pump2, model2 = model_for("dynamics.steady_state_tolerance=1e-9")
    b = simulate_setups(model2, [model2.setup(3500 * RPM, 21.01325e5, trapped_law(pump2))])[0]
    assert a["mesh_force_rms"] == pytest.approx(b["mesh_force_rms"], rel=1e-4)
    assert b["periods"] >= a["periods"]


def test_agrees_with_solve_ivp_reference():
    pump, model = model_for()
    s = model.setup(4000 * RPM, 31.01325e5, trapped_law(pump))
    mine = simulate_setups(model, [s])[0]
    q, v, fm, delta, _ = reference_response(s, model.params, n_periods=mine["periods"])
    ref = postprocess(s, model.params, q, v, fm, delta)
    assert mine["mesh_force_rms"] == pytest.approx(ref["mesh_force_rms"], rel=0.01)
    np.testing.assert_allclose(mine["bearing_force_rms"], ref["bearing_force_rms"], rtol=0.01)


def test_contact_events_detected():
    pump, model = model_for()
    p = model.params
    b = p.half_backlash
    n = 256
    delta = np.full(n, 2 * b)
    delta[40:50] = 0.0        # contact loss ...
    delta[95:100] = 0.0       # ... through the gap to
    delta[100:105] = -2 * b   # back-side contact
    delta[105:110] = 0.0      # and back
    km = p.mesh_stiffness
    fm = np.where(delta > b, km * (delta - b), np.where(delta < -b, km * (delta + b), 0.0))
    s = model.setup(3000 * RPM, 21.01325e5, trapped_law(pump))
    r = postprocess(s, p, np.zeros((n, 6)), np.zeros((n, 6)), fm, delta)
    assert r["contact_loss_fraction"] == pytest.approx(20 / n)
    assert r["back_contact_fraction"] == pytest.approx(5 / n)
    assert r["impacts_per_period"] == 3  # gap -> drive flank, gap -> back flank, gap -> drive


def test_true_rms_of_harmonics():
    t = np.arange(512) / 512
    x = 3.0 + 2.0 * np.cos(2 * np.pi * t) + 0.5 * np.sin(2 * np.pi * 3 * t + 0.3)
    a = harmonics(x)
    np.testing.assert_allclose(a, [2.0, 0.0, 0.5, 0.0, 0.0], atol=1e-12)
    assert true_rms(a) == pytest.approx(np.sqrt(np.mean((x - 3.0) ** 2)), rel=1e-12)


def _sdof_sweep(freqs, fm=0.1, fa=0.02):
    # Kahraman & Singh type oscillator: x'' + 0.1 x' + g(x) = fm + fa cos(W t), gap 1
    minv, c, k, w = np.array([[1.0]]), np.array([[0.1]]), np.array([[0.0]]), np.array([1.0])
    q, v = np.array([1.0 + fm]), np.array([0.0])
    amps = []
    for big_w in freqs:
        period = 2 * math.pi / big_w
        t = np.arange(512) / 512 * period
        table = (fm + fa * np.cos(big_w * t))[:, None]
        qo, vo, _, d, _, conv = simulate_to_periodic(minv, c, k, w, 1.0, 0.0, 1.0, table, period,
                                                     512, 128, q, v, 3000, 1e-8, 0.0)
        assert conv
        q, v = qo[0].copy(), vo[0].copy()
        amps.append(0.5 * (d.max() - d.min()))
    return np.array(amps)


def test_jump_phenomenon_with_hysteresis():
    freqs = np.linspace(0.6, 1.3, 36)
    up = _sdof_sweep(freqs)
    down = _sdof_sweep(freqs[::-1])[::-1]
    i = int(np.argmin(np.abs(freqs - 0.85)))
    assert down[i] > 2.5 * up[i]                      # two coexisting periodic solutions
    far = (freqs < 0.75) | (freqs > 1.0)
    np.testing.assert_allclose(up[far], down[far], rtol=1e-4)  # unique elsewhere
    jump_up = np.max(np.diff(up))                     # the up-sweep jumps to the upper branch
    assert jump_up > 0.05
    # softening: the peak leans below the linear natural frequency 1
    assert freqs[np.argmax(down)] < 0.95


def test_mass_properties_against_grid_integration():
    import shapely
    from shapely.geometry import Polygon

    from gearpump.dynamics.parameters import gear_mass_properties
    from gearpump.geometry.outline import gear_outline

    pump, model = model_for()
    pair = model.pair
    (m1, _), (j1, _) = gear_mass_properties(pair, 7850.0)
    outline = gear_outline(pair, 0, flank_points=400, fillet_points=100, tip_points=40)
    poly = Polygon(outline)
    assert m1 == pytest.approx(7850.0 * pair.facewidth * poly.area, rel=1e-12)
    ra = pair.tip_radius[0]
    x, y = np.meshgrid(np.linspace(-ra, ra, 1201), np.linspace(-ra, ra, 1201))
    inside = shapely.contains_xy(poly, x, y)
    cell = (2 * ra / 1200) ** 2
    j_grid = 7850.0 * pair.facewidth * np.sum((x * x + y * y)[inside]) * cell
    assert j1 == pytest.approx(j_grid, rel=3e-3)


def test_pressurizing_zone_changes_only_the_mean_loads():
    # thesis §2.4.2: the extension of the pressurizing zone moves the mean force, not its
    # harmonics (nor the torque)
    _, a = model_for('dynamics.pressurizing_zone_angle="30 deg"')
    _, b = model_for('dynamics.pressurizing_zone_angle="70 deg"')
    ta, tb = a.tables.per_pressure_rise, b.tables.per_pressure_rise
    np.testing.assert_allclose(harmonics(ta.T), harmonics(tb.T), rtol=1e-9, atol=1e-12)
    assert np.max(np.abs(ta.mean(axis=0) - tb.mean(axis=0))) > 1e-4
    np.testing.assert_allclose(ta[:, [2, 5]], tb[:, [2, 5]], rtol=1e-12)


def test_unequal_teeth_power_balance(tmp_path):
    text = CH2.read_text().replace("teeth = [14, 14]", "teeth = [13, 17]").replace(
        "profile_shift = [0.0, 0.0]", "profile_shift = [0.1, 0.0]")
    text = text.replace('masses = ["0.564 kg", "0.414 kg"]', "").replace(
        'inertias = ["8.14e-5 kg*m^2", "7.22e-5 kg*m^2"]', "")
    path = tmp_path / "tau.toml"
    path.write_text(text)
    pump = load_pump_file(path, ['dynamics.drag_a3="3e4 N*s/m"', "dynamics.mesh_damping_ratio=0.15"])
    model = DynamicModel(dynamics_inputs(pump), gear_pair_from_input(pump.gears))
    p = model.params
    assert p.masses[1] > p.masses[0]  # computed from the geometry: the 17-tooth gear is heavier
    s = model.setup(2500 * RPM, 21.01325e5, trapped_law(pump))
    r = simulate_setups(model, [s])[0]
    q, v = r["state"]
    w1, w2 = p.speeds(s.speed)
    assert w2 == pytest.approx(w1 * 13 / 17)
    p_in = w1 * (-(p.shaft_stiffness * q[:, 2] + p.shaft_damping * v[:, 2])).mean()
    f = s.table.mean(axis=0)
    assert p_in == pytest.approx(-(w1 * f[2] + w2 * f[5]), rel=2e-3)


def test_helical_loads_are_averaged_over_the_face_width(tmp_path):
    # slices turned by zeta tan(beta)/r1 smooth the load ripple; the mean load is unchanged
    spur_pump, spur = model_for()
    _, hel = model_for('gears.helix_angle="15 deg"')
    for col in (2, 5):  # pressure torques
        a, b = spur.tables.per_pressure_rise[:, col], hel.tables.per_pressure_rise[:, col]
        assert np.ptp(b) < 0.5 * np.ptp(a)
    # and the mean pressure-torque power per pascal is still the kinematic flow of the
    # (transverse) pair with the outlet closed at the older contact, as for spur gears
    pair = hel.pair
    w1, w2 = 1.0, pair.teeth[0] / pair.teeth[1]
    t = hel.tables.per_pressure_rise
    power = -(w1 * t[:, 2] + w2 * t[:, 5]).mean()
    poc, p = pair.path_of_contact, pair.base_pitch
    u_s = poc["s_B"] - poc["s_P"]
    mean_u2 = u_s ** 2 + u_s * p + p ** 2 / 3
    (ra1, ra2), (rw1, rw2) = pair.tip_radius, pair.operating_pitch_radius
    q = 0.5 * pair.facewidth * (w1 * (ra1 ** 2 - rw1 ** 2) + w2 * (ra2 ** 2 - rw2 ** 2)
                                - (w1 + w2) * mean_u2)
    assert power == pytest.approx(q, rel=2e-3)  # table of 1024 points, 24 slices
