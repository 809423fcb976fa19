"""Pressure-load checks aimed at bugs that once survived the suite (issue 9, item 5): the
``loads --json`` values of CM, PM1 and PM2 against an independent quadrature of the same LP
pressures on the tip circles, PM1 torques on both gears against the torque and power
identities, and the mirror symmetry of the two gears.

Independent integration (written here, not taken from :mod:`gearpump.loads.pressure_methods`): a uniform
pressure on any open piece of outline loads the gear like the same pressure on the tip-circle
arc between the same end points (divergence theorem), so away from the mesh window each
tooth space is integrated on its tip-circle arc between the tip corners, and each tip land
at the mean of the pressures of its two sides (linear pressure in the tip gap, thesis
Eqn 30), by Gauss-Legendre quadrature of :math:`\\mathbf F = -b\\int p\\,\\mathbf n\\,r_a\\,d\\varphi`.
Only the window CVs of CM (the CV division of the mesh) use the package's influence tables.
"""

import dataclasses
import json
import math

import numpy as np
import pytest

from gearpump.cli.main import main as cli
from gearpump.config import load_pump_file
from gearpump.kinematics.analysis import with_minimum_backlash
from gearpump.kinematics.mesh_frame import build_templates
from gearpump.loads.pressure_methods import double_contact, gear_loads
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import solve_lp

EXAMPLE = "examples/ch3_table6.toml"
STEP = 'kinematics.angular_step="1 deg"'
NODES, WEIGHTS = np.polynomial.legendre.leggauss(8)


@pytest.fixture(scope="module")
def solution(cache):
    pump = load_pump_file(EXAMPLE, [STEP])
    sol = solve_lp(pump)
    assert sol.converged and sol.mass_balance_error < 1e-6
    return sol, gear_pair_from_input(pump.gears)


def _arc_force(radius, centre_pressure_pieces):
    """-(integral of p n r dphi) over arcs [(phi0, phi1, p)], Gauss-Legendre, per unit width."""
    f = np.zeros(2)
    for a0, a1, p in centre_pressure_pieces:
        if a1 <= a0:
            continue
        phi = 0.5 * (a1 - a0) * NODES + 0.5 * (a1 + a0)
        w = 0.5 * (a1 - a0) * WEIGHTS
        f -= p * radius * np.array([np.sum(w * np.cos(phi)), np.sum(w * np.sin(phi))])
    return f


def tip_circle_loads(sol, pair, method):
    """Forces (n, 2, 2) [N] and torques (n, 2) [N m] on both gears, integrated here."""
    z1, z2 = pair.teeth
    tables = sol.tables
    n = tables.n_steps
    tpl = build_templates(with_minimum_backlash(pair), flank_points=20)
    a, b = pair.center_distance, pair.facewidth
    ra = pair.tip_radius
    # half-angle of the tip-circle overlap about each centre (law of cosines)
    lens = [math.acos((a * a + ra[g] ** 2 - ra[1 - g] ** 2) / (2 * a * ra[g])) for g in (0, 1)]
    two = double_contact(sol, pair)
    force = np.zeros((n, 2, 2))
    torque = np.zeros((n, 2))
    for i in range(n):
        theta = i * tables.step
        use_window = method == "CM" or (method == "PM2" and two[i])
        for g, (z, first, centre_angle) in enumerate(((z1, 0, 0.0), (z2, z1, math.pi))):
            pitch = 2 * math.pi / z
            psi = float(pair.half_thickness_angle(g, ra[g]))
            rot = theta if g == 0 else math.pi + tpl.gear2_angle(theta)
            p = sol.pressures[i, first:first + z]
            window = tables.in_window[i, first:first + z] if use_window else np.zeros(z, bool)
            pieces = []
            for k in range(z):
                # tooth k centred at rot + k pitch (relative to the line of centres: d);
                # space k runs from tooth k to tooth k + 1
                d = (rot + k * pitch - centre_angle + math.pi) % (2 * math.pi) - math.pi
                land = 0.5 * (p[k] + p[k - 1])
                if use_window:
                    pieces += [(d - psi, min(d + psi, -lens[g]), land),
                               (max(d - psi, lens[g]), d + psi, land)]
                else:
                    pieces.append((d - psi, d + psi, land))
                if not window[k]:
                    pieces.append((d + psi, d + pitch - psi, p[k]))
            f = _arc_force(ra[g], [(centre_angle + u, centre_angle + v, q) for u, v, q in pieces])
            force[i, g] = b * f
        if use_window:   # the mesh CVs on the flanks of both gears: the package's CV division
            cvs = np.where(tables.in_window[i, :z1 + z2], sol.pressures[i, :z1 + z2], 0.0)
            infl = tables.load[i, :z1 + z2]
            force[i] += b * np.einsum("q,qgk->gk", cvs, infl[..., :2])
            torque[i] += b * np.einsum("q,qg->g", cvs, infl[..., 2])
    if method != "CM":
        # PM1 torque: dP acting on the tooth between the tip circle and the operating pitch
        # circle, against the rotation (gear 1 counter-clockwise, gear 2 clockwise)
        dp = sol.outlet_pressure - sol.inlet_pressure
        rw = pair.operating_pitch_radius
        pm1 = np.array([-1.0, 1.0]) * dp * b * (np.array(ra) ** 2 - np.array(rw) ** 2) / 2
        rows = ~two if method == "PM2" else np.ones(n, bool)
        torque[rows] = pm1
    return force, torque


