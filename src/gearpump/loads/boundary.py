r"""Closed-form resultants of pressure acting on pieces of a rigid body's boundary.

For a boundary piece traversed counter-clockwise about the body (outward normal
:math:`\mathbf{n} = (\mathrm{d}y, -\mathrm{d}x)/\mathrm{d}s`) from :math:`X` to :math:`Y`
under a *uniform* pressure :math:`p`, per unit of facewidth :math:`b`:

.. math::
    \mathbf{F} = -p\,b\int_X^Y \mathbf{n}\,\mathrm{d}s = p\,b\,(-(Y_y - X_y),\; Y_x - X_x),
    \qquad
    T_z = p\,b\int_X^Y (x\,\mathrm{d}x + y\,\mathrm{d}y) = \tfrac12 p\,b\,(|Y|^2 - |X|^2)

(moments about the origin). Only the end points matter, whatever the shape of the piece:
the resultant of a uniform pressure on a tooth space is that on its chord (thesis Eqn 41),
and the pressure torque of the meshing zone depends only on the radii of the tip and of the
contact point (thesis Eqns 13-14).

For a pressure rising linearly with angle on a circular arc of radius :math:`r` (the
pressurizing zone of thesis §2.3, whose printed Eqn 9 is garbled), with
:math:`p(\varphi) = p_0 + k(\varphi - \varphi_0)`:

.. math::
    \mathbf{F} = -b\,r\int_{\varphi_0}^{\varphi_1} p(\varphi)\,(\cos\varphi, \sin\varphi)\,
    \mathrm{d}\varphi
    = -b\,r\,\Big[\big(p\sin\varphi + k\cos\varphi,\; -p\cos\varphi + k\sin\varphi\big)
    \Big]_{\varphi_0}^{\varphi_1}

and no torque (the pressure is radial). Forces [N], torques [N m], pressures [Pa].
"""

from __future__ import annotations

import numpy as np


def uniform_piece(pressure, facewidth, start, end):
    r"""Return the resultant of a uniform pressure on a boundary piece (thesis Eqns 13-14, 41).

    :math:`\mathbf{F} = p\,b\,(-(Y_y - X_y),\; Y_x - X_x)`,
    :math:`T_z = \tfrac12 p\,b\,(|Y|^2 - |X|^2)` (module docstring).

    Parameters
    ----------
    pressure : float or ndarray
        Uniform pressure [Pa].
    facewidth : float
        Facewidth [m].
    start : array_like
        Start point(s) [m], shape (..., 2); the piece runs counter-clockwise about the body.
    end : array_like
        End point(s) [m], shape (..., 2).

    Returns
    -------
    fx, fy : ndarray
        Force components [N].
    tz : ndarray
        Torque [N m] about the origin, counter-clockwise positive.
    """
    start = np.asarray(start, dtype=float)
    end = np.asarray(end, dtype=float)
    d = end - start
    p = np.asarray(pressure, dtype=float) * facewidth
    fx = -p * d[..., 1]
    fy = p * d[..., 0]
    tz = 0.5 * p * (np.sum(end * end, axis=-1) - np.sum(start * start, axis=-1))
    return fx, fy, tz


def linear_arc(p_start, p_end, radius, facewidth, angle_start, angle_end):
    """Return the force of a pressure varying linearly in angle on a circular arc (thesis §2.3).

    Replaces the garbled thesis Eqn 9 with the closed-form integral of the module docstring;
    the pressure is radial, so there is no torque about the centre.

    Parameters
    ----------
    p_start : float
        Pressure [Pa] at ``angle_start``.
    p_end : float
        Pressure [Pa] at ``angle_end``.
    radius : float
        Arc radius [m], centred at the origin.
    facewidth : float
        Facewidth [m].
    angle_start : float
        Start angle [rad].
    angle_end : float
        End angle [rad], counter-clockwise from ``angle_start`` (``angle_end > angle_start``).

    Returns
    -------
    fx, fy : float
        Force components [N].
    """
    span = angle_end - angle_start
    k = (p_end - p_start) / span

    def primitive(phi):
        p = p_start + k * (phi - angle_start)
        return np.array([p * np.sin(phi) + k * np.cos(phi), -p * np.cos(phi) + k * np.sin(phi)])

    fx, fy = -facewidth * radius * (primitive(angle_end) - primitive(angle_start))
    return float(fx), float(fy)
