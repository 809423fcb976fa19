"""The branch laws of gearpump.fluid.flow_laws (the functions the solver calls) against
independent computations: closed forms written out here, quadrature of velocity profiles and
film shapes, the implicit form of the series law, finite differences."""

import math

import numpy as np
import pytest
from scipy.integrate import dblquad, quad

from gearpump.fluid.flow_laws import (
    cylinder_gap_resistance,
    disk_shear_flow,
    gap_flow,
    gap_flows,
    gap_orifice_flow,
    opening_flow,
    opening_flows,
    orifice_coefficient,
    orifice_coefficient_for_flow,
    orifice_flow,
    shear_flow,
    slit_resistance,
    slot_conductance,
    transition_pressure,
)

RHO, MU = 860.0, 0.018


def _fd(fun, pa, pb, h):
    """Central differences of fun(pa, pb)[0] in pa and pb."""
    return ((fun(pa + h, pb)[0] - fun(pa - h, pb)[0]) / (2 * h),
            (fun(pa, pb + h)[0] - fun(pa, pb - h)[0]) / (2 * h))


# --- orifice (thesis Eqn 31, regularised) --------------------------------------------------------

def test_orifice_coefficient_gives_eqn31():
    area, cd, dp = 2e-6, 0.7, 5e5
    k = orifice_coefficient(cd, area, RHO)
    assert k * math.sqrt(dp) == pytest.approx(cd * area * math.sqrt(2 * dp / RHO), rel=1e-15)


def test_regularised_orifice_tends_to_eqn31_and_is_laminar_near_zero():
    area, cd = 2e-6, 0.7
    k = orifice_coefficient(cd, area, RHO)
    pt = float(transition_pressure(700.0, MU / RHO, cd, math.sqrt(4 * area / math.pi), RHO))
    for dp in (30 * pt, 300 * pt, 3e6):
        q31 = cd * area * math.sqrt(2 * dp / RHO)
        q = orifice_flow(1e5 + dp, 1e5, k, pt)[0]
        assert q == pytest.approx(q31, rel=0.26 * (pt / dp) ** 2 + 1e-15)
        assert orifice_flow(1e5, 1e5 + dp, k, pt)[0] == -q          # odd
    assert orifice_flow(2e5, 2e5, k, pt)[1] == pytest.approx(k / math.sqrt(pt), rel=1e-12)


@pytest.mark.parametrize("dp", [-2e5, -2.5e3, 0.0, 750.0, 4e4])
def test_orifice_derivatives_against_finite_differences(dp):
    k, pt = 3e-7, 2.5e3
    h = 1e-4 * max(abs(dp), pt)
    fa, fb = _fd(lambda a, b: orifice_flow(a, b, k, pt), 1e6 + dp, 1e6, h)
    _, da, db = orifice_flow(1e6 + dp, 1e6, k, pt)
    assert da == pytest.approx(fa, rel=1e-7) and db == pytest.approx(fb, rel=1e-7)


def test_transition_pressure_meets_the_transition_reynolds_number():
    area, cd, nu = 3e-6, 0.7, 20e-6
    d_h = math.sqrt(4 * area / math.pi)
    pt = transition_pressure(10.0, nu, cd, d_h, 850.0)
    v = cd * math.sqrt(2 * pt / 850.0)  # turbulent-law mean velocity at the transition
    assert v * d_h / nu == pytest.approx(10.0, rel=1e-12)


def test_load_sizing_inverts_the_orifice():
    k, pt, dp = 4e-7, 900.0, 2.7e6
    q = orifice_flow(1e5 + dp, 1e5, k, pt)[0]
    assert orifice_coefficient_for_flow(q, dp, pt) == pytest.approx(k, rel=1e-14)


# --- the gap-orifice series law -----------------------------------------------------------------

