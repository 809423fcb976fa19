"""Pressure loads from the LP pressures (issue #5, CM and PM1)."""

import dataclasses
import math

import numpy as np
import pytest

from gearpump.config import load_pump_file
from gearpump.loads.pressure_methods import gear_loads
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import solve_lp


@pytest.fixture(scope="module")
def solution(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("GEARPUMP_CACHE", str(tmp_path_factory.mktemp("cache")))
    pump = load_pump_file("examples/ch3_table6.toml", ['kinematics.angular_step="1 deg"'])
    sol = solve_lp(pump)
    yield sol, gear_pair_from_input(pump.gears)
    mp.undo()


@pytest.mark.parametrize("method", ["CM", "PM1"])
def test_uniform_pressure_gives_no_net_load(solution, method):
    sol, pair = solution
    uniform = dataclasses.replace(sol, pressures=np.full_like(sol.pressures, 30e5))
    loads = gear_loads(uniform, pair, method)
    scale = 30e5 * pair.facewidth * pair.tip_radius[0]
    assert np.abs(loads["force"]).max() < 2e-3 * scale
    if method == "CM":
        assert np.abs(loads["torque"]).max() < 2e-3 * scale * pair.tip_radius[0]


def test_gear_torque_power_equals_the_fluid_boundary_work(solution):
    """Virtual work: the power the gears give through the pressure torques equals the work of
    the CV pressures on their changing volumes, sum P (-dV/dt)."""
    sol, pair = solution
    loads = gear_loads(sol, pair, "CM")
    z1, z2 = pair.teeth
    omega = sol.speed
    gear_power = -(loads["torque"][:, 0].mean() * omega
                   - loads["torque"][:, 1].mean() * omega * z1 / z2)
    net, n = sol.network, sol.tables.n_steps
    zc = net.cvs_per_slice
    dv = net.volume[1:n + 1, :zc] - net.volume[:n, :zc] - net.jump[:, :zc]
    p_mid = 0.5 * (sol.pressures[:, :zc] + np.roll(sol.pressures[:, :zc], -1, axis=0))
    fluid_power = -np.sum(p_mid * dv) * omega / (2 * math.pi / z1)
    assert gear_power == pytest.approx(fluid_power, rel=0.02)
    # and both exceed the ideal pumping power dP Q_th (trapping and compression losses)
    ideal = (sol.outlet_pressure - sol.inlet_pressure) * sol.displacement * omega / (2 * math.pi)
    assert gear_power > ideal


def test_pressure_pushes_both_gears_towards_the_inlet(solution):
    sol, pair = solution
    f = gear_loads(sol, pair, "CM")["force"].mean(axis=0)
    assert f[0, 1] > 0 and f[1, 1] > 0            # +y: the inlet side
    assert f[0, 0] < 0 < f[1, 0]                  # and apart along the line of centres
    # symmetric pair: mirror-image mean forces within 10 %
    assert abs(f[0, 0]) == pytest.approx(abs(f[1, 0]), rel=0.1)


def test_pm1_torque_is_the_classical_formula(solution):
    sol, pair = solution
    t = gear_loads(sol, pair, "PM1")["torque"]
    dp = sol.outlet_pressure - sol.inlet_pressure
    expected = dp * pair.facewidth * (pair.tip_radius[0] ** 2 - pair.operating_pitch_radius[0] ** 2) / 2
    np.testing.assert_allclose(t[:, 0], -expected, rtol=1e-12)


@pytest.fixture(scope="module")
def helical(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("GEARPUMP_CACHE", str(tmp_path_factory.mktemp("cache_h")))
    pump = load_pump_file("examples/ch3_table6.toml", ['kinematics.angular_step="1 deg"',
                                                       'gears.helix_angle="15 deg"',
                                                       "lp.axial_slices=4"])
    sol = solve_lp(pump)
    yield sol, gear_pair_from_input(pump.gears)
    mp.undo()


def test_helical_loads_have_axial_and_tilting_components(helical):
    sol, pair = helical
    assert sol.converged and sol.mass_balance_error < 1e-6
    loads = gear_loads(sol, pair, "CM")
    # the slices add up, the axial force follows the screw identity, tilting is present
    np.testing.assert_allclose(loads["force_slices"].sum(axis=1), loads["force"])
    expected = -loads["torque"][:, 0] * math.tan(pair.helix_angle) / pair.pitch_radius[0]
    np.testing.assert_allclose(loads["axial_force"][:, 0], expected)
    assert np.abs(loads["tilting_torque"]).max() > 0
    # a uniform pressure loads neither gear in any direction
    uniform = dataclasses.replace(sol, pressures=np.full_like(sol.pressures, 30e5))
    u = gear_loads(uniform, pair, "CM")
    scale = 30e5 * pair.facewidth * pair.tip_radius[0]
    assert np.abs(u["force"]).max() < 2e-3 * scale
    assert np.abs(u["axial_force"]).max() < 2e-3 * scale
    assert np.abs(u["tilting_torque"]).max() < 2e-3 * scale * pair.facewidth


def test_helical_slices_smooth_the_trapping(helical, solution):
    sol_h, _ = helical
    sol_s, _ = solution
    zc = 34
    peak_h = sol_h.pressures[:, :4 * zc].max()
    peak_s = sol_s.pressures[:, :zc].max()
    assert peak_h < peak_s


def test_pm2_is_cm_with_two_contacts_and_pm1_with_one(solution):
    from gearpump.loads.pressure_methods import double_contact

    sol, pair = solution
    cm, pm1, pm2 = (gear_loads(sol, pair, m) for m in ("CM", "PM1", "PM2"))
    two = double_contact(sol, pair)
    assert two.any() and (~two).any()        # contact ratio between 1 and 2
    np.testing.assert_array_equal(pm2["force"][two], cm["force"][two])
    np.testing.assert_array_equal(pm2["torque"][~two], pm1["torque"][~two])
    # the share of double contact is eps_alpha - 1
    assert two.mean() == pytest.approx(pair.transverse_contact_ratio - 1, abs=2 / len(two))