@pytest.mark.parametrize("method", ["CM", "PM1", "PM2"])
def test_loads_match_an_independent_quadrature_of_the_lp_pressures(solution, method):
    sol, pair = solution
    mine_f, mine_t = tip_circle_loads(sol, pair, method)
    pkg = gear_loads(sol, pair, method)
    scale = np.abs(mine_f).max()
    np.testing.assert_allclose(pkg["force"], mine_f, atol=1e-6 * scale)
    np.testing.assert_allclose(pkg["torque"], mine_t, atol=1e-6 * np.abs(mine_t).max())


@pytest.mark.parametrize("method", ["CM", "PM2"])
def test_loads_json_matches_the_independent_quadrature(solution, method, capsys):
    # the user-facing numbers: `gearpump loads FILE --json` (its own LP run, same inputs)
    sol, pair = solution
    assert cli(["loads", EXAMPLE, "--set", STEP, "--method", method, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    mine_f, mine_t = tip_circle_loads(sol, pair, method)
    np.testing.assert_allclose(out["mean_force_n"], mine_f.mean(axis=0), rtol=1e-6)
    np.testing.assert_allclose(out["mean_torque_nm"], mine_t.mean(axis=0), rtol=1e-6)
    np.testing.assert_allclose(out["max_force_magnitude_n"],
                               np.linalg.norm(mine_f, axis=2).max(axis=0), rtol=1e-6)


def test_pm1_torques_on_both_gears_satisfy_the_power_identity(solution):
    # each pressure torque resists its gear's rotation (gear 1 turns counter-clockwise,
    # gear 2 clockwise), and the power they absorb is dP times the PM1 flow
    # b/2 sum w_i (r_a,i^2 - r_w,i^2) (the classical flow without the trapped-volume term)
    sol, pair = solution
    t = gear_loads(sol, pair, "PM1")["torque"]
    z1, z2 = pair.teeth
    w1, w2 = sol.speed, -sol.speed * z1 / z2            # counter-clockwise positive
    dp = sol.outlet_pressure - sol.inlet_pressure
    (ra1, ra2), (rw1, rw2) = pair.tip_radius, pair.operating_pitch_radius
    assert np.all(t[:, 0] < 0) and np.all(t[:, 1] > 0)
    absorbed = -(t[:, 0] * w1 + t[:, 1] * w2)
    flow = 0.5 * pair.facewidth * (abs(w1) * (ra1 ** 2 - rw1 ** 2) + abs(w2) * (ra2 ** 2 - rw2 ** 2))
    np.testing.assert_allclose(absorbed, dp * flow, rtol=1e-12)
    # it exceeds the ideal pumping power dP Q_th by the trapped-volume term, by a few %
    ideal = dp * sol.displacement * sol.speed / (2 * math.pi)
    assert 1.0 < absorbed.mean() / ideal < 1.15
    # torque balance through the mesh: the driver's input torque T1 + (r_w1/r_w2) T2 ...
    # for equal gears the two pressure torques are equal and opposite
    np.testing.assert_allclose(t[:, 1], -t[:, 0], rtol=1e-12)


def _mirror_field(sol, pair):
    """LP pressures replaced by a smooth field of the space-centre angle, the same function
    on both gears after the mirror x -> a - x (polar angle phi about O1 <-> pi - phi about
    O2): p = P_in + dP (0.35 (1 - sin phi) + 0.15 (1 + s cos phi)), s = +1 on gear 1 and -1
    on gear 2: low on the inlet side (+y), higher towards the other gear."""
    z1, z2 = pair.teeth
    tpl = build_templates(with_minimum_backlash(pair), flank_points=20)
    p = sol.pressures.copy()
    dp = sol.outlet_pressure - sol.inlet_pressure
    for i in range(sol.tables.n_steps):
        theta = i * sol.tables.step
        for first, z, rot, sense in ((0, z1, theta, 1.0),
                                     (z1, z2, math.pi + tpl.gear2_angle(theta), -1.0)):
            phi = rot + (np.arange(z) + 0.5) * 2 * math.pi / z
            p[i, first:first + z] = sol.inlet_pressure + dp * (
                0.35 * (1 - np.sin(phi)) + 0.15 * (1 + sense * np.cos(phi)))
    return dataclasses.replace(sol, pressures=p)


def test_pm1_mean_loads_are_mirror_symmetric(solution):
    # equal gears and a mirror-symmetric pressure field: over the mesh cycle each gear sweeps
    # all tooth phases, so the mean loads mirror: F2x = -F1x, F2y = F1y, T2 = -T1
    sol, pair = solution
    loads = gear_loads(_mirror_field(sol, pair), pair, "PM1")
    f = loads["force"].mean(axis=0)
    t = loads["torque"].mean(axis=0)
    assert f[1, 0] == pytest.approx(-f[0, 0], rel=0.01)
    assert f[1, 1] == pytest.approx(f[0, 1], rel=0.01)
    assert t[1] == pytest.approx(-t[0], rel=1e-12)
    assert f[0, 0] < 0 < f[1, 0]          # pushed apart, and towards the low pressure (+y)
    assert f[0, 1] > 0 and f[1, 1] > 0


def test_mirror_field_loads_match_the_closed_form_for_a_continuous_field(solution):
    # the same field continuous on the whole tip circle gives F = -b ra int p n dphi
    # = pi b ra dP (-0.15 s, 0.35); the discrete spaces (each at its centre value) and lands
    # reproduce it within the pitch sampling
    sol, pair = solution
    loads = gear_loads(_mirror_field(sol, pair), pair, "PM1")
    dp = sol.outlet_pressure - sol.inlet_pressure
    unit = math.pi * pair.facewidth * pair.tip_radius[0] * dp
    f = loads["force"].mean(axis=0)
    for g, sense in ((0, 1.0), (1, -1.0)):
        np.testing.assert_allclose(f[g], unit * np.array([-0.15 * sense, 0.35]), rtol=0.02)


# --- the Chapter 2 analytical loads on both gears ---------------------------------------------

@pytest.mark.parametrize("teeth", [(14, 14), (13, 17)])
def test_analytical_torques_on_each_gear_follow_the_sealing_contact(teeth):
    # two-level field (no trapped overpressure): outlet pressure from the port edge on the tip
    # circle to the oldest contact K (the seal), so each gear carries the classical torque
    # T1 = -dP b (r_a1^2 - rho_1^2)/2, T2 = +dP b (r_a2^2 - rho_2^2)/2, rho_i = |K O_i| from the
    # path of contact: rho_1^2 = r_b1^2 + s^2, rho_2^2 = r_b2^2 + (a sin(alpha_wt) - s)^2
    from gearpump.loads.analytical import PressureZones, default_pressurizing_zone_angle, loads_at

    text = [f"gears.teeth=[{teeth[0]}, {teeth[1]}]"]
    if teeth[0] != teeth[1]:
        text.append("gears.profile_shift=[0.1, 0.0]")
    pump = load_pump_file("examples/ch2_table1.toml", text)
    pair = gear_pair_from_input(pump.gears)
    dp = 20e5
    zones = PressureZones(dp, default_pressurizing_zone_angle(pair), pump.casing.outlet_port_angle)
    (rb1, rb2), (ra1, ra2) = pair.base_radius, pair.tip_radius
    length = pair.center_distance * math.sin(pair.operating_pressure_angle)
    b = pair.facewidth
    for theta in np.linspace(0.0, pair.mesh_angular_pitch, 13, endpoint=False):
        s = pair.contact_distances(theta)[-1]
        t1, t2 = loads_at(pair, zones, theta)[[2, 5]]
        assert t1 == pytest.approx(-dp * b * (ra1 ** 2 - rb1 ** 2 - s ** 2) / 2, rel=1e-9)
        assert t2 == pytest.approx(dp * b * (ra2 ** 2 - rb2 ** 2 - (length - s) ** 2) / 2, rel=1e-9)
