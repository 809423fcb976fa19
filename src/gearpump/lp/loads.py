"""Pressure force and torque on both gears from the LP pressures (thesis §3.4).

**CM (current method).** The pressure of every control volume acts on the part of the gear
outline that bounds it. In the mesh those parts run between the points the thesis names
(tip edge L, contact K, chord M, minimum distance H, root R, Eqns 41-67): the CV division of
:mod:`gearpump.lp.mesh_cells` is bounded by exactly these points. A uniform pressure on an
open piece of outline from :math:`\\mathbf s` to :math:`\\mathbf e` (counter-clockwise round the
gear) gives :math:`\\mathbf F = p\\,b\\,(-(e_y - s_y), e_x - s_x)` and
:math:`T = p\\,b\\,(|\\mathbf e - \\mathbf O|^2 - |\\mathbf s - \\mathbf O|^2)/2`, so the load is
linear in the CV pressures with influence coefficients tabulated per frame
(:class:`~gearpump.lp.tables.CycleTables` ``load``). Away from the mesh a space acts on its
tip-to-tip chord; each tip land outside the other gear's tip circle carries the mean of the
pressures on its two sides (linear pressure in the tip gap, Eqn 30).

**PM2** (thesis §3.4.4, its ref. [16]): CM while two contacts define a trapped volume, PM1
while a single contact exists.

**PM1** (thesis §3.4.4, after its ref. [17]): the mesh is ignored. Every space acts on its
tip-to-tip chord over the whole revolution (Eqn 41), and the torque is that of the
inlet-outlet pressure difference alone, :math:`T = \\Delta P\\,b\\,(r_a^2 - r_w^2)/2`.

**Helical pairs and the mesh** (:func:`helical_loads`): the axial pressure force from the
screw identity of the helicoids, the mesh thrust, the net axial force and the tilting torques
with the moments of the axial-force density; the mesh force itself by :func:`mesh_forces`.

Forces [N] on each gear in the pump frame (x along the line of centres, y towards the
inlet, z = x × y along the axes), torques [N m] about each gear centre, positive
counter-clockwise.
"""

from __future__ import annotations

import math

import numpy as np


def _chord(centre, radius, a0, a1):
    """Influence (F per p b) of a uniform pressure on an arc from polar angle a0 to a1."""
    sx, sy = centre[0] + radius * np.cos(a0), centre[1] + radius * np.sin(a0)
    ex, ey = centre[0] + radius * np.cos(a1), centre[1] + radius * np.sin(a1)
    return -(ey - sy), ex - sx


def _rotate(vectors, angle):
    """Vectors (..., 2) turned counter-clockwise by ``angle`` [rad] (broadcast)."""
    c, s = np.cos(angle), np.sin(angle)
    return np.stack([c * vectors[..., 0] - s * vectors[..., 1],
                     s * vectors[..., 0] + c * vectors[..., 1]], axis=-1)


def _space_moment(tpl, gear):
    """:math:`\\int \\mathbf r\\,d(r^2/2)` [m^4] over the outline of space 0 (from the tip of
    tooth 0 to the tip of tooth 1, counter-clockwise) at rotation 0, about the gear centre;
    the tip lands, at constant radius, add nothing."""
    from gearpump.lp.mesh_cells import torque_moments

    tooth = tpl.tooth[gear]
    polar = np.arctan2(tooth[:, 1], tooth[:, 0])
    pitch = 2 * math.pi / tpl.pair.teeth[gear]
    path = np.vstack([tooth[polar >= 0.0], _rotate(tooth[polar <= 0.0], pitch)])
    return torque_moments(path)


_TEMPLATES: dict = {}


def _rotations(tables, pair, frames):
    from gearpump.kinematics.analysis import with_minimum_backlash
    from gearpump.kinematics.mesh_frame import build_templates

    key = repr(sorted(pair.to_dict().items()))
    if key not in _TEMPLATES:
        _TEMPLATES.clear()
        _TEMPLATES[key] = build_templates(with_minimum_backlash(pair), flank_points=20)
    tpl = _TEMPLATES[key]
    theta = np.asarray(frames) * tables.step
    rot1 = theta
    rot2 = np.array([math.pi + tpl.gear2_angle(float(t)) for t in theta])
    return tpl, rot1, rot2


