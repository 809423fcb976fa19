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

Forces [N] on each gear in the pump frame (x along the line of centres, y towards the
inlet), torques [N m] about each gear centre, positive counter-clockwise.
"""

from __future__ import annotations

import math

import numpy as np


def _chord(centre, radius, a0, a1):
    """Influence (F per p b) of a uniform pressure on an arc from polar angle a0 to a1."""
    sx, sy = centre[0] + radius * np.cos(a0), centre[1] + radius * np.sin(a0)
    ex, ey = centre[0] + radius * np.cos(a1), centre[1] + radius * np.sin(a1)
    return -(ey - sy), ex - sx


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


def gear_loads(sol, pair, method: str = "CM") -> dict:
    """Forces and torques on both gears over the mesh cycle of an LP solution.

    Returns arrays ``force`` (n, 2 gears, 2) [N] and ``torque`` (n, 2) [N m].
    """
    if method not in ("CM", "PM1", "PM2"):
        raise ValueError(f"unknown load method {method!r}")
    if method == "PM2":
        return _pm2(sol, pair)
    net, tables = sol.network, sol.tables
    n = tables.n_steps
    z1, z2 = tables.teeth
    zs = (z1, z2)
    zc = z1 + z2
    frames = np.arange(n)
    ns = net.n_slices
    force_sl = np.zeros((n, ns, 2, 2))
    torque_sl = np.zeros((n, ns, 2))
    centres = ((0.0, 0.0), (pair.center_distance, 0.0))
    gear_of = np.array([0] * z1 + [1] * z2)
    local_of = np.concatenate([np.arange(z1), np.arange(z2)])
    for sl in range(ns):
        force = force_sl[:, sl]
        torque = torque_sl[:, sl]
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
    # helical gears (thesis §3.5, derived): the toothed surfaces are helicoids, invariant under
    # a screw motion (rotation d phi with axial shift dz = d phi r / tan beta), so the pressure
    # does no work on it: T_z d phi + F_z dz = 0, i.e. F_z = -T_z tan(beta)/r for gear 1 and
    # +T_z tan(beta)/r for gear 2 (opposite hand). Tilting torques about the mid-face centre
    # from the slice forces at their axial positions zeta: T_x = sum zeta F_y, T_y = -sum zeta F_x
    # (the moments of the axial force distribution about x and y are not included).
    beta = pair.helix_angle
    axial = np.zeros((n, 2))
    tilt = np.zeros((n, 2, 2))
    if beta != 0.0:
        for g, sense in ((0, -1.0), (1, 1.0)):
            axial[:, g] = sense * torque[:, g] * math.tan(beta) / pair.pitch_radius[g]
        zeta = (np.arange(ns) + 0.5) / ns * pair.facewidth - 0.5 * pair.facewidth
        tilt[:, :, 0] = np.einsum("l,ilg->ig", zeta, force_sl[..., 1])
        tilt[:, :, 1] = -np.einsum("l,ilg->ig", zeta, force_sl[..., 0])
    return {"force": force, "torque": torque, "axial_force": axial, "tilting_torque": tilt,
            "force_slices": force_sl, "torque_slices": torque_sl, "method": method}


def double_contact(sol, pair) -> np.ndarray:
    """(n,) True where two tooth pairs are in contact (a trapped volume exists), spur frames."""
    from gearpump.kinematics.mesh_frame import contact_points

    tpl, rot1, _ = _rotations(sol.tables, pair, np.arange(sol.tables.n_steps))
    return np.array([len(contact_points(tpl, float(t))) >= 2 for t in rot1])


def _pm2(sol, pair) -> dict:
    """PM2 (thesis §3.4.4, its ref. [16]): the mesh is accounted for only while two contacts
    define a trapped volume (CM there); with a single contact, PM1."""
    cm = gear_loads(sol, pair, "CM")
    pm1 = gear_loads(sol, pair, "PM1")
    two = double_contact(sol, pair)
    out = {}
    for key in ("force", "torque", "axial_force", "tilting_torque", "force_slices",
                "torque_slices"):
        mask = two.reshape((-1,) + (1,) * (cm[key].ndim - 1))
        out[key] = np.where(mask, cm[key], pm1[key])
    out["method"] = "PM2"
    return out


def _slice_shift(sol, sl):
    shifts = getattr(sol, "slice_shifts", None)
    return 0 if shifts is None else int(shifts[sl])
