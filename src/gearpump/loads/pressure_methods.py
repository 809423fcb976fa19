r"""Pressure force and torque on both gears from the LP pressures (thesis §3.4).

The methods CM, PM1 and PM2, registered in :data:`LOAD_METHODS` with their validity ranges.

**CM (current method).** The pressure of every control volume acts on the part of the gear
outline that bounds it. In the mesh those parts run between the points the thesis names
(tip edge L, contact K, chord M, minimum distance H, root R, Eqns 41-67): the CV division of
:mod:`gearpump.lp.mesh_cells` is bounded by exactly these points. A uniform pressure on an
open piece of outline from :math:`\mathbf s` to :math:`\mathbf e` (counter-clockwise round the
gear) gives :math:`\mathbf F = p\,b\,(-(e_y - s_y), e_x - s_x)` and
:math:`T = p\,b\,(|\mathbf e - \mathbf O|^2 - |\mathbf s - \mathbf O|^2)/2`, so the load is
linear in the CV pressures with influence coefficients tabulated per frame
(:class:`~gearpump.lp.tables.CycleTables` ``load``). Away from the mesh a space acts on its
tip-to-tip chord; each tip land outside the other gear's tip circle carries the mean of the
pressures on its two sides (linear pressure in the tip gap, Eqn 30).

**PM2** (thesis §3.4.4, its ref. [16]): CM while two contacts define a trapped volume, PM1
while a single contact exists.

**PM1** (thesis §3.4.4, after its ref. [17]): the mesh is ignored. Every space acts on its
tip-to-tip chord over the whole revolution (Eqn 41), and the torque is that of the
inlet-outlet pressure difference alone, :math:`T = \Delta P\,b\,(r_a^2 - r_w^2)/2`.

The methods read a :class:`~gearpump.loads.inputs.LoadInputs`; :func:`gear_loads` is the
convenience entry from an LP solution (one adapter, :func:`~gearpump.loads.inputs.load_inputs`).
Forces [N] on each gear in the pump frame (x along the line of centres, y towards the
inlet, z = x × y along the axes), torques [N m] about each gear centre, positive
counter-clockwise.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from gearpump.errors import InputError
from gearpump.loads.helical import helical_loads
from gearpump.loads.inputs import LoadInputs, _rotate, load_inputs
from gearpump.loads.mesh_force import mesh_forces

#: the keys of every method's result that are arrays over the frames
LOAD_ARRAYS = ("force", "torque", "axial_force", "tilting_torque", "force_slices",
               "torque_slices", "mesh_force", "mesh_axial_force", "mesh_tilting_torque",
               "net_axial_force", "net_tilting_torque")


class LoadMethodError(InputError):
    """A load method asked for outside its validity range, or one that does not exist.

    The key is ``method``, the value the method's name, the rule its range.

    Parameters
    ----------
    method : str
        The method's name.
    rule : str
        Why it is refused.
    """

    def __init__(self, method: str, rule: str):
        super().__init__("method", method, rule)

    def __reduce__(self):
        """Pickle by the method's name and the rule."""
        return (type(self), (self.value, self.rule))


def _chord(centre, radius, a0, a1):
    """Influence (F per p b) of a uniform pressure on an arc from polar angle a0 to a1."""
    sx, sy = centre[0] + radius * np.cos(a0), centre[1] + radius * np.sin(a0)
    ex, ey = centre[0] + radius * np.cos(a1), centre[1] + radius * np.sin(a1)
    return -(ey - sy), ex - sx


def _pressure_loads(inp: LoadInputs, method: str) -> dict:
    """CM or PM1 (``method``) over the mesh cycle: see the module docstring."""
    pair = inp.pair
    n = inp.n_steps
    z1, z2 = pair.teeth
    zs = (z1, z2)
    zc = z1 + z2
    frames = np.arange(n)
    ns = inp.n_slices
    force_sl = np.zeros((n, ns, 2, 2))
    torque_sl = np.zeros((n, ns, 2))
    moment_sl = np.zeros((n, ns, 2, 2))      # int r dT per slice and gear [N m^2]
    centres = ((0.0, 0.0), (pair.center_distance, 0.0))
    gear_of = np.array([0] * z1 + [1] * z2)
    local_of = np.concatenate([np.arange(z1), np.arange(z2)])
    lens = inp.lens_half_angle
    for sl in range(ns):
        force = force_sl[:, sl]
        torque = torque_sl[:, sl]
        moment = moment_sl[:, sl]
        shift = inp.slice_shifts[sl]
        frame_t = (frames + shift) % n
        cyc = (frames + shift) // n
        col = np.where(gear_of[None, :] == 0, (local_of[None, :] + cyc[:, None]) % z1,
                       z1 + (local_of[None, :] - cyc[:, None]) % z2)
        b_l = inp.slice_width[sl]
        p_state = inp.pressures[:, sl * zc:(sl + 1) * zc]          # (n, Zc) by state label
        p_col = np.empty_like(p_state)                              # by transverse column
        np.put_along_axis(p_col, col, p_state, axis=1)
        rots = (inp.rotation[frame_t, 0], inp.rotation[frame_t, 1])
        window = inp.in_window[frame_t] if method == "CM" else np.zeros((n, zc), bool)
        if method == "CM":
            infl = inp.influence[frame_t]                            # (n, Zc, 2, 5)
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
            m0 = _rotate(inp.space_moment[g], rot + s * p_ang)               # (n, z, 2)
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
        dp = inp.outlet_pressure - inp.inlet_pressure
        for g, sense in ((0, -1.0), (1, 1.0)):
            rw = pair.operating_pitch_radius[g]
            # the pressure torque resists the rotation of each gear
            torque_sl[:, :, g] = (sense * dp * inp.slice_width[:, None].T
                                  * (pair.tip_radius[g] ** 2 - rw ** 2) / 2)
    force = force_sl.sum(axis=1)
    torque = torque_sl.sum(axis=1)
    f_mesh, _ = mesh_forces(pair, torque,
                            hydromechanical_efficiency=inp.hydromechanical_efficiency)
    out = {"force": force, "torque": torque, "force_slices": force_sl,
           "torque_slices": torque_sl, "mesh_force": f_mesh, "method": method}
    out.update(helical_loads(pair, force_sl, torque, moment_sl.sum(axis=1), f_mesh))
    return out


