"""Anderson acceleration (gearpump.numerics.anderson) on linear fixed-point problems whose
solution is known in closed form: x = A x + b has x* = (I - A)^-1 b."""

import numpy as np
import pytest

from gearpump.numerics.anderson import accelerate


def _problem(n=12, rho=0.9, seed=3):
    """A non-symmetric contraction A (spectral radius rho) and b, with x* by a direct solve."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    eig = rho * np.linspace(-1.0, 1.0, n)
    a = q @ np.diag(eig) @ q.T + 0.05 * np.triu(rng.normal(size=(n, n)), 1)
    a *= rho / max(abs(np.linalg.eigvals(a)))
    b = rng.normal(size=n)
    return a, b, np.linalg.solve(np.eye(n) - a, b)


def _iterate(step, a, b, x0, tol=1e-10, max_iter=2000):
    x, history = x0.copy(), []
    for k in range(1, max_iter + 1):
        gx = a @ x + b
        if np.linalg.norm(gx - x) < tol:
            return x, k
        x = step(x, gx, history)
    return x, max_iter


def test_first_step_is_plain_relaxation():
    x, gx = np.array([1.0, 2.0]), np.array([3.0, -2.0])
    np.testing.assert_allclose(accelerate(x, gx, [], mixing=0.3), x + 0.3 * (gx - x))


@pytest.mark.parametrize("shape", [(12,), (3, 2, 2)])
def test_converges_to_the_known_fixed_point(shape):
    a, b, exact = _problem()
    x0 = np.zeros(12)

    def step(x, gx, history):
        return accelerate(x.reshape(shape), gx.reshape(shape), history).ravel()

    x, _ = _iterate(step, a, b, x0)
    np.testing.assert_allclose(x, exact, atol=1e-8 * np.abs(exact).max())


def test_beats_plain_relaxation_by_far():
    a, b, exact = _problem()
    x0 = np.zeros(12)
    _, plain = _iterate(lambda x, gx, h: x + 0.3 * (gx - x), a, b, x0)
    _, anderson = _iterate(lambda x, gx, h: accelerate(x, gx, h, depth=8, mixing=0.3), a, b, x0)
    assert anderson < plain / 5
    # with the full depth on a linear map it is GMRES-like: at most n + 1 steps or so
    _, full = _iterate(lambda x, gx, h: accelerate(x, gx, h, depth=12, mixing=0.3), a, b, x0)
    assert full <= 12 + 4


def test_history_keeps_depth_plus_one_entries():
    history = []
    x = np.zeros(3)
    for k in range(20):
        x = accelerate(x, x + 1.0 / (k + 1), history, depth=4)
    assert len(history) == 5