@pytest.mark.parametrize("dp", [-3e6, -40.0, 0.0, 1e-3, 55.0, 8e4, 2.5e7])
def test_gap_orifice_solves_its_implicit_law(dp):
    """Delta P = R Q + Q|Q| / k^2 (Idelchik: friction and local loss in series)."""
    k, r = 2e-7, 3e9
    q, da, db = gap_orifice_flow(2e6 + dp, 2e6, k, r)
    assert r * q + q * abs(q) / k ** 2 == pytest.approx(dp, rel=1e-12, abs=1e-9)
    assert math.copysign(1.0, q) == math.copysign(1.0, dp) or dp == 0.0
    # the slope of the implicit law: dQ/dDp = 1 / (R + 2|Q|/k^2)
    assert da == pytest.approx(1.0 / (r + 2 * abs(q) / k ** 2), rel=1e-12)
    assert db == -da
    h = 1e-4 * max(abs(dp), 1.0)
    fa, fb = _fd(lambda a, b: gap_orifice_flow(a, b, k, r), 2e6 + dp, 2e6, h)
    assert da == pytest.approx(fa, rel=1e-6) and db == pytest.approx(fb, rel=1e-6)


def test_gap_orifice_limits_are_the_laminar_gap_and_the_orifice():
    k, r = 2e-7, 3e9
    # laminar: 4|dp|/k^2 << R^2, i.e. dp << R^2 k^2 / 4 = 9e4 Pa
    dp = 1e-1
    assert gap_orifice_flow(1e5 + dp, 1e5, k, r)[0] == pytest.approx(dp / r, rel=1e-5)
    # orifice: dp >> 9e4 Pa; the relative gap to it is R k / (2 sqrt(dp)) to first order
    dp = 9e11
    assert gap_orifice_flow(1e5 + dp, 1e5, k, r)[0] == pytest.approx(k * math.sqrt(dp), rel=5e-4)
    for d in (9e7, 9e9):
        err = 1 - gap_orifice_flow(1e5 + d, 1e5, k, r)[0] / (k * math.sqrt(d))
        assert err == pytest.approx(r * k / (2 * math.sqrt(d)), rel=0.05)


def test_opening_flow_picks_the_law_by_the_resistance():
    k, pt, r = 2e-7, 500.0, 3e9
    assert opening_flow(3e5, 1e5, k, pt, 0.0) == orifice_flow(3e5, 1e5, k, pt)
    assert opening_flow(3e5, 1e5, k, pt, r) == gap_orifice_flow(3e5, 1e5, k, r)


# --- laminar resistances from the film shape ----------------------------------------------------

@pytest.mark.parametrize("h0,r_e", [(5e-6, 2e-3), (20e-6, 4.5e-3), (200e-6, 1e-3)])
def test_cylinder_gap_resistance_against_quadrature(h0, r_e):
    """R = 12 mu / b * int dx / h^3, h = h0 + x^2/(2 R_e), by numerical quadrature."""
    b = 7.5e-3
    integral = quad(lambda x: (h0 + x * x / (2 * r_e)) ** -3, -np.inf, np.inf,
                    epsabs=0.0, epsrel=1e-12)[0]
    assert cylinder_gap_resistance(h0, r_e, b, MU) == pytest.approx(12 * MU / b * integral,
                                                                     rel=1e-9)


def test_cylinder_gap_resistance_matches_two_real_circles():
    """The parabolic film against the exact gap between two circles of radii R1, R2 (the
    lubrication integral over the overlap of the two circles) for h0 << R."""
    r1, r2, h0, b = 6e-3, 9e-3, 10e-6, 5e-3
    r_e = r1 * r2 / (r1 + r2)
    x_max = 0.999 * r1

    def gap(x):
        return h0 + (r1 - math.sqrt(r1 * r1 - x * x)) + (r2 - math.sqrt(r2 * r2 - x * x))

    exact = 12 * MU / b * quad(lambda x: gap(x) ** -3, -x_max, x_max, points=[0.0],
                               limit=200)[0]
    assert cylinder_gap_resistance(h0, r_e, b, MU) == pytest.approx(exact, rel=5e-3)


def test_slit_resistance_is_hasimoto():
    """Stokes flow through a slit of half-width a in a thin wall: Q/l = pi a^2 dP / (8 mu)
    (Hasimoto 1958)."""
    a, length, dp = 15e-6, 2e-3, 1e4
    q = dp / slit_resistance(2 * a, length, MU)
    assert q / length == pytest.approx(math.pi * a * a * dp / (8 * MU), rel=1e-14)