def current_method(inp: LoadInputs) -> dict:
    """Return the CM loads: every CV's pressure on its own stretch of outline (thesis §3.4).

    Thesis Eqns 41-67: the outline pieces between the points L, K, M, H, R of the mesh (module
    docstring).

    Parameters
    ----------
    inp : LoadInputs
        The CV pressures, influence tables and rotations over the mesh cycle.

    Returns
    -------
    dict
        Arrays over the n frames: ``force`` (n, 2 gears, 2) [N] and ``torque`` (n, 2) [N m] of
        the pressure, per slice ``force_slices`` and ``torque_slices``, ``axial_force`` (n, 2)
        [N] and ``tilting_torque`` (n, 2, 2) [N m] (helical), the mesh force ``mesh_force``
        (n, 2, 2) [N] (:func:`~gearpump.loads.mesh_force.mesh_forces`), its axial part
        ``mesh_axial_force`` and tilting ``mesh_tilting_torque``, the totals
        ``net_axial_force`` and ``net_tilting_torque`` (pressure + mesh), and ``method``.
    """
    return _pressure_loads(inp, "CM")


def pm1(inp: LoadInputs) -> dict:
    r"""Return the PM1 loads (thesis §3.4.4, after its ref. [17]): the mesh is ignored.

    Every space acts on its tip-to-tip chord (Eqn 41); the torque is
    :math:`T = \Delta P\,b\,(r_a^2 - r_w^2)/2`.

    Parameters
    ----------
    inp : LoadInputs
        The CV pressures, influence tables and rotations over the mesh cycle.

    Returns
    -------
    dict
        Arrays over the n frames: ``force`` (n, 2 gears, 2) [N] and ``torque`` (n, 2) [N m] of
        the pressure, per slice ``force_slices`` and ``torque_slices``, ``axial_force`` (n, 2)
        [N] and ``tilting_torque`` (n, 2, 2) [N m] (helical), the mesh force ``mesh_force``
        (n, 2, 2) [N] (:func:`~gearpump.loads.mesh_force.mesh_forces`), its axial part
        ``mesh_axial_force`` and tilting ``mesh_tilting_torque``, the totals
        ``net_axial_force`` and ``net_tilting_torque`` (pressure + mesh), and ``method``.
    """
    return _pressure_loads(inp, "PM1")


def pm2(inp: LoadInputs) -> dict:
    """Return the PM2 loads (thesis §3.4.4, its ref. [16]).

    The mesh is accounted for only while two contacts define a trapped volume (CM there);
    with a single contact, PM1.

    Parameters
    ----------
    inp : LoadInputs
        The CV pressures, influence tables and rotations over the mesh cycle.

    Returns
    -------
    dict
        Arrays over the n frames: ``force`` (n, 2 gears, 2) [N] and ``torque`` (n, 2) [N m] of
        the pressure, per slice ``force_slices`` and ``torque_slices``, ``axial_force`` (n, 2)
        [N] and ``tilting_torque`` (n, 2, 2) [N m] (helical), the mesh force ``mesh_force``
        (n, 2, 2) [N] (:func:`~gearpump.loads.mesh_force.mesh_forces`), its axial part
        ``mesh_axial_force`` and tilting ``mesh_tilting_torque``, the totals
        ``net_axial_force`` and ``net_tilting_torque`` (pressure + mesh), and ``method``.
    """
    cm, single = _pressure_loads(inp, "CM"), _pressure_loads(inp, "PM1")
    two = inp.double_contact
    out = {}
    for key in LOAD_ARRAYS:
        mask = two.reshape((-1,) + (1,) * (cm[key].ndim - 1))
        out[key] = np.where(mask, cm[key], single[key])
    out["method"] = "PM2"
    return out


