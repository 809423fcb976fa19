"""Bearing stiffness and damping checks aimed at bugs that once survived the suite (issue 9,
item 5): the finite-difference journal bearing's Lund coefficients against the short-bearing
closed forms, and the dynamic model's bearing matrices against thesis Eqns 20-24 rotated to
the static load direction."""

import math
from pathlib import Path

import numpy as np
import pytest

from gearpump.bearings.journal import JournalBearing, solve_bearing
from gearpump.config import load_pump_file
from gearpump.dynamics.model import DynamicModel, postprocess
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.inputs import dynamics_inputs, trapped_law

ROOT = Path(__file__).resolve().parents[2]
RPM = 2 * math.pi / 60


def short_bearing_coefficients(eps):
    """Dimensionless stiffness K C/W and damping C_b C omega/W of the short (Ocvirk, pi-film)
    plain journal bearing, closed forms of Friswell, Penny, Garvey & Lees, *Dynamics of
    Rotating Machines* (2010) §5.5.2 (also Childs 1993, ch. 3), in their frame: v along the
    load, u horizontal."""
    e2 = eps * eps
    s = 1.0 - e2
    pi2 = math.pi ** 2
    h0 = 1.0 / (pi2 * s + 16.0 * e2) ** 1.5
    root = math.sqrt(s)
    a_uu = h0 * 4.0 * (pi2 * (2.0 - e2) + 16.0 * e2)
    a_uv = h0 * math.pi * (pi2 * s * s - 16.0 * e2 * e2) / (eps * root)
    a_vu = -h0 * math.pi * (pi2 * s * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2)) / (eps * root)
    a_vv = h0 * 4.0 * (pi2 * (1.0 + 2.0 * e2) + 32.0 * e2 * (1.0 + e2) / s)
    b_uu = h0 * 2.0 * math.pi * root * (pi2 * (1.0 + 2.0 * e2) - 16.0 * e2) / eps
    b_uv = -h0 * 8.0 * (pi2 * (1.0 + 2.0 * e2) - 16.0 * e2)
    b_vv = h0 * 2.0 * math.pi * (pi2 * s * s + 48.0 * e2) / (eps * root)
    return np.array([[a_uu, a_uv], [a_vu, a_vv]]), np.array([[b_uu, b_uv], [b_uv, b_vv]])


def to_load_frame(coeff_uv):
    """(u, v) with v along the load -> the package frame: x along the load, y = -u (turned
    +90 deg from x in the sense of rotation)."""
    t = np.array([[0.0, 1.0], [-1.0, 0.0]])  # rows: x, y in (u, v) components
    return t @ coeff_uv @ t.T


@pytest.mark.parametrize("eps", [0.2, 0.5, 0.8])
def test_lund_coefficients_approach_the_short_bearing_closed_forms(eps):
    # L/D = 0.1 lies in the short bearing's range of validity; the load is chosen for the
    # short bearing's eccentricity, so the finite bearing sits within 1 % of it
    from gearpump.bearings.analytic import short_bearing_force

    diameter, ld, clearance, viscosity, speed = 0.02, 0.1, 20e-6, 0.018, 300.0
    bearing = JournalBearing(diameter, ld * diameter, clearance, viscosity)
    fr, ft = short_bearing_force(eps, ld)
    load = bearing.force_scale * speed * math.hypot(fr, ft)
    r = solve_bearing(bearing, speed, load)
    assert r.eccentricity_ratio == pytest.approx(eps, rel=0.01)
    a, b = short_bearing_coefficients(r.eccentricity_ratio)
    k_ref = to_load_frame(a) * load / clearance
    c_ref = to_load_frame(b) * load / (clearance * speed)
    np.testing.assert_allclose(r.stiffness, k_ref, rtol=0.025, atol=0.01 * np.abs(k_ref).max())
    np.testing.assert_allclose(r.damping, c_ref, rtol=0.025, atol=0.01 * np.abs(c_ref).max())


