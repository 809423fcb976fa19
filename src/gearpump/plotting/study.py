"""Figures of a study: output histograms, sensitivity bars and the Pareto front.

Each function returns a :class:`matplotlib.figure.Figure` built with
:func:`gearpump.plotting.new_figure` (no pyplot); write it with
:func:`gearpump.plotting.save_figure`. Axis labels carry the units given (``"name [unit]"``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from gearpump.errors import DomainError
from gearpump.numerics.sensitivity import MorrisIndices, SobolIndices, quantile_summary
from gearpump.plotting import new_figure

#: quantiles drawn on each histogram: key, line style, label
HISTOGRAM_QUANTILES = (("q05", ":", "5 %"), ("q50", "-", "50 %"), ("q95", ":", "95 %"))
SENSES = ("minimise", "maximise")
FRONT_COLOR = "tab:red"
TRIAL_COLOR = "0.7"


def _label(name: str, units: dict | None) -> str:
    unit = (units or {}).get(name)
    return f"{name} [{unit}]" if unit else name


def _grid(count: int, ncols: int = 3, size=(4.2, 3.2)):
    ncols = max(1, min(ncols, count))
    nrows = math.ceil(count / ncols)
    fig, axes = new_figure(nrows, ncols, figsize=(size[0] * ncols, size[1] * nrows), squeeze=False)
    for ax in axes.flat[count:]:
        ax.set_visible(False)
    return fig, list(axes.flat[:count])


def histogram_figure(samples: dict, units: dict | None = None, quantiles: dict | None = None,
                     bins: int | str = "auto"):
    """Histogram of each output's finite values, with its 5, 50 and 95 % quantiles.

    Parameters
    ----------
    samples : dict
        Output name -> its values [output's units] (NaN of failed points left out).
    units : dict or None
        Output name -> unit text, shown in brackets on the axis.
    quantiles : dict or None
        Output name -> its :func:`~gearpump.numerics.sensitivity.quantile_summary` (keys
        ``q05``, ``q50``, ``q95`` are drawn); computed from the values when missing.
    bins : int or str
        Bins of each histogram (numpy's ``histogram_bin_edges`` rules).

    Returns
    -------
    matplotlib.figure.Figure
        One panel per output, in a grid of up to three columns.
    """
    if not isinstance(samples, dict) or not samples:
        raise DomainError("samples", samples, "must map at least one output name to its values")
    fig, axes = _grid(len(samples))
    for ax, (name, values) in zip(axes, samples.items()):
        v = np.asarray(values, dtype=float).ravel()
        finite = v[np.isfinite(v)]
        summary = (quantiles or {}).get(name) or quantile_summary(v, (0.05, 0.5, 0.95))
        if finite.size:
            ax.hist(finite, bins=bins, color="tab:blue", alpha=0.75)
        else:
            ax.text(0.5, 0.5, "no finite value", ha="center", va="center", transform=ax.transAxes)
        for key, style, text in HISTOGRAM_QUANTILES:
            if summary.get(key) is not None:
                ax.axvline(summary[key], color="k", ls=style, lw=1.2, label=f"{text}: {summary[key]:.4g}")
        missing = int(v.size - finite.size)
        ax.set_title(f"{name}: n = {finite.size}" + (f", failed {missing}" if missing else ""),
                     fontsize=9)
        ax.set_xlabel(_label(name, units))
        ax.set_ylabel("points [-]")
        ax.grid(True, alpha=0.3)
        if finite.size:
            ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def sensitivity_figure(indices: SobolIndices | MorrisIndices, output_name: str,
                       unit: str | None = None):
    r"""Bars of an output's sensitivity indices.

    Sobol': first-order and total indices side by side with their 95 % half-widths (and, with
    second order, the matrix of :math:`S_{ij}`). Morris: :math:`\mu^*` bars with their 95 %
    half-widths, and :math:`\sigma` against :math:`\mu^*` (a point far above the diagonal is
    an input acting non-linearly or through interactions).

    Parameters
    ----------
    indices : SobolIndices or MorrisIndices
        The indices of one output.
    output_name : str
        The output, for titles.
    unit : str or None
        The output's unit (Morris effects carry it).

    Returns
    -------
    matplotlib.figure.Figure
        The bar figure.
    """
    if not isinstance(indices, (SobolIndices, MorrisIndices)):
        raise DomainError("indices", type(indices).__name__, "must be SobolIndices or MorrisIndices")
    names = list(indices.names)
    x = np.arange(len(names))
    if isinstance(indices, SobolIndices):
        panels = 2 if indices.second is not None else 1
        fig, axes = new_figure(1, panels, figsize=(max(5.0, 1.1 * len(names) + 2) * panels, 4),
                               squeeze=False)
        ax = axes[0, 0]
        ax.bar(x - 0.2, indices.first, 0.4, yerr=indices.first_conf, capsize=3,
               color="tab:blue", label="first order S_i")
        ax.bar(x + 0.2, indices.total, 0.4, yerr=indices.total_conf, capsize=3,
               color="tab:orange", label="total S_Ti")
        ax.axhline(0.0, color="k", lw=0.8)
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel("Sobol' index [-]")
        ax.set_title(f"{output_name}: Sobol' indices (95 % bootstrap)", fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(True, axis="y", alpha=0.3)
        if indices.second is not None:
            ax2 = axes[0, 1]
            image = ax2.imshow(indices.second, cmap="viridis", vmin=0.0)
            ax2.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
            ax2.set_yticks(x, names, fontsize=8)
            ax2.set_title("second order S_ij [-]", fontsize=9)
            fig.colorbar(image, ax=ax2)
    else:
        fig, (ax, ax2) = new_figure(1, 2, figsize=(11, 4))
        shown = f" [{unit}]" if unit else ""
        ax.bar(x, indices.mu_star, 0.6, yerr=indices.mu_star_conf, capsize=3, color="tab:blue")
        ax.set_xticks(x, names, rotation=30, ha="right", fontsize=8)
        ax.set_ylabel(f"μ* (effect over the input's range){shown}")
        ax.set_title(f"{output_name}: Morris screening", fontsize=9)
        ax.grid(True, axis="y", alpha=0.3)
        ax2.scatter(indices.mu_star, indices.sigma, color="tab:blue")
        for name, a, s in zip(names, indices.mu_star, indices.sigma):
            ax2.annotate(name, (a, s), fontsize=7, xytext=(3, 3), textcoords="offset points")
        top = float(max(np.max(indices.mu_star), np.max(indices.sigma), 0.0)) or 1.0
        ax2.plot([0.0, top], [0.0, top], "k--", lw=0.8, label="σ = μ*")
        ax2.set_xlabel(f"μ*{shown}")
        ax2.set_ylabel(f"σ{shown}")
        ax2.legend(fontsize=8)
        ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    return fig


def front_order(values: np.ndarray, senses: Sequence[str]) -> np.ndarray:
    """Order of two-objective front points along the first objective, best first.

    Parameters
    ----------
    values : ndarray
        Front points, shape (m, 2) [objectives' units].
    senses : sequence of str
        ``"minimise"`` or ``"maximise"`` for each objective.

    Returns
    -------
    ndarray
        Indices [-] into ``values``; the staircase through them (``where="post"``) bounds the
        dominated region.
    """
    key = values[:, 0] if senses[0] == "minimise" else -values[:, 0]
    return np.argsort(key, kind="stable")


def pareto_figure(values: np.ndarray, senses: Sequence[str], names: Sequence[str],
                  front: np.ndarray, best: int | None = None, units: dict | None = None):
    """Trials of an optimisation and their Pareto front.

    One objective: the objective against the trial index with the running best. Two: every
    trial in grey, the front in colour joined by its staircase. More: a matrix of pairwise
    scatters (histograms on the diagonal). Trials with a non-finite objective are left out.

    Parameters
    ----------
    values : ndarray
        Objectives of each trial, shape (n_trials, n_objectives) [objectives' units].
    senses : sequence of str
        ``"minimise"`` or ``"maximise"`` for each objective.
    names : sequence of str
        The objectives' names.
    front : ndarray
        Boolean mask [-] of the trials on the front, shape (n_trials,).
    best : int or None
        Index of the trial to mark as the chosen best.
    units : dict or None
        Objective name -> unit text.

    Returns
    -------
    matplotlib.figure.Figure
        The figure.
    """
    v = np.asarray(values, dtype=float)
    if v.ndim == 1:
        v = v[:, None]
    if v.ndim != 2 or not v.shape[0] or not v.shape[1]:
        raise DomainError("values", f"shape {np.shape(values)}",
                          "must be (n_trials, n_objectives), both >= 1")
    n, k = v.shape
    senses, names = list(senses), list(names)
    if len(senses) != k or any(s not in SENSES for s in senses):
        raise DomainError("senses", senses, f"must be {k} of minimise / maximise")
    if len(names) != k:
        raise DomainError("names", names, f"must name the {k} objectives")
    mask = np.asarray(front)
    if mask.shape != (n,) or mask.dtype != bool:
        raise DomainError("front", f"shape {mask.shape}, {mask.dtype}",
                          f"must be a boolean mask of the {n} trials")
    if best is not None and not (isinstance(best, (int, np.integer)) and 0 <= best < n):
        raise DomainError("best", best, f"must be a trial index in [0, {n - 1}]")
    ok = np.all(np.isfinite(v), axis=1)
    on = mask & ok
    if k == 1:
        fig, ax = new_figure(figsize=(7, 4))
        index = np.flatnonzero(ok)
        y = v[ok, 0]
        ax.plot(index, y, "o", color=TRIAL_COLOR, ms=4, label="trials")
        running = (np.minimum if senses[0] == "minimise" else np.maximum).accumulate(y)
        ax.step(index, running, where="post", color=FRONT_COLOR, label="running best")
        ax.plot(np.flatnonzero(on), v[on, 0], "o", color=FRONT_COLOR, ms=6, label="front")
        ax.set_xlabel("trial [-]")
        ax.set_ylabel(_label(names[0], units))
        panels = [(ax, None, 0)]
    elif k == 2:
        fig, ax = new_figure(figsize=(6.5, 5))
        ax.scatter(v[ok, 0], v[ok, 1], s=12, color=TRIAL_COLOR, label="trials")
        pts = v[on]
        order = front_order(pts, senses)
        ax.step(pts[order, 0], pts[order, 1], where="post", color=FRONT_COLOR, lw=1.2)
        ax.scatter(pts[:, 0], pts[:, 1], s=24, color=FRONT_COLOR, label="Pareto front", zorder=3)
        ax.set_xlabel(_label(names[0], units) + f" ({senses[0]})")
        ax.set_ylabel(_label(names[1], units) + f" ({senses[1]})")
        panels = [(ax, 0, 1)]
    else:
        fig, grid = new_figure(k, k, figsize=(2.6 * k, 2.6 * k), squeeze=False)
        for i in range(k):
            for j in range(k):
                ax = grid[i, j]
                if i == j:
                    ax.hist(v[ok, i], bins="auto", color=TRIAL_COLOR)
                    ax.hist(v[on, i], bins="auto", color=FRONT_COLOR, alpha=0.7)
                else:
                    ax.scatter(v[ok, j], v[ok, i], s=6, color=TRIAL_COLOR)
                    ax.scatter(v[on, j], v[on, i], s=10, color=FRONT_COLOR)
                if i == k - 1:
                    ax.set_xlabel(_label(names[j], units), fontsize=8)
                if j == 0:
                    ax.set_ylabel(_label(names[i], units), fontsize=8)
        panels = [(grid[i, j], j, i) for i in range(k) for j in range(k) if i != j]
    for ax, col_x, col_y in panels:
        if best is not None and ok[best]:
            x_best = best if col_x is None else v[best, col_x]
            ax.plot([x_best], [v[best, col_y]], "*", color="k", ms=12, label="best", zorder=4)
        ax.grid(True, alpha=0.3)
    first = panels[0][0]
    if k <= 2:
        first.legend(fontsize=8)
    fig.suptitle(f"{int(on.sum())} of {int(ok.sum())} trials on the front", fontsize=9)
    fig.tight_layout()
    return fig
