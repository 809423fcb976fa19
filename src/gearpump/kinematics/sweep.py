r"""Sweep the transverse mesh frame over one mesh cycle and assemble per-revolution curves.

Spur pairs need one transverse section; helical pairs are cut into axial slices, each the
spur section turned by :math:`\zeta\tan\beta / r_1` (:math:`\zeta` axial position of the
slice centre), rounded to the angular grid. Because every tooth pair is identical, one mesh
cycle (:math:`2\pi/z_1`) of frames gives the curves of every tooth space over a revolution.

Numerical kinematic flow (independent of the closed form): between frames *n* and *n+1* the
outlet-connected fluid changes by :math:`\Delta A_{out}` (open outlet-side components, plus
trapped pockets while they shrink: ideal relief grooves), and

.. math:: Q_{n+1/2} = -\,b\,\omega_1\,\frac{\Delta A_{out}}{\Delta\theta}

The same is done for the inlet side; the two must agree (conservation of the fluid area).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from tqdm import tqdm

from gearpump.errors import KinematicsError
from gearpump.geometry.gear_pair import GearPair
from gearpump.kinematics.mesh_frame import (
    build_templates,
    classify_components,
    flank_gaps,
    frame_regions,
    space_pieces,
)


@dataclass(frozen=True)
class TransverseCycle:
    r"""Per-unit-facewidth results of one mesh cycle of a transverse section.

    Arrays over ``n_steps`` frames :math:`\theta_n = n\Delta\theta` unless stated.

    Attributes
    ----------
    step : float
        Angular step :math:`\Delta\theta` [rad] of the driving gear.
    n_steps : int
        Frames per mesh cycle.
    space_curve1 : ndarray
        (z1 n,) area [m^2] of gear-1 space 0 against :math:`\theta_1 = m\Delta\theta`.
    space_curve2 : ndarray
        (z2 n,) area [m^2] of gear-2 space 0 against :math:`\theta_1 = m\Delta\theta`.
    trapped_area : ndarray
        (n,) total trapped area [m^2].
    trapped_count : ndarray
        (n,) number of enclosed pockets [-].
    outlet_rate : ndarray
        (n,) :math:`-\mathrm{d}A_{out}/\mathrm{d}\theta` [m^2/rad] at the midpoints n+1/2.
    inlet_rate : ndarray
        (n,) :math:`\mathrm{d}A_{in}/\mathrm{d}\theta` [m^2/rad] at the midpoints.
    pocket_minima : tuple
        Minimum area [m^2] of every trapped pocket over its life.
    space_full1 : float
        Area [m^2] of a gear-1 space away from the mesh.
    space_full2 : float
        Area [m^2] of a gear-2 space away from the mesh.
    min_flank_gap : ndarray
        (n,) smallest non-contact flank gap [m] in the mesh.
    point_k : ndarray
        (n, 2) contact point K [m] of the space nearest the pitch point.
    point_h : ndarray
        (n, 2, 2) minimum-distance points H [m] (on gear 1, on gear 2).
    contact_count : ndarray
        (n,) number of loaded-flank contacts [-].
    """

    step: float
    n_steps: int
    space_curve1: np.ndarray      # (z1*n,) area of gear-1 space 0 vs theta1 = m*step
    space_curve2: np.ndarray      # (z2*n,) area of gear-2 space 0 vs theta1 = m*step
    trapped_area: np.ndarray      # (n,) total trapped area
    trapped_count: np.ndarray     # (n,) number of enclosed pockets
    outlet_rate: np.ndarray       # (n,) -dA_out/dtheta at midpoints (n+1/2)
    inlet_rate: np.ndarray        # (n,)  dA_in/dtheta at midpoints
    pocket_minima: tuple          # minima of every trapped pocket over its life [m^2]
    space_full1: float
    space_full2: float
    min_flank_gap: np.ndarray     # (n,) smallest non-contact flank gap in the mesh
    point_k: np.ndarray           # (n, 2) contact point K of the space nearest the pitch point
    point_h: np.ndarray           # (n, 2, 2) min-distance points H (on gear 1, on gear 2)
    contact_count: np.ndarray     # (n,) loaded-flank contacts


def check_double_contact_resolved(pair: GearPair, step: float, requested_step: float) -> None:
    r"""Refuse a step that cannot see the two-contact phase of the mesh cycle.

    Two teeth are in contact for :math:`(\varepsilon_\alpha - 1)\,2\pi/z_1` of driving-gear
    rotation per cycle; a step longer than half of that can miss the trapped pocket and the
    hand-over of the sealing contact (displacement 20-35 % off at
    :math:`\varepsilon_\alpha = 1.001`-1.02 and 0.5 deg, 17 % for undercut 13/13 and 10/9
    pairs with 1.06 and 1.5 steps per window; within 1e-3 from two steps per window).
    Undercut pairs, whose contact ratio is cut on the shortened flank, reach such values.

    Parameters
    ----------
    pair : GearPair
        The gear pair (its contact ratio and tooth numbers).
    step : float
        The step [rad] the sweep would use.
    requested_step : float
        The step [rad] asked for, shown in the refusal.

    Raises
    ------
    KinematicsError
        Field ``angular_step``: the step is longer than half the two-contact window.
    """
    window = (pair.transverse_contact_ratio - 1.0) * 2.0 * math.pi / pair.teeth[0]
    if step > 0.5 * window:
        raise KinematicsError(
            "angular_step", f"{math.degrees(requested_step):.4g} deg",
            f"too coarse for this pair: two teeth share the load for only "
            f"{math.degrees(window):.3g} deg per mesh cycle (contact ratio "
            f"{pair.transverse_contact_ratio:.4f}); use a step of at most half of that, "
            f"{math.degrees(0.5 * window):.3g} deg")


def sweep_mesh_cycle(pair: GearPair, angular_step: float, flank_points: int = 120,
                     progress: bool = False) -> TransverseCycle:
    r"""Sweep the transverse mesh frame over one mesh cycle (module docstring).

    The step is the mesh cycle :math:`2\pi/z_1` divided into a whole number (at least 8) of
    frames, nearest to ``angular_step``.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    angular_step : float
        Requested driving-gear step [rad].
    flank_points : int
        Points per flank of the outline templates.
    progress : bool
        Show a progress bar.

    Returns
    -------
    TransverseCycle
        The per-unit-facewidth curves of the cycle.

    Raises
    ------
    KinematicsError
        Field ``angular_step``: too coarse to see the two-contact phase.
    """
    z1, z2 = pair.teeth
    pitch = 2 * math.pi / z1
    n = max(8, int(round(pitch / angular_step)))
    step = pitch / n
    check_double_contact_resolved(pair, step, angular_step)
    tpl = build_templates(pair, flank_points=flank_points)
    curve1 = np.full(z1 * n, np.nan)
    curve2 = np.full(z2 * n, np.nan)
    out_area = np.zeros(n + 1)
    in_area = np.zeros(n + 1)
    pockets = []
    trapped = np.zeros(n)
    tcount = np.zeros(n, dtype=int)
    gaps = np.full(n, np.nan)
    pk = np.full((n, 2), np.nan)
    ph = np.full((n, 2, 2), np.nan)
    ccount = np.zeros(n, dtype=int)
    p_point = pair.path_of_contact["P"]
    frames = range(n + 1)
    for i in tqdm(frames, disable=not progress, desc="kinematics", unit="frame", leave=False):
        theta = i * step
        reg = frame_regions(tpl, theta)
        comp = classify_components(tpl, reg)
        out_area[i], in_area[i] = comp.outlet_area, comp.inlet_area
        pockets.append(list(zip(comp.trapped_areas, comp.trapped_centroids)))
        if i == n:
            break
        trapped[i] = sum(comp.trapped_areas)
        tcount[i] = len(comp.trapped_areas)
        a1, a2 = space_pieces(tpl, reg)
        for k, area in a1.items():
            curve1[(i + k * n) % (z1 * n)] = area
        for j, area in a2.items():
            curve2[(i - j * n) % (z2 * n)] = area
        fg = flank_gaps(tpl, reg)
        ccount[i] = int(np.sum([(d1 < tpl.seal_radius) for _, _, d1, _, _, _ in fg]))
        best = None
        for _, _, d1, c1, d2, c2 in fg:
            if d1 <= d2:
                k_pts, h_pts, h = c1, c2, d2
            else:
                k_pts, h_pts, h = c2, c1, d1
            dist_p = np.hypot(*(k_pts[0] - p_point))
            if best is None or dist_p < best[0]:
                best = (dist_p, k_pts, h_pts)
            gaps[i] = h if np.isnan(gaps[i]) else min(gaps[i], h)
        if best is not None:
            pk[i] = best[1][0]
            ph[i] = best[2]
    # every space far from the mesh is full
    full1 = float(np.nanmax(curve1))
    full2 = float(np.nanmax(curve2))
    curve1 = np.where(np.isnan(curve1), full1, curve1)
    curve2 = np.where(np.isnan(curve2), full2, curve2)
    # flow from the outlet / inlet components, trapped pockets by ideal grooves
    outlet_rate = np.zeros(n)
    inlet_rate = np.zeros(n)
    tracks = []  # each: list of areas
    starts = {}  # pocket index at frame 0 -> its track
    active = {}
    for i in range(n):
        prev, nxt = pockets[i], pockets[i + 1]
        d_out = out_area[i + 1] - out_area[i]
        d_in = in_area[i + 1] - in_area[i]
        used = set()
        new_active = {}
        for pi, (area0, c0) in enumerate(prev):
            best, bj = None, None
            for nj, (_area1, c1) in enumerate(nxt):
                if nj in used:
                    continue
                dist = math.hypot(c1[0] - c0[0], c1[1] - c0[1])
                if best is None or dist < best:
                    best, bj = dist, nj
            if bj is not None and best < pair.normal_module:
                used.add(bj)
                area1 = nxt[bj][0]
                if area1 < area0:
                    d_out += area1 - area0
                else:
                    d_in += area1 - area0
                track = active.get(pi)
                if track is None:
                    track = [area0]
                    tracks.append(track)
                    if i == 0:
                        starts[pi] = track
                track.append(area1)
                new_active[bj] = track
            else:
                d_in -= area0  # pocket opened to the inlet between the frames
        for nj, (area1, _) in enumerate(nxt):
            if nj not in used:
                d_out += area1  # pocket split off the outlet between the frames
        active = new_active
        outlet_rate[i] = -d_out / step
        inlet_rate[i] = d_in / step
    # Frame n is frame 0 one tooth later. A pocket alive across the cycle boundary continues in
    # the track that starts at frame 0 at the same place (matched by centroid). Chaining the
    # tracks this way closes them into loops, one loop per pocket life (a life can span
    # several cycles when eps_alpha > 2), and each loop has one minimum per cycle.
    parent = list(range(len(tracks)))

    def root(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    index = {id(t): i for i, t in enumerate(tracks)}
    for nj, track in active.items():
        c_end = pockets[n][nj][1]
        for pi, first in starts.items():
            c0 = pockets[0][pi][1]
            if math.hypot(c_end[0] - c0[0], c_end[1] - c0[1]) < pair.normal_module:
                parent[root(index[id(track)])] = root(index[id(first)])
                break
    loops = {}
    for i, t in enumerate(tracks):
        if len(t) > 1:
            r = root(i)
            loops[r] = min(loops.get(r, math.inf), min(t))
    minima = tuple(loops.values())
    return TransverseCycle(step=step, n_steps=n, space_curve1=curve1, space_curve2=curve2,
                           trapped_area=trapped, trapped_count=tcount, outlet_rate=outlet_rate,
                           inlet_rate=inlet_rate, pocket_minima=minima, space_full1=full1,
                           space_full2=full2, min_flank_gap=gaps, point_k=pk, point_h=ph,
                           contact_count=ccount)


def slice_shifts(pair: GearPair, n_slices: int, step: float) -> np.ndarray:
    r"""Return the grid shifts of the transverse sections of equal axial slices.

    Each slice is the spur section turned by :math:`\zeta\tan\beta / r_1` at its centre
    :math:`\zeta`, rounded to the angular grid.

    Parameters
    ----------
    pair : GearPair
        The gear pair (helix angle, facewidth, pitch radius).
    n_slices : int
        Number of equal axial slices.
    step : float
        Angular step [rad] of the grid.

    Returns
    -------
    ndarray
        Integer shifts [frames], one per slice (a single 0 for spur pairs or one slice).
    """
    if pair.helix_angle == 0.0 or n_slices <= 1:
        return np.zeros(1, dtype=int)
    zeta = (np.arange(n_slices) + 0.5) / n_slices * pair.facewidth
    phase = zeta * math.tan(pair.helix_angle) / pair.pitch_radius[0]
    return np.rint(phase / step).astype(int)
