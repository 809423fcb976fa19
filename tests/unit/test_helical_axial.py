"""Axial forces and tilting torques of a helical pair (issue 9, item 6): the mesh thrust, the
net thrust against the shaft-torque identity, and the moments of the axial-force density
against an independent polygon computation."""

import json
import math

import numpy as np
import pytest

from gearpump.cli.main import main
from gearpump.config import load_pump_file
from gearpump.kinematics.analysis import with_minimum_backlash
from gearpump.kinematics.mesh_frame import build_templates
from gearpump.loads.inputs import _space_moment
from gearpump.loads.pressure_methods import gear_loads
from gearpump.lp.mesh_cells import torque_moments
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import solve_lp

EXAMPLE = "examples/ch3_table6.toml"
HELICAL = ['kinematics.angular_step="1 deg"', 'gears.helix_angle="15 deg"', "lp.axial_slices=4"]


@pytest.fixture(scope="module")
def helical(cache):
    pump = load_pump_file(EXAMPLE, HELICAL)
    return solve_lp(pump), gear_pair_from_input(pump.gears)


def _shaft_torque(torque, pair, eta):
    """Power balance (thesis Eqn 38): eta T_shaft omega_1 = -(T_p1 omega_1 + T_p2 omega_2)."""
    z1, z2 = pair.teeth
    return -(torque[:, 0] - torque[:, 1] * z1 / z2) / eta


