r"""Excitation of the 6-DOF model over one mesh period.

Pressure loads (thesis §2.3), drag torques (Eqns 16, 18), their static equilibrium and the
static bearing-load directions.

Generalized forces in the dynamic frame (:mod:`gearpump.dynamics.parameters`):

.. math:: f = [F_{x1}, F_{y1}, T_{p1} - T_{d1}, F_{x2}, F_{y2}, T_{p2} - T_{d2}]

with pressure torques taken positive in each gear's sense of rotation (gear 2 turns
clockwise, so :math:`T_{p2} = -T_{z2}`). The loads are linear in the pressure rise
:math:`\Delta P` and in the peak trapped overpressure, so two unit tables serve every
operating point.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearpump.dynamics.parameters import DynamicParameters
from gearpump.geometry.gear_pair import GearPair
from gearpump.loads.analytical import PressureZones, pressure_loads


@dataclass(frozen=True)
class UnitLoadTables:
    """Generalized pressure forces per pascal over one mesh period, shape (n_table, 6).

    Attributes
    ----------
    per_pressure_rise : ndarray, shape (n_table, 6)
        Generalized force :math:`[F_{x1}, F_{y1}, T_{p1}, F_{x2}, F_{y2}, T_{p2}]` per pascal of
        pressure rise [N/Pa, N m/Pa], dynamic frame, no trapped overpressure.
    per_trapped_overpressure : ndarray, shape (n_table, 6)
        The same per pascal of peak trapped overpressure, with no pressure rise
        [N/Pa, N m/Pa].
    """

    per_pressure_rise: np.ndarray
    per_trapped_overpressure: np.ndarray

    @property
    def n_table(self) -> int:
        """Samples per mesh period [-]."""
        return self.per_pressure_rise.shape[0]


def _to_dynamic(loads_pump: np.ndarray, frame: np.ndarray) -> np.ndarray:
    out = np.empty_like(loads_pump)
    out[:, 0:2] = loads_pump[:, 0:2] @ frame.T
    out[:, 2] = loads_pump[:, 2]
    out[:, 3:5] = loads_pump[:, 3:5] @ frame.T
    out[:, 5] = -loads_pump[:, 5]
    return out


def unit_load_tables(pair: GearPair, params: DynamicParameters, pressurizing_zone_angle,
                     outlet_zone_angle: float, n_table: int = 1024,
                     axial_slices: int = 1) -> UnitLoadTables:
    r"""Tabulate the pressure loads over one mesh period per pascal (thesis §2.3, Eqns 9-14).

    :func:`gearpump.loads.analytical.pressure_loads` with a unit pressure rise and no trapped
    overpressure, then with a unit trapped overpressure and no rise, at ``n_table`` driving-gear
    angles over a mesh pitch :math:`2\pi/z_1`; rotated to the dynamic frame. Helical gears: the
    transverse loads of ``axial_slices`` equal slices, each turned by
    :math:`\zeta\tan\beta/r_1`, are averaged (each acts on b/n). The planar model keeps the
    transverse force and torque; the axial force and tilting torques of helical teeth are
    outside it.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    params : DynamicParameters
        SI parameters of the 6-DOF model.
    pressurizing_zone_angle : float or tuple of float
        Angular extent of the pressurizing zone :math:`\Delta\vartheta_{seal}` [rad], one value
        or one per gear.
    outlet_zone_angle : float
        Angle from the line of centres to the outlet port edge [rad].
    n_table : int
        Samples per mesh period [-].
    axial_slices : int
        Transverse slices of a helical pair [-].

    Returns
    -------
    UnitLoadTables
        The two unit tables [N/Pa, N m/Pa].
    """
    theta = np.arange(n_table) * (pair.mesh_angular_pitch / n_table)
    if pair.helix_angle > 0 and axial_slices > 1:
        zeta = (np.arange(axial_slices) + 0.5) / axial_slices * pair.facewidth
        phases = zeta * np.tan(pair.helix_angle) / pair.pitch_radius[0]
    else:
        phases = np.zeros(1)
    frame = params.dynamic_frame()
    zones = PressureZones(1.0, pressurizing_zone_angle, outlet_zone_angle)
    zones0 = PressureZones(0.0, pressurizing_zone_angle, outlet_zone_angle)
    per_dp = np.mean([pressure_loads(pair, zones, theta + ph, 0.0) for ph in phases], axis=0)
    per_trap = np.mean([pressure_loads(pair, zones0, theta + ph, 1.0) for ph in phases], axis=0)
    return UnitLoadTables(per_pressure_rise=_to_dynamic(per_dp, frame),
                          per_trapped_overpressure=_to_dynamic(per_trap, frame))


def force_table(tables: UnitLoadTables, params: DynamicParameters, speed: float,
                pressure_rise: float, trapped_overpressure: float) -> np.ndarray:
    r"""Generalized force table at one operating point.

    :math:`f = \Delta P\,f_{\Delta P} + P_{trap}\,f_{trap} - [0, 0, T_{d1}, 0, 0, T_{d2}]`, the
    right-hand side of thesis Eqn 4 (:math:`\mathbf F_p - \mathbf T_d`, Eqns 7-8), with the drag
    torques of Eqns 16 and 18.

    Parameters
    ----------
    tables : UnitLoadTables
        Loads per pascal (:func:`unit_load_tables`).
    params : DynamicParameters
        SI parameters of the 6-DOF model.
    speed : float
        Driving-gear speed [rad/s].
    pressure_rise : float
        Outlet minus inlet pressure :math:`\Delta P` [Pa].
    trapped_overpressure : float
        Peak trapped overpressure above the outlet pressure [Pa].

    Returns
    -------
    ndarray, shape (n_table, 6)
        Generalized forces [N, N, N m, N, N, N m], dynamic frame.
    """
    f = pressure_rise * tables.per_pressure_rise + trapped_overpressure * tables.per_trapped_overpressure
    td1, td2 = params.drag_torques(speed)
    f = f.copy()
    f[:, 2] -= td1
    f[:, 5] -= td2
    return f


def static_mesh_force(params: DynamicParameters, mean_force: np.ndarray) -> float:
    r"""Mean mesh force from the torque balance of the driven gear (thesis Eqn 35).

    :math:`r_2 F_m + \bar f_6 = 0`, with :math:`\bar f_6 = T_{p2} - T_{d2}` the mean generalized
    torque on the driven gear.

    Parameters
    ----------
    params : DynamicParameters
        SI parameters of the 6-DOF model.
    mean_force : ndarray, shape (6,)
        Mean generalized force over a mesh period [N, N, N m, N, N, N m].

    Returns
    -------
    float
        :math:`F_m` [N].
    """
    return -mean_force[5] / params.base_radii[1]


def static_load_angles(params: DynamicParameters, mean_force: np.ndarray) -> tuple[float, float]:
    r"""Directions of the static loads that the gears apply to their bearings.

    The load is pressure force plus mesh force (thesis Eqn 34): :math:`(\bar f_1, \bar f_2 - F_m)`
    on gear 1 and :math:`(\bar f_4, \bar f_5 + F_m)` on gear 2; the bearing patterns of Eqns
    20-21 and 23-24 are turned by these angles.

    Parameters
    ----------
    params : DynamicParameters
        SI parameters of the 6-DOF model.
    mean_force : ndarray, shape (6,)
        Mean generalized force over a mesh period [N, N, N m, N, N, N m].

    Returns
    -------
    tuple of float
        Load angles :math:`\gamma_1, \gamma_2` from the dynamic x axis [rad].
    """
    fm = static_mesh_force(params, mean_force)
    l1 = (mean_force[0], mean_force[1] - fm)
    l2 = (mean_force[3], mean_force[4] + fm)
    return math.atan2(l1[1], l1[0]), math.atan2(l2[1], l2[0])
