r"""Journal velocity under a given load: the film with its squeeze terms, inertia neglected.

A journal of negligible inertia moves so that its film force balances the applied load at
every instant, :math:`\mathbf F_{film}(\mathbf e, \dot{\mathbf e}) + \mathbf W = \mathbf 0`
(the mobility idea of Booker 1965, *J. Basic Eng.* 87, 537; Frêne et al., *Hydrodynamic
Lubrication*, 1997, ch. 8). With the fast corrected model and its squeeze terms
(:func:`gearpump.bearings.analytic.corrected_squeeze`), in the frame of the line of centres
(:math:`\hat{\mathbf e}` along the offset, :math:`\hat{\mathbf t}` turned +90 deg in the
sense of rotation) and :math:`S = \mu\omega R^3L/C^2`:

.. math::
    F_r/S = \bar F_r - 2\frac{\bar F_r}{\varepsilon}\frac{\dot e_t}{C\omega}
            + a_r\frac{\dot e_r}{C\omega},\qquad
    F_t/S = \bar F_t - 2\frac{\bar F_t}{\varepsilon}\frac{\dot e_t}{C\omega}
            + a_t\frac{\dot e_r}{C\omega}

(:math:`\dot e_r = C\dot\varepsilon`, :math:`\dot e_t = C\varepsilon\dot\varphi`). This is
linear in the velocity: a 2 x 2 solve per instant. :math:`\bar F/\varepsilon` stays finite as
:math:`\varepsilon\to 0`, where the matrix becomes the isotropic squeeze of a centred journal,
so the velocity is smooth through the centre. With the load held still the velocity vanishes
at the static equilibrium of :func:`gearpump.bearings.analytic.corrected_force`.
"""

from __future__ import annotations

import numpy as np

from gearpump.bearings.analytic import corrected_force, corrected_squeeze

#: eccentricity ratio below which the line-of-centres frame is taken along x
_CENTRED = 1e-9


def journal_velocity(position, load, speed, sense, diameter, length, clearance, viscosity):
    r"""Velocity of journals whose film force balances the applied load (inertia neglected).

    Solves the 2 x 2 linear system of the module docstring,
    :math:`\mathbf F_{film}(\mathbf e, \dot{\mathbf e}) + \mathbf W = \mathbf 0`, for
    :math:`\dot{\mathbf e}` (mobility, Booker 1965), one journal per row. A clockwise journal
    is mirrored (y to -y) onto a counter-clockwise one.

    Parameters
    ----------
    position : array_like, shape (m, 2)
        Journal centres relative to the bushing centres [m], pump frame.
    load : array_like, shape (m, 2)
        Load applied to each journal [N], pump frame.
    speed : array_like, shape (m,)
        Journal speeds [rad/s] (their magnitude is used).
    sense : array_like, shape (m,)
        Sense of rotation [-]: +1 counter-clockwise, -1 clockwise.
    diameter, length, clearance : float
        Bushing diameter, length and radial clearance [m].
    viscosity : float
        Dynamic viscosity of the oil [Pa s].

    Returns
    -------
    ndarray, shape (m, 2)
        Journal centre velocities [m/s], pump frame.
    """
    sense = np.asarray(sense, dtype=float)
    mirror = np.stack([np.ones_like(sense), sense], axis=-1)      # clockwise: y -> -y
    pos = np.asarray(position, dtype=float) * mirror
    w = np.asarray(load, dtype=float) * mirror
    omega = np.abs(np.asarray(speed, dtype=float))
    e = np.hypot(pos[:, 0], pos[:, 1])
    eps = e / clearance
    centred = eps < _CENTRED
    ex = np.where(centred, 1.0, pos[:, 0] / np.where(centred, 1.0, e))
    ey = np.where(centred, 0.0, pos[:, 1] / np.where(centred, 1.0, e))
    ld = length / diameter
    # past 0.99 (only in a trial orbit of a refused case) the film is evaluated at 0.99
    eps_safe = np.clip(eps, _CENTRED, 0.99)
    fr, ft = corrected_force(eps_safe, ld)
    ar, at = corrected_squeeze(np.minimum(eps, 0.99), ld)
    scale = viscosity * omega * (0.5 * diameter) ** 3 * length / clearance ** 2
    w_r = (w[:, 0] * ex + w[:, 1] * ey) / scale
    w_t = (-w[:, 0] * ey + w[:, 1] * ex) / scale
    # M q = -(W/S) - F0, q = (e_r dot, e_t dot) / (C omega)
    m11, m12 = ar, -2.0 * fr / eps_safe
    m21, m22 = at, -2.0 * ft / eps_safe
    b1, b2 = -w_r - fr, -w_t - ft
    det = m11 * m22 - m12 * m21
    q_r = (b1 * m22 - m12 * b2) / det
    q_t = (m11 * b2 - m21 * b1) / det
    v_r, v_t = q_r * clearance * omega, q_t * clearance * omega
    vel = np.stack([v_r * ex - v_t * ey, v_r * ey + v_t * ex], axis=-1)
    return vel * mirror
