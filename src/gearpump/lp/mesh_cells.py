r"""Control volumes of the meshing zone in one transverse frame (thesis §3.2, Figs 15-16).

Every tooth space is one control volume (CV). Away from the mesh a CV is the space's sector
of the fluid. In the mesh the fluid is one meandering channel between the two gears; it is
cut by the *throats*, the lines of minimum distance between adjacent teeth of the two gears
(thesis: "the shape of the control volume is conventionally limited by the minimum distance
between the flanks of two meshing teeth", after Vacca et al. 2010). The channel segment
between two throats wraps round one tooth tip and contains the root of the tooth space that
tooth sits in: that segment is the space's CV. A segment that contains the roots of several
spaces (the open ends of the mesh) is divided by the common chord of the tip circles and
the space sectors, and a piece whose own space root lies elsewhere goes to the space beside
it whose root is in the segment. Each point of the fluid thus belongs to exactly one CV, and
a CV is always connected to its own root.

A throat becomes a cut when one of its two teeth has its tip inside the other gear's tip
circle. At that instant the division changes, and the volumes of the CVs involved jump by
amounts that add up to zero: the V_var of thesis Eqn 26. The jumps are found from the area
curves and handed over between the CVs (:func:`gearpump.lp.tables.volume_jumps`).

Connections found per frame (areas are per unit facewidth, i.e. lengths [m]):

- throat: the two CVs on either side of a cut throat, width = throat length, and the
  equivalent radius :math:`R_e = \rho_1\rho_2/(\rho_1+\rho_2)` of the two flanks at its
  ends (:func:`throat_radius`; the gap law of :mod:`gearpump.fluid.flow_laws`);
- interface: two CVs of one open segment that share a boundary, width = its length;
- port: CV boundary on a tip-circle arc inside a casing port (outside the other tip circle);
- relief groove: CV area overlapping a groove outline (a plate area [m^2]).

Pump frame, lengths [m], areas [m^2], angles [rad].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import LineString, Point, Polygon

from gearpump.kinematics.mesh_frame import MeshTemplates, _rot, _wrap, frame_regions

_CUT_HALF_WIDTH = 1e-10   # [m] the cut lines are removed as strips this wide
_SIDE_OFFSET = 2e-6       # [m] probe offset across a throat to find its two CVs


@dataclass(frozen=True)
class FrameCells:
    r"""CVs and connections of one frame; CV keys are ``(gear, local space index)``.

    Attributes
    ----------
    area : dict
        ``(g, s) -> transverse area [m^2]`` of each CV.
    throats : list
        ``((g, s), (g, s), width [m], equivalent radius [m])`` of each cut throat.
    interfaces : list
        ``((g, s), (g, s), length [m])`` of each shared boundary inside an open segment.
    port_length : dict
        ``(g, s) -> (outlet [m], inlet [m])``: CV boundary length on the port arcs.
    groove_area : dict
        ``(g, s) -> (outlet groove [m^2], inlet groove [m^2])``: overlap with the grooves
        (empty without grooves).
    min_throat : float
        Smallest open throat [m] (nan when none).
    load : dict
        ``(g, s) -> (2, 5)``: per gear, :math:`(a_x, a_y)` [m], :math:`a_T` [m^2] and the two
        torque moments [m^3] per unit pressure and facewidth, :math:`F = p\,b\,(a_x, a_y)`,
        :math:`T = p\,b\,a_T` (:func:`_load_influence`).
    """

    area: dict
    throats: list
    interfaces: list
    port_length: dict
    groove_area: dict
    min_throat: float
    load: dict = None


def _tooth_tip(tpl: MeshTemplates, gear: int, angle: float) -> np.ndarray:
    pair = tpl.pair
    centre = np.array([0.0, 0.0]) if gear == 0 else np.array([pair.center_distance, 0.0])
    ra = pair.tip_radius[gear]
    return centre + ra * np.array([math.cos(angle), math.sin(angle)])


def adjacent_tooth_pairs(tpl: MeshTemplates, theta1: float) -> set[tuple[int, int]]:
    """Find the tooth pairs that face each other across a throat that cuts the fluid.

    A throat cuts when one of its two teeth has its tip inside the other gear's tip circle
    (module docstring; the minimum-distance CV boundary of thesis §3.2 after Vacca et al.
    2010). Only teeth of the templates' window count.

    Parameters
    ----------
    tpl : MeshTemplates
        The mesh-frame templates of the pair.
    theta1 : float
        Driving-gear angle of the frame [rad].

    Returns
    -------
    set of tuple of int
        Pairs ``(k, j)`` [-] of a gear-1 tooth k and a gear-2 tooth j.
    """
    pair = tpl.pair
    a = pair.center_distance
    z1, z2 = pair.teeth
    p1, p2 = 2 * math.pi / z1, 2 * math.pi / z2
    rot2 = math.pi + tpl.gear2_angle(theta1)
    pairs = set()
    for j in tpl.teeth2:
        tip = _tooth_tip(tpl, 1, rot2 + j * p2)
        if math.hypot(*tip) < pair.tip_radius[0]:
            k = math.floor((math.atan2(tip[1], tip[0]) - theta1) / p1)
            pairs.update({(k, j), (k + 1, j)})
    for k in tpl.teeth1:
        tip = _tooth_tip(tpl, 0, theta1 + k * p1)
        if math.hypot(tip[0] - a, tip[1]) < pair.tip_radius[1]:
            j = math.floor((math.atan2(tip[1], tip[0] - a) - rot2) / p2)
            pairs.update({(k, j), (k, j + 1)})
    lo1, hi1 = tpl.teeth1[0], tpl.teeth1[-1]
    lo2, hi2 = tpl.teeth2[0], tpl.teeth2[-1]
    return {(k, j) for k, j in pairs if lo1 <= k <= hi1 and lo2 <= j <= hi2}


def _throat_lines(tpl: MeshTemplates, theta1: float, pairs) -> list:
    """Return ``(k, j, width, (p1, p2))`` for each tooth pair.

    The shortest line between the facing halves of the two tooth outlines (each half runs
    from the tip centre to the mid-space root).
    """
    pair = tpl.pair
    a = pair.center_distance
    z1, z2 = pair.teeth
    p1, p2 = 2 * math.pi / z1, 2 * math.pi / z2
    rot2 = math.pi + tpl.gear2_angle(theta1)
    r_w = pair.operating_pitch_radius[1]
    upper1, upper2 = tpl.flank_upper
    lower1 = upper1[::-1] * np.array([1.0, -1.0])
    lower2 = upper2[::-1] * np.array([1.0, -1.0])
    out = []
    for k, j in sorted(pairs):
        ang1 = theta1 + k * p1
        ang2 = rot2 + j * p2
        mid2 = np.array([a + r_w * math.cos(ang2), r_w * math.sin(ang2)])
        ahead = _wrap(math.atan2(mid2[1], mid2[0]) - ang1) > 0.0  # j on the +y side of k
        h1 = upper1 if ahead else lower1
        h2 = upper2 if ahead else lower2
        t1 = LineString(_rot(h1, ang1))
        t2 = LineString(_rot(h2, ang2) + np.array([a, 0.0]))
        line = shapely.shortest_line(t1, t2)
        c = np.asarray(line.coords)
        out.append((k, j, float(line.length), c))
    return out


def throat_radius(pair, ends) -> float:
    r"""Return the equivalent radius of the two flanks at the ends of a throat.

    :math:`R_e = \rho_1\rho_2/(\rho_1+\rho_2)`. The radius of curvature of an involute at
    radius r is its distance along the line of action from the base-circle tangent point,
    :math:`\rho = \sqrt{r^2 - r_b^2}` (Litvin & Fuentes, *Gear Geometry and Applied Theory*,
    2004, §10.3); an end on the fillet or the tip rounding is given the involute value at its
    radius (0 below the base circle). The gap law of :mod:`gearpump.fluid.flow_laws` reads it.

    Parameters
    ----------
    pair : GearPair
        The gear pair (centre distance [m], base radii [m]).
    ends : array_like
        The throat's two end points (2, 2) [m] in the pump frame, gear 1's end first.

    Returns
    -------
    float
        :math:`R_e` [m]; 0 when both ends lie on or below their base circles.
    """
    rho = []
    for g, centre in ((0, (0.0, 0.0)), (1, (pair.center_distance, 0.0))):
        r = math.hypot(ends[g][0] - centre[0], ends[g][1] - centre[1])
        rho.append(math.sqrt(max(r * r - pair.base_radius[g] ** 2, 0.0)))
    total = rho[0] + rho[1]
    return rho[0] * rho[1] / total if total > 0.0 else 0.0


def _space_sector(tpl: MeshTemplates, gear: int, s: int, rotation: float) -> Polygon:
    pair = tpl.pair
    z = pair.teeth[gear]
    p = 2 * math.pi / z
    centre = (0.0, 0.0) if gear == 0 else (pair.center_distance, 0.0)
    r = pair.tip_radius[gear] * 1.001
    ang = np.linspace(rotation + s * p, rotation + (s + 1) * p, 24)
    pts = np.column_stack([centre[0] + r * np.cos(ang), centre[1] + r * np.sin(ang)])
    return Polygon(np.vstack([[centre], pts]))


def _root_point(tpl: MeshTemplates, gear: int, s: int, rotation: float) -> Point:
    """Return a point in the fluid at the root of space ``s``.

    Mid-space, half-way between the root circle and the other gear's tip circle seen from
    this centre.
    """
    pair = tpl.pair
    a = pair.center_distance
    z = pair.teeth[gear]
    rf = pair.root_radius[gear]
    r = 0.5 * (rf + (a - pair.tip_radius[1 - gear]))
    r = max(r, rf + 0.05 * pair.normal_module)
    ang = rotation + (s + 0.5) * 2 * math.pi / z
    centre = (0.0, 0.0) if gear == 0 else (a, 0.0)
    return Point(centre[0] + r * math.cos(ang), centre[1] + r * math.sin(ang))


def port_arcs(tpl: MeshTemplates, outlet_angle: float, inlet_angle: float):
    """Return the tip-circle arcs open to the ports, as thin strips.

    Each arc lies outside the other gear's tip circle and is buffered 0.1 um either side, so
    that it picks the CV boundary lying on it (the port connections of the module
    docstring).

    Parameters
    ----------
    tpl : MeshTemplates
        The mesh-frame templates of the pair.
    outlet_angle : float
        Angle of the outlet port's edge from the line of centres [rad].
    inlet_angle : float
        Angle of the inlet port's edge from the line of centres [rad].

    Returns
    -------
    dict
        ``{(gear, 'outlet'|'inlet'): Polygon or None}`` (coordinates [m]; None where the port
        does not reach past the tip-circle overlap).
    """
    pair = tpl.pair
    a = pair.center_distance
    arcs = {}
    for g in (0, 1):
        lens = tpl.lens_half_angle[g]
        ra = pair.tip_radius[g]
        for side, extent in (("outlet", outlet_angle), ("inlet", inlet_angle)):
            if extent <= lens:
                arcs[(g, side)] = None
                continue
            # gear 1: outlet below (-y), angles -extent..-lens; gear 2 mirrored about x = a/2
            lo, hi = (-extent, -lens) if side == "outlet" else (lens, extent)
            ang = np.linspace(lo, hi, max(16, int((hi - lo) / 2e-3)))
            if g == 0:
                pts = np.column_stack([ra * np.cos(ang), ra * np.sin(ang)])
            else:
                pts = np.column_stack([a - ra * np.cos(ang), ra * np.sin(ang)])
            arcs[(g, side)] = LineString(pts).buffer(1e-7, quad_segs=1)
    return arcs


def analyse_frame(tpl: MeshTemplates, theta1: float, arcs: dict,
                  grooves: tuple | None) -> FrameCells:
    """Divide the fluid of frame ``theta1`` into CVs and find their connections.

    The division of the module docstring (thesis §3.2, Fig. 16: the CV is "limited by the
    minimum distance between the flanks of two meshing teeth", after Vacca et al. 2010):
    the cut throats split the meandering channel, an open segment is shared by chord and
    sectors, and each CV gets its throats, interfaces, port lengths, groove overlaps and
    load influence.

    Parameters
    ----------
    tpl : MeshTemplates
        The mesh-frame templates of the pair.
    theta1 : float
        Driving-gear angle of the frame [rad].
    arcs : dict
        The port strips of :func:`port_arcs`.
    grooves : tuple or None
        (outlet polygon, inlet polygon) in the pump frame (coordinates [m]), or None.

    Returns
    -------
    FrameCells
        The CVs and connections of the frame.
    """
    pair = tpl.pair
    z = pair.teeth
    reg = frame_regions(tpl, theta1)
    rotations = (reg.rotation1, reg.rotation2)
    fluid = reg.fluid
    pairs = adjacent_tooth_pairs(tpl, theta1)
    lines = _throat_lines(tpl, theta1, pairs)
    seal = 2.0 * tpl.seal_radius
    cuts = []
    for _k, _j, width, c in lines:
        if width <= seal:
            continue
        d = c[1] - c[0]
        ext = d / np.linalg.norm(d) * max(2e-6, 0.05 * width)
        cuts.append(LineString([c[0] - ext, c[1] + ext]))
    cut_fluid = fluid
    if cuts:
        strip = shapely.union_all(cuts).buffer(_CUT_HALF_WIDTH, quad_segs=1)
        cut_fluid = shapely.difference(fluid, strip)
    parts = list(shapely.get_parts(cut_fluid))
    keys = [(0, s) for s in tpl.teeth1[:-1]] + [(1, s) for s in tpl.teeth2[:-1]]
    roots = {key: _root_point(tpl, key[0], key[1], rotations[key[0]]) for key in keys}
    root_pts = np.array([roots[key] for key in keys], dtype=object)
    big = 4 * (pair.tip_radius[0] + pair.tip_radius[1] + pair.center_distance)
    halves = (shapely.box(-big, -big, tpl.chord_x, big), shapely.box(tpl.chord_x, -big, big, big))
    sectors = {}
    regions: dict = {}
    part_of: dict = {}
    floor_area = 1e-14 * pair.normal_module ** 2 * 1e6
    for pi, part in enumerate(parts):
        if part.area < floor_area:
            continue
        inside = shapely.contains(part, root_pts)
        owners = [keys[i] for i in np.flatnonzero(inside)]
        if len(owners) == 1:
            regions.setdefault(owners[0], []).append(part)
            part_of[owners[0]] = pi
            continue
        # an open segment: chord and sectors, then pieces without their root to a neighbour
        pieces = []
        for key in keys:
            if not roots[key].distance(part) < 2.5 * pair.tip_radius[key[0]] / z[key[0]] * 4:
                continue
            if key not in sectors:
                sectors[key] = shapely.intersection(
                    _space_sector(tpl, key[0], key[1], rotations[key[0]]), halves[key[0]])
            piece = shapely.intersection(part, sectors[key])
            if piece.area > floor_area:
                pieces.append((key, piece))
        if not owners:  # a sliver or a region cut off from every root: keep it by sector
            for key, piece in pieces:
                regions.setdefault(key, []).append(piece)
            continue
        own = {key: piece for key, piece in pieces if key in owners}
        for key in owners:
            part_of[key] = pi
        for key, piece in pieces:
            if key in own:
                regions.setdefault(key, []).append(piece)
                continue
            best, best_len, best_dist = None, -1.0, math.inf
            edge = piece.boundary
            for okey, opiece in own.items():
                shared = _shared_length(edge, opiece.boundary)
                dist = piece.distance(opiece)
                if shared > best_len + 1e-12 or (best_len <= 1e-12 and dist < best_dist):
                    best, best_len, best_dist = okey, shared, dist
            regions.setdefault(best, []).append(piece)
    merged = {key: shapely.union_all(polys) if len(polys) > 1 else polys[0]
              for key, polys in regions.items()}
    area = {key: float(geom.area) for key, geom in merged.items()}
    # throats: probe either side of each cut
    rkeys = list(merged)
    rgeoms = np.array([merged[k] for k in rkeys], dtype=object)
    shapely.prepare(rgeoms)
    throats = []
    open_widths = []
    for _k, _j, width, c in lines:
        if width <= seal:
            continue
        open_widths.append(width)
        r_e = throat_radius(pair, c)
        mid = 0.5 * (c[0] + c[1])
        d = (c[1] - c[0]) / width
        n = np.array([-d[1], d[0]])
        sides = []
        for sign in (1.0, -1.0):
            probe = Point(*(mid + sign * _SIDE_OFFSET * n))
            hit = np.flatnonzero(shapely.contains(rgeoms, probe))
            sides.append(rkeys[hit[0]] if len(hit) else None)
        if sides[0] is not None and sides[1] is not None and sides[0] != sides[1]:
            throats.append((sides[0], sides[1], width, r_e))
    # interfaces: CVs sharing a boundary inside one open segment
    interfaces = []
    by_part: dict = {}
    for key in rkeys:
        by_part.setdefault(part_of.get(key, -1), []).append(key)
    for pi, members in by_part.items():
        if pi < 0 or len(members) < 2:
            continue
        edges = {key: merged[key].boundary for key in members}
        for ia in range(len(members)):
            for ib in range(ia + 1, len(members)):
                ka, kb = members[ia], members[ib]
                if merged[ka].distance(merged[kb]) > 1e-8:
                    continue
                length = _shared_length(edges[ka], edges[kb])
                if length > 1e-7:
                    interfaces.append((ka, kb, float(length)))
    port_length = {}
    for key in rkeys:
        g = key[0]
        boundary = merged[key].boundary
        lengths = []
        for side in ("outlet", "inlet"):
            arc = arcs.get((g, side))
            lengths.append(0.0 if arc is None else
                           float(shapely.intersection(boundary, arc).length))
        port_length[key] = tuple(lengths)
    groove_area = {}
    if grooves is not None:
        for key in rkeys:
            groove_area[key] = (float(shapely.intersection(merged[key], grooves[0]).area),
                                float(shapely.intersection(merged[key], grooves[1]).area))
    load = _load_influence(tpl, reg, merged)
    return FrameCells(area=area, throats=throats, interfaces=interfaces, port_length=port_length,
                      load=load,
                      groove_area=groove_area,
                      min_throat=min(open_widths) if open_widths else math.nan)


def _load_influence(tpl: MeshTemplates, reg, merged: dict) -> dict:
    r"""Force and torque per unit pressure and facewidth that each CV exerts on each gear.

    A uniform pressure :math:`p` on an open piece of a gear's outline, traversed
    counter-clockwise round the gear from :math:`\mathbf s` to :math:`\mathbf e`, gives
    :math:`\mathbf F = -p\,b\int\mathbf n\,ds = p\,b\,(-(e_y-s_y),\;e_x-s_x)` and
    :math:`T_z = p\,b\,(|\mathbf e-\mathbf O|^2-|\mathbf s-\mathbf O|^2)/2` about the gear
    centre :math:`\mathbf O` (the end-point identity of loads/boundary.py): only the end
    points of each wetted piece matter.

    Two more columns hold the first moments :math:`\int (\mathbf r - \mathbf O)\,
    d(|\mathbf r - \mathbf O|^2/2)` along the same pieces (:func:`torque_moments`): the
    moments about x and y of the axial force of a helical gear, whose local density is
    proportional to the torque's (loads/helical.py).
    """
    from shapely.geometry.polygon import orient

    out = {key: np.zeros((2, 5)) for key in merged}
    centres = ((0.0, 0.0), (tpl.pair.center_distance, 0.0))
    for g, body in ((0, reg.body1), (1, reg.body2)):
        ring = orient(body, 1.0).exterior
        strip = ring.buffer(1e-8, quad_segs=1)
        total = ring.length
        ox, oy = centres[g]
        for key, geom in merged.items():
            wet = shapely.intersection(geom.boundary, strip)
            for piece in shapely.get_parts(shapely.line_merge(wet) if wet.geom_type not in (
                    "LineString", "Point") else wet):
                if piece.geom_type != "LineString" or piece.length < 1e-9:
                    continue
                c = np.asarray(piece.coords)
                a, b = c[0], c[-1]
                da, db = ring.project(Point(*a)), ring.project(Point(*b))
                if (db - da) % total > 0.5 * total:   # traversed clockwise: swap
                    a, b = b, a
                    c = c[::-1]
                out[key][g] += (-(b[1] - a[1]), b[0] - a[0],
                                0.5 * ((b[0] - ox) ** 2 + (b[1] - oy) ** 2
                                       - (a[0] - ox) ** 2 - (a[1] - oy) ** 2),
                                *torque_moments(c - np.array([ox, oy])))
    return out


def torque_moments(points) -> np.ndarray:
    r"""Integrate :math:`\int \mathbf r\,d(|\mathbf r|^2/2)` along a polyline.

    Exact on each straight segment :math:`\mathbf s \to \mathbf s + \mathbf d`
    (:math:`\mathbf r = \mathbf s + t\,\mathbf d`, :math:`t \in [0, 1]`):
    :math:`\mathbf s(\mathbf s\cdot\mathbf d) + \mathbf s|\mathbf d|^2/2 +
    \mathbf d(\mathbf s\cdot\mathbf d)/2 + \mathbf d|\mathbf d|^2/3`. These are the moments
    about x and y of the axial force of a helical gear, whose local density is proportional
    to the torque's (:mod:`gearpump.loads.helical`).

    Parameters
    ----------
    points : array_like
        The polyline's vertices (k, 2) [m], relative to the gear centre.

    Returns
    -------
    ndarray
        The integral (2,) [m^3].
    """
    pts = np.asarray(points, dtype=float)
    s, d = pts[:-1], np.diff(pts, axis=0)
    sd = np.sum(s * d, axis=1)[:, None]
    dd = np.sum(d * d, axis=1)[:, None]
    return np.sum(s * sd + 0.5 * s * dd + 0.5 * d * sd + d * dd / 3.0, axis=0)


def _shared_length(edge_a, edge_b) -> float:
    """Length [m] of the boundary two regions of one division share."""
    common = shapely.intersection(edge_a, edge_b, grid_size=None)
    return float(shapely.length(common))


__all__ = ["FrameCells", "adjacent_tooth_pairs", "analyse_frame", "port_arcs"]