def gear_loads(sol, pair, method: str = "CM", hydromechanical_efficiency: float = 1.0) -> dict:
    """Forces and torques on both gears over the mesh cycle of an LP solution.

    Returns arrays ``force`` (n, 2 gears, 2) [N] and ``torque`` (n, 2) [N m] of the
    pressure, ``axial_force`` (n, 2) [N] and ``tilting_torque`` (n, 2, 2) [N m] (helical),
    the mesh force ``mesh_force`` (n, 2, 2) [N] (:func:`mesh_forces`), its axial part
    ``mesh_axial_force`` and tilting ``mesh_tilting_torque``, and the totals
    ``net_axial_force`` and ``net_tilting_torque`` (pressure + mesh).
    """
    if method not in ("CM", "PM1", "PM2"):
        raise ValueError(f"unknown load method {method!r}")
    if method == "PM2":
        return _pm2(sol, pair, hydromechanical_efficiency)
    net, tables = sol.network, sol.tables
    n = tables.n_steps
    z1, z2 = tables.teeth
    zs = (z1, z2)
    zc = z1 + z2
    frames = np.arange(n)
    ns = net.n_slices
    force_sl = np.zeros((n, ns, 2, 2))
    torque_sl = np.zeros((n, ns, 2))
    moment_sl = np.zeros((n, ns, 2, 2))      # int r dT per slice and gear [N m^2]
    centres = ((0.0, 0.0), (pair.center_distance, 0.0))
    gear_of = np.array([0] * z1 + [1] * z2)
    local_of = np.concatenate([np.arange(z1), np.arange(z2)])
    for sl in range(ns):
        force = force_sl[:, sl]
        torque = torque_sl[:, sl]
        moment = moment_sl[:, sl]
        shift = _slice_shift(sol, sl)
        frame_t = (frames + shift) % n
        cyc = (frames + shift) // n
        col = np.where(gear_of[None, :] == 0, (local_of[None, :] + cyc[:, None]) % z1,
                       z1 + (local_of[None, :] - cyc[:, None]) % z2)
        b_l = net.slice_width[sl]
        p_state = sol.pressures[:, sl * zc:(sl + 1) * zc]          # (n, Zc) by state label
        p_col = np.empty_like(p_state)                              # by transverse column
        np.put_along_axis(p_col, col, p_state, axis=1)
        tpl, rot1, rot2 = _rotations(tables, pair, frame_t)
        rots = (rot1, rot2)
        lens = tpl.lens_half_angle
        window = tables.in_window[frame_t] if method == "CM" else np.zeros((n, zc), bool)
        if method == "CM":
            infl = tables.load[frame_t]                              # (n, Zc, 2, 3)
            force += b_l * np.einsum("iq,iqgk->igk", np.where(window, p_col, 0.0), infl[..., :2])
            torque += b_l * np.einsum("iq,iqg->ig", np.where(window, p_col, 0.0), infl[..., 2])
            moment += b_l * np.einsum("iq,iqgk->igk", np.where(window, p_col, 0.0), infl[..., 3:5])
        for g in (0, 1):
            z = zs[g]
            p_ang = 2 * math.pi / z
            ra = pair.tip_radius[g]
            psi = float(pair.half_thickness_angle(g, ra))
            cols = np.arange(z) + (0 if g == 0 else z1)
            rot = rots[g][:, None]
            s = np.arange(z)[None, :]
            # spaces outside the window: their tip-to-tip chord
            fx, fy = _chord(centres[g], ra, rot + s * p_ang + psi, rot + (s + 1) * p_ang - psi)
            pc = p_col[:, cols]
            free = ~window[:, cols]
            force[:, g, 0] += b_l * np.sum(np.where(free, pc * fx, 0.0), axis=1)
            force[:, g, 1] += b_l * np.sum(np.where(free, pc * fy, 0.0), axis=1)
            m0 = _rotate(_space_moment(tpl, g), rot + s * p_ang)              # (n, z, 2)
            moment[:, g] += b_l * np.sum(np.where(free, pc, 0.0)[..., None] * m0, axis=1)
            # tip lands (tooth k between spaces k-1 and k), the part outside the other tip
            # circle, at the mean pressure of the two sides
            p_land = 0.5 * (pc + np.roll(pc, 1, axis=1))
            centre_ang = 0.0 if g == 0 else math.pi
            d = (rot + s * p_ang - centre_ang + math.pi) % (2 * math.pi) - math.pi
            lo, hi = d - psi, d + psi
            pieces = ([(lo, hi)] if method == "PM1"     # PM1: the whole land, everywhere
                      else [(lo, np.minimum(hi, -lens[g])), (np.maximum(lo, lens[g]), hi)])
            for u, v in pieces:
                ok = v > u
                fx, fy = _chord(centres[g], ra, centre_ang + u, centre_ang + v)
                force[:, g, 0] += b_l * np.sum(np.where(ok, p_land * fx, 0.0), axis=1)
                force[:, g, 1] += b_l * np.sum(np.where(ok, p_land * fy, 0.0), axis=1)
    if method == "PM1":
        dp = sol.outlet_pressure - sol.inlet_pressure
        for g, sense in ((0, -1.0), (1, 1.0)):
            rw = pair.operating_pitch_radius[g]
            # the pressure torque resists the rotation of each gear
            torque_sl[:, :, g] = (sense * dp * net.slice_width[:, None].T
                                  * (pair.tip_radius[g] ** 2 - rw ** 2) / 2)
    force = force_sl.sum(axis=1)
    torque = torque_sl.sum(axis=1)
    f_mesh, _ = mesh_forces(pair, torque, hydromechanical_efficiency=hydromechanical_efficiency)
    out = {"force": force, "torque": torque, "force_slices": force_sl,
           "torque_slices": torque_sl, "mesh_force": f_mesh, "method": method}
    out.update(helical_loads(pair, force_sl, torque, moment_sl.sum(axis=1), f_mesh))
    return out


