"""The network integrator against a closed-form solution, and the block-arrow algebra."""

import math

import numpy as np
import pytest

from gearpump.lp.integrator import Branches, Fluid, StepControl, density, integrate_cycle
from gearpump.numerics.hydraulic_network import (
    BlockLayout,
    _lu_solve_inplace,
    clear_blocks,
    solve_block_arrow,
)


def _one_volume(n_steps, bulk=1.6e9, conductance=1e-13, volume=1e-6, omega=100.0, cycles=1):
    """One node of constant volume, a laminar branch to a boundary at p_b (no shear).

    The Newton tolerance cannot go below the round-off floor of the mass residual,
    about 1e-16 x K = 2e-7 Pa; 1e-5 Pa is used.
    """
    p0, p_b = 1.0e5, 1.0e5 + 100.0   # small: the density ratio rho_b/rho stays 1 to 6e-8
    law = np.array([0.0, 860.0, p0, bulk, 0.0, 500.0, 500.0])
    vol = np.full((n_steps + 1, 1), volume)
    jump = np.zeros((n_steps, 1))
    empty_i = np.full((n_steps + 1, 1), -1, dtype=np.int64)
    empty_f = np.zeros((n_steps + 1, 1))
    la = np.zeros((n_steps + 1, 1), dtype=np.int64)          # node 0 -> boundary 1
    lb = np.ones((n_steps + 1, 1), dtype=np.int64)
    lg = np.full((n_steps + 1, 1), conductance)
    lq = np.zeros((n_steps + 1, 1))
    p = np.array([p0, p_b])
    rho0 = density(p0, law)[0]
    m1 = np.array([rho0 * volume])
    m2 = m1.copy()
    rec = np.zeros((n_steps, 1))
    flows = np.zeros((n_steps, 1))
    step = 1.0 / n_steps
    for c in range(cycles):
        integrate_cycle(p, m1, m2, c > 0, np.array([p_b]),
                        Branches(vol, jump, empty_i, empty_i, empty_f, empty_f, la, lb, lg, lq,
                                 empty_f),
                        BlockLayout(np.array([0]), np.array([0]), np.array([[0]]),
                                    np.array([1]), np.array([0]), np.zeros(0, dtype=np.int64)),
                        Fluid(law, 860.0, 0.0, p0), StepControl(step, omega, 1e-5, 50, 2, 1e5),
                        rec, flows)
    rate = bulk * conductance / (volume * omega)     # d(p)/d(theta) = rate (p_b - p)
    return p[0], p_b - (p_b - p0) * math.exp(-rate * cycles), p_b - p0


@pytest.mark.parametrize("n_steps", [200, 400])
def test_relaxation_matches_the_exponential(n_steps):
    p, exact, span = _one_volume(n_steps)
    assert abs(p - exact) / span < 5e-3


def test_second_order_convergence():
    e1 = abs(_one_volume(200)[0] - _one_volume(200)[1])
    e2 = abs(_one_volume(400)[0] - _one_volume(400)[1])
    assert 3.0 < e1 / e2 < 5.0           # BDF2 (its one BE start step fades)


def test_density_laws_and_floor():
    const = np.array([0.0, 860.0, 1e5, 1.6e9, 0.0, 2000.0, 2000.0])
    rho, drho = density(1e5 + 1.6e7, const)
    assert rho == pytest.approx(860.0 * math.exp(0.01), rel=1e-14)
    assert drho == pytest.approx(rho / 1.6e9, rel=1e-14)
    # below the floor the mixture density falls linearly to zero at p = 0
    rho_f = density(2000.0, const)[0]
    assert density(1000.0, const)[0] == pytest.approx(0.5 * rho_f, rel=1e-12)
    assert density(0.0, const)[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("band", [1, 3, 11])
def test_banded_elimination_matches_a_dense_solver(band):
    """The band-limited Gaussian elimination (partial pivoting) against LAPACK, on a banded
    matrix whose pivots must be swapped (weak diagonal)."""
    rng = np.random.default_rng(band)
    m = 40
    a = rng.normal(size=(m, m))
    i, j = np.indices((m, m))
    a[np.abs(i - j) > band] = 0.0
    a[i == j] *= 1e-3
    rhs = rng.normal(size=(m, 3))
    exact = np.linalg.solve(a, rhs)
    work, x = a.copy(), rhs.copy()
    _lu_solve_inplace(work, x, band, band)
    assert np.max(np.abs(x - exact)) < 1e-9 * np.max(np.abs(exact))


def test_a_block_factorised_in_place_is_cleared_whole_for_the_next_iteration():
    """The block is factorised where it is assembled; pivoting spreads U to twice the band,
    and the next assembly must start from zeros there (stale fill would give Newton a wrong
    Jacobian: it still converges, slowly, so only this check sees it)."""
    rng = np.random.default_rng(7)
    m, band = 30, 3
    a = rng.normal(size=(m, m))
    i, j = np.indices((m, m))
    a[np.abs(i - j) > band] = 0.0
    a[i == j] *= 1e-3
    jb = a[None, :, :].copy()
    r = rng.normal(size=m)
    dx = np.zeros(m)
    solve_block_arrow(jb, np.zeros((1, m, 0)), np.zeros((1, 0, m)), np.zeros((0, 0)), r,
                       np.arange(m)[None, :], np.array([m]), np.array([band]),
                       np.zeros(0, dtype=np.int64), dx)
    assert np.allclose(dx, np.linalg.solve(a, r), rtol=1e-9, atol=1e-12)
    assert np.any(jb[0][(j - i > band)] != 0.0)      # the fill is really there
    clear_blocks(jb, np.array([m]), np.array([band]))
    assert not np.any(jb)
