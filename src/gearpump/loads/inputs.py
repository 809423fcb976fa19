"""Typed inputs of the pressure-load methods (CM, PM1, PM2) and their one adapter.

The adapter reads an LP solution.

The methods of :mod:`gearpump.loads.pressure_methods` read a frozen :class:`LoadInputs`: the
control-volume (CV) pressures over the mesh cycle, the influence tables of the LP CV division,
the rotations of both gears at every frame, the slice widths and the boundary pressures. They
never see the LP solution object; :func:`load_inputs` is the only place that reads one.

Everything here is data, not physics: the rotations are the kinematics of the mesh
(:meth:`gearpump.kinematics.mesh_frame.MeshTemplates.gear2_angle`), the space moments the
:func:`gearpump.lp.mesh_cells.torque_moments` of a tooth-space outline, the double-contact
frames those where two tooth pairs touch (:func:`gearpump.kinematics.mesh_frame.contact_points`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearpump.geometry.gear_pair import GearPair


@dataclass(frozen=True)
class LoadInputs:
    """What a pressure-load method needs, in SI units.

    Attributes
    ----------
    pair : GearPair
        The gear pair.
    pressures : ndarray
        CV pressures (n, N) [Pa] at the n frames of one mesh cycle, ordered by state label,
        ``cvs_per_slice`` per axial slice.
    cvs_per_slice : int
        Control volumes per axial slice.
    slice_width : ndarray
        Widths (ns,) [m] of the axial slices.
    slice_shifts : tuple of int
        Frame shifts (ns,) [frames] of the axial slices.
    rotation : ndarray
        Gear rotations (n, 2) [rad] at each frame (gear 1 counter-clockwise, gear 2 about its
        own centre).
    influence : ndarray or None
        Influence tables (n, Zc, 2, 5) of the LP CV division in the mesh: force per p b [m],
        torque per p b [m^2], torque moment [m^3]; None without one.
    in_window : ndarray or None
        Flags (n, Zc) [-]: True where a CV of the division is in the mesh window; None
        without one.
    lens_half_angle : tuple of float
        Half angles [rad] of the tip-circle overlap on each gear.
    space_moment : ndarray
        Moments (2, 2) [m^4] of tooth space 0 per gear (:func:`_space_moment`).
    double_contact : ndarray
        Flags (n,) [-]: True where two tooth pairs touch.
    inlet_pressure : float
        Inlet pressure [Pa].
    outlet_pressure : float
        Outlet pressure [Pa].
    hydromechanical_efficiency : float
        Hydromechanical efficiency [-] of the mesh-force balance.
    """

    pair: GearPair
    pressures: np.ndarray
    cvs_per_slice: int
    slice_width: np.ndarray
    slice_shifts: tuple[int, ...]
    rotation: np.ndarray
    influence: np.ndarray | None
    in_window: np.ndarray | None
    lens_half_angle: tuple[float, float]
    space_moment: np.ndarray
    double_contact: np.ndarray
    inlet_pressure: float
    outlet_pressure: float
    hydromechanical_efficiency: float = 1.0

    @property
    def n_steps(self) -> int:
        """Frames per mesh cycle [-]."""
        return self.pressures.shape[0]

    @property
    def n_slices(self) -> int:
        """Axial slices [-]."""
        return len(self.slice_width)


def _rotate(vectors, angle):
    """Vectors (..., 2) turned counter-clockwise by ``angle`` [rad] (broadcast)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * vectors[..., 0] - s * vectors[..., 1],
                     s * vectors[..., 0] + c * vectors[..., 1]], axis=-1)


def _space_moment(tpl, gear):
    r"""Return :math:`\int \mathbf r\,d(r^2/2)` [m^4] over the outline of tooth space 0.

    From the tip of tooth 0 to the tip of tooth 1, counter-clockwise, at rotation 0, about the
    gear centre; the tip lands, at constant radius, add nothing.
    """
    from gearpump.lp.mesh_cells import torque_moments

    tooth = tpl.tooth[gear]
    polar = np.arctan2(tooth[:, 1], tooth[:, 0])
    pitch = 2 * math.pi / tpl.pair.teeth[gear]
    path = np.vstack([tooth[polar >= 0.0], _rotate(tooth[polar <= 0.0], pitch)])
    return torque_moments(path)


def load_inputs(sol, pair: GearPair, hydromechanical_efficiency: float = 1.0) -> LoadInputs:
    """Return the :class:`LoadInputs` of an LP solution on a gear pair.

    Parameters
    ----------
    sol : LPSolution
        A :class:`gearpump.lp.solver.LPSolution`, or any object with its ``network``,
        ``tables``, ``pressures``, ``inlet_pressure``, ``outlet_pressure`` and optional
        ``slice_shifts``.
    pair : GearPair
        The gear pair.
    hydromechanical_efficiency : float
        Hydromechanical efficiency [-] of the mesh-force balance.

    Returns
    -------
    LoadInputs
        The frozen inputs of the pressure-load methods.

    Raises
    ------
    ValueError
        When the solution's slice shifts do not match its axial slices.
    """
    from gearpump.kinematics.analysis import with_minimum_backlash
    from gearpump.kinematics.mesh_frame import build_templates, contact_points

    tables, net = sol.tables, sol.network
    n = tables.n_steps
    tpl = build_templates(with_minimum_backlash(pair), flank_points=20)
    theta = np.arange(n) * tables.step
    rotation = np.stack([theta, np.array([math.pi + tpl.gear2_angle(float(t)) for t in theta])],
                        axis=1)
    shifts = getattr(sol, "slice_shifts", None)
    shifts = (0,) * net.n_slices if shifts is None else tuple(int(s) for s in shifts)
    if len(shifts) != net.n_slices:
        raise ValueError(f"{len(shifts)} slice shifts for {net.n_slices} axial slices")
    two = np.array([len(contact_points(tpl, float(t))) >= 2 for t in theta])
    return LoadInputs(
        pair=pair, pressures=np.asarray(sol.pressures), cvs_per_slice=int(net.cvs_per_slice),
        slice_width=np.asarray(net.slice_width, dtype=float), slice_shifts=shifts,
        rotation=rotation, influence=getattr(tables, "load", None),
        in_window=getattr(tables, "in_window", None),
        lens_half_angle=tuple(float(a) for a in tpl.lens_half_angle),
        space_moment=np.stack([_space_moment(tpl, g) for g in (0, 1)]), double_contact=two,
        inlet_pressure=float(sol.inlet_pressure), outlet_pressure=float(sol.outlet_pressure),
        hydromechanical_efficiency=float(hydromechanical_efficiency))