def test_short_bearing_damping_dissipates_and_direct_terms_dominate():
    # sanity of the reference itself: symmetric, positive definite damping (a passive film)
    for eps in (0.1, 0.4, 0.7, 0.9):
        _, b = short_bearing_coefficients(eps)
        assert b[0, 1] == b[1, 0]
        assert np.all(np.linalg.eigvalsh(b) > 0)


# --- the dynamic model's bearing matrices ---------------------------------------------------

#: thesis Eqns 20-21 (K / k_xx) and 23-24 (C omega / k_xx), load along x, gears 1 and 2
THESIS_K = (np.array([[1.0, 0.5], [0.1, 0.1]]), np.array([[1.0, -0.5], [-0.1, 0.1]]))
THESIS_C = (np.array([[1.0, 0.2], [0.2, 0.08]]), np.array([[1.0, -0.2], [-0.2, 0.08]]))


@pytest.fixture(scope="module")
def ch2():
    pump = load_pump_file(ROOT / "examples" / "ch2_table1.toml", [])
    return pump, DynamicModel(dynamics_inputs(pump), gear_pair_from_input(pump.gears), n_table=256)


@pytest.mark.parametrize("angles", [(0.0, 0.0), (-math.pi / 2, math.pi / 2), (0.4, 2.3)])
def test_bearing_matrices_are_thesis_eqns_20_to_24_turned_to_the_load(ch2, angles):
    # projected on the load direction e = (cos g, sin g) and its normal n (dynamic frame),
    # each gear's block must give back the thesis matrices: e.K.e = k_xx, n.K.e = 0.1 k_xx
    # (gear 1), e.C.e = k_xx / omega, n.C.n = 0.08 k_xx / omega, ...
    _, model = ch2
    p = model.params
    speed = 2500 * RPM
    k, c = p.bearing_matrices(speed, angles)
    omega = p.speeds(speed)
    for g, gamma in enumerate(angles):
        e = np.array([math.cos(gamma), math.sin(gamma)])
        n = np.array([-math.sin(gamma), math.cos(gamma)])
        basis = np.column_stack([e, n])
        sl = slice(3 * g, 3 * g + 2)
        np.testing.assert_allclose(basis.T @ k[sl, sl] @ basis, p.bearing_xx * THESIS_K[g],
                                   atol=1e-9 * p.bearing_xx)
        np.testing.assert_allclose(basis.T @ c[sl, sl] @ basis,
                                   p.bearing_xx / omega[g] * THESIS_C[g],
                                   atol=1e-9 * p.bearing_xx / omega[g])
        # the rotation DOF and the other gear are not touched by the bearing
        assert np.all(k[3 * g + 2] == 0) and np.all(c[3 * g + 2] == 0)
        other = slice(3 * (1 - g), 3 * (1 - g) + 3)
        assert np.all(k[sl, other] == 0) and np.all(c[sl, other] == 0)
    assert p.bearing_xx == pytest.approx(0.1 * p.mesh_stiffness)   # thesis §2.4.1


def test_bearing_damping_force_and_power_in_the_response(ch2):
    # a pure journal velocity v along the load gives the bearing force C v = k_xx/omega v on
    # the load line (thesis Eqn 23), and the bearing dissipates v.C.v > 0
    pump, model = ch2
    s = model.setup(2500 * RPM, 21.01325e5, trapped_law(pump))
    p = model.params
    omega = p.speeds(s.speed)
    v = np.zeros((1, 6))
    gamma = s.load_angles[1]
    v[0, 3:5] = 1e-3 * np.array([math.cos(gamma), math.sin(gamma)])
    r = postprocess(s, p, np.zeros((1, 6)), v, np.zeros(1), np.zeros(1))
    force = np.array([r["bearing_force"][1, 1, 0], r["bearing_force"][1, 0, 0]])  # (x, y)
    expected = p.bearing_xx / omega[1] * 1e-3
    assert force @ v[0, 3:5] / 1e-3 == pytest.approx(expected, rel=1e-9)
    assert v[0] @ s.c_bear @ v[0] > 0
