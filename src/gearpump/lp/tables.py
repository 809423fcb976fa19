r"""Geometry pre-processing of the LP model: tables over one mesh cycle (thesis §3.2).

All teeth are alike, so one mesh cycle :math:`2\pi/z_1` of transverse frames holds the
geometry of every control volume (CV): after a cycle, space *k* of gear 1 stands where
space *k+1* stood at its start, and space *j* of gear 2 where *j-1* stood. The solver
relabels the CVs at the end of each cycle and reuses the same tables.

Per frame *i* (driving-gear angle :math:`i\Delta\vartheta`), for every CV *q* (gear-1
spaces first, then gear-2 spaces, in the frame's local numbering):

- ``area``: transverse area [m^2] (:mod:`gearpump.lp.mesh_cells` in the mesh; the full
  space elsewhere);
- ``port_outlet``, ``port_inlet``: tip-circle length open to the casing ports [m];
- ``groove_outlet``, ``groove_inlet``: overlap with the relief grooves on one plate [m^2];
- ``covered_arc``: length of the space's tip opening under the bore [m] (the clearance
  layer above it belongs to the CV);
- ``tip_sealed``: length of the tip land of the tooth on the space's leading side that lies
  under the bore [m], and ``tip_angle``, its angle from the line of centres [rad];
- ``links``: mesh connections ``(q_a, q_b, width [m], kind, equivalent radius [m])``, kind 0
  throat (radius of the two flanks at its ends), 1 interface (radius 0);
- ``jump``: the V_var hand-over, the change of area [m^2] when the set of cutting throats
  changes between frame *i* and *i+1* (zero sum).

Lengths [m], areas [m^2], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np
from tqdm import tqdm

from gearpump.budget import check_time
from gearpump.geometry.gear_pair import GearPair
from gearpump.kinematics.analysis import with_minimum_backlash
from gearpump.kinematics.mesh_frame import build_templates
from gearpump.kinematics.sweep import check_double_contact_resolved
from gearpump.lp.mesh_cells import analyse_frame, port_arcs


@dataclass(frozen=True)
class CycleTables:
    r"""Geometry of every CV over one mesh cycle (thesis §3.2; see the module docstring).

    Frame *i* is the driving-gear angle :math:`i\,\Delta\vartheta`: the geometry is
    "calculated and stored at a fixed angular step", the angular domain of thesis Eqn 27.
    Z = z1 + z2 CVs (gear-1 spaces first), at most M connections per frame; transverse
    quantities, per unit facewidth where they are areas of flow.

    Attributes
    ----------
    step : float
        Angular step of the frames [rad], :math:`2\pi/(z_1 n)`.
    n_steps : int
        Frames per mesh cycle n [-].
    teeth : tuple of int
        Teeth (z1, z2) [-] of the driving and the driven gear.
    area : ndarray
        Transverse area of each CV (n, Z) [m^2].
    port_outlet : ndarray
        Tip-circle length of each CV open to the outlet port (n, Z) [m].
    port_inlet : ndarray
        The same for the inlet port (n, Z) [m].
    groove_outlet : ndarray
        Overlap of each CV with the outlet relief groove on one plate (n, Z) [m^2].
    groove_inlet : ndarray
        The same for the inlet relief groove (n, Z) [m^2].
    covered_arc : ndarray
        Length of each space's tip opening under the bore (n, Z) [m].
    tip_sealed : ndarray
        Length of the tip land on the space's leading side that lies under the bore (n, Z) [m].
    tip_angle : ndarray
        Angle of that tip land from the line of centres (n, Z) [rad].
    space_angle : ndarray
        Angle of each space's centre from the line of centres, positive towards the inlet
        (n, Z) [rad].
    link_a : ndarray
        First CV of each mesh connection (n, M) [-] (int; -1: unused).
    link_b : ndarray
        Second CV of each mesh connection (n, M) [-] (int).
    link_width : ndarray
        Width of each connection (n, M) [m]: the throat length or the interface length.
    link_kind : ndarray
        Kind of each connection (n, M) [-] (int): 0 throat, 1 interface.
    link_radius : ndarray
        Equivalent flank radius of a throat (n, M) [m] (0: interface),
        :func:`gearpump.lp.mesh_cells.throat_radius`.
    jump : ndarray
        The V_var hand-over of thesis Eqn 26 (n, Z) [m^2]: the change of area when the set of
        cutting throats changes between frames *i* and *i+1* (:func:`volume_jumps`).
    load : ndarray
        Load influence of each CV on each gear per unit pressure and facewidth
        (n, Z, 2, 5): force (x, y) [m], torque [m^2] and the two torque moments [m^3]
        (:func:`gearpump.lp.mesh_cells.torque_moments`); zero outside the mesh window.
    in_window : ndarray
        Flags (n, Z) [-] (bool): the CV was divided geometrically in this frame.
    min_throat : ndarray
        Smallest open throat of each frame (n,) [m] (nan when none).
    full_area : tuple of float
        Transverse area of a whole tooth space of each gear [m^2].
    tip_land : tuple of float
        Tip-land arc length of each gear [m].
    mid_thickness : tuple of float
        Tooth arc thickness at mid height of each gear [m].
    """

    step: float
    n_steps: int
    teeth: tuple[int, int]
    area: np.ndarray
    port_outlet: np.ndarray
    port_inlet: np.ndarray
    groove_outlet: np.ndarray
    groove_inlet: np.ndarray
    covered_arc: np.ndarray
    tip_sealed: np.ndarray
    tip_angle: np.ndarray
    space_angle: np.ndarray
    link_a: np.ndarray
    link_b: np.ndarray
    link_width: np.ndarray
    link_kind: np.ndarray
    link_radius: np.ndarray
    jump: np.ndarray
    load: np.ndarray
    in_window: np.ndarray
    min_throat: np.ndarray
    full_area: tuple[float, float]
    tip_land: tuple[float, float]
    mid_thickness: tuple[float, float]

    def to_arrays(self) -> dict:
        """Return the fields by name.

        Returns
        -------
        dict
            Field name -> value (the arrays themselves, not copies; units as in the class
            docstring).
        """
        return {f.name: getattr(self, f.name) for f in fields(self)}


def _interval_overlap(lo, hi, a, b):
    """Length of [lo, hi] ∩ [a, b] (arrays, angles unwrapped near each other)."""
    return np.maximum(0.0, np.minimum(hi, b) - np.maximum(lo, a))


def _from_centre_line(gear: int, polar):
    """Angle from the line of centres, positive towards the inlet (+y), in (-pi, pi]."""
    phi = polar if gear == 0 else math.pi - polar
    return (np.asarray(phi) + math.pi) % (2 * math.pi) - math.pi


def _analytic_openings(pair: GearPair, gear: int, centre_angle, lens, outlet_angle, inlet_angle):
    """Return the port-open and bore-covered tip-opening lengths [m] of the spaces.

    Spaces centred at polar angle ``centre_angle`` (arrays); ``lens``: half-angle of the
    tip-circle overlap.
    """
    z = pair.teeth[gear]
    ra = pair.tip_radius[gear]
    p = 2 * math.pi / z
    half_land = float(pair.half_thickness_angle(gear, ra))
    half_open = 0.5 * p - half_land
    phi = _from_centre_line(gear, centre_angle)
    lo, hi = phi - half_open, phi + half_open
    out = _interval_overlap(lo, hi, -outlet_angle, -lens) if outlet_angle > lens else 0 * phi
    inl = _interval_overlap(lo, hi, lens, inlet_angle) if inlet_angle > lens else 0 * phi
    in_lens = _interval_overlap(lo, hi, -lens, lens)
    sealed_lo, sealed_hi = max(inlet_angle, lens), 2 * math.pi - max(outlet_angle, lens)
    covered = _interval_overlap(np.mod(lo, 2 * math.pi), np.mod(lo, 2 * math.pi) + 2 * half_open,
                                sealed_lo, sealed_hi)
    covered = np.where(in_lens > 0, 0.0, covered)
    return ra * out, ra * inl, ra * covered


def _tip_sealing(pair: GearPair, gear: int, tooth_angle, lens, outlet_angle, inlet_angle):
    """Length [m] of the tip land under the bore, and the land angle from the centre line."""
    ra = pair.tip_radius[gear]
    half_land = float(pair.half_thickness_angle(gear, ra))
    phi = np.mod(_from_centre_line(gear, tooth_angle), 2 * math.pi)
    sealed_lo, sealed_hi = max(inlet_angle, lens), 2 * math.pi - max(outlet_angle, lens)
    sealed = _interval_overlap(phi - half_land, phi + half_land, sealed_lo, sealed_hi)
    return ra * sealed, phi


def relabel_next_cycle(values: np.ndarray, z1: int) -> np.ndarray:
    r"""Renumber CV values for the next mesh cycle.

    After one cycle :math:`2\pi/z_1` every space stands where its neighbour stood (module
    docstring): gear-1 space *k* becomes *k+1*, gear-2 space *j* becomes *j-1* (cyclically).

    Parameters
    ----------
    values : ndarray
        Values of the Z = z1 + z2 CVs on the last axis, this cycle's local numbering
        (gear-1 spaces first) [any units].
    z1 : int
        Teeth of the driving gear [-].

    Returns
    -------
    ndarray
        The same values in the next cycle's numbering [units of values] (a new array).
    """
    out = np.empty_like(values)
    out[..., :z1] = np.roll(values[..., :z1], 1, axis=-1)
    out[..., z1:] = np.roll(values[..., z1:], -1, axis=-1)
    return out


def relabel_previous_cycle(values: np.ndarray, z1: int) -> np.ndarray:
    """Renumber CV values for the previous mesh cycle, the inverse of :func:`relabel_next_cycle`.

    Parameters
    ----------
    values : ndarray
        Values of the Z = z1 + z2 CVs on the last axis [any units].
    z1 : int
        Teeth of the driving gear [-].

    Returns
    -------
    ndarray
        The same values in the previous cycle's numbering [units of values] (a new array).
    """
    out = np.empty_like(values)
    out[..., :z1] = np.roll(values[..., :z1], -1, axis=-1)
    out[..., z1:] = np.roll(values[..., z1:], 1, axis=-1)
    return out


def volume_jumps(area: np.ndarray, z1: int, threshold: float = 1e-3) -> np.ndarray:
    r"""Find the V_var hand-overs: discontinuities of the CV areas between frames *i* and *i+1*.

    A CV's division changes at discrete instants (a throat starts or stops cutting, a piece
    of an open segment changes owner), and its area jumps. With
    :math:`\Delta_i = A_{i+1}-A_i` the jump is the part of :math:`\Delta_i` that the
    neighbouring changes do not explain, :math:`J_i = \Delta_i - (\Delta_{i-1}+\Delta_{i+1})/2`,
    which is :math:`O(\Delta\vartheta^3 A''')` for a smooth area. Values below ``threshold``
    times the largest area are smooth and set to zero; the jumps of one transition are made
    to add up to zero (the fluid area of a frame does not jump). These are the
    :math:`V^{var}` terms of the continuity equation, thesis Eqn 26 (the thesis refers to
    its ref. [35], Vacca et al., §2.1, for the volume discontinuities of the meshing zone).

    Parameters
    ----------
    area : ndarray
        CV areas (n, Z) [m^2] over one cycle, local numbering; frames before and after the
        cycle are taken from it by :func:`relabel_next_cycle` and
        :func:`relabel_previous_cycle`.
    z1 : int
        Teeth of the driving gear [-].
    threshold : float
        Smallest jump kept, as a fraction of the largest area [-].

    Returns
    -------
    ndarray
        The jumps :math:`J_i` (n, Z) [m^2]; each frame's row adds up to zero.
    """
    n = area.shape[0]
    # frames -2, -1 and n, n+1 in this cycle's numbering
    ext = np.concatenate([relabel_next_cycle(area[-2:], z1), area,
                          relabel_previous_cycle(area[:2], z1)])
    delta = np.diff(ext, axis=0)          # frame i -> delta[i + 2] = A[i+1] - A[i]
    floor = threshold * float(np.max(area))
    jump = np.zeros_like(area)
    smooth = delta.copy()
    for _ in range(4 * n):
        residual = smooth[2:n + 2] - 0.5 * (smooth[1:n + 1] + smooth[3:n + 3])
        i, q = np.unravel_index(np.argmax(np.abs(residual)), residual.shape)
        if abs(residual[i, q]) <= floor:
            break
        jump[i, q] += residual[i, q]
        smooth[i + 2, q] -= residual[i, q]
        # the same transition seen from the neighbouring cycles
        if n + 2 + i < smooth.shape[0]:
            smooth[n + 2 + i, :] = relabel_previous_cycle(delta[i + 2] - jump[i], z1)
        if i >= n - 2:
            smooth[i + 2 - n, :] = relabel_next_cycle(delta[i + 2] - jump[i], z1)
    for i in np.flatnonzero(np.any(jump != 0.0, axis=1)):
        hit = jump[i] != 0.0
        jump[i, hit] -= jump[i, hit].sum() / hit.sum()
    return jump


def cycle_frames(driving_teeth: int, angular_step: float) -> int:
    r"""Return the frames per mesh cycle :math:`2\pi/z_1` for an angular step.

    Parameters
    ----------
    driving_teeth : int
        Teeth :math:`z_1` of the driving gear [-].
    angular_step : float
        The angular step asked for [rad].

    Returns
    -------
    int
        :math:`\max(8, \mathrm{round}(2\pi/(z_1\,\Delta\vartheta)))` [-].
    """
    return max(8, int(round(2 * math.pi / driving_teeth / angular_step)))


def _frames_chunk(job):
    tpl, arcs, grooves, thetas = job
    return [analyse_frame(tpl, t, arcs, grooves) for t in thetas]


def _all_frames(tpl, arcs, grooves, n, step, progress, workers):
    """Run the frame analyses in order, on ``workers`` processes.

    The caller chooses; inside a worker of a pool always one: pools never nest.
    """
    from gearpump.parallel import in_worker, map_in_processes

    thetas = [i * step for i in range(n)]
    workers = max(1, int(workers))
    if in_worker():
        workers = 1          # already a worker of a sweep: the cores are taken
    if workers <= 1 or n < 60:
        frames = []
        for i, t in enumerate(tqdm(thetas, disable=not progress, desc="LP geometry",
                                   unit="frame", leave=False)):
            check_time(f"LP table frame {i + 1} of {n}")
            frames.append(analyse_frame(tpl, t, arcs, grooves))
        return frames
    chunks = [thetas[k::workers * 4] for k in range(workers * 4)]
    out = [None] * n
    jobs = [(tpl, arcs, grooves, c) for c in chunks]
    results = map_in_processes(_frames_chunk, jobs, workers, progress=progress,
                               desc="LP geometry", unit="chunk")
    for k, result in enumerate(results):
        for j, cells in enumerate(result):
            out[k + j * workers * 4] = cells
    return out


def build_cycle_tables(pair: GearPair, outlet_angle: float, inlet_angle: float,
                       grooves: tuple | None, angular_step: float, flank_points: int = 120,
                       progress: bool = False, workers: int = 1) -> CycleTables:
    """Sweep one mesh cycle and tabulate the CV geometry (thesis §3.2, Figs 15-16).

    The pair is taken at its minimum backlash; each frame of the mesh window is divided into
    CVs by :func:`gearpump.lp.mesh_cells.analyse_frame`, the spaces outside it get their
    analytic port openings, and the V_var hand-overs (thesis Eqn 26) come from
    :func:`volume_jumps`.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    outlet_angle : float
        Angle of the outlet port's edge from the line of centres [rad].
    inlet_angle : float
        Angle of the inlet port's edge from the line of centres [rad].
    grooves : tuple or None
        (outlet polygon, inlet polygon) as shapely Polygons in the pump frame
        (coordinates [m]), or None.
    angular_step : float
        The angular step asked for [rad]; the tables use :func:`cycle_frames` frames.
    flank_points : int
        Points per involute flank [-].
    progress : bool
        Show a progress bar.
    workers : int
        Processes for the frame analyses (1: in this process, no pool); the CLI and the
        studies choose it, e.g. ``os.cpu_count()``.

    Returns
    -------
    CycleTables
        The CV geometry over one mesh cycle.

    Raises
    ------
    KinematicsError
        Field ``angular_step``: the step is too coarse to resolve the double contact.
    BudgetError
        Field ``max_time``, once the run's time budget is spent.
    """
    pair = with_minimum_backlash(pair)
    z1, z2 = pair.teeth
    zs = (z1, z2)
    big_z = z1 + z2
    pitch = 2 * math.pi / z1
    n = cycle_frames(z1, angular_step)
    step = pitch / n
    check_double_contact_resolved(pair, step, angular_step)
    tpl = build_templates(pair, flank_points=flank_points)
    arcs = port_arcs(tpl, outlet_angle, inlet_angle)
    lens = tpl.lens_half_angle
    area = np.full((n, big_z), np.nan)
    p_out = np.zeros((n, big_z))
    p_in = np.zeros((n, big_z))
    g_out = np.zeros((n, big_z))
    g_in = np.zeros((n, big_z))
    min_throat = np.full(n, np.nan)
    load = np.zeros((n, big_z, 2, 5))
    in_window = np.zeros((n, big_z), dtype=bool)
    links = []
    in_range = (set(s % z1 for s in tpl.teeth1[:-1]), set(s % z2 for s in tpl.teeth2[:-1]))

    def q_of(key):
        g, s = key
        return s % z1 if g == 0 else z1 + s % z2

    for i, cells in enumerate(_all_frames(tpl, arcs, grooves, n, step, progress, workers)):
        for key, value in cells.area.items():
            area[i, q_of(key)] = value
            in_window[i, q_of(key)] = True
        for key, value in cells.load.items():
            load[i, q_of(key)] += value
        for key, (lo, li) in cells.port_length.items():
            p_out[i, q_of(key)] = lo
            p_in[i, q_of(key)] = li
        for key, (ao, ai) in cells.groove_area.items():
            g_out[i, q_of(key)] = ao
            g_in[i, q_of(key)] = ai
        frame_links = [(q_of(a), q_of(b), w, 0, r_e) for a, b, w, r_e in cells.throats]
        frame_links += [(q_of(a), q_of(b), w, 1, 0.0) for a, b, w in cells.interfaces]
        links.append(frame_links)
        min_throat[i] = cells.min_throat
    full = []
    for g in (0, 1):
        block = area[:, :z1] if g == 0 else area[:, z1:]
        full.append(float(np.nanmax(block)))
    area[:, :z1] = np.where(np.isnan(area[:, :z1]), full[0], area[:, :z1])
    area[:, z1:] = np.where(np.isnan(area[:, z1:]), full[1], area[:, z1:])
    jump = volume_jumps(area, z1)
    # analytic openings of the spaces outside the frame window, and the bore layer of all
    theta = np.arange(n)[:, None] * step
    covered = np.zeros((n, big_z))
    tip_sealed = np.zeros((n, big_z))
    tip_angle = np.zeros((n, big_z))
    space_angle = np.zeros((n, big_z))
    for g in (0, 1):
        z = zs[g]
        p = 2 * math.pi / z
        s = np.arange(z)[None, :]
        cols = slice(0, z1) if g == 0 else slice(z1, big_z)
        rot = theta if g == 0 else math.pi + np.array(
            [tpl.gear2_angle(float(t)) for t in theta[:, 0]])[:, None]
        centre = rot + (s + 0.5) * p
        space_angle[:, cols] = _from_centre_line(g, centre)
        lo, li, cov = _analytic_openings(pair, g, centre, lens[g], outlet_angle, inlet_angle)
        outside = np.array([si not in in_range[g] for si in range(z)])[None, :]
        p_out[:, cols] = np.where(outside, lo, p_out[:, cols])
        p_in[:, cols] = np.where(outside, li, p_in[:, cols])
        covered[:, cols] = cov
        # the tooth on the leading side: gear 1 turns +angle (tooth s+1), gear 2 -angle (tooth s)
        lead = rot + (s + 1) * p if g == 0 else rot + s * p
        ts, ta = _tip_sealing(pair, g, lead, lens[g], outlet_angle, inlet_angle)
        tip_sealed[:, cols] = ts
        tip_angle[:, cols] = ta
    m = max(1, max(len(fl) for fl in links))
    la = np.full((n, m), -1, dtype=np.int64)
    lb = np.full((n, m), -1, dtype=np.int64)
    lw = np.zeros((n, m))
    lk = np.zeros((n, m), dtype=np.int64)
    lr = np.zeros((n, m))
    for i, fl in enumerate(links):
        for c, (a, b, w, kind, r_e) in enumerate(fl):
            la[i, c], lb[i, c], lw[i, c], lk[i, c], lr[i, c] = a, b, w, kind, r_e
    lands = tuple(2 * pair.tip_radius[g] * float(pair.half_thickness_angle(g, pair.tip_radius[g]))
                  for g in (0, 1))
    mids = []
    for g in (0, 1):
        r_mid = 0.5 * (pair.tip_radius[g] + pair.root_radius[g])
        r_eval = max(r_mid, pair.base_radius[g] * 1.0000001)
        mids.append(2 * r_mid * float(pair.half_thickness_angle(g, r_eval)))
    return CycleTables(step=step, n_steps=n, teeth=(z1, z2), area=area, port_outlet=p_out,
                       port_inlet=p_in, groove_outlet=g_out, groove_inlet=g_in,
                       covered_arc=covered, tip_sealed=tip_sealed, tip_angle=tip_angle,
                       space_angle=space_angle,
                       link_a=la, link_b=lb, link_width=lw, link_kind=lk, link_radius=lr,
                       jump=jump,
                       load=load, in_window=in_window,
                       min_throat=min_throat, full_area=(full[0], full[1]),
                       tip_land=(lands[0], lands[1]), mid_thickness=(mids[0], mids[1]))
