r"""Periodic solution of many small independent first-order systems driven over one period.

Each of the ``m`` systems :math:`\dot x_i = f_i(s, x_i)`, :math:`x_i \in \mathbb R^d`, is
integrated over a period of ``n`` frames (the time ``s`` counted in frames) by the classical
fixed-step fourth-order Runge-Kutta scheme, one step per frame. The periodic start is found
by Newton shooting on :math:`x(n) - x(0) = 0`; the monodromy Jacobian of every system comes
from ``d`` perturbed copies integrated in the same batch, so one Newton step is one batched
integration. Knows nothing about bearings or pumps.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class PeriodicOrbit:
    """Periodic orbit of a batch of systems found by Newton shooting.

    Attributes
    ----------
    states : ndarray, shape (n, m, d)
        States at the frames 0 .. n-1 (units of x).
    iterations : int
        Newton steps taken [-].
    residual : float
        Largest return error abs(x(n) - x(0)) of the last integration (units of x).
    converged : bool
        Whether the residual fell below the tolerance.
    """

    states: np.ndarray       # (n, m, d) at the frames 0 .. n-1
    iterations: int          # Newton steps
    residual: float          # largest |x(n) - x(0)| of the last integration
    converged: bool


def integrate_period(rhs, x0, n_frames: int) -> np.ndarray:
    r"""Integrate over one period by classical RK4, one step per frame.

    Parameters
    ----------
    rhs : callable
        ``rhs(s, x)`` gives :math:`dx/ds` [units of x per frame] for the frame position ``s``
        (a float) and states of the shape of ``x0``.
    x0 : ndarray, shape (..., m, d)
        Initial states (units of x).
    n_frames : int
        Frames per period :math:`n` [-].

    Returns
    -------
    ndarray, shape (n + 1, ..., m, d)
        States at the frames 0 .. n (units of x); NaN from the first non-finite state on.
    """
    out = np.empty((n_frames + 1,) + np.shape(x0))
    x = np.asarray(x0, dtype=float)
    out[0] = x
    for k in range(n_frames):
        k1 = rhs(k, x)
        k2 = rhs(k + 0.5, x + 0.5 * k1)
        k3 = rhs(k + 0.5, x + 0.5 * k2)
        k4 = rhs(k + 1.0, x + k3)
        x = x + (k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0
        if not np.all(np.isfinite(x)):
            out[k + 1:] = np.nan
            return out
        out[k + 1] = x
    return out


def periodic_orbit(rhs, x0, n_frames: int, perturbation: float, tol: float,
                   max_iterations: int = 12) -> PeriodicOrbit:
    r"""Find the periodic orbit of each system by Newton shooting.

    Newton on :math:`r(x_0) = x(n) - x_0 = 0`, :math:`(\Phi - I)\,\Delta x_0 = -r` with the
    monodromy :math:`\Phi = \partial x(n)/\partial x_0` by forward differences (steps of
    ``perturbation``), all systems and perturbed copies in one batch.

    Parameters
    ----------
    rhs : callable
        ``rhs(s, x)``, as in :func:`integrate_period`.
    x0 : ndarray, shape (m, d)
        Initial guess (units of x).
    n_frames : int
        Frames per period [-].
    perturbation : float
        Finite-difference step of the monodromy (units of x).
    tol : float
        Largest return error abs(x(n) - x(0)) accepted (units of x).
    max_iterations : int
        Newton steps at most [-].

    Returns
    -------
    PeriodicOrbit
        The states over the period, the Newton steps, the residual and the convergence flag.
    """
    x0 = np.array(x0, dtype=float)
    m, d = x0.shape
    eye = np.eye(d)
    residual = np.inf
    for it in range(1, max_iterations + 1):
        batch = np.concatenate([x0[None], x0[None] + perturbation * eye[:, None, :]], axis=0)
        traj = integrate_period(rhs, batch, n_frames)           # (n + 1, d + 1, m, d)
        end = traj[-1]
        if not np.all(np.isfinite(end)):
            return PeriodicOrbit(traj[:-1, 0], it, np.inf, False)
        r = end[0] - x0                                          # (m, d)
        residual = float(np.max(np.abs(r)))
        if residual < tol:
            return PeriodicOrbit(traj[:-1, 0], it, residual, True)
        jac = np.moveaxis((end[1:] - end[0]) / perturbation, 0, -1)   # (m, d, d): d x_end / d x0
        x0 = x0 + np.linalg.solve(jac - eye, -r[..., None])[..., 0]
    return PeriodicOrbit(traj[:-1, 0], max_iterations, residual, False)
