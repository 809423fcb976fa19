"""Journal bearings: the finite-difference Reynolds solver against Raimondi & Boyd, the short-
and long-bearing limits, closed forms against quadrature, the fast corrected model against the
solver, and the stiffness against the equilibrium locus."""

import math

import numpy as np
import pytest
from scipy.integrate import quad

from gearpump.bearings.analytic import corrected_force, long_bearing_force, short_bearing_force
from gearpump.bearings.journal import JournalBearing, film_force_xy, solve_bearing
from gearpump.bearings.reynolds import film_force

# Raimondi & Boyd (1958), full journal bearing, L/D = 1, as tabulated in Shigley's Mechanical
# Engineering Design (table 12-? "chart data"): eccentricity ratio, Sommerfeld number, attitude.
RAIMONDI_BOYD_LD1 = [(0.1, 1.33, 79.5), (0.2, 0.631, 74.02), (0.4, 0.264, 63.10),
                     (0.6, 0.121, 50.58), (0.8, 0.0446, 36.24), (0.9, 0.0188, 26.45)]


@pytest.mark.parametrize(("eps", "sommerfeld", "attitude"), RAIMONDI_BOYD_LD1)
def test_reynolds_solver_reproduces_raimondi_boyd(eps, sommerfeld, attitude):
    fr, ft = film_force(eps, 1.0, n_theta=192, n_axial=49, supply_at_max_film=True)
    assert 1.0 / (math.pi * math.hypot(fr, ft)) == pytest.approx(sommerfeld, rel=0.015)
    assert math.degrees(math.atan2(ft, -fr)) == pytest.approx(attitude, abs=0.6)


@pytest.mark.parametrize("eps", [0.3, 0.6])
def test_short_bearing_limit(eps):
    fr, ft = film_force(eps, 0.05, n_theta=144, n_axial=25)
    sr, st = short_bearing_force(eps, 0.05)
    assert fr == pytest.approx(sr, rel=0.03) and ft == pytest.approx(st, rel=0.03)


@pytest.mark.parametrize("eps", [0.2, 0.5, 0.8])
def test_closed_forms_equal_quadrature_of_their_pressure(eps):
    # long bearing: Sommerfeld pressure, positive half (0, pi)
    def p_long(t):
        return 6 * eps * math.sin(t) * (2 + eps * math.cos(t)) / (
            (2 + eps ** 2) * (1 + eps * math.cos(t)) ** 2)

    lr, lt = long_bearing_force(eps)
    assert quad(lambda t: p_long(t) * math.cos(t), 0, math.pi)[0] == pytest.approx(lr, rel=1e-9)
    assert quad(lambda t: p_long(t) * math.sin(t), 0, math.pi)[0] == pytest.approx(lt, rel=1e-9)
    # short bearing: p = 3 (L/D)^2 eps sin(t) (1 - zeta^2) / h^3, F = 1/2 int int p (.) dt dzeta
    ld = 0.4

    def f_short(t, trig):
        return 0.5 * (4.0 / 3.0) * 3 * ld ** 2 * eps * math.sin(t) * trig(t) / (
            1 + eps * math.cos(t)) ** 3

    sr, st = short_bearing_force(eps, ld)
    assert quad(f_short, 0, math.pi, args=(math.cos,))[0] == pytest.approx(sr, rel=1e-9)
    assert quad(f_short, 0, math.pi, args=(math.sin,))[0] == pytest.approx(st, rel=1e-9)


def test_corrected_model_matches_the_solver():
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(12):
        eps = rng.uniform(0.08, 0.92)
        ld = math.exp(rng.uniform(math.log(0.22), math.log(1.9)))
        fr, ft = film_force(eps, ld, n_theta=144, n_axial=37)
        cr, ct = corrected_force(eps, ld)
        worst = max(worst, abs(cr / fr - 1), abs(ct / ft - 1))
    assert worst < 0.03          # the fit's largest error over its range is 2 %


BEARING = JournalBearing(0.02, 0.02, 20e-6, 0.018)
SPEED = 3020 * math.pi / 30


def test_equilibrium_balances_the_load():
    r = solve_bearing(BEARING, SPEED, 2000.0)
    e = r.eccentricity_ratio * BEARING.radial_clearance
    pos = e * np.array([math.cos(r.attitude_angle), math.sin(r.attitude_angle)])
    force = film_force_xy(BEARING, SPEED, pos)
    np.testing.assert_allclose(force, [-2000.0, 0.0], atol=2000.0 * 1e-6)
    assert r.min_film_thickness == pytest.approx(BEARING.radial_clearance * (1 - r.eccentricity_ratio))
    # Sommerfeld number from its definition (R/C)^2 mu N / P
    s = (0.01 / 20e-6) ** 2 * 0.018 * (SPEED / (2 * math.pi)) / (2000.0 / (0.02 * 0.02))
    assert r.sommerfeld_number == pytest.approx(s, rel=1e-8)


def test_stiffness_predicts_the_equilibrium_locus():
    w, dw = 2000.0, 20.0
    r0 = solve_bearing(BEARING, SPEED, w)
    r1 = solve_bearing(BEARING, SPEED, w + dw)
    c = BEARING.radial_clearance

    def position(r):
        return r.eccentricity_ratio * c * np.array([math.cos(r.attitude_angle),
                                                    math.sin(r.attitude_angle)])

    moved = position(r1) - position(r0)
    predicted = np.linalg.solve(r0.stiffness, [dw, 0.0])
    np.testing.assert_allclose(moved, predicted, rtol=0.03, atol=1e-3 * np.abs(predicted).max())


def test_damping_is_symmetric():
    r = solve_bearing(BEARING, SPEED, 2000.0)
    assert r.damping[0, 1] == pytest.approx(r.damping[1, 0], rel=0.02)
    assert r.damping[0, 0] > 0 and r.damping[1, 1] > 0