def helical_loads(pair, force_slices, torque, torque_moment, mesh_force) -> dict:
    """Axial forces [N] (n, 2) and tilting torques [N m] (n, 2, 2) of a helical pair about
    each gear centre at mid-face (thesis §3.5 is missing: derived here; zero for spur gears).

    - **Pressure, axial.** The toothed surfaces are helicoids, invariant under the screw
      motion (rotation :math:`\\delta\\varphi`, axial shift :math:`\\delta z = \\delta\\varphi
      \\,r/\\tan\\beta`), so the local normal obeys :math:`n_z = -(\\tan\\beta/r)(\\mathbf r
      \\times\\mathbf n)_z` and the axial force density is that of the torque:
      :math:`dF_z = \\mp(\\tan\\beta/r)\\,dT_z` (gear 1 -, gear 2 +, opposite hands), so
      :math:`F_z = \\mp T_z\\tan\\beta/r`, with :math:`r, \\beta` at the reference pitch circle.
    - **Pressure, tilting.** The slice forces at their axial positions :math:`\\zeta_l`,
      :math:`T_x = -\\sum\\zeta_l F_{y,l}`, :math:`T_y = \\sum\\zeta_l F_{x,l}` (the x and y
      components of :math:`\\mathbf r\\times\\mathbf F`, z along the axis), plus the moments
      of the axial-force density, :math:`\\int y\\,dF_z` and :math:`-\\int x\\,dF_z`, that is
      :math:`\\mp(\\tan\\beta/r)\\int\\mathbf r\\,dT_z` (``torque_moment`` (n, 2, 2) [N m^2]).
    - **Mesh.** The same identity on the mesh torque :math:`T_m = (\\mathbf P - \\mathbf O)\\times
      \\mathbf F_m` gives :math:`F_a = \\mp T_m\\tan\\beta/r = F_m\\tan\\beta_b` in size
      (:math:`r_b/r = \\cos\\alpha_t`), equal and opposite on the two gears. It acts at the
      pitch point P, the mesh force spread evenly over the face (no tilting from its
      transverse part).
    - **Net**: pressure + mesh. On gear 1 it is the shaft-torque thrust
      :math:`T_{shaft}\\tan\\beta/r_1`; on gear 2 only its drag share is left.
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


def mesh_forces(pair, torque, speed: float = 1.0, hydromechanical_efficiency: float = 1.0):
    """Mesh force on (gear 1, gear 2) [N], (n, 2, 2), and its size along +u on gear 2 [N].

    Moment balance of the driven gear (thesis Eqn 35): :math:`T_{p,2} + T_{d,2} +
    F_m\\,(\\mathbf r_c - \\mathbf O_2)\\times\\hat{\\mathbf u} = 0`. Without friction
    (:math:`\\eta_{HM} = 1`) this is Eqn 40. With friction the shaft torque follows from the
    power balance, :math:`T_{shaft}\\,\\eta_{HM}\\,\\omega_1 = -(T_{p,1}\\omega_1 +
    T_{p,2}\\omega_2)` (Eqn 38), and the drag power :math:`(1-\\eta_{HM})T_{shaft}\\omega_1` is
    shared equally by the two gears, which is the thesis's :math:`T_d^{(1)} = T_d^{(2)}` for
    identical gears (Eqn 36) and avoids the :math:`r_1 - r_2` of Eqn 39 for
    :math:`\\tau \\ne 1`. Torques counter-clockwise positive; gear 2 turns clockwise.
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


def double_contact(sol, pair) -> np.ndarray:
    """(n,) True where two tooth pairs are in contact (a trapped volume exists), spur frames."""
    from gearpump.kinematics.mesh_frame import contact_points

    tpl, rot1, _ = _rotations(sol.tables, pair, np.arange(sol.tables.n_steps))
    return np.array([len(contact_points(tpl, float(t))) >= 2 for t in rot1])


def _pm2(sol, pair, hydromechanical_efficiency) -> dict:
    """PM2 (thesis §3.4.4, its ref. [16]): the mesh is accounted for only while two contacts
    define a trapped volume (CM there); with a single contact, PM1."""
    cm = gear_loads(sol, pair, "CM", hydromechanical_efficiency)
    pm1 = gear_loads(sol, pair, "PM1", hydromechanical_efficiency)
    two = double_contact(sol, pair)
    out = {}
    for key in ("force", "torque", "axial_force", "tilting_torque", "force_slices",
                "torque_slices", "mesh_force", "mesh_axial_force", "mesh_tilting_torque",
                "net_axial_force", "net_tilting_torque"):
        mask = two.reshape((-1,) + (1,) * (cm[key].ndim - 1))
        out[key] = np.where(mask, cm[key], pm1[key])
    out["method"] = "PM2"
    return out


def _slice_shift(sol, sl):
    shifts = getattr(sol, "slice_shifts", None)
    return 0 if shifts is None else int(shifts[sl])
