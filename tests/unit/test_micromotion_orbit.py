"""Journal motion over the mesh cycle with squeeze-film damping (issue 9, item 6): the
mobility of the fast model against the finite-difference Reynolds solver, and the periodic
orbit under a rippling load against Lund's linearised stiffness and damping."""

import math

import numpy as np
import pytest

from gearpump.bearings.analytic import corrected_squeeze
from gearpump.bearings.bushing import bushing_positions, journal_orbits
from gearpump.bearings.journal import JournalBearing, film_force_xy, solve_bearing
from gearpump.bearings.mobility import journal_velocity
from gearpump.bearings.reynolds import film_force
from gearpump.config.lp_schema import BearingsInput
from gearpump.numerics.periodic_orbit import periodic_orbit

D, L, C, MU, OMEGA = 0.012, 0.010, 12e-6, 0.018, 316.0


def _velocity(pos, load, sense=1.0):
    return journal_velocity(np.atleast_2d(pos), np.atleast_2d(load), np.array([OMEGA]),
                            np.array([sense]), D, L, C, MU)[0]


@pytest.mark.parametrize("sense", [1.0, -1.0])
def test_journal_rests_at_the_static_equilibrium(sense):
    load = np.array([[150.0, -60.0], [-20.0, 35.0], [0.0, 400.0]])
    pos, _ = bushing_positions(load, OMEGA, sense, D, L, C, MU)
    for k in range(len(load)):
        v = _velocity(pos[k], load[k], sense)
        assert np.hypot(*v) < 1e-7 * C * OMEGA


def test_centred_journal_moves_along_the_load():
    """At the centre the squeeze of a rotating journal is isotropic: it starts along W."""
    v = _velocity([0.0, 0.0], [30.0, 40.0])
    assert math.atan2(v[1], v[0]) == pytest.approx(math.atan2(40.0, 30.0), abs=0.02)


@pytest.mark.parametrize("eps", [0.15, 0.45, 0.7])
@pytest.mark.parametrize("direction", ["radial", "tangential"])
def test_mobility_matches_the_reynolds_solver(eps, direction):
    """Loads that the FD Reynolds film balances with the small velocities +-v give the
    velocity difference 2v back through the fast model (static model errors cancel in the
    difference; the central difference cancels the film's curvature in v)."""
    brg = JournalBearing(D, L, C, MU)
    pos = np.array([eps * C, 0.0])                 # frame: x along e, y = e turned +90 deg
    v = 0.01 * C * OMEGA * (np.array([1.0, 0.0]) if direction == "radial"
                            else np.array([0.0, 1.0]))
    f_plus = film_force_xy(brg, OMEGA, pos, v)
    f_minus = film_force_xy(brg, OMEGA, pos, -v)
    dv = _velocity(pos, -f_plus) - _velocity(pos, -f_minus)
    np.testing.assert_allclose(dv, 2 * v, atol=0.03 * np.hypot(*(2 * v)))


@pytest.mark.parametrize("ld", [0.3, 0.83, 1.5])
def test_squeeze_coefficients_match_the_reynolds_solver(ld):
    for eps in (0.12, 0.43, 0.77):
        rate = 1e-3
        fp = np.array(film_force(eps, ld, rate, 0.0))
        fm = np.array(film_force(eps, ld, -rate, 0.0))
        reference = (fp - fm) / (2 * rate)
        np.testing.assert_allclose(np.ravel(corrected_squeeze(eps, ld)), reference, rtol=0.04)


def test_periodic_orbit_of_a_linear_system():
    """x' = -a x + cos(2 pi s / n): the periodic solution is known in closed form."""
    n, a = 40, 0.3
    w = 2 * math.pi / n
    orbit = periodic_orbit(lambda s, x: -a * x + math.cos(w * s), np.zeros((1, 1)), n,
                           perturbation=1e-3, tol=1e-12)
    s = np.arange(n)
    exact = (a * np.cos(w * s) + w * np.sin(w * s)) / (a * a + w * w)
    assert orbit.converged
    np.testing.assert_allclose(orbit.states[:, 0, 0], exact, atol=1e-4 * np.abs(exact).max())


@pytest.mark.parametrize("gear", [0, 1])
def test_orbit_under_a_rippling_load_follows_lunds_coefficients(gear):
    """Load W0 + dW cos(Omega t) at the mesh frequency (17 omega): the first harmonic of the
    orbit is (K + i Omega C)^-1 dW with K, C from the FD Reynolds solver (Lund)."""
    w0, ripple, n = 120.0, 6.0, 64
    omega_mesh = 17 * OMEGA
    t = np.arange(n) * (2 * math.pi / omega_mesh) / n
    sense = 1.0 if gear == 0 else -1.0
    applied = np.zeros((n, 2, 2))
    applied[:, :, 0] = w0                                    # along +x on both gears
    applied[:, :, 1] = sense * ripple * np.cos(omega_mesh * t)[:, None]
    bearings = BearingsInput(diameter=D, length=L, radial_clearance=C)
    states, ratio = journal_orbits(applied, t[1], (OMEGA, -OMEGA), bearings, MU)
    xy = states[:, gear] * np.array([1.0, sense])            # load frame of the rotation
    first = 2 * np.fft.fft(xy, axis=0)[1] / n                # complex amplitude of cos
    ref = solve_bearing(JournalBearing(D, L, C, MU), OMEGA, w0)
    expected = np.linalg.solve(ref.stiffness + 1j * omega_mesh * ref.damping,
                               np.array([0.0, ripple]))
    np.testing.assert_allclose(first, expected, atol=0.05 * np.abs(expected).max())
    # the mean position is the static equilibrium, and the film damps the ripple
    static = ref.eccentricity_ratio
    assert ratio[:, gear].mean() == pytest.approx(static, rel=0.02)
    quasi_static = np.abs(np.linalg.solve(ref.stiffness, np.array([0.0, ripple]))).max()
    assert np.abs(first).max() < 0.2 * quasi_static
