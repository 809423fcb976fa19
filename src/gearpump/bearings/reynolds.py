r"""Finite-difference Reynolds solver for a finite plain journal bearing (the reference).

Isoviscous, incompressible film, journal rotating at :math:`\omega`, bearing at rest. In the
frame of the line of centres (:math:`\theta = 0` at the largest film, measured in the sense
of rotation), :math:`h = C(1+\varepsilon\cos\theta)` and with
:math:`\bar p = pC^2/(\mu\omega R^2)`, :math:`\zeta = 2z/L \in [-1, 1]`:

.. math::
    \frac{\partial}{\partial\theta}\Big(\bar h^3\frac{\partial\bar p}{\partial\theta}\Big)
    + \Big(\frac{D}{L}\Big)^2\frac{\partial}{\partial\zeta}\Big(\bar h^3
      \frac{\partial\bar p}{\partial\zeta}\Big)
    = -6\varepsilon\sin\theta\,\big(1 - 2\dot\varphi/\omega\big)
      + 12\,\frac{\dot\varepsilon}{\omega}\cos\theta

(:math:`\dot\varepsilon`, :math:`\dot\varphi`: rates of the eccentricity ratio and of the
line of centres). Ends at ambient (:math:`\bar p = 0`), periodic in :math:`\theta`, and the
Reynolds (Swift-Stieber) cavitation condition :math:`\bar p \ge 0` imposed by projected
successive over-relaxation (Christopherson 1941).

Film force on the journal, :math:`\mathbf F = -\int p\,\mathbf n\,dA`, in the
dimensionless form :math:`\bar F = F C^2/(\mu\omega R^3 L)`, as two components:
``radial`` along the eccentricity vector :math:`\mathbf e` (negative: pushes the journal
back to the centre) and ``tangential`` along :math:`\mathbf t`, :math:`\mathbf e` turned by
+90 deg in the sense of rotation. The attitude angle is
:math:`\phi = \operatorname{atan2}(\bar F_t, -\bar F_r)`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _psor(p, h3e, h3w, h3n, h3s, rhs, dth, dze, ratio2, tol, max_sweeps, relax, first_row):
    m, nz = p.shape
    a_th = 1.0 / (dth * dth)
    a_z = ratio2 / (dze * dze)
    for sweep in range(max_sweeps):
        change = 0.0
        scale = 1e-300
        for i in range(first_row, m):
            ie = (i + 1) % m
            iw = (i - 1) % m
            for j in range(1, nz - 1):
                ce = a_th * h3e[i, j]
                cw = a_th * h3w[i, j]
                cn = a_z * h3n[i, j]
                cs = a_z * h3s[i, j]
                diag = ce + cw + cn + cs
                target = (ce * p[ie, j] + cw * p[iw, j] + cn * p[i, j + 1] + cs * p[i, j - 1]
                          - rhs[i, j]) / diag
                new = p[i, j] + relax * (target - p[i, j])
                if new < 0.0:
                    new = 0.0
                d = abs(new - p[i, j])
                if d > change:
                    change = d
                if new > scale:
                    scale = new
                p[i, j] = new
        if change < tol * scale:
            return sweep + 1
    return max_sweeps


def film_pressure(eccentricity: float, length_over_diameter: float, eps_rate: float = 0.0,
                  phi_rate: float = 0.0, n_theta: int = 96, n_axial: int = 25,
                  tol: float = 1e-9, max_sweeps: int = 200000, supply_at_max_film: bool = False):
    r"""Solve the dimensionless Reynolds equation of the module docstring on a grid.

    Projected SOR with the Reynolds cavitation condition :math:`\bar p \ge 0`
    (Christopherson 1941), ends at ambient, periodic in :math:`\theta`.

    Parameters
    ----------
    eccentricity : float
        Eccentricity ratio :math:`\varepsilon` [-], in [0, 1).
    length_over_diameter : float
        :math:`L/D` [-].
    eps_rate, phi_rate : float
        :math:`\dot\varepsilon/\omega` and :math:`\dot\varphi/\omega` [-].
    n_theta, n_axial : int
        Grid points around and along the bearing [-].
    tol : float
        Relative pressure change per sweep that ends the iteration [-].
    max_sweeps : int
        SOR sweeps at most [-].
    supply_at_max_film : bool
        Ambient pressure along the line of largest film (an oil supply there, the
        Raimondi-Boyd convention); otherwise the full 360 deg film with the Reynolds condition
        (a plain bushing).

    Returns
    -------
    theta : ndarray, shape (n_theta,)
        Angle from the largest film [rad].
    zeta : ndarray, shape (n_axial,)
        :math:`2z/L` [-].
    pbar : ndarray, shape (n_theta, n_axial)
        :math:`\bar p = pC^2/(\mu\omega R^2)` [-].
    """
    eps = float(eccentricity)
    if not 0.0 <= eps < 1.0:
        raise ValueError(f"eccentricity ratio must lie in [0, 1); got {eps}")
    theta = np.arange(n_theta) * (2 * math.pi / n_theta)
    zeta = np.linspace(-1.0, 1.0, n_axial)
    dth = 2 * math.pi / n_theta
    dze = zeta[1] - zeta[0]
    h = 1.0 + eps * np.cos(theta)
    h_e = 1.0 + eps * np.cos(theta + 0.5 * dth)
    h_w = 1.0 + eps * np.cos(theta - 0.5 * dth)
    ones = np.ones(n_axial)
    h3e = np.outer(h_e ** 3, ones)
    h3w = np.outer(h_w ** 3, ones)
    h3n = np.outer(h ** 3, ones)
    h3s = h3n
    rhs_th = -6.0 * eps * np.sin(theta) * (1.0 - 2.0 * phi_rate) + 12.0 * eps_rate * np.cos(theta)
    rhs = np.outer(rhs_th, ones)
    ratio2 = (1.0 / length_over_diameter) ** 2
    # start from the short-bearing solution (positive part): fast convergence
    p = np.maximum(0.0, -np.outer(rhs_th / h ** 3, (1 - zeta ** 2)) * 0.5 / ratio2)
    p[:, 0] = 0.0
    p[:, -1] = 0.0
    relax = 2.0 / (1.0 + math.sin(math.pi * min(dth, dze / math.sqrt(ratio2))))
    relax = min(max(relax, 1.0), 1.95)
    if supply_at_max_film:
        p[0, :] = 0.0
    _psor(p, h3e, h3w, h3n, h3s, rhs, dth, dze, ratio2, tol, max_sweeps, relax,
          1 if supply_at_max_film else 0)
    return theta, zeta, p


def film_force(eccentricity: float, length_over_diameter: float, eps_rate: float = 0.0,
               phi_rate: float = 0.0, n_theta: int = 96, n_axial: int = 25,
               supply_at_max_film: bool = False) -> tuple[float, float]:
    r"""Dimensionless film force :math:`\bar F = F C^2/(\mu\omega R^3 L)` on the journal.

    :math:`\mathbf F = -\int p\,\mathbf n\,dA` of :func:`film_pressure` (trapezoid rule in
    :math:`\zeta`, rectangle rule in :math:`\theta`, periodic).

    Parameters
    ----------
    eccentricity : float
        Eccentricity ratio :math:`\varepsilon` [-], in [0, 1).
    length_over_diameter : float
        :math:`L/D` [-].
    eps_rate, phi_rate : float
        :math:`\dot\varepsilon/\omega` and :math:`\dot\varphi/\omega` [-].
    n_theta, n_axial : int
        Grid points around and along the bearing [-].
    supply_at_max_film : bool
        Ambient pressure along the line of largest film (see :func:`film_pressure`).

    Returns
    -------
    tuple of float
        ``(radial, tangential)``: :math:`\bar F\cdot\hat{\mathbf e}` (negative) and
        :math:`\bar F\cdot\hat{\mathbf t}` [-].
    """
    theta, zeta, p = film_pressure(eccentricity, length_over_diameter, eps_rate, phi_rate,
                                   n_theta, n_axial, supply_at_max_film=supply_at_max_film)
    dth = theta[1] - theta[0]
    # trapezoid in zeta (ends are zero), rectangle (periodic) in theta; dA = R dtheta L/2 dzeta
    w_z = np.full(len(zeta), zeta[1] - zeta[0])
    w_z[[0, -1]] *= 0.5
    integral = p @ w_z * dth * 0.5          # per theta, already x 1/2 from dz = L/2 dzeta
    # F = -int p n dA, n = (cos, sin) with x towards the largest film. The eccentricity
    # vector e points to theta = pi; t is e turned +90 deg in the sense of rotation (-y).
    radial = float(np.sum(integral * np.cos(theta)))        # F . e
    tangential = float(np.sum(integral * np.sin(theta)))    # F . t
    return radial, tangential