def test_slot_conductance_and_shear_flow_against_the_velocity_profile():
    """Q = w int_0^h u(y) dy, u = G y (h - y) / (2 mu) + U (1 - y/h) (Couette-Poiseuille)."""
    w, h, length, dp, u_wall = 0.02, 20e-6, 3e-3, 5e5, 10.0
    grad = dp / length
    pois = w * quad(lambda y: grad * y * (h - y) / (2 * MU), 0, h)[0]
    drag = w * quad(lambda y: u_wall * (1 - y / h), 0, h)[0]
    assert slot_conductance(w, h, length, MU) * dp == pytest.approx(pois, rel=1e-12)
    assert shear_flow(w, h, u_wall) == pytest.approx(drag, rel=1e-12)
    assert shear_flow(w, h, -u_wall) == -shear_flow(w, h, u_wall)


def test_disk_shear_flow_against_the_face_profile():
    """Across a radial line of a face gap whose wall turns at omega: int int omega r (1 - y/h)."""
    h, omega, r_o, r_i = 10e-6, 316.0, 9.3e-3, 7.05e-3
    q = dblquad(lambda y, r: omega * r * (1 - y / h), r_i, r_o, 0.0, h)[0]
    assert disk_shear_flow(h, omega, r_o, r_i) == pytest.approx(q, rel=1e-10)


# --- laminar gap with the Barus viscosity -------------------------------------------------------

def test_gap_flow_is_the_slot_law_at_the_barus_viscosity_of_the_mean_pressure():
    w, h, length, alpha, p_ref = 0.01, 15e-6, 2e-3, 2.2e-8, 1e5
    g = slot_conductance(w, h, length, MU)
    pa, pb, q0 = 250e5, 30e5, 3e-7
    mu_mean = MU * math.exp(alpha * (0.5 * (pa + pb) - p_ref))   # Barus
    expected = w * h ** 3 * (pa - pb) / (12 * mu_mean * length) + q0
    assert gap_flow(pa, pb, g, q0, alpha, p_ref)[0] == pytest.approx(expected, rel=1e-13)
    # the viscosity rises with pressure: the same drop leaks less at a higher mean pressure
    assert gap_flow(pa + 1e7, pb + 1e7, g, 0.0, alpha, p_ref)[0] < gap_flow(pa, pb, g, 0.0,
                                                                             alpha, p_ref)[0]
    # without pressure drop only the shear flow is left
    assert gap_flow(pa, pa, g, q0, alpha, p_ref)[0] == q0


@pytest.mark.parametrize("alpha", [0.0, 2.2e-8])
def test_gap_flow_derivatives_against_finite_differences(alpha):
    g, q0 = 1e-13, 2e-7
    fa, fb = _fd(lambda a, b: gap_flow(a, b, g, q0, alpha, 1e5), 2e7, 3e6, 10.0)
    _, da, db = gap_flow(2e7, 3e6, g, q0, alpha, 1e5)
    assert da == pytest.approx(fa, rel=1e-6) and db == pytest.approx(fb, rel=1e-6)


def test_array_wrappers_call_the_scalar_kernels():
    rng = np.random.default_rng(3)
    pa, pb = 1e5 + 3e6 * rng.random(20), 1e5 + 3e6 * rng.random(20)
    k, dpt = 1e-7 * rng.random(20), 1e3 * rng.random(20)
    r = np.where(rng.random(20) > 0.5, 1e10 * rng.random(20), 0.0)
    valid = rng.random(20) > 0.2
    q = opening_flows(pa, pb, k, dpt, r, valid)
    for i in range(20):
        expect = opening_flow(pa[i], pb[i], k[i], dpt[i], r[i])[0] if valid[i] else 0.0
        assert q[i] == expect
    g, q0 = 1e-13 * rng.random(20), 1e-7 * rng.random(20)
    ql = gap_flows(pa, pb, g, q0, 2e-8, 1e5, valid)
    for i in range(20):
        expect = gap_flow(pa[i], pb[i], g[i], q0[i], 2e-8, 1e5)[0] if valid[i] else 0.0
        assert ql[i] == expect
