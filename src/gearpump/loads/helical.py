"""Axial forces and tilting torques of a helical pair.

From the pressure loads per slice and the mesh force (thesis §3.5 is missing from the text:
derived here; zero for spur gears).

Forces [N] on each gear in the pump frame (x along the line of centres, y towards the
inlet, z = x × y along the axes), torques [N m] about each gear centre at mid-face.
"""

from __future__ import annotations

import math

import numpy as np


def helical_loads(pair, force_slices, torque, torque_moment, mesh_force) -> dict:
    r"""Return the axial forces and tilting torques of a helical pair (derived; thesis §3.5 missing).

    About each gear centre at mid-face; all zero for spur gears.

    - **Pressure, axial.** The toothed surfaces are helicoids, invariant under the screw
      motion (rotation :math:`\delta\varphi`, axial shift :math:`\delta z = \delta\varphi
      \,r/\tan\beta`), so the local normal obeys :math:`n_z = -(\tan\beta/r)(\mathbf r
      \times\mathbf n)_z` and the axial force density is that of the torque:
      :math:`dF_z = \mp(\tan\beta/r)\,dT_z` (gear 1 -, gear 2 +, opposite hands), so
      :math:`F_z = \mp T_z\tan\beta/r`, with :math:`r, \beta` at the reference pitch circle.
    - **Pressure, tilting.** The slice forces at their axial positions :math:`\zeta_l`,
      :math:`T_x = -\sum\zeta_l F_{y,l}`, :math:`T_y = \sum\zeta_l F_{x,l}` (the x and y
      components of :math:`\mathbf r\times\mathbf F`, z along the axis), plus the moments
      of the axial-force density, :math:`\int y\,dF_z` and :math:`-\int x\,dF_z`, that is
      :math:`\mp(\tan\beta/r)\int\mathbf r\,dT_z`.
    - **Mesh.** The same identity on the mesh torque :math:`T_m = (\mathbf P - \mathbf O)\times
      \mathbf F_m` gives :math:`F_a = \mp T_m\tan\beta/r = F_m\tan\beta_b` in size
      (:math:`r_b/r = \cos\alpha_t`), equal and opposite on the two gears. It acts at the
      pitch point P, the mesh force spread evenly over the face (no tilting from its
      transverse part).
    - **Net**: pressure + mesh. On gear 1 it is the shaft-torque thrust
      :math:`T_{shaft}\tan\beta/r_1`; on gear 2 only its drag share is left.

    Parameters
    ----------
    pair : GearPair
        The gear pair (helix angle, facewidth, pitch radii, pitch point).
    force_slices : ndarray
        Pressure forces (n, ns, 2 gears, 2) [N] of the ns axial slices at the n frames.
    torque : ndarray
        Pressure torques (n, 2) [N m] about each gear centre.
    torque_moment : ndarray
        First moments of the torque density :math:`\int\mathbf r\,dT_z` (n, 2, 2) [N m^2].
    mesh_force : ndarray
        Mesh force (n, 2, 2) [N] on each gear (:func:`gearpump.loads.mesh_force.mesh_forces`).

    Returns
    -------
    dict
        ``axial_force`` (n, 2) [N] and ``tilting_torque`` (n, 2, 2) [N m] of the pressure,
        ``mesh_axial_force``, ``mesh_tilting_torque`` of the mesh force, and their sums
        ``net_axial_force``, ``net_tilting_torque`` (same units).
    """
    n, ns = force_slices.shape[:2]
    beta = pair.helix_angle
    axial = np.zeros((n, 2))
    tilt = np.zeros((n, 2, 2))
    mesh_axial = np.zeros((n, 2))
    mesh_tilt = np.zeros((n, 2, 2))
    if beta != 0.0:
        zeta = (np.arange(ns) + 0.5) / ns * pair.facewidth - 0.5 * pair.facewidth
        tilt[:, :, 0] = -np.einsum("l,ilg->ig", zeta, force_slices[..., 1])   # (r x F)_x
        tilt[:, :, 1] = np.einsum("l,ilg->ig", zeta, force_slices[..., 0])    # (r x F)_y
        p = np.asarray(pair.path_of_contact["P"], dtype=float)
        centres = (np.zeros(2), np.array([pair.center_distance, 0.0]))
        for g, sense in ((0, -1.0), (1, 1.0)):
            k = sense * math.tan(beta) / pair.pitch_radius[g]
            axial[:, g] = k * torque[:, g]
            tilt[:, g, 0] += k * torque_moment[:, g, 1]
            tilt[:, g, 1] -= k * torque_moment[:, g, 0]
            arm = p - centres[g]
            t_mesh = arm[0] * mesh_force[:, g, 1] - arm[1] * mesh_force[:, g, 0]
            mesh_axial[:, g] = k * t_mesh
            mesh_tilt[:, g, 0] = arm[1] * mesh_axial[:, g]
            mesh_tilt[:, g, 1] = -arm[0] * mesh_axial[:, g]
    return {"axial_force": axial, "tilting_torque": tilt, "mesh_axial_force": mesh_axial,
            "mesh_tilting_torque": mesh_tilt, "net_axial_force": axial + mesh_axial,
            "net_tilting_torque": tilt + mesh_tilt}
