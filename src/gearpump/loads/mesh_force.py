"""The mesh force between the gears (thesis §3.3, Eqns 35-40) and the bushing loads.

The loads the mesh force and the pressure put on the bushings are the micromotion's
applied loads (thesis Eqn 33).

Forces [N] on each gear in the pump frame (x along the line of centres, y towards the
inlet), torques [N m] about each gear centre, positive counter-clockwise.
"""

from __future__ import annotations

import numpy as np


def mesh_forces(pair, torque, speed: float = 1.0, hydromechanical_efficiency: float = 1.0):
    r"""Return the mesh force on both gears (thesis §3.3, Eqns 35-40).

    Moment balance of the driven gear (thesis Eqn 35): :math:`T_{p,2} + T_{d,2} +
    F_m\,(\mathbf r_c - \mathbf O_2)\times\hat{\mathbf u} = 0`. Without friction
    (:math:`\eta_{HM} = 1`) this is Eqn 40. With friction the shaft torque follows from the
    power balance, :math:`T_{shaft}\,\eta_{HM}\,\omega_1 = -(T_{p,1}\omega_1 +
    T_{p,2}\omega_2)` (Eqn 38), and the drag power :math:`(1-\eta_{HM})T_{shaft}\omega_1` is
    shared equally by the two gears, which is the thesis's :math:`T_d^{(1)} = T_d^{(2)}` for
    identical gears (Eqn 36) and avoids the :math:`r_1 - r_2` of Eqn 39 for
    :math:`\tau \ne 1`. Torques counter-clockwise positive; gear 2 turns clockwise.

    Parameters
    ----------
    pair : GearPair
        The gear pair (line of action, pitch point, tooth numbers).
    torque : ndarray
        Pressure torques (n, 2) [N m] about each gear centre, counter-clockwise positive.
    speed : float
        Driving-gear speed [rad/s]; the balance does not depend on it.
    hydromechanical_efficiency : float
        Hydromechanical efficiency :math:`\eta_{HM}` [-].

    Returns
    -------
    forces : ndarray
        Mesh force (n, 2 gears, 2) [N] in the pump frame.
    size : ndarray
        Its size (n,) [N] along +u on gear 2.
    """
    u = np.asarray(pair.line_of_action_direction(), dtype=float)
    p = np.asarray(pair.path_of_contact["P"], dtype=float)
    r = p - np.array([pair.center_distance, 0.0])
    arm = r[0] * u[1] - r[1] * u[0]                 # torque on gear 2 of a unit force +u
    z1, z2 = pair.teeth
    ratio = z1 / z2                                 # |omega_2| / omega_1
    t_shaft = -(torque[:, 0] - torque[:, 1] * ratio) / hydromechanical_efficiency
    drag2 = 0.5 * (1.0 - hydromechanical_efficiency) * t_shaft / ratio   # |T_d2|, CCW on gear 2
    f_m = -(torque[:, 1] + drag2) / arm
    on2 = f_m[:, None] * u[None, :]
    return np.stack([-on2, on2], axis=1), f_m


def bushing_loads(pressure_force, mesh_force) -> np.ndarray:
    """Return the load each of the two bushings of a gear carries (thesis Eqn 33).

    Half the pressure force plus the mesh force on the gear, without the gear inertia; the
    film forces of the two bushings balance it.

    Parameters
    ----------
    pressure_force : ndarray
        Pressure force (n, 2 gears, 2) [N] on each gear.
    mesh_force : ndarray
        Mesh force (n, 2 gears, 2) [N] on each gear.

    Returns
    -------
    ndarray
        Load (n, 2 gears, 2) [N] on each bushing.
    """
    return 0.5 * (pressure_force + mesh_force)
