"""Gear micromotion coupled with the LP model (issue #5): balances and the coupled solution."""

import math

import numpy as np
import pytest

from gearpump.bearings.analytic import corrected_force
from gearpump.bearings.bushing import bushing_positions
from gearpump.config import load_pump_file
from gearpump.errors import ConvergenceError
from gearpump.loads.mesh_force import mesh_forces
from gearpump.lp.network import tip_gaps
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.micromotion import run_micromotion

EXAMPLE = "examples/ch3_table6.toml"


@pytest.fixture(scope="module")
def coupled(cache):
    pump = load_pump_file(EXAMPLE, ['kinematics.angular_step="1 deg"'])
    return pump, run_micromotion(pump)


def test_mesh_force_arm_is_the_base_radius():
    pair = gear_pair_from_input(load_pump_file(EXAMPLE).gears)
    torque = np.array([[-0.2, 0.3]])
    force, f_m = mesh_forces(pair, torque)
    assert abs(torque[0, 1] / f_m[0]) == pytest.approx(pair.base_radius[1], rel=1e-9)
    np.testing.assert_allclose(force[0, 0], -force[0, 1])


def test_bushing_position_balances_its_load():
    load = np.array([[120.0, 40.0], [-60.0, 200.0], [5.0, -3.0]])
    d, length, c, mu, speed = 0.012, 0.010, 12e-6, 0.018, 316.0
    for sense in (1.0, -1.0):
        pos, eps = bushing_positions(load, speed, sense, d, length, c, mu)
        for k in range(len(load)):
            e = np.hypot(*pos[k])
            assert e / c == pytest.approx(eps[k], rel=1e-9)
            ehat = pos[k] / e
            that = sense * np.array([-ehat[1], ehat[0]])      # +90 deg in the sense of rotation
            fr, ft = corrected_force(eps[k], length / d)
            film = mu * speed * (d / 2) ** 3 * length / c ** 2 * (fr * ehat + ft * that)
            np.testing.assert_allclose(film + load[k], 0.0, atol=1e-6 * np.hypot(*load[k]))


def test_tip_gap_follows_the_centre_offset():
    e = np.array([3e-6, 4e-6])
    assert tip_gaps(20e-6, np.zeros(2), 1.0, 0) == pytest.approx(20e-6)
    phi = math.atan2(4, 3)                          # gear 1: a tooth along e
    assert tip_gaps(20e-6, e, phi, 0) == pytest.approx(15e-6)
    assert tip_gaps(20e-6, e, math.pi - phi, 1) == pytest.approx(15e-6)   # gear 2 mirrored


def test_coupled_solution_converges_and_moves_the_gears_to_the_inlet(coupled):
    pump, mm = coupled
    assert mm.converged and mm.residual < pump.lp.micromotion_tolerance
    mean = mm.eccentricity.mean(axis=0)
    assert mean[0, 1] > 0 and mean[1, 1] > 0        # towards the inlet side (+y)
    assert mean[0, 0] < 0 < mean[1, 0]              # apart, like the pressure forces
    assert np.all((mm.eccentricity_ratio > 0) & (mm.eccentricity_ratio < 0.98))
    assert np.all(mm.min_tip_clearance < np.array(pump.casing.radial_clearance))
    d = mm.result.to_dict()
    assert len(d["eccentricity_ratio"]) == 2 and len(d["min_tip_clearance_m"]) == 2
    assert d["mass_balance_error"] < 1e-6
    # the offsets change the efficiency, but by well under a percentage point here
    assert abs(d["volumetric_efficiency"] - d["volumetric_efficiency_centred"]) < 0.01


def test_mesh_force_with_friction_balances_the_power():
    """Shaft power x eta_HM = pumping power of the pressure torques; the drag shares the rest."""
    pair = gear_pair_from_input(load_pump_file(EXAMPLE).gears)
    torque = np.array([[-0.2, 0.3], [-0.1, 0.25]])
    _, ideal = mesh_forces(pair, torque)
    _, lossy = mesh_forces(pair, torque, hydromechanical_efficiency=0.9)
    # friction on the driven gear needs a larger mesh force to keep it turning
    assert np.all(np.abs(lossy) > np.abs(ideal))
    # the extra mesh torque on gear 2 equals its share of the drag: half of (1/eta - 1) x
    # the pumping torque (same-size gears)
    pumping = -(torque[:, 0] - torque[:, 1])
    extra = np.abs(lossy - ideal) * pair.base_radius[1]
    np.testing.assert_allclose(extra, 0.5 * (1 / 0.9 - 1) * pumping, rtol=1e-9)


