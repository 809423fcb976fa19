r"""A finite plain journal bearing under a steady load: equilibrium, stiffness and damping.

Uses the finite-difference Reynolds solution (:mod:`gearpump.bearings.reynolds`), 360 deg film
with the Reynolds cavitation condition (a plain bushing without a supply groove).

Frame: :math:`x` along the load :math:`W` (applied to the journal), :math:`y` perpendicular,
turned +90 deg in the sense of rotation. At equilibrium the film force is :math:`-W\hat x`
and the journal centre sits at :math:`e(\cos\phi, \sin\phi)`, :math:`\phi` the attitude
angle. Sommerfeld number :math:`S = (R/C)^2\,\mu N/P` with :math:`N` [rev/s] and
:math:`P = W/(LD)`, so that :math:`S = 1/(\pi|\bar F|)`.

Stiffness and damping (Lund's linearisation): :math:`K_{ij} = -\partial F_i/\partial x_j`,
:math:`C_{ij} = -\partial F_i/\partial\dot x_j`, by central differences of the film force
(displacements of :math:`10^{-3}C`, velocities of :math:`10^{-3}C\omega`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from gearpump.bearings.reynolds import film_force


@dataclass(frozen=True)
class JournalBearing:
    r"""Geometry and oil of one bearing (SI).

    Attributes
    ----------
    diameter : float
        Bushing diameter :math:`D` [m].
    length : float
        Bushing length :math:`L` [m].
    radial_clearance : float
        Radial clearance :math:`C` [m].
    viscosity : float
        Dynamic viscosity of the oil :math:`\mu` [Pa s].
    """

    diameter: float
    length: float
    radial_clearance: float
    viscosity: float

    @property
    def radius(self) -> float:
        """Journal radius :math:`R = D/2` [m]."""
        return 0.5 * self.diameter

    @property
    def force_scale(self) -> float:
        r"""Force scale :math:`\mu R^3 L / C^2` [N s].

        The film force is :math:`\omega` times this times :math:`\bar F`.
        """
        r, c = self.radius, self.radial_clearance
        return self.viscosity * r ** 3 * self.length / c ** 2


def film_force_xy(bearing: JournalBearing, speed: float, position, velocity=(0.0, 0.0),
                  n_theta: int = 96, n_axial: int = 25) -> np.ndarray:
    r"""Film force on the journal for a centre position and velocity, in the load frame.

    :math:`\mathbf F = (\mu\omega R^3 L/C^2)(\bar F_r\hat{\mathbf e} + \bar F_t\hat{\mathbf t})`
    with :math:`\bar F` of :func:`gearpump.bearings.reynolds.film_force` at
    :math:`\dot\varepsilon/\omega = \dot{\mathbf e}\cdot\hat{\mathbf e}/(C\omega)` and
    :math:`\dot\varphi/\omega = \dot{\mathbf e}\cdot\hat{\mathbf t}/(e\omega)`.

    Parameters
    ----------
    bearing : JournalBearing
        Bushing geometry [m] and oil viscosity [Pa s].
    speed : float
        Journal speed :math:`\omega` [rad/s].
    position : sequence of float
        Journal centre (x, y) [m], load frame.
    velocity : sequence of float
        Journal centre velocity (x, y) [m/s].
    n_theta, n_axial : int
        Finite-difference grid [-].

    Returns
    -------
    ndarray, shape (2,)
        Film force (x, y) on the journal [N].
    """
    c = bearing.radial_clearance
    x, y = position
    e = math.hypot(x, y)
    eps = e / c
    if eps >= 0.995:
        raise ValueError(f"eccentricity ratio {eps:.4f} is at the wall")
    ang = math.atan2(y, x) if e > 0 else 0.0
    ehat = np.array([math.cos(ang), math.sin(ang)])
    that = np.array([-math.sin(ang), math.cos(ang)])
    v = np.asarray(velocity, dtype=float)
    eps_rate = float(v @ ehat) / (c * speed)
    phi_rate = float(v @ that) / (max(e, 1e-12 * c) * speed)
    fr, ft = film_force(eps, bearing.length / bearing.diameter, eps_rate, phi_rate,
                        n_theta=n_theta, n_axial=n_axial)
    scale = bearing.force_scale * speed
    return scale * (fr * ehat + ft * that)


@dataclass(frozen=True)
class BearingResult:
    r"""Steady operating point of a journal bearing.

    Attributes
    ----------
    eccentricity_ratio : float
        :math:`\varepsilon = e/C` [-].
    attitude_angle : float
        :math:`\phi` [rad], from the load to the eccentricity, in the sense of rotation.
    min_film_thickness : float
        :math:`h_{min} = C(1 - \varepsilon)` [m].
    sommerfeld_number : float
        :math:`S = (R/C)^2\,\mu N/P = 1/(\pi|\bar F|)` [-].
    stiffness : ndarray, shape (2, 2)
        :math:`K_{ij} = -\partial F_i/\partial x_j` [N/m], load frame.
    damping : ndarray, shape (2, 2)
        :math:`C_{ij} = -\partial F_i/\partial\dot x_j` [N s/m], load frame.
    load : float
        Load :math:`W` [N].
    speed : float
        Journal speed :math:`\omega` [rad/s].
    """

    eccentricity_ratio: float
    attitude_angle: float          # [rad]
    min_film_thickness: float      # [m]
    sommerfeld_number: float
    stiffness: np.ndarray          # (2, 2) [N/m], load frame
    damping: np.ndarray            # (2, 2) [N s/m]
    load: float
    speed: float

    def to_dict(self) -> dict:
        """Return the operating point as a JSON-ready dict (angles in degrees, SI otherwise)."""
        return {
            "eccentricity_ratio": self.eccentricity_ratio,
            "attitude_angle_deg": math.degrees(self.attitude_angle),
            "min_film_thickness_m": self.min_film_thickness,
            "sommerfeld_number": self.sommerfeld_number,
            "stiffness_n_per_m": self.stiffness.tolist(),
            "damping_ns_per_m": self.damping.tolist(),
            "load_n": self.load,
            "speed_rad_per_s": self.speed,
            "frame": "x along the load, y turned +90 deg in the sense of rotation",
            "method": "finite-difference Reynolds equation, 360 deg film, Reynolds cavitation",
        }


def solve_bearing(bearing: JournalBearing, speed: float, load: float) -> BearingResult:
    r"""Solve the equilibrium of a loaded bearing and linearise the film there.

    The eccentricity ratio solves :math:`|\bar F(\varepsilon)| = W C^2/(\mu\omega R^3 L)`
    (Brent's method); the attitude angle is :math:`\operatorname{atan2}(\bar F_t, -\bar F_r)`.
    Stiffness and damping are Lund's linearisation, central differences of
    :func:`film_force_xy` with steps of :math:`10^{-3}C` and :math:`10^{-3}C\omega`.

    Parameters
    ----------
    bearing : JournalBearing
        Bushing geometry [m] and oil viscosity [Pa s].
    speed : float
        Journal speed :math:`\omega` [rad/s], > 0.
    load : float
        Load :math:`W` [N], > 0.

    Returns
    -------
    BearingResult
        Eccentricity ratio [-], attitude angle [rad], minimum film [m], Sommerfeld number [-],
        stiffness [N/m] and damping [N s/m].

    Raises
    ------
    ValueError
        If the load needs an eccentricity ratio above 0.985.
    """
    ld = bearing.length / bearing.diameter
    target = load / (bearing.force_scale * speed)      # |F bar| needed

    def excess(eps):
        fr, ft = film_force(eps, ld)
        return math.log(math.hypot(fr, ft) / target)

    lo, hi = 1e-4, 0.985
    if excess(hi) < 0:
        raise ValueError(f"load {load:.6g} N needs an eccentricity ratio above {hi}")
    if excess(lo) > 0:
        eps = lo
    else:
        eps = brentq(excess, lo, hi, xtol=1e-10)
    fr, ft = film_force(eps, ld)
    phi = math.atan2(ft, -fr)
    c = bearing.radial_clearance
    e0 = eps * c * np.array([math.cos(phi), math.sin(phi)])
    stiffness = np.zeros((2, 2))
    damping = np.zeros((2, 2))
    dx = 1e-3 * c
    dv = 1e-3 * c * speed
    for j in range(2):
        step = np.zeros(2)
        step[j] = dx
        fp = film_force_xy(bearing, speed, e0 + step)
        fm = film_force_xy(bearing, speed, e0 - step)
        stiffness[:, j] = -(fp - fm) / (2 * dx)
        vel = np.zeros(2)
        vel[j] = dv
        fp = film_force_xy(bearing, speed, e0, vel)
        fm = film_force_xy(bearing, speed, e0, -vel)
        damping[:, j] = -(fp - fm) / (2 * dv)
    return BearingResult(eccentricity_ratio=float(eps), attitude_angle=float(phi),
                         min_film_thickness=float(c * (1 - eps)),
                         sommerfeld_number=float(1.0 / (math.pi * math.hypot(fr, ft))),
                         stiffness=stiffness, damping=damping, load=float(load),
                         speed=float(speed))
