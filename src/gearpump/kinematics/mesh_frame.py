r"""One frame of the meshing gear pair as planar regions (transverse section).

At a driving-gear angle the fluid region near the mesh is

.. math:: F = (S_1 \cup S_2) \setminus (B_1 \cup B_2 \cup \text{seals})

where :math:`S_i` is the sector of gear *i*'s tip circle that spans the teeth near the mesh,
:math:`B_i` the solid gear (exact involute + trochoid outline) and the seals are discs of
sub-micrometre radius at the contact points, which close the chord gaps of the polygonal
flanks exactly where the true flanks touch. Polygon booleans use shapely (GEOS).

The tooth spaces are divided by the *meshing boundary*: the common chord of the two tip
circles (their radical axis). Each point of the fluid belongs to exactly one tooth space, so
the space volumes of both gears add up to the fluid volume, and on gear 1's side of the chord
the part of gear 2's tip disc lies inside gear 1's tip disc.

Connected components of :math:`F` classify the fluid: components touching the outer boundary
of :math:`D_1 \cup D_2` are open to a chamber (outlet side y < 0, inlet side y > 0 in the pump
frame); components that do not are the trapped volume(s).

Lengths [m], areas [m^2], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon

from gearpump.geometry.gear_pair import GearPair
from gearpump.geometry.outline import tooth_outline

#: [m] and [-] of m_n, the smaller: tip lands lie just outside the tip-disc polygon (no slivers)
_TIP_INFLATION, _TIP_INFLATION_PER_MODULE = 5e-8, 5e-5


def _rot(points, angle):
    c, s = math.cos(angle), math.sin(angle)
    return points @ np.array([[c, s], [-s, c]])


def _sector(centre, radius, a0, a1, max_step=2e-3):
    n = max(8, int(math.ceil(abs(a1 - a0) / max_step)) + 1)
    ang = np.linspace(a0, a1, n)
    pts = np.column_stack([centre[0] + radius * np.cos(ang), centre[1] + radius * np.sin(ang)])
    return Polygon(np.vstack([[centre], pts]))


@dataclass(frozen=True)
class MeshTemplates:
    """Everything about the pair that does not change from frame to frame.

    Attributes
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    tooth : tuple of ndarray, shape (n, 2)
        Outline of tooth 0 of each gear [m], gear frames, tip lands inflated by < 0.05 um.
    flank_upper : tuple of ndarray, shape (n, 2)
        Upper flank (with the fillet) of tooth 0 of each gear [m].
    teeth1, teeth2 : tuple of int
        Tooth indices of gear 1 and gear 2 kept near the mesh.
    chord_x : float
        x of the common chord of the tip circles [m].
    cusp_y : float
        abs(y) of the tip-circle intersections [m].
    seal_radius : float
        Radius of the sealing discs at the contact points [m].
    psi_w : tuple of float
        Half-thickness angles at the operating pitch radii [rad].
    double_flank : bool
        Whether both flanks are in contact (never, by construction; see the source).
    lens_half_angle : tuple of float
        Half-angle of the tip-circle overlap seen from each centre [rad].
    """

    pair: GearPair
    tooth: tuple[np.ndarray, np.ndarray]        # tooth-0 outlines, gear frames
    flank_upper: tuple[np.ndarray, np.ndarray]  # upper flank (incl. fillet) of tooth 0
    teeth1: tuple[int, ...]                     # gear-1 tooth indices kept near the mesh
    teeth2: tuple[int, ...]
    chord_x: float                              # x of the common chord of the tip circles
    cusp_y: float                               # |y| of the tip-circle intersections
    seal_radius: float                          # [m]
    psi_w: tuple[float, float]                  # half-thickness angles at r_w
    double_flank: bool                          # zero backlash: both flanks in contact
    lens_half_angle: tuple[float, float]        # half-angle of the tip-circle overlap [rad]

    def gear2_angle(self, theta1):
        r"""Return the rotation of gear 2 at a driving-gear angle.

        :math:`\theta_2 = -(z_1/z_2)(\theta_1 + \psi_{w1}) - \psi_{w2}` (conjugate action at the
        pitch point; tooth 0 of gear 2 is centred at :math:`\pi + \theta_2` about :math:`O_2`).

        Parameters
        ----------
        theta1 : float
            Driving-gear angle [rad].

        Returns
        -------
        float
            :math:`\theta_2` [rad].
        """
        z1, z2 = self.pair.teeth
        return -(z1 / z2) * (theta1 + self.psi_w[0]) - self.psi_w[1]


def build_templates(pair: GearPair, flank_points: int = 120, fillet_points: int = 40,
                    window_pitches: float = 1.6) -> MeshTemplates:
    r"""Precompute tooth outlines, the teeth kept near the mesh and the sealing radius.

    The sealing radius is three times the largest chord sag of the polygonal involute,
    :math:`(r_b u_a \Delta u)^2 / (8 r_b u)` with the involute curvature radius :math:`r_b u`
    (Litvin & Fuentes ch. 10), plus 1 nm at most.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    flank_points, fillet_points : int
        Points per involute flank and per fillet [-].
    window_pitches : float
        Angular pitches kept on each side of the tip-circle overlap [-].

    Returns
    -------
    MeshTemplates
        The frame-independent data.
    """
    z1, z2 = pair.teeth
    a = pair.center_distance
    ra1, ra2 = pair.tip_radius
    tip_points = 32
    inflation = min(_TIP_INFLATION, _TIP_INFLATION_PER_MODULE * pair.normal_module)
    kw = dict(flank_points=flank_points, fillet_points=fillet_points, tip_points=tip_points)
    outlines = []
    for g in (0, 1):
        t = tooth_outline(pair, g, **kw)
        r = np.hypot(t[:, 0], t[:, 1])
        ra = pair.tip_radius[g]
        on_tip = r >= ra * (1 - 1e-12)
        t[on_tip] *= ((ra + inflation) / r[on_tip])[:, None]
        outlines.append(t)
    uppers = tuple(o[len(o) // 2:] for o in outlines)
    x_c = (a * a + ra1 * ra1 - ra2 * ra2) / (2 * a)
    y_c = math.sqrt(max(ra1 * ra1 - x_c * x_c, 0.0))
    phi1 = math.atan2(y_c, x_c)
    phi2 = math.atan2(y_c, a - x_c)
    p1, p2 = 2 * math.pi / z1, 2 * math.pi / z2
    k_max = int(math.ceil(phi1 / p1 + window_pitches))
    j_max = int(math.ceil(phi2 / p2 + window_pitches))
    teeth1 = tuple(range(-k_max - 1, k_max + 1))
    teeth2 = tuple(range(-j_max - 1, j_max + 1))
    # chord sag of the involute polygon bounds the gap at a contact; the seal must span it.
    # Involute curvature radius at radius r is sqrt(r^2 - r_b^2) (>= its value at the SAP).
    sags = []
    for g in (0, 1):
        rb = pair.base_radius[g]
        u_a = math.sqrt(pair.tip_radius[g] ** 2 - rb ** 2) / rb
        u_s = math.sqrt(max(pair.start_of_active_profile_radius[g] ** 2 - rb ** 2, 0.0)) / rb
        u_f = math.sqrt(max(pair.form_radius[g] ** 2 - rb ** 2, 0.0)) / rb
        du = (u_a - u_f) / (flank_points - 1)
        # arc length of one segment ~ rb u du; curvature radius rb u (u >= u_s)
        u = max(u_s, 1e-6)
        sags.append((rb * u_a * du) ** 2 / (8.0 * rb * u))
    sag = max(sags)
    seal = 3.0 * sag + min(1e-9, 1e-6 * pair.normal_module)
    psi_w = (float(pair.half_thickness_angle(0, pair.operating_pitch_radius[0])),
             float(pair.half_thickness_angle(1, pair.operating_pitch_radius[1])))
    # Coast flanks never seal: zero backlash is treated as the limit of vanishing backlash
    # (single-flank contact), which is what ideal relief grooves and real pumps see.
    double_flank = False
    return MeshTemplates(pair=pair, tooth=(outlines[0], outlines[1]), flank_upper=uppers,
                         teeth1=teeth1, teeth2=teeth2, chord_x=x_c, cusp_y=y_c,
                         seal_radius=seal, psi_w=psi_w, double_flank=double_flank,
                         lens_half_angle=(phi1, phi2))


def contact_points(tpl: MeshTemplates, theta1: float) -> np.ndarray:
    """Return the contact points on the path of contact at a driving-gear angle.

    Contacts are a base pitch apart on the line of action and lie on the path of contact,
    between its ends A and D (loaded flanks; also the coast flanks when the pair has zero backlash).

    Parameters
    ----------
    tpl : MeshTemplates
        The frame-independent data of the pair (:func:`build_templates`).
    theta1 : float
        Driving-gear angle [rad].

    Returns
    -------
    ndarray, shape (n, 2)
        Contact points [m], pump frame (O1 at the origin, O2 on +x).
    """
    pair = tpl.pair
    poc = pair.path_of_contact
    p = pair.base_pitch
    rb1 = pair.base_radius[0]
    s_a, s_d = poc["s_A"], poc["s_D"]
    pts = []
    s0 = poc["s_P"] + rb1 * (theta1 + tpl.psi_w[0])
    n_lo = math.ceil((s_a - s0) / p - 1e-12)
    n_hi = math.floor((s_d - s0) / p + 1e-12)
    for n in range(n_lo, n_hi + 1):
        pts.append(pair.point_on_line_of_action(s0 + n * p))
    if tpl.double_flank:
        aw = pair.operating_pressure_angle
        t1c = np.array([rb1 * math.cos(aw), rb1 * math.sin(aw)])
        dc = np.array([math.sin(aw), -math.cos(aw)])
        s0c = poc["s_P"] - rb1 * (theta1 - tpl.psi_w[0])
        n_lo = math.ceil((s_a - s0c) / p - 1e-12)
        n_hi = math.floor((s_d - s0c) / p + 1e-12)
        for n in range(n_lo, n_hi + 1):
            pts.append(t1c + (s0c + n * p) * dc)
    return np.array(pts).reshape(-1, 2)


def _body(tpl: MeshTemplates, gear: int, rotation: float, centre) -> Polygon:
    z = tpl.pair.teeth[gear]
    teeth = tpl.teeth1 if gear == 0 else tpl.teeth2
    pitch = 2 * math.pi / z
    tooth = tpl.tooth[gear]
    parts = [_rot(tooth, rotation + k * pitch) for k in teeth]
    end = _rot(tooth[:1], rotation + (teeth[-1] + 1) * pitch)
    ring = np.vstack(parts + [end, [[0.0, 0.0]]]) + np.asarray(centre)
    return Polygon(ring)


@dataclass(frozen=True)
class FrameRegions:
    """Planar regions of one frame (for plotting and analysis).

    Attributes
    ----------
    fluid : shapely geometry
        Fluid region :math:`F` near the mesh [m].
    body1, body2 : Polygon
        Solid outlines of the teeth of each gear near the mesh [m].
    contacts : ndarray, shape (n, 2)
        Contact points [m].
    rotation1, rotation2 : float
        Rotations of tooth 0 of gear 1 (about O1) and of gear 2 (about O2) [rad].
    """

    fluid: object
    body1: Polygon
    body2: Polygon
    contacts: np.ndarray
    rotation1: float
    rotation2: float


def frame_regions(tpl: MeshTemplates, theta1: float) -> FrameRegions:
    r"""Build the fluid region at a driving-gear angle.

    :math:`F = (S_1 \cup S_2) \setminus (B_1 \cup B_2 \cup \text{seals})` (module docstring).

    Parameters
    ----------
    tpl : MeshTemplates
        The frame-independent data of the pair (:func:`build_templates`).
    theta1 : float
        Driving-gear angle [rad].

    Returns
    -------
    FrameRegions
        Fluid, solid bodies [m] and contact points [m] of the frame.
    """
    pair = tpl.pair
    a = pair.center_distance
    z1, z2 = pair.teeth
    rot2 = math.pi + tpl.gear2_angle(theta1)
    b1 = _body(tpl, 0, theta1, (0.0, 0.0))
    b2 = _body(tpl, 1, rot2, (a, 0.0))
    p1, p2 = 2 * math.pi / z1, 2 * math.pi / z2
    s1 = _sector((0.0, 0.0), pair.tip_radius[0], theta1 + tpl.teeth1[0] * p1,
                 theta1 + tpl.teeth1[-1] * p1)
    s2 = _sector((a, 0.0), pair.tip_radius[1], rot2 + tpl.teeth2[0] * p2,
                 rot2 + tpl.teeth2[-1] * p2)
    contacts = contact_points(tpl, theta1)
    solids = [b1, b2] + [Point(*c).buffer(tpl.seal_radius, quad_segs=4) for c in contacts]
    fluid = shapely.difference(shapely.union(s1, s2), shapely.union_all(solids))
    return FrameRegions(fluid=fluid, body1=b1, body2=b2, contacts=contacts,
                        rotation1=theta1, rotation2=rot2)


def space_pieces(tpl: MeshTemplates, regions: FrameRegions):
    """Areas [m^2] of the tooth spaces near the mesh, keyed by space index.

    Gear-1 space k lies between teeth k and k+1; gear-2 space j between teeth j and j+1.
    The spaces are cut at the common chord of the tip circles, so the areas of both gears add
    up to the fluid area.

    Parameters
    ----------
    tpl : MeshTemplates
        The frame-independent data of the pair (:func:`build_templates`).
    regions : FrameRegions
        The frame's regions (:func:`frame_regions`).

    Returns
    -------
    tuple of dict
        ``({k: area}, {j: area})`` for gear 1 and gear 2 [m^2] (transverse section).
    """
    pair = tpl.pair
    a = pair.center_distance
    z1, z2 = pair.teeth
    p1, p2 = 2 * math.pi / z1, 2 * math.pi / z2
    big = 4 * (pair.tip_radius[0] + pair.tip_radius[1] + a)
    half1 = shapely.box(-big, -big, tpl.chord_x, big)
    half2 = shapely.box(tpl.chord_x, -big, big, big)
    margin1 = tpl.lens_half_angle[0] + 0.5 * p1
    margin2 = tpl.lens_half_angle[1] + 0.5 * p2
    polys1, keys1, polys2, keys2 = [], [], [], []
    for k in tpl.teeth1[:-1]:
        mid = _wrap(regions.rotation1 + (k + 0.5) * p1)
        if abs(mid) > margin1:
            continue  # a full space, far from the mesh
        sec = _sector((0.0, 0.0), pair.tip_radius[0] * 1.001, regions.rotation1 + k * p1,
                      regions.rotation1 + (k + 1) * p1)
        polys1.append(shapely.intersection(sec, half1))
        keys1.append(k)
    for j in tpl.teeth2[:-1]:
        mid = _wrap(regions.rotation2 + (j + 0.5) * p2 - math.pi)
        if abs(mid) > margin2:
            continue
        sec = _sector((a, 0.0), pair.tip_radius[1] * 1.001, regions.rotation2 + j * p2,
                      regions.rotation2 + (j + 1) * p2)
        polys2.append(shapely.intersection(sec, half2))
        keys2.append(j)
    fl = regions.fluid
    a1 = shapely.area(shapely.intersection(fl, np.array(polys1, dtype=object)))
    a2 = shapely.area(shapely.intersection(fl, np.array(polys2, dtype=object)))
    return dict(zip(keys1, a1)), dict(zip(keys2, a2))


def _wrap(angle):
    return (angle + math.pi) % (2 * math.pi) - math.pi


@dataclass(frozen=True)
class FluidComponents:
    """Classification of the fluid components of a frame.

    Attributes
    ----------
    outlet_area, inlet_area : float
        Area of the components open to the outlet side (y < 0) and the inlet side [m^2].
    trapped_areas : tuple of float
        Areas of the enclosed (trapped) components [m^2].
    trapped_centroids : tuple of (float, float)
        Their centroids [m].
    """

    outlet_area: float                 # open components on the outlet side [m^2]
    inlet_area: float                  # open components on the inlet side [m^2]
    trapped_areas: tuple[float, ...]   # enclosed components [m^2]
    trapped_centroids: tuple[tuple[float, float], ...]


def classify_components(tpl: MeshTemplates, regions: FrameRegions,
                        tolerance: float = 1e-7) -> FluidComponents:
    r"""Split the fluid into outlet-open, inlet-open and trapped components.

    A component is open when its outline reaches a tip circle outside the other gear's tip
    disc, i.e. the outer boundary of :math:`D_1 \cup D_2`.

    Parameters
    ----------
    tpl : MeshTemplates
        The frame-independent data of the pair (:func:`build_templates`).
    regions : FrameRegions
        The frame's regions (:func:`frame_regions`).
    tolerance : float
        Distance within which a point lies on a tip circle [m].

    Returns
    -------
    FluidComponents
        Areas [m^2] and centroids [m] of the components.
    """
    geoms = shapely.get_parts(regions.fluid)
    areas = shapely.area(geoms)
    pair = tpl.pair
    ra1, ra2 = pair.tip_radius
    a = pair.center_distance
    open_flags = []
    for g in geoms:
        xy = np.asarray(g.exterior.coords)
        r1 = np.hypot(xy[:, 0], xy[:, 1])
        r2 = np.hypot(xy[:, 0] - a, xy[:, 1])
        on1 = (r1 > ra1 - tolerance) & (r2 > ra2 + tolerance)
        on2 = (r2 > ra2 - tolerance) & (r1 > ra1 + tolerance)
        open_flags.append(bool(np.any(on1 | on2)))
    dist = np.where(open_flags, 0.0, 1.0)
    cent = shapely.centroid(geoms)
    cy = shapely.get_y(cent)
    cx = shapely.get_x(cent)
    out_a = in_a = 0.0
    trapped, tc = [], []
    floor = 1e-14 * tpl.pair.normal_module ** 2 * 1e6
    for area, d, x, y in zip(areas, dist, cx, cy):
        if area < floor:
            continue
        if d > tolerance:
            trapped.append(float(area))
            tc.append((float(x), float(y)))
        elif y < 0:
            out_a += float(area)
        else:
            in_a += float(area)
    return FluidComponents(outlet_area=out_a, inlet_area=in_a, trapped_areas=tuple(trapped),
                           trapped_centroids=tuple(tc))


def flank_gaps(tpl: MeshTemplates, regions: FrameRegions):
    """Return the minimum distances between the meshing flanks (thesis Figs 25-26).

    One entry per gear-1 tooth space with a gear-2 tooth inside it.

    For each such space returns ``(k, j, d_lead, K_or_H_lead, d_trail, K_or_H_trail)``: the
    shortest distance [m] from gear-2 tooth *j* to the upper flank of gear-1 tooth *k* (the
    loaded flank) and to the lower flank of tooth *k+1*, each with its pair of end points
    (on gear 1, on gear 2). The near-zero one is the contact point K, the other the
    minimum-distance point H.

    Parameters
    ----------
    tpl : MeshTemplates
        The frame-independent data of the pair (:func:`build_templates`).
    regions : FrameRegions
        The frame's regions (:func:`frame_regions`).

    Returns
    -------
    list of tuple
        ``(k, j, d_lead, points_lead, d_trail, points_trail)``: distances [m] and end points
        (ndarray, shape (2, 2), [m]).
    """
    pair = tpl.pair
    a = pair.center_distance
    z1, z2 = pair.teeth
    p1, p2 = 2 * math.pi / z1, 2 * math.pi / z2
    out = []
    upper = tpl.flank_upper[0]
    lower = upper[::-1] * np.array([1.0, -1.0])
    x_lim = tpl.chord_x
    for j in tpl.teeth2:
        ang2 = regions.rotation2 + j * p2
        tip = np.array([a + pair.tip_radius[1] * math.cos(ang2),
                        pair.tip_radius[1] * math.sin(ang2)])
        if tip[0] > x_lim and np.hypot(*tip) > pair.tip_radius[0]:
            continue  # this gear-2 tooth is not inside gear 1's tip circle
        ang_about_o1 = math.atan2(tip[1], tip[0])
        k = math.floor((ang_about_o1 - regions.rotation1) / p1)
        tooth2 = LineString(_rot(tpl.tooth[1], ang2) + np.array([a, 0.0]))
        f_lead = LineString(_rot(upper, regions.rotation1 + k * p1))
        f_trail = LineString(_rot(lower, regions.rotation1 + (k + 1) * p1))
        l1 = shapely.shortest_line(f_lead, tooth2)
        l2 = shapely.shortest_line(f_trail, tooth2)
        c1 = np.asarray(l1.coords)
        c2 = np.asarray(l2.coords)
        out.append((k, j, float(l1.length), c1, float(l2.length), c2))
    return out