def test_mesh_thrust_is_the_base_helix_share_and_opposite_on_the_gears(helical):
    sol, pair = helical
    loads = gear_loads(sol, pair, "CM")
    f_m = np.hypot(loads["mesh_force"][..., 0], loads["mesh_force"][..., 1])
    thrust = loads["mesh_axial_force"]
    # the normal mesh force leans by the base helix angle out of the transverse plane
    np.testing.assert_allclose(np.abs(thrust), f_m * math.tan(pair.base_helix_angle), rtol=1e-9)
    np.testing.assert_allclose(thrust[:, 0], -thrust[:, 1], rtol=1e-9)   # action, reaction
    assert np.all(f_m > 0)
    # the thrust acts at the pitch point, on the line of centres at r_w from each centre:
    # its moment is r x F with r = (P - O, 0), F = (0, 0, F_a)
    for g, centre in ((0, 0.0), (1, pair.center_distance)):
        arm = np.array([pair.operating_pitch_radius[0] - centre, 0.0, 0.0])
        assert abs(arm[0]) == pytest.approx(pair.operating_pitch_radius[g], rel=1e-9)
        expected = np.cross(arm, np.stack([0 * thrust[:, g], 0 * thrust[:, g], thrust[:, g]], -1))
        np.testing.assert_allclose(loads["mesh_tilting_torque"][:, g], expected[:, :2],
                                   atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("eta", [1.0, 0.9])
def test_net_thrust_is_the_shaft_torque_identity(helical, eta):
    """Pressure + mesh on the helicoids: gear 1 carries T_shaft tan(beta)/r, gear 2 only
    its share of the drag, -T_d2 tan(beta)/r (zero without friction)."""
    sol, pair = helical
    loads = gear_loads(sol, pair, "CM", hydromechanical_efficiency=eta)
    t_shaft = _shaft_torque(loads["torque"], pair, eta)
    tb = math.tan(pair.helix_angle)
    z1, z2 = pair.teeth
    drag1 = 0.5 * (1 - eta) * t_shaft                # each gear's share of the drag power
    drag2 = drag1 * z2 / z1
    net = loads["net_axial_force"]
    np.testing.assert_allclose(net[:, 0], (t_shaft - drag1) * tb / pair.pitch_radius[0],
                               rtol=1e-9)
    np.testing.assert_allclose(net[:, 1], -drag2 * tb / pair.pitch_radius[1],
                               atol=1e-9 * np.abs(net[:, 0]).max())
    # the thrusts are a few per cent of the radial loads: realistic for 15 deg
    radial = np.hypot(loads["force"][..., 0], loads["force"][..., 1]).mean()
    assert 0.005 < np.abs(net[:, 0]).mean() / radial < 0.2


def test_torque_moments_agree_with_polygon_first_moments():
    """Green: round a closed polygon, int x d(r^2/2) = A y_c and int y d(r^2/2) = -A x_c
    (signed), here by the shoelace centroid formulas."""
    rng = np.random.default_rng(3)
    ang = np.sort(rng.uniform(0, 2 * math.pi, 9))
    pts = np.column_stack([(1 + 0.5 * rng.uniform(size=9)) * np.cos(ang),
                           (1 + 0.5 * rng.uniform(size=9)) * np.sin(ang)]) + [0.3, -0.2]
    closed = np.vstack([pts, pts[:1]])
    x, y = closed[:, 0], closed[:, 1]
    cross = x[:-1] * y[1:] - x[1:] * y[:-1]
    a_x = np.sum(cross * (x[:-1] + x[1:])) / 6                  # signed int x dA
    a_y = np.sum(cross * (y[:-1] + y[1:])) / 6                  # signed int y dA
    np.testing.assert_allclose(torque_moments(closed), [a_y, -a_x], rtol=1e-12)


def test_space_moment_is_the_flank_couple(helical):
    """The moment of a space's outline (tip to tip) closed by the tip chord equals the signed
    first moments of the space region between them, and the flank couple points along the
    space's bisector, perpendicular to the lever arm between the two flanks."""
    _, pair = helical
    tpl = build_templates(with_minimum_backlash(pair), flank_points=20)
    for g in (0, 1):
        m = _space_moment(tpl, g)
        tooth = tpl.tooth[g]
        polar = np.arctan2(tooth[:, 1], tooth[:, 0])
        pitch = 2 * math.pi / pair.teeth[g]
        lower = tooth[polar <= 0.0]
        c, s = math.cos(pitch), math.sin(pitch)
        path = np.vstack([tooth[polar >= 0.0], lower @ np.array([[c, s], [-s, c]])])
        closed = np.vstack([path, path[:1]])
        x, y = closed[:, 0], closed[:, 1]
        cross = x[:-1] * y[1:] - x[1:] * y[:-1]
        a_x = np.sum(cross * (x[:-1] + x[1:])) / 6
        a_y = np.sum(cross * (y[:-1] + y[1:])) / 6
        chord = torque_moments(np.vstack([path[-1], path[0]]))
        np.testing.assert_allclose(m + chord, [a_y, -a_x], rtol=1e-9, atol=1e-15)
        # the space is its own mirror image about its bisector (angle pitch/2), traversed the
        # other way: the moment has no component along the bisector (a pure flank couple)
        bis = np.array([math.cos(pitch / 2), math.sin(pitch / 2)])
        assert abs(m @ bis) < 1e-6 * np.hypot(*m)


def test_uniform_pressure_gives_no_axial_moments(helical):
    import dataclasses

    sol, pair = helical
    uniform = dataclasses.replace(sol, pressures=np.full_like(sol.pressures, 30e5))
    u = gear_loads(uniform, pair, "CM")
    scale = 30e5 * pair.facewidth * pair.tip_radius[0] ** 2
    for key in ("net_axial_force", "mesh_axial_force"):
        assert np.abs(u[key]).max() < 2e-3 * scale / pair.tip_radius[0]
    assert np.abs(u["net_tilting_torque"]).max() < 2e-3 * scale


def test_loads_json_reports_the_net_thrust(cache, capsys):
    code = main(["loads", EXAMPLE, "--json"] + [a for s in HELICAL for a in ("--set", s)])
    out, err = capsys.readouterr()
    assert code == 0, err
    d = json.loads(out)
    for key in ("mean_net_axial_force_n", "mean_mesh_axial_force_n", "mean_axial_force_n"):
        assert len(d[key]) == 2 and all(math.isfinite(v) for v in d[key])
    # net = pressure + mesh, per gear; the driven gear is free of thrust without friction
    np.testing.assert_allclose(d["mean_net_axial_force_n"],
                               np.add(d["mean_axial_force_n"], d["mean_mesh_axial_force_n"]),
                               atol=1e-9 * abs(d["mean_net_axial_force_n"][0]))
    assert abs(d["mean_net_axial_force_n"][1]) < 1e-9 * abs(d["mean_net_axial_force_n"][0])
    assert len(d["mean_net_tilting_torque_nm"]) == 2


def _turn(points, angle):
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]])


