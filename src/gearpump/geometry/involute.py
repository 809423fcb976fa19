"""The involute function, its inverse and the polar form of an involute flank.

Pure functions of SI floats and numpy arrays: angles [rad], lengths [m].

References: ISO 21771:2007 §4 (involute function, tooth thickness half-angle);
F. L. Litvin & A. Fuentes, *Gear Geometry and Applied Theory*, 2nd ed., ch. 10.
"""

from __future__ import annotations

import numpy as np


def involute(pressure_angle):
    r"""Involute function.

    .. math:: \operatorname{inv}\alpha = \tan\alpha - \alpha

    Parameters
    ----------
    pressure_angle : float or ndarray
        Pressure angle :math:`\alpha` [rad], in [0, pi/2).

    Returns
    -------
    float or ndarray
        :math:`\operatorname{inv}\alpha` [rad].
    """
    a = np.asarray(pressure_angle, dtype=float)
    out = np.tan(a) - a
    return float(out) if out.ndim == 0 else out


def inverse_involute(value, tolerance: float = 1e-15, max_iterations: int = 60):
    r"""Inverse of the involute function.

    Returns the angle :math:`\alpha` with :math:`\tan\alpha - \alpha = v` (ISO 21771:2007 §4).
    Newton iteration on :math:`f(\alpha) = \tan\alpha - \alpha - v`, with
    :math:`f'(\alpha) = \tan^2\alpha`, started from Cheng's approximation
    :math:`\alpha_0 = (3v)^{1/3}` which is accurate to about 1 % below 60 deg. The
    iteration converges quadratically to machine precision (tested against the forward
    function to 1e-14).

    Parameters
    ----------
    value : float or ndarray
        :math:`\operatorname{inv}\alpha` [rad], >= 0.
    tolerance : float
        Relative step size that ends the iteration [-].
    max_iterations : int
        Newton steps at most [-].

    Returns
    -------
    float or ndarray
        :math:`\alpha` [rad].
    """
    v = np.asarray(value, dtype=float)
    if np.any(v < 0):
        raise ValueError("the involute function is non-negative")
    alpha = np.cbrt(3.0 * v)
    # shrink the start where (3v)^(1/3) overshoots pi/2 for large v
    alpha = np.minimum(alpha, 1.5)
    for _ in range(max_iterations):
        t = np.tan(alpha)
        f = t - alpha - v
        fp = np.where(t * t > 1e-300, t * t, 1e-300)
        step = f / fp
        alpha = alpha - step
        alpha = np.clip(alpha, 0.0, 1.5707963)
        if np.all(np.abs(step) < tolerance * np.maximum(1.0, np.abs(alpha))):
            break
    return float(alpha) if alpha.ndim == 0 else alpha


def pressure_angle_at_radius(base_radius, radius):
    r"""Transverse pressure angle of an involute at a radius.

    .. math:: \cos\alpha_y = r_b / r_y

    Parameters
    ----------
    base_radius : float
        Base radius :math:`r_b` [m].
    radius : float or ndarray
        Radius :math:`r_y \geq r_b` [m].

    Returns
    -------
    float or ndarray
        :math:`\alpha_y` [rad].
    """
    ratio = np.clip(np.asarray(base_radius, dtype=float) / np.asarray(radius, dtype=float),
                    -1.0, 1.0)
    out = np.arccos(ratio)
    return float(out) if out.ndim == 0 else out


def half_thickness_angle(radius, base_radius, reference_radius, reference_thickness,
                         transverse_pressure_angle):
    r"""Polar half-angle subtended by the tooth at a radius (transverse section).

    .. math::
        \psi_y = \frac{s_t}{2 r} + \operatorname{inv}\alpha_t - \operatorname{inv}\alpha_y,
        \qquad \cos\alpha_y = r_b / r_y

    (ISO 21771 eq. for the transverse tooth thickness :math:`s_{yt} = 2 r_y \psi_y`.)

    Parameters
    ----------
    radius : float or ndarray
        Radius :math:`r_y \geq r_b` [m].
    base_radius : float
        :math:`r_b` [m].
    reference_radius : float
        Reference (pitch) radius :math:`r` [m].
    reference_thickness : float
        Transverse arc tooth thickness on the reference circle :math:`s_t` [m].
    transverse_pressure_angle : float
        :math:`\alpha_t` [rad].

    Returns
    -------
    float or ndarray
        :math:`\psi_y` [rad]; negative above the radius where the tooth is pointed.
    """
    alpha_y = pressure_angle_at_radius(base_radius, radius)
    return (reference_thickness / (2.0 * reference_radius)
            + involute(transverse_pressure_angle) - involute(alpha_y))


def radius_of_zero_thickness(base_radius, reference_radius, reference_thickness,
                             transverse_pressure_angle):
    r"""Radius at which the two involutes of a tooth meet (the tooth is pointed).

    Solves :math:`\psi_y = 0` of :func:`half_thickness_angle`, i.e.

    .. math:: \operatorname{inv}\alpha_y = \frac{s_t}{2r} + \operatorname{inv}\alpha_t,
              \qquad r_y = r_b / \cos\alpha_y

    (ISO 21771:2007 §4, the tooth thickness half-angle set to zero).

    Parameters
    ----------
    base_radius : float
        Base radius :math:`r_b` [m].
    reference_radius : float
        Reference (pitch) radius :math:`r` [m].
    reference_thickness : float
        Transverse arc tooth thickness on the reference circle :math:`s_t` [m].
    transverse_pressure_angle : float
        :math:`\alpha_t` [rad].

    Returns
    -------
    float
        Radius of the pointed tooth :math:`r_y` [m].
    """
    target = reference_thickness / (2.0 * reference_radius) + involute(transverse_pressure_angle)
    return base_radius / np.cos(inverse_involute(target))
