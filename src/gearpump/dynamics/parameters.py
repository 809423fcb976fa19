r"""Parameters of the 6-DOF model (thesis Eqns 1-8, 16, 18, 20-24) and its matrices.

Dynamic frame (thesis Fig. 1): :math:`y` along the line of action (from T1 to T2),
:math:`x` normal to it, :math:`e_x = (\cos\alpha_{wt}, -\sin\alpha_{wt})`,
:math:`e_y = (\sin\alpha_{wt}, \cos\alpha_{wt})` in the pump frame. Degrees of freedom
:math:`q = [x_1, y_1, \theta_1, x_2, y_2, \theta_2]`, each :math:`\theta_i` positive in the
nominal sense of rotation of its gear (gear 1 counter-clockwise, gear 2 clockwise), so that
the relative mesh displacement along the line of action is

.. math:: \delta = (y_1 + r_1\theta_1) - (y_2 + r_2\theta_2) = \mathbf{w}^T q,\qquad
          \mathbf{w} = [0, 1, r_1, 0, -1, -r_2]

with base radii :math:`r_i` (thesis Eqn 3 with its signs fixed to this frame). The mesh force
(Eqn 2) acts on the generalized coordinates as :math:`-F_m \mathbf{w}`.

Bearings: the thesis patterns (Eqns 20-21, 23-24) hold in a frame whose x axis is the static
bearing load; they are rotated to the dynamic frame by the load angle :math:`\gamma_i`:
:math:`K_i = R(\gamma_i)\,k_{xx} P_i\,R(\gamma_i)^T`, :math:`C_i = R\,(k_{xx}/\omega_i) Q_i\,R^T`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearpump.geometry.gear_pair import GearPair


@dataclass(frozen=True)
class DynamicParameters:
    r"""SI parameters of the dynamic model (tuples hold driving, driven).

    Attributes
    ----------
    masses : tuple of float
        Gear masses :math:`m_i` [kg].
    inertias : tuple of float
        Polar moments of inertia :math:`J_i` [kg m^2].
    base_radii : tuple of float
        Base radii :math:`r_i` [m].
    mesh_stiffness : float
        Mean mesh stiffness :math:`k_m` [N/m] (thesis Eqn 2).
    mesh_damping : float
        Mesh damping [N s/m].
    half_backlash : float
        Half backlash :math:`\bar x_b = j_{bt}/2` along the line of action [m] (thesis Eqn 2).
    bearing_xx : float
        Bearing stiffness :math:`k_{xx}` [N/m] (thesis Eqns 20-21).
    stiffness_pattern : tuple
        Per gear, the 2 x 2 stiffness pattern :math:`P_i` in the load frame [-] (Eqns 20-21).
    damping_pattern : tuple
        Per gear, the 2 x 2 damping pattern :math:`Q_i` in the load frame [-] (Eqns 23-24).
    shaft_stiffness : float
        Torsional stiffness of the input shaft :math:`k_s` [N m/rad] (thesis Eqn 1).
    shaft_damping : float
        Torsional damping of the input shaft [N m s/rad].
    teeth : tuple of int
        Numbers of teeth [-].
    operating_pressure_angle : float
        Transverse operating pressure angle :math:`\alpha_{wt}` [rad].
    drag : tuple of float
        Drag-law coefficients :math:`a_1` [N s/m], :math:`a_2` [-], :math:`a_3` [N s/m]
        (thesis Eqn 18, :math:`\omega` in rad/s).
    """

    masses: tuple[float, float]                 # [kg]
    inertias: tuple[float, float]               # [kg m^2]
    base_radii: tuple[float, float]             # [m]
    mesh_stiffness: float                       # [N/m]
    mesh_damping: float                         # [N s/m]
    half_backlash: float                        # [m] along the line of action, j_bt / 2
    bearing_xx: float                           # k_xx [N/m]
    stiffness_pattern: tuple                    # 2 x (2x2) [-]
    damping_pattern: tuple                      # 2 x (2x2) [-]
    shaft_stiffness: float                      # [N m/rad]
    shaft_damping: float                        # [N m s/rad]
    teeth: tuple[int, int]
    operating_pressure_angle: float             # [rad]
    drag: tuple[float, float, float]            # a1 [N s/m], a2 [-], a3 [N s/m]

    @property
    def mesh_vector(self) -> np.ndarray:
        r"""Mesh vector :math:`\mathbf w = [0, 1, r_1, 0, -1, -r_2]` [-, m].

        The relative mesh displacement is :math:`\delta = \mathbf w^T q` (thesis Eqn 3, its
        signs fixed to this frame: each rotation positive in its gear's sense of rotation).
        """
        r1, r2 = self.base_radii
        return np.array([0.0, 1.0, r1, 0.0, -1.0, -r2])

    def mass_matrix(self) -> np.ndarray:
        r""":math:`\mathbf M = \mathrm{Diag}[m_1, m_1, J_1, m_2, m_2, J_2]` (thesis Eqn 4) [kg, kg m^2]."""
        m1, m2 = self.masses
        j1, j2 = self.inertias
        return np.diag([m1, m1, j1, m2, m2, j2])

    def speeds(self, speed: float) -> tuple[float, float]:
        r"""Return the nominal speeds of both gears, :math:`(\omega, \omega z_1/z_2)`.

        Parameters
        ----------
        speed : float
            Driving-gear speed [rad/s].

        Returns
        -------
        tuple of float
            Speeds of the driving and the driven gear [rad/s].
        """
        return speed, speed * self.teeth[0] / self.teeth[1]

    def drag_torques(self, speed: float) -> tuple[float, float]:
        r"""Drag torque on each gear (thesis Eqns 16 and 18).

        :math:`T_d^{(i)} = c\,r_i^2\omega_i`, :math:`c = a_1 \omega_i^{-a_2} + a_3`
        (:math:`\omega` in rad/s; :math:`c = a_3` at rest).

        Parameters
        ----------
        speed : float
            Driving-gear speed [rad/s].

        Returns
        -------
        tuple of float
            :math:`T_d^{(1)}, T_d^{(2)}` [N m].
        """
        a1, a2, a3 = self.drag
        out = []
        for w, r in zip(self.speeds(speed), self.base_radii):
            c = a1 * w ** (-a2) + a3 if w > 0 else a3
            out.append(c * r * r * w)
        return out[0], out[1]

    def bearing_matrices(self, speed: float, load_angles) -> tuple[np.ndarray, np.ndarray]:
        r"""Return the 6 x 6 bearing stiffness and damping in the dynamic frame.

        :math:`K_i = R(\gamma_i)\,k_{xx} P_i\,R(\gamma_i)^T` and
        :math:`C_i = R\,(k_{xx}/\omega_i) Q_i\,R^T` (thesis Eqns 20-21 and 23-24, rotated to
        the static load direction).

        Parameters
        ----------
        speed : float
            Driving-gear speed [rad/s].
        load_angles : tuple of float
            Static bearing-load angles :math:`\gamma_i` from the dynamic x axis [rad].

        Returns
        -------
        stiffness : ndarray, shape (6, 6)
            [N/m] on the translations.
        damping : ndarray, shape (6, 6)
            [N s/m] on the translations.
        """
        k = np.zeros((6, 6))
        c = np.zeros((6, 6))
        for i, (w, gamma) in enumerate(zip(self.speeds(speed), load_angles)):
            rot = np.array([[math.cos(gamma), -math.sin(gamma)], [math.sin(gamma), math.cos(gamma)]])
            kp = self.bearing_xx * np.array(self.stiffness_pattern[i])
            cp = self.bearing_xx / w * np.array(self.damping_pattern[i])
            sl = slice(3 * i, 3 * i + 2)
            k[sl, sl] = rot @ kp @ rot.T
            c[sl, sl] = rot @ cp @ rot.T
        return k, c

    def linear_matrices(self, speed: float, load_angles, in_contact: bool = True):
        r"""Return M, C, K of the system linearised about drive-side contact (thesis Eqns 4-6).

        Bearings (:meth:`bearing_matrices`), the input-shaft spring and damper on
        :math:`\theta_1`, and, when ``in_contact``, the mesh :math:`k_m\mathbf w\mathbf w^T`.

        Parameters
        ----------
        speed : float
            Driving-gear speed [rad/s].
        load_angles : tuple of float
            Static bearing-load angles [rad].
        in_contact : bool
            Include the mesh spring and damper.

        Returns
        -------
        tuple of ndarray, shape (6, 6)
            ``(M, C, K)`` in SI [kg, N s/m, N/m; rotations in rad].
        """
        m = self.mass_matrix()
        k, c = self.bearing_matrices(speed, load_angles)
        k[2, 2] += self.shaft_stiffness
        c[2, 2] += self.shaft_damping
        if in_contact:
            w = self.mesh_vector
            k = k + self.mesh_stiffness * np.outer(w, w)
            c = c + self.mesh_damping * np.outer(w, w)
        return m, c, k

    def dynamic_frame(self) -> np.ndarray:
        r"""Return the rows :math:`e_x, e_y` of the dynamic frame in pump-frame components.

        :math:`e_x = (\cos\alpha_{wt}, -\sin\alpha_{wt})`, :math:`e_y = (\sin\alpha_{wt},
        \cos\alpha_{wt})` (thesis Fig. 1: y along the line of action).

        Returns
        -------
        ndarray, shape (2, 2)
            Rows :math:`e_x, e_y` [-].
        """
        a = self.operating_pressure_angle
        return np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])

    def equivalent_mesh_mass(self) -> float:
        """Return the equivalent mesh mass :math:`m_e = (r_1^2/J_1 + r_2^2/J_2)^{-1}` [kg]."""
        (r1, r2), (j1, j2) = self.base_radii, self.inertias
        return 1.0 / (r1 * r1 / j1 + r2 * r2 / j2)


def gear_mass_properties(pair: GearPair, density: float) -> tuple[tuple, tuple]:
    r"""Mass and polar inertia of each gear as a solid prism of its exact outline (no bore, no shaft).

    :math:`m = \rho b A`, :math:`J = \rho b I_p`, with the shoelace area :math:`A` and polar
    second moment :math:`I_p = \tfrac1{12}\sum (x_i y_{i+1} - x_{i+1} y_i)(x_i^2 + x_i x_{i+1} +
    x_{i+1}^2 + y_i^2 + y_i y_{i+1} + y_{i+1}^2)` of the polygon.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    density : float
        Gear material density :math:`\rho` [kg/m^3].

    Returns
    -------
    masses : tuple of float
        [kg].
    inertias : tuple of float
        About each gear's axis [kg m^2].
    """
    from gearpump.geometry.outline import gear_outline

    masses, inertias = [], []
    for g in (0, 1):
        p = gear_outline(pair, g, flank_points=400, fillet_points=100, tip_points=40)
        x, y = p[:, 0], p[:, 1]
        xn, yn = np.roll(x, -1), np.roll(y, -1)
        cross = x * yn - xn * y
        area = 0.5 * np.sum(cross)
        polar = np.sum(cross * (x * x + x * xn + xn * xn + y * y + y * yn + yn * yn)) / 12.0
        masses.append(density * pair.facewidth * area)
        inertias.append(density * pair.facewidth * polar)
    return tuple(masses), tuple(inertias)


def shaft_stiffness(diameter: float, length: float, shear_modulus: float) -> float:
    r"""Torsional stiffness of a solid round shaft, :math:`k_s = G\pi d^4 / (32 L)`.

    The :math:`k_s` of thesis Eqn 1 (Roark, *Formulas for Stress and Strain*, torsion of a
    solid circular bar).

    Parameters
    ----------
    diameter : float
        Shaft diameter :math:`d` [m].
    length : float
        Shaft length :math:`L` [m].
    shear_modulus : float
        Shear modulus :math:`G` [Pa].

    Returns
    -------
    float
        :math:`k_s` [N m/rad].
    """
    return shear_modulus * math.pi * diameter ** 4 / (32.0 * length)