def _helicoid_loads(path, twist, facewidth, nz):
    """Force and moment [per unit pressure] of a pressure on the helicoid swept by the
    transverse ``path`` (counter-clockwise round the gear, gear on its left) turned by
    ``twist`` z [rad] at height z, by direct 3D quadrature of -p n dA and r x (-p n dA)."""
    z = (np.arange(nz) + 0.5) / nz * facewidth - 0.5 * facewidth
    mid = 0.5 * (path[:-1] + path[1:])
    t = np.diff(path, axis=0)
    force = np.zeros(3)
    moment = np.zeros(3)
    for zk in z:
        m, tu = _turn(mid, twist * zk), _turn(t, twist * zk)
        t_u = np.column_stack([tu, np.zeros(len(tu))])
        t_z = np.column_stack([-twist * m[:, 1], twist * m[:, 0], np.ones(len(m))])
        d_f = -np.cross(t_u, t_z) * facewidth / nz          # -p n_out dA, p = 1
        force += d_f.sum(axis=0)
        moment += np.cross(np.column_stack([m, np.full(len(m), zk)]), d_f).sum(axis=0)
    return force, moment


@pytest.mark.parametrize("gear", [0, 1])
@pytest.mark.parametrize("piece", ["space", "flank"])
def test_axial_force_and_tilting_match_a_3d_quadrature_of_the_helicoid(helical, gear, piece):
    """A unit pressure on one space (tip to tip) or on one flank (root to tip), on the
    helicoid of each gear's own hand (the LP slices' stagger: +zeta tan(beta)/r on gear 1,
    the opposite on gear 2): the slice model of helical_loads (slice forces, screw identity,
    moments of the axial-force density) against a direct 3D surface quadrature."""
    from gearpump.loads.helical import helical_loads

    _, pair = helical
    tpl = build_templates(with_minimum_backlash(pair), flank_points=20)
    tooth = tpl.tooth[gear]
    polar = np.arctan2(tooth[:, 1], tooth[:, 0])
    pitch = 2 * math.pi / pair.teeth[gear]
    upper = tooth[polar >= 0.0]
    path = upper if piece == "flank" else np.vstack([upper, _turn(tooth[polar <= 0.0], pitch)])
    hand = 1.0 if gear == 0 else -1.0
    twist = hand * math.tan(pair.helix_angle) / pair.pitch_radius[gear]
    b, ns = pair.facewidth, 200
    force_3d, moment_3d = _helicoid_loads(path, twist, b, ns)
    # the same load in the slice model
    zeta = (np.arange(ns) + 0.5) / ns * b - 0.5 * b
    force_sl = np.zeros((1, ns, 2, 2))
    moment = np.zeros((1, 2, 2))
    for l, zk in enumerate(zeta):
        p = _turn(path, twist * zk)
        d = p[-1] - p[0]
        force_sl[0, l, gear] = (b / ns) * np.array([-d[1], d[0]])
        moment[0, gear] += (b / ns) * torque_moments(p)
    torque = np.zeros((1, 2))
    torque[0, gear] = b * 0.5 * (path[-1] @ path[-1] - path[0] @ path[0])
    out = helical_loads(pair, force_sl, torque, moment, np.zeros((1, 2, 2)))
    scale = np.abs(force_3d[:2]).max()
    np.testing.assert_allclose(force_sl[0, :, gear].sum(axis=0), force_3d[:2], atol=1e-6 * scale)
    np.testing.assert_allclose(out["axial_force"][0, gear], force_3d[2], atol=1e-4 * scale)
    np.testing.assert_allclose(out["tilting_torque"][0, gear], moment_3d[:2],
                               atol=1e-3 * np.abs(moment_3d[:2]).max())
    if piece == "flank":
        assert abs(force_3d[2]) > 1e-3 * scale               # a real thrust, not 0 = 0
