r"""Drag (friction) torque of thesis Eqns 15-18 and its regression from performance tests.

.. math:: T_d^{(i)} = c\, r_i^2\, \omega_i, \qquad c(\omega) = a_1 \omega^{-a_2} + a_3

(:math:`r_i` base radii, :math:`\omega` in rad/s, :math:`c` in N s/m). From a performance
test (thesis Eqn 17, written for either tooth numbers) the power balance

.. math:: T_e \omega_1 = \Delta P\, Q_{th} + T_d^{(1)}\omega_1 + T_d^{(2)}\omega_2,
          \qquad Q_{th} = Q_{out} / \eta_v

gives :math:`c = (T_e\omega_1 - \Delta P\,Q_{th}) / (r_1^2\omega_1^2 + r_2^2\omega_2^2)`;
for equal gears this is Eqn 17 exactly. Without a measured :math:`\eta_v`, :math:`Q_{th}` is
the displacement times the speed. The three coefficients are fitted by bounded least squares
(:math:`a_i \ge 0`) with standard errors from the covariance of the fit.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import curve_fit


def drag_law(speed, a1, a2, a3):
    r"""Return the drag coefficient :math:`c(\omega) = a_1 \omega^{-a_2} + a_3` (thesis Eqn 18).

    Parameters
    ----------
    speed : float or ndarray
        Driving-gear speed :math:`\omega` [rad/s].
    a1 : float
        Coefficient :math:`a_1` [N s/m (rad/s)^a2].
    a2 : float
        Exponent :math:`a_2` [-].
    a3 : float
        Constant :math:`a_3` [N s/m].

    Returns
    -------
    float or ndarray
        :math:`c` [N s/m].
    """
    return a1 * np.power(speed, -a2) + a3


def drag_coefficient_from_tests(torque, speed, delta_p, theoretical_flow, base_radii, teeth):
    r"""Return thesis Eqn 17 solved for the drag coefficient at each test point.

    :math:`c = (T_e\omega_1 - \Delta P\,Q_{th}) / (r_1^2\omega_1^2 + r_2^2\omega_2^2)`, with
    :math:`\omega_2 = \omega_1 z_1/z_2`.

    Parameters
    ----------
    torque : array_like
        Measured input torque :math:`T_e` [N m].
    speed : array_like
        Driving-gear speed :math:`\omega_1` [rad/s].
    delta_p : array_like
        Pressure rise :math:`\Delta P` [Pa].
    theoretical_flow : array_like
        Theoretical flow :math:`Q_{th}` [m^3/s].
    base_radii : tuple of float
        Base radii :math:`r_1, r_2` [m].
    teeth : tuple of int
        Tooth numbers :math:`z_1, z_2`.

    Returns
    -------
    ndarray
        :math:`c` [N s/m] per test point.
    """
    w1 = np.asarray(speed, dtype=float)
    w2 = w1 * teeth[0] / teeth[1]
    r1, r2 = base_radii
    return (np.asarray(torque) * w1 - np.asarray(delta_p) * np.asarray(theoretical_flow)) / (
        r1 * r1 * w1 * w1 + r2 * r2 * w2 * w2)


@dataclass(frozen=True)
class DragFit:
    r"""Fitted drag law :math:`c(\omega) = a_1 \omega^{-a_2} + a_3` (thesis Eqn 18).

    Attributes
    ----------
    a1 : float
        Coefficient :math:`a_1` [N s/m (rad/s)^a2].
    a2 : float
        Exponent :math:`a_2` [-].
    a3 : float
        Constant :math:`a_3` [N s/m].
    stderr : tuple of float
        Standard errors of ``a1`` [N s/m (rad/s)^a2], ``a2`` [-] and ``a3`` [N s/m].
    residual_rms : float
        Root-mean-square residual of the fit [N s/m].
    r_squared : float
        Coefficient of determination [-].
    n_points : int
        Number of test points fitted.
    """

    a1: float
    a2: float
    a3: float
    stderr: tuple[float, float, float]
    residual_rms: float       # [N s/m]
    r_squared: float
    n_points: int

    def coefficient(self, speed):
        """Return the fitted drag coefficient (thesis Eqn 18).

        Parameters
        ----------
        speed : float or array_like
            Driving-gear speed [rad/s].

        Returns
        -------
        float or ndarray
            :math:`c` [N s/m].
        """
        return drag_law(np.asarray(speed, dtype=float), self.a1, self.a2, self.a3)


def fit_drag_law(speed, c_values) -> DragFit:
    r"""Fit :math:`c = a_1\omega^{-a_2} + a_3` with :math:`a_i \ge 0` by least squares (thesis Eqn 18).

    Parameters
    ----------
    speed : array_like
        Driving-gear speeds [rad/s] of the test points.
    c_values : array_like
        Drag coefficients [N s/m] of the test points (thesis Eqn 17).

    Returns
    -------
    DragFit
        The coefficients with their standard errors and the quality of the fit.

    Raises
    ------
    ValueError
        With fewer than 4 points or fewer than 3 different speeds.
    """
    w = np.asarray(speed, dtype=float)
    c = np.asarray(c_values, dtype=float)
    if len(w) < 4 or len(np.unique(w)) < 3:
        raise ValueError("the drag fit needs at least 4 points at 3 different speeds")
    pos = c > 0
    slope, icpt = np.polyfit(np.log(w[pos]), np.log(c[pos]), 1) if pos.sum() >= 2 else (-1.0, 0.0)
    p0 = [max(np.exp(icpt), 1e-12), max(-slope, 0.0), max(c.min() * 0.1, 0.0)]
    scale = np.array([max(p0[0], 1e-12), 1.0, max(abs(c).mean(), 1e-12)])

    def model(x, b1, b2, b3):
        return drag_law(x, b1 * scale[0], b2, b3 * scale[2])

    popt, pcov = curve_fit(model, w, c, p0=np.array(p0) / scale, bounds=([0, 0, 0], [np.inf, 10, np.inf]),
                           maxfev=20000)
    popt = popt * scale
    err = np.sqrt(np.clip(np.diag(pcov), 0, None)) * scale
    pred = drag_law(w, *popt)
    ss_res = float(np.sum((c - pred) ** 2))
    ss_tot = float(np.sum((c - c.mean()) ** 2))
    return DragFit(a1=float(popt[0]), a2=float(popt[1]), a3=float(popt[2]),
                   stderr=tuple(float(e) for e in err), residual_rms=float(np.sqrt(ss_res / len(c))),
                   r_squared=1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0, n_points=len(c))
