"""Drawing of the gear pair in the pump frame with the line of action and contact points."""

from __future__ import annotations

import math

import numpy as np

from gearpump.geometry.gear_pair import GearPair
from gearpump.geometry.outline import gear_outline
from gearpump.kinematics.mesh_frame import build_templates, contact_points
from gearpump.plotting import new_figure


def _circle(ax, centre, radius, **kw):
    t = np.linspace(0, 2 * math.pi, 721)
    ax.plot(centre[0] + radius * np.cos(t), centre[1] + radius * np.sin(t), **kw)


def plot_gear_pair(pair: GearPair, theta1: float = 0.0, bore_clearance=(0.0, 0.0), ax=None):
    """Draw both gears in the pump frame with the line of action and the contact points.

    Circles (base, operating pitch, casing bore), the line of action T1-T2 with A, B, P, C, D and the
    current contact points. Lengths are drawn in mm.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    theta1 : float
        Driving-gear angle [rad].
    bore_clearance : tuple of float
        Radial tip clearances of the two bores [m]; the bores are drawn at tip radius plus
        clearance.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    if ax is None:
        fig, ax = new_figure(figsize=(9, 6))
    else:
        fig = ax.figure
    tpl = build_templates(pair)
    a = pair.center_distance
    mm = 1e3
    g1 = gear_outline(pair, 0, rotation=theta1)
    g2 = gear_outline(pair, 1, rotation=math.pi + tpl.gear2_angle(theta1)) + np.array([a, 0.0])
    for g, colour in ((g1, "tab:blue"), (g2, "tab:orange")):
        closed = np.vstack([g, g[:1]]) * mm
        ax.fill(closed[:, 0], closed[:, 1], color=colour, alpha=0.35, lw=0)
        ax.plot(closed[:, 0], closed[:, 1], color=colour, lw=0.8)
    for i, centre in enumerate(((0.0, 0.0), (a * mm, 0.0))):
        _circle(ax, centre, pair.base_radius[i] * mm, ls=":", color="grey", lw=0.7)
        _circle(ax, centre, pair.operating_pitch_radius[i] * mm, ls="-.", color="grey", lw=0.7)
        _circle(ax, centre, (pair.tip_radius[i] + bore_clearance[i]) * mm, color="k", lw=0.6)
    poc = pair.path_of_contact
    t1, t2 = poc["T1"] * mm, poc["T2"] * mm
    ax.plot([t1[0], t2[0]], [t1[1], t2[1]], color="crimson", lw=1.0, label="line of action")
    for name in ("A", "B", "P", "C", "D", "T1", "T2"):
        p = poc[name] * mm
        ax.plot(*p, "o", color="crimson", ms=3)
        ax.annotate(name, p, textcoords="offset points", xytext=(4, 4), fontsize=8)
    cps = contact_points(tpl, theta1) * mm
    if len(cps):
        ax.plot(cps[:, 0], cps[:, 1], "kx", ms=6, label="contact points")
    ax.set_aspect("equal")
    ax.set_xlabel("x [mm]")
    ax.set_ylabel("y [mm]  (outlet y < 0, inlet y > 0)")
    ax.set_title(f"z = {pair.teeth[0]}/{pair.teeth[1]}, m_n = {pair.normal_module * mm:g} mm, "
                 f"a = {a * mm:.4f} mm, eps_alpha = {pair.transverse_contact_ratio:.4f}")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(True, alpha=0.2)
    return fig


def plot_mesh_zoom(pair: GearPair, theta1: float = 0.0, ax=None):
    """Draw a close-up of the mesh: fluid region, contact points and the trapped pocket.

    Parameters
    ----------
    pair : GearPair
        The gear pair (lengths [m], angles [rad]).
    theta1 : float
        Driving-gear angle [rad].
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; a new figure when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        The figure drawn on.
    """
    import shapely

    from gearpump.kinematics.mesh_frame import frame_regions

    if ax is None:
        fig, ax = new_figure(figsize=(6, 6))
    else:
        fig = ax.figure
    tpl = build_templates(pair)
    reg = frame_regions(tpl, theta1)
    mm = 1e3
    for poly in shapely.get_parts(reg.fluid):
        xy = np.asarray(poly.exterior.coords) * mm
        ax.fill(xy[:, 0], xy[:, 1], alpha=0.4)
    for body, colour in ((reg.body1, "tab:blue"), (reg.body2, "tab:orange")):
        xy = np.asarray(body.exterior.coords) * mm
        ax.plot(xy[:, 0], xy[:, 1], color=colour, lw=0.8)
    if len(reg.contacts):
        ax.plot(reg.contacts[:, 0] * mm, reg.contacts[:, 1] * mm, "kx")
    half = 1.2 * tpl.cusp_y * mm
    x0 = pair.operating_pitch_radius[0] * mm
    ax.set_xlim(x0 - half, x0 + half)
    ax.set_ylim(-half, half)
    ax.set_aspect("equal")
    ax.set_title("mesh zone: fluid components (colours), contacts (x)")
    return fig
