"""Straightforward reference implementation of the 6-DOF equations with ``solve_ivp``.

``scipy.integrate.solve_ivp`` (RK45, Python right-hand side): the code a user would write by
hand. Used by the benchmark and by the cross-method test; not used for production runs.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from gearpump.dynamics.model import SAMPLES_PER_PERIOD, OperatingSetup
from gearpump.dynamics.parameters import DynamicParameters


def reference_response(setup: OperatingSetup, params: DynamicParameters, n_periods: int,
                       rtol: float = 1e-6, atol: float | None = None):
    r"""Integrate the 6-DOF model over mesh periods and return the last one.

    :math:`M\ddot q + C\dot q + K q + F_m(\delta, \dot\delta)\,\mathbf w = f(t)` (thesis Eqns
    1-4 with the backlash mesh force of Eqn 2 and its damper), RK45, the force table
    interpolated linearly.

    Parameters
    ----------
    setup : OperatingSetup
        The operating point (:mod:`gearpump.dynamics.model`): force table, bearing matrices,
        initial state.
    params : DynamicParameters
        SI parameters of the 6-DOF model.
    n_periods : int
        Mesh periods to integrate [-].
    rtol : float
        Relative tolerance of RK45 [-].
    atol : float or ndarray, optional
        Absolute tolerance [m, rad; m/s, rad/s]; 1e-9 on positions and 1e-6 on velocities
        by default.

    Returns
    -------
    q : ndarray, shape (n, 6)
        Displacements over the last period, sampled like the package [m, rad].
    v : ndarray, shape (n, 6)
        Velocities [m/s, rad/s].
    mesh_force : ndarray, shape (n,)
        :math:`F_m` [N].
    delta : ndarray, shape (n,)
        Relative mesh displacement :math:`\delta` [m].
    calls : int
        Right-hand-side evaluations [-].
    """
    m_inv, c, k = setup.minv, setup.c_bear, setup.k_bear
    w = params.mesh_vector
    km, cm, b = params.mesh_stiffness, params.mesh_damping, params.half_backlash
    table, period = setup.table, setup.period
    n_tab = table.shape[0]
    calls = [0]

    def mesh_force(q, v):
        d = w @ q
        dd = w @ v
        if d > b:
            return km * (d - b) + cm * dd, d
        if d < -b:
            return km * (d + b) + cm * dd, d
        return 0.0, d

    def rhs(t, z):
        calls[0] += 1
        q, v = z[:6], z[6:]
        x = (t / period) % 1.0 * n_tab
        i0 = int(x) % n_tab
        fr = x - int(x)
        f = table[i0] * (1 - fr) + table[(i0 + 1) % n_tab] * fr
        fm, _ = mesh_force(q, v)
        a = m_inv @ (f - c @ v - k @ q - fm * w)
        return np.concatenate([v, a])

    if atol is None:
        scale = np.concatenate([np.full(6, 1e-9), np.full(6, 1e-6)])
        atol = scale
    z0 = np.concatenate([setup.q0, setup.v0])
    t_end = n_periods * period
    t_eval = (n_periods - 1) * period + np.arange(SAMPLES_PER_PERIOD) * period / SAMPLES_PER_PERIOD
    sol = solve_ivp(rhs, (0.0, t_end), z0, method="RK45", rtol=rtol, atol=atol, t_eval=t_eval)
    q = sol.y[:6].T
    v = sol.y[6:].T
    fm = np.empty(len(t_eval))
    delta = np.empty(len(t_eval))
    for i in range(len(t_eval)):
        fm[i], delta[i] = mesh_force(q[i], v[i])
    return q, v, fm, delta, calls[0]
