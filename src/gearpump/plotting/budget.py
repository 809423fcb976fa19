"""Bar chart of a loss budget: one bar per path, in percent of a reference flow."""

from __future__ import annotations

LABELS = {"tip_poiseuille": "tip, pressure", "tip_drag": "tip, drag",
          "lateral_tooth_to_tooth": "lateral, tooth to tooth",
          "lateral_across_mesh": "lateral, across mesh", "face_to_drain": "face to drain",
          "bearings": "bearings", "mesh_backlash": "mesh / backlash",
          "compression": "compression", "trapping": "trapping"}


def plot_budget(ax, budget: dict, reference: float, title: str = "") -> None:
    """Draw horizontal bars of a loss budget in percent of a reference flow.

    Negative entries (a path that returns oil at this point) point left; the total is
    written in the title.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on.
    budget : dict
        Entry name -> flow [m^3/s].
    reference : float
        Reference flow [m^3/s] (the derived flow :math:`V_i n`).
    title : str
        Title prefix.
    """
    names = list(budget)
    values = [100.0 * budget[k] / reference for k in names]
    y = range(len(names))
    ax.barh(list(y), values, color=["tab:red" if v >= 0 else "tab:green" for v in values])
    ax.set_yticks(list(y))
    ax.set_yticklabels([LABELS.get(k, k.replace("_", " ")) for k in names], fontsize=8)
    ax.invert_yaxis()
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("loss [% of the derived flow V_i n]")
    ax.grid(True, axis="x", alpha=0.3)
    total = sum(values)
    ax.set_title(f"{title}{': ' if title else ''}Q_i - Q_e = {total:.3f} %", fontsize=9)