def _needs_cv_division(inp: LoadInputs) -> str | None:
    if inp.influence is None or inp.in_window is None:
        return "needs the LP control-volume division of the mesh (its influence tables)"
    if inp.influence.shape[0] != inp.n_steps:
        return (f"needs influence tables at the {inp.n_steps} frames of the pressures, "
                f"got {inp.influence.shape[0]}")
    return None


def _any_pair(inp: LoadInputs) -> str | None:
    return None


def _one_or_two_pairs(inp: LoadInputs) -> str | None:
    eps = inp.pair.transverse_contact_ratio
    if not 1.0 <= eps < 2.0:
        return (f"needs a transverse contact ratio in [1, 2) (one or two tooth pairs in "
                f"contact), the pair has {eps:.4g}; use CM")
    return _needs_cv_division(inp)


@dataclass(frozen=True)
class LoadMethod:
    """A registered pressure-load method.

    Attributes
    ----------
    name : str
        The method's name (``CM``, ``PM1``, ``PM2``).
    description : str
        One line on what it does.
    section : str
        The thesis section (and equations) it implements.
    validity : str
        Its validity range in words.
    compute : callable
        The function of a :class:`LoadInputs` that computes it.
    out_of_range : callable
        The check of a :class:`LoadInputs` that returns why it is out of range (None when in
        range).
    """

    name: str
    description: str
    section: str
    validity: str
    compute: Callable[[LoadInputs], dict]
    out_of_range: Callable[[LoadInputs], str | None]

    def __call__(self, inp: LoadInputs) -> dict:
        """Return the loads of ``inp``, refusing it outside the validity range.

        Parameters
        ----------
        inp : LoadInputs
            The inputs of the method.

        Returns
        -------
        dict
            The loads (keys as :func:`current_method`).

        Raises
        ------
        LoadMethodError
            When ``inp`` is out of the method's validity range.
        """
        reason = self.out_of_range(inp)
        if reason is not None:
            raise LoadMethodError(self.name, f"the {self.name} load method {reason}")
        return self.compute(inp)


#: the pressure-load methods by name (the CLI's and the API's ``method``)
LOAD_METHODS: dict[str, LoadMethod] = {m.name: m for m in (
    LoadMethod("CM", "every control volume's pressure on its own stretch of outline",
               "§3.4 (Eqns 41-67)", "any contact ratio; needs the LP control-volume division",
               current_method, _needs_cv_division),
    LoadMethod("PM1", "the mesh ignored: each space on its tip chord, torque from the inlet-"
               "outlet difference", "§3.4.4 (ref. [17])", "any contact ratio (ignores the mesh)",
               pm1, _any_pair),
    LoadMethod("PM2", "CM while two contacts trap a volume, PM1 with one contact",
               "§3.4.4 (ref. [16])", "transverse contact ratio in [1, 2); needs the LP "
               "control-volume division", pm2, _one_or_two_pairs),
)}


def load_method(name: str) -> LoadMethod:
    """Return the registered load method ``name``.

    Parameters
    ----------
    name : str
        ``CM``, ``PM1`` or ``PM2`` (the keys of :data:`LOAD_METHODS`).

    Returns
    -------
    LoadMethod
        The registered method.

    Raises
    ------
    LoadMethodError
        For an unknown name, naming the known ones.
    """
    if name not in LOAD_METHODS:
        raise LoadMethodError(name, "unknown load method: must be one of "
                              + ", ".join(LOAD_METHODS))
    return LOAD_METHODS[name]


def gear_loads(sol, pair, method: str = "CM", hydromechanical_efficiency: float = 1.0) -> dict:
    """Return the forces and torques on both gears over the mesh cycle of an LP solution (§3.4).

    Parameters
    ----------
    sol : LPSolution
        The LP solution (:func:`~gearpump.loads.inputs.load_inputs` reads it).
    pair : GearPair
        The gear pair.
    method : str
        The registered load method (``CM``, ``PM1``, ``PM2``).
    hydromechanical_efficiency : float
        Hydromechanical efficiency [-] of the mesh-force balance.

    Returns
    -------
    dict
        Arrays over the n frames: ``force`` (n, 2 gears, 2) [N] and ``torque`` (n, 2) [N m] of
        the pressure, per slice ``force_slices`` and ``torque_slices``, ``axial_force`` (n, 2)
        [N] and ``tilting_torque`` (n, 2, 2) [N m] (helical), the mesh force ``mesh_force``
        (n, 2, 2) [N] (:func:`~gearpump.loads.mesh_force.mesh_forces`), its axial part
        ``mesh_axial_force`` and tilting ``mesh_tilting_torque``, the totals
        ``net_axial_force`` and ``net_tilting_torque`` (pressure + mesh), and ``method``.
    """
    chosen = load_method(method)
    return chosen(load_inputs(sol, pair, hydromechanical_efficiency))


def double_contact(sol, pair) -> np.ndarray:
    """Tell at which frames two tooth pairs are in contact (a trapped volume exists).

    Parameters
    ----------
    sol : LPSolution
        The LP solution (its frames).
    pair : GearPair
        The gear pair.

    Returns
    -------
    ndarray
        Flags (n,) [-]: True where two tooth pairs touch (spur frames).
    """
    return load_inputs(sol, pair).double_contact