@pytest.mark.parametrize("rpm", [1500, 2250])
def test_low_pressure_low_speed_points_converge(cache, rpm):
    """The two map points where a static balance per frame never settled (10 bar): with the
    squeeze film the journals ride a smooth orbit and the coupling converges."""
    pump = load_pump_file(EXAMPLE, ['kinematics.angular_step="1 deg"', f'operating.speed="{rpm} rpm"',
                                    'operating.outlet_pressure="11.01325 bar"'])
    mm = run_micromotion(pump)
    assert mm.converged and mm.residual < pump.lp.micromotion_tolerance
    assert mm.iterations <= 10
    assert mm.result.to_dict()["mass_balance_error"] < 1e-6
    # the film filters the mesh-frequency load: the orbit is a small ripple on the mean
    e = np.hypot(mm.eccentricity[..., 0], mm.eccentricity[..., 1])
    assert np.all(np.ptp(e, axis=0) < 0.05 * pump.bearings.radial_clearance)


def test_a_coupling_that_cannot_converge_is_refused(cache):
    pump = load_pump_file(EXAMPLE, ['kinematics.angular_step="1 deg"', "lp.micromotion_iterations=1",
                                    'lp.micromotion_tolerance="1e-10 m"'])
    with pytest.raises(ConvergenceError) as info:
        run_micromotion(pump)
    assert info.value.key == "lp.micromotion_iterations"
    assert "did not converge" in info.value.rule


def test_film_of_the_two_bushings_carries_the_gear_load(cache):
    """At the orbit positions and velocities (central differences) returned for an LP
    solution, the FD Reynolds film of the two bushings of each gear balances the pressure +
    mesh load on the gear over the cycle: within 10 % of the mean load (the squeeze terms are
    linearised; one bushing per gear would be 50 % off). Measured 3.8 / 3.2 % with the
    regularised orifice in the mesh, 7.1 / 6.2 % with the gap-orifice law of issue 11 (a
    different load history over the cycle; not analysed further)."""
    from gearpump.bearings.journal import JournalBearing, film_force_xy
    from gearpump.fluid.properties import oil_state
    from gearpump.loads.pressure_methods import gear_loads
    from gearpump.studies.lp import solve_lp
    from gearpump.studies.micromotion import _positions

    pump = load_pump_file(EXAMPLE, ['kinematics.angular_step="1 deg"'])
    pair = gear_pair_from_input(pump.gears)
    sol = solve_lp(pump)
    mu = oil_state(pump.oil, pump.operating.temperature, pump.operating.inlet_pressure).viscosity
    omega = pump.operating.speed
    speeds = (omega, omega * pair.teeth[0] / pair.teeth[1])
    pos, _ = _positions(sol, pair, pump, speeds, mu)
    loads = gear_loads(sol, pair, "CM")
    total = loads["force"] + loads["mesh_force"]
    dt = sol.tables.step / omega
    vel = (np.roll(pos, -1, axis=0) - np.roll(pos, 1, axis=0)) / (2 * dt)
    brg = pump.bearings
    bearing = JournalBearing(brg.diameter, brg.length, brg.radial_clearance, mu)
    film = np.zeros_like(total)
    for k in range(len(pos)):
        for g, mirror in ((0, np.array([1.0, 1.0])), (1, np.array([1.0, -1.0]))):
            film[k, g] = mirror * film_force_xy(bearing, speeds[g], pos[k, g] * mirror,
                                                vel[k, g] * mirror)
    mean_load = np.hypot(*total.mean(axis=0).T)
    imbalance = np.hypot(*(2 * film + total).mean(axis=0).T)
    assert np.all(imbalance < 0.10 * mean_load)


def test_reported_film_and_tip_gaps_follow_the_gear_centre_offsets(coupled):
    """The reported minimum film of each gear's bushings is the clearance less the largest
    offset of the gear centre over the cycle (h_min = C - max |e|), within the coupling's
    tolerance (the film is that of the last orbit, the offsets the converged iterate); the
    reported smallest tip gap is no smaller than the clearance less that offset."""
    pump, mm = coupled
    d = mm.result.to_dict()
    offset = mm.result.dataset["gear_centre_offset"].values           # (n, 2, 2) [m]
    largest = np.hypot(offset[..., 0], offset[..., 1]).max(axis=0)
    c = pump.bearings.radial_clearance
    np.testing.assert_allclose(d["min_film_thickness_m"], c - largest, rtol=0,
                               atol=pump.lp.micromotion_tolerance)
    assert np.all(np.array(d["min_tip_clearance_m"])
                  >= np.array(pump.casing.radial_clearance) - largest - 1e-12)
