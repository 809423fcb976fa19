r"""Periodic steady state of a linear MDOF system with one clearance (dead-zone) element.

The system is driven by a periodic force table; the element is a spring-damper with a gap.

.. math::
    \ddot q = M^{-1}\left[f(t) - C\dot q - K q - F(\delta, \dot\delta)\,w\right],\quad
    \delta = w^T q

.. math::
    F = \begin{cases} k(\delta - g) + c\dot\delta & \delta > g \\ 0 & |\delta| \le g \\
        k(\delta + g) + c\dot\delta & \delta < -g \end{cases}

Classical fixed-step fourth-order Runge-Kutta, compiled with numba; the force table is
periodic (``period`` [s]) and linearly interpolated. The integration runs period by period
until the element force over a period repeats itself to ``tol`` (relative to its range) on two
consecutive periods, or ``max_periods`` is reached. Knows nothing about gears or pumps.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange


@njit(cache=True, fastmath=True)
def _force(t, table_m, period, out_f):
    """Linear interpolation of the periodic table at time t (into out_f)."""
    n_tab = table_m.shape[0]
    x = t / period
    x = (x - math.floor(x)) * n_tab
    i0 = int(x)
    if i0 >= n_tab:
        i0 = n_tab - 1
    fr = x - i0
    i1 = i0 + 1
    if i1 == n_tab:
        i1 = 0
    for j in range(out_f.shape[0]):
        out_f[j] = table_m[i0, j] + fr * (table_m[i1, j] - table_m[i0, j])


@njit(cache=True, fastmath=True)
def _element(delta, ddelta, k_el, c_el, gap):
    if delta > gap:
        return k_el * (delta - gap) + c_el * ddelta
    if delta < -gap:
        return k_el * (delta + gap) + c_el * ddelta
    return 0.0


@njit(cache=True, fastmath=True)
def _accel6(q, v, f, ab, mw, w, k_el, c_el, gap, out_a):
    """Six degrees of freedom, written out (2.7x faster than the loops); ab = [M^-1 K | M^-1 C]."""
    q0, q1, q2, q3, q4, q5 = q[0], q[1], q[2], q[3], q[4], q[5]
    v0, v1, v2, v3, v4, v5 = v[0], v[1], v[2], v[3], v[4], v[5]
    delta = w[0] * q0 + w[1] * q1 + w[2] * q2 + w[3] * q3 + w[4] * q4 + w[5] * q5
    ddelta = w[0] * v0 + w[1] * v1 + w[2] * v2 + w[3] * v3 + w[4] * v4 + w[5] * v5
    fel = _element(delta, ddelta, k_el, c_el, gap)
    for j in range(6):
        out_a[j] = (f[j] - fel * mw[j]
                    - ab[j, 0] * q0 - ab[j, 1] * q1 - ab[j, 2] * q2
                    - ab[j, 3] * q3 - ab[j, 4] * q4 - ab[j, 5] * q5
                    - ab[j, 6] * v0 - ab[j, 7] * v1 - ab[j, 8] * v2
                    - ab[j, 9] * v3 - ab[j, 10] * v4 - ab[j, 11] * v5)
    return fel, delta


@njit(cache=True, fastmath=True)
def _accel(q, v, f, ab, mw, w, k_el, c_el, gap, out_a):
    """out_a = f - [M^-1 K | M^-1 C] [q; v] - F M^-1 w, with f = M^-1 f(t) interpolated."""
    n = q.shape[0]
    delta = 0.0
    ddelta = 0.0
    for j in range(n):
        delta += w[j] * q[j]
        ddelta += w[j] * v[j]
    fel = _element(delta, ddelta, k_el, c_el, gap)
    for j in range(n):
        s = f[j] - fel * mw[j]
        for m in range(n):
            s -= ab[j, m] * q[m] + ab[j, n + m] * v[m]
        out_a[j] = s
    return fel, delta


@njit(cache=True)
def simulate_to_periodic(minv, c, k, w, k_el, c_el, gap, table, period, steps_per_period,
                         samples_per_period, q0, v0, max_periods, tol, t0):
    r"""Integrate to the periodic steady state (module docstring: RK4, fixed step).

    Parameters
    ----------
    minv : ndarray, shape (n, n)
        Inverse mass matrix :math:`M^{-1}` [1/kg, or 1/(kg m^2) on rotations].
    c, k : ndarray, shape (n, n)
        Damping [N s/m] and stiffness [N/m] matrices (SI of the coordinates).
    w : ndarray, shape (n,)
        Element vector of :math:`\delta = w^T q` [-, or m on rotations].
    k_el, c_el : float
        Element stiffness [N/m] and damping [N s/m].
    gap : float
        Half clearance :math:`g` of the element [m].
    table : ndarray, shape (n_tab, n)
        Force over one period [N, N m], sampled uniformly, linearly interpolated.
    period : float
        Period of the force table [s].
    steps_per_period : int
        RK4 steps per period [-] (a multiple of ``samples_per_period``).
    samples_per_period : int
        Output samples per period [-].
    q0, v0 : ndarray, shape (n,)
        Initial displacements [m, rad] and velocities [m/s, rad/s].
    max_periods : int
        Periods at most [-].
    tol : float
        Largest change of the element force between two periods, relative to its range, on
        two consecutive periods, that counts as periodic [-].
    t0 : float
        Start time [s].

    Returns
    -------
    q_out, v_out : ndarray, shape (samples, n)
        State over the last period [m, rad; m/s, rad/s].
    f_out, d_out : ndarray, shape (samples,)
        Element force [N] and deformation :math:`\delta` [m] over the last period.
    periods : int
        Periods simulated [-].
    converged : bool
        Whether the force repeated itself to ``tol``.
    """
    ab = np.hstack((minv @ k, minv @ c))
    mw = minv @ w
    table_m = table @ minv.T
    if q0.shape[0] == 6:
        return _run6(ab, mw, w, k_el, c_el, gap, table_m, period, steps_per_period,
                     samples_per_period, q0, v0, max_periods, tol, t0)
    return _run_any(ab, mw, w, k_el, c_el, gap, table_m, period, steps_per_period,
                    samples_per_period, q0, v0, max_periods, tol, t0)


def _make_runner(accel):
    """Compile the RK4 period loop around one acceleration kernel.

    A closure, so that each kernel gets its own optimised and cacheable loop.
    """

    @njit(cache=True, fastmath=True)
    def run(ab, mw, w, k_el, c_el, gap, table_m, period, steps_per_period,
            samples_per_period, q0, v0, max_periods, tol, t0):
        n = q0.shape[0]
        h = period / steps_per_period
        stride = steps_per_period // samples_per_period
        q = q0.copy()
        v = v0.copy()
        a1 = np.empty(n)
        a2 = np.empty(n)
        a3 = np.empty(n)
        a4 = np.empty(n)
        qt = np.empty(n)
        v2 = np.empty(n)
        v3 = np.empty(n)
        v4 = np.empty(n)
        f0 = np.empty(n)
        fh = np.empty(n)
        f1 = np.empty(n)
        q_out = np.empty((samples_per_period, n))
        v_out = np.empty((samples_per_period, n))
        f_out = np.empty(samples_per_period)
        d_out = np.empty(samples_per_period)
        f_prev = np.zeros(samples_per_period)
        calm = 0
        converged = False
        periods = 0
        t = t0
        _force(t, table_m, period, f0)
        for p in range(max_periods):
            next_sample = 0
            i = 0
            for s in range(steps_per_period):
                fel, delta = accel(q, v, f0, ab, mw, w, k_el, c_el, gap, a1)
                if s == next_sample:
                    for j in range(n):
                        q_out[i, j] = q[j]
                        v_out[i, j] = v[j]
                    f_out[i] = fel
                    d_out[i] = delta
                    i += 1
                    next_sample += stride
                for j in range(n):
                    qt[j] = q[j] + 0.5 * h * v[j]
                    v2[j] = v[j] + 0.5 * h * a1[j]
                _force(t + 0.5 * h, table_m, period, fh)
                accel(qt, v2, fh, ab, mw, w, k_el, c_el, gap, a2)
                for j in range(n):
                    qt[j] = q[j] + 0.5 * h * v2[j]
                    v3[j] = v[j] + 0.5 * h * a2[j]
                accel(qt, v3, fh, ab, mw, w, k_el, c_el, gap, a3)
                for j in range(n):
                    qt[j] = q[j] + h * v3[j]
                    v4[j] = v[j] + h * a3[j]
                _force(t + h, table_m, period, f1)
                accel(qt, v4, f1, ab, mw, w, k_el, c_el, gap, a4)
                for j in range(n):
                    q[j] += h / 6.0 * (v[j] + 2.0 * v2[j] + 2.0 * v3[j] + v4[j])
                    v[j] += h / 6.0 * (a1[j] + 2.0 * a2[j] + 2.0 * a3[j] + a4[j])
                    f0[j] = f1[j]  # the force at the end of this step starts the next one
                t += h
            periods = p + 1
            fmax = f_out.max()
            fmin = f_out.min()
            scale = max(fmax - fmin, 1e-3 * max(abs(fmax), abs(fmin)), 1e-300)
            change = 0.0
            for i in range(samples_per_period):
                dlt = abs(f_out[i] - f_prev[i])
                if dlt > change:
                    change = dlt
            f_prev[:] = f_out
            if p > 0 and change <= tol * scale:
                calm += 1
                if calm >= 2:
                    converged = True
                    break
            else:
                calm = 0
        return q_out, v_out, f_out, d_out, periods, converged

    return run


_run6 = _make_runner(_accel6)
_run_any = _make_runner(_accel)


@njit(cache=True, parallel=True)
def simulate_many(minv, c, k, w, k_el, c_el, gap, table, period, steps_per_period,
                  samples_per_period, q0, v0, max_periods, tol):
    r"""Run :func:`simulate_to_periodic` over a batch of independent systems in parallel threads.

    Parameters
    ----------
    minv, c, k : ndarray, shape (P, n, n)
        Per system, as in :func:`simulate_to_periodic` [SI].
    w : ndarray, shape (n,)
        Element vector, shared [-, or m on rotations].
    k_el, c_el, gap : float
        Element stiffness [N/m], damping [N s/m] and half clearance [m], shared.
    table : ndarray, shape (P, n_tab, n)
        Force tables [N, N m].
    period : ndarray, shape (P,)
        Periods [s].
    steps_per_period : ndarray, shape (P,)
        RK4 steps per period [-].
    samples_per_period : int
        Output samples per period [-], shared.
    q0, v0 : ndarray, shape (P, n)
        Initial states [m, rad; m/s, rad/s].
    max_periods : int
        Periods at most [-].
    tol : float
        Periodicity tolerance [-] (see :func:`simulate_to_periodic`).

    Returns
    -------
    tuple
        The outputs of :func:`simulate_to_periodic` stacked along a leading axis of length P.
    """
    n_pts = minv.shape[0]
    n = q0.shape[1]
    q_out = np.empty((n_pts, samples_per_period, n))
    v_out = np.empty((n_pts, samples_per_period, n))
    f_out = np.empty((n_pts, samples_per_period))
    d_out = np.empty((n_pts, samples_per_period))
    periods = np.zeros(n_pts, dtype=np.int64)
    conv = np.zeros(n_pts, dtype=np.bool_)
    for p in prange(n_pts):
        qo, vo, fo, do, per, cv = simulate_to_periodic(
            minv[p], c[p], k[p], w, k_el, c_el, gap, table[p], period[p], steps_per_period[p],
            samples_per_period, q0[p], v0[p], max_periods, tol, 0.0)
        q_out[p] = qo
        v_out[p] = vo
        f_out[p] = fo
        d_out[p] = do
        periods[p] = per
        conv[p] = cv
    return q_out, v_out, f_out, d_out, periods, conv
