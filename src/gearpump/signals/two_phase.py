r"""Two-phase regression with a jump: where a trend leaves its line, between two points.

The model (Quandt 1958, "The estimation of the parameters of a linear regression system
obeying two separate regimes", J. Am. Stat. Assoc. 53, 873-880; Hinkley 1969, Biometrika 56,
495-504) splits the sorted points after the ``k``-th into two straight lines,

.. math:: y = a_1 + b_1 x \ (i \le k), \qquad y = a_2 + b_2 x \ (i > k),

each fitted by least squares; ``k`` minimises the total RSS over the splits that leave at
least ``min_side`` points on each side and that **rise**: the second line lies above the
first one's extension at its first point :math:`x_{k+1}` and at the last point. Unlike the
continuous hinge (:mod:`gearpump.signals.changepoint`), the second regime may start with a
step, which is what a level in decibels does when a new source (bubble collapses) adds to a
floor: the hinge then bends early to follow the step with a ramp, the two-phase split does not.

The change point is where the lines meet, clipped to :math:`[x_k, x_{k+1}]` (the boundary
:math:`\bar x_k` when they do not meet there); its :math:`1-\alpha` interval runs from
:math:`x_k` of the earliest to :math:`x_{k+1}` of the latest split in the profile set
:math:`\{k : \mathrm{RSS}_k \le \mathrm{RSS}_\min (1 + F_{1, n-4; 1-\alpha}/(n-4))\}`
(Lerman 1980, Appl. Stat. 29, 77-84, the same threshold as the hinge's), widened by one point
below: the last point the first line keeps may already have left it by less than the noise.

Significance against one straight line: :math:`F = ((\mathrm{RSS}_1 - \mathrm{RSS}_k)/2)/
(\mathrm{RSS}_k/(n-4))` maximised over the rising splits, with a Monte-Carlo p-value under
Gaussian white noise on the same abscissae (the statistic is free of the line's coefficients
and of the noise level: Dufour and Kiviet 1998, Econometrica 66). Robust to one outlier: the
point whose removal lowers the best RSS most is left out when its studentised deleted residual
exceeds the Bonferroni quantile (Cook and Weisberg 1982, §2.2.1), as in
:func:`~gearpump.signals.changepoint.two_segment_fit`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
import scipy.stats

from gearpump.signals._blocks import SignalError
from gearpump.signals.changepoint import OUTLIER_LEVEL, ChangePoint, checked_xy, standardised


def _line_fits(x: np.ndarray, ys: np.ndarray, k: int):
    """RSS of the two lines of split ``k`` (first k points, the rest) for each row of ys,
    and the coefficients (a1, b1, a2, b2) of each row."""
    out = []
    for part in (slice(0, k), slice(k, x.size)):
        xs = x[part]
        design = np.column_stack([np.ones_like(xs), xs])
        q, r = np.linalg.qr(design)
        yp = ys[:, part]
        proj = yp @ q
        resid = np.einsum("ij,ij->i", yp, yp) - np.einsum("ij,ij->i", proj, proj)
        coef = np.linalg.solve(r, proj.T).T
        out.append((np.maximum(resid, 0.0), coef))
    (r1, c1), (r2, c2) = out
    return r1 + r2, np.column_stack([c1, c2])


def _splits(n: int, min_side: int) -> range:
    return range(min_side, n - min_side + 1)


def _statistic(x: np.ndarray, ys: np.ndarray, min_side: int):
    """Per row of ys: (max F over the rising splits, RSS of each split with non-rising ones
    at the line's RSS, coefficients of each split)."""
    n = x.size
    design = np.column_stack([np.ones_like(x), x])
    q = np.linalg.qr(design)[0]
    proj = ys @ q
    rss_line = np.einsum("ij,ij->i", ys, ys) - np.einsum("ij,ij->i", proj, proj)
    rss_line = np.maximum(rss_line, 0.0)
    splits = list(_splits(n, min_side))
    rss = np.empty((ys.shape[0], len(splits)))
    coefs = np.empty((ys.shape[0], len(splits), 4))
    for j, k in enumerate(splits):
        r, c = _line_fits(x, ys, k)
        rising = np.ones(c.shape[0], bool)
        for xe in (x[k], x[-1]):        # the second line above the first one's extension
            rising &= (c[:, 2] + c[:, 3] * xe) > (c[:, 0] + c[:, 1] * xe)
        rss[:, j] = np.where(rising, r, rss_line)
        coefs[:, j] = c
    floor = 1e-300 + 1e-15 * rss_line[:, None]
    f = ((rss_line[:, None] - rss) / 2.0) / (np.maximum(rss, floor) / (n - 4))
    return f.max(axis=1), rss, coefs, rss_line


@lru_cache(maxsize=64)
def _null_law(x_bytes: bytes, min_side: int, n_null: int, seed: int) -> np.ndarray:
    x = np.frombuffer(x_bytes)
    noise = np.random.default_rng(seed).standard_normal((n_null, x.size))
    return np.sort(_statistic(x, noise, min_side)[0])


def _leave_one_out(x, y, min_side) -> int | None:
    """The index whose removal lowers the best split's RSS most, if it is an outlier.

    The two points on either side of the best split of all the points are never flagged: a
    run caught in the transition (a level half-way up its step) lies on neither line, and
    leaving it out would move the change point, not clean the data."""
    _, rss_all, _, _ = _statistic(x, y[None, :], min_side)
    k_all = min_side + int(np.argmin(rss_all[0]))
    best, best_rss, best_k = None, np.inf, None
    for i in range(x.size):
        if i in (k_all - 1, k_all):
            continue
        xi, yi = np.delete(x, i), np.delete(y, i)
        _, rss, _, _ = _statistic(xi, yi[None, :], min_side)
        j = int(np.argmin(rss[0]))
        if rss[0, j] < best_rss:
            best, best_rss, best_k = i, float(rss[0, j]), min_side + j
    xi, yi = np.delete(x, best), np.delete(y, best)
    k = best_k
    seg = slice(0, k) if x[best] <= 0.5 * (xi[k - 1] + xi[k]) else slice(k, xi.size)
    xs, ys = xi[seg], yi[seg]
    design = np.column_stack([np.ones_like(xs), xs])
    coef, *_ = np.linalg.lstsq(design, ys, rcond=None)
    row = np.array([1.0, x[best]])
    leverage = float(row @ np.linalg.solve(design.T @ design, row))
    dof = xi.size - 4
    floor = 1e-9 * max(float(np.ptp(y)), float(np.max(np.abs(y))), 1e-300)
    spread = max(np.sqrt(best_rss / dof), floor)
    deleted = abs(y[best] - row @ coef) / (spread * np.sqrt(1.0 + leverage))
    limit = scipy.stats.t.ppf(1.0 - OUTLIER_LEVEL / (2 * x.size), dof)
    return best if deleted > limit else None


def two_phase_fit(x, y, min_side: int = 3, alpha: float = 0.05, robust: bool = True, *,
                  n_null: int = 1999, seed: int = 0) -> ChangePoint:
    """Fit two straight lines split between two points, and test them against one line.

    Parameters
    ----------
    x, y : array_like
        Abscissae and ordinates [any units], 1-D, finite, at least ``2 min_side + 1`` points
        (``2 min_side + 2`` with ``robust``).
    min_side : int
        Fewest points of each line [-], >= 2.
    alpha : float
        Level of the test and 1 - confidence of the interval [-].
    robust : bool
        Leave out one outlier (module docstring).
    n_null : int
        Monte-Carlo draws of the null law [-].
    seed : int
        Their seed [-].

    Returns
    -------
    ChangePoint
        ``x0`` where the lines meet within the split (else its middle), the interval, the
        slopes of the two lines (``slope_before``, ``slope_after``), the p-value, the outlier
        (index in the caller's order) and the RSS.
    """
    x, y = checked_xy(x, y, min_side, alpha, n_null)
    min_side = int(min_side)
    least = 2 * min_side + 1
    if x.size < least:
        raise SignalError("x", f"{x.size} points", f"give at least {least} points")
    order, centre, scale, xs, ys = standardised(x, y)
    if np.any(np.diff(xs) <= 0.0):
        raise SignalError("x", "repeated abscissae", "give distinct abscissae")
    keep = np.arange(xs.size)
    outlier = None
    if robust and xs.size - 1 >= least + 1:
        outlier = _leave_one_out(xs, ys, min_side)
        if outlier is not None:
            keep = np.delete(keep, outlier)
    xk, yk = xs[keep], ys[keep]
    n = xk.size
    observed, rss, coefs, rss_line = _statistic(xk, yk[None, :], min_side)
    null = _null_law(xk.tobytes(), min_side, int(n_null), int(seed))
    exceed = null.size - np.searchsorted(null, observed[0], side="left")
    p_value = float((1 + exceed) / (null.size + 1))
    rss, coefs = rss[0], coefs[0]
    j = int(np.argmin(rss))
    k = min_side + j
    a1, b1, a2, b2 = coefs[j]
    original = None if outlier is None else int(order[outlier])
    if not (p_value < alpha and rss[j] < rss_line[0]):
        line = np.polyfit(xk, yk, 1)
        return ChangePoint(False, None, None, None, float(line[0] / scale),
                           float(line[0] / scale), p_value, original, float(rss_line[0]))
    lo, hi = xk[k - 1], xk[k]
    if b2 != b1:
        meet = (a1 - a2) / (b2 - b1)
        x0 = float(np.clip(meet, lo, hi))
    else:
        x0 = 0.5 * (lo + hi)
    threshold = rss[j] * (1.0 + scipy.stats.f.ppf(1.0 - alpha, 1, n - 4) / (n - 4))
    inside = np.flatnonzero(rss <= threshold)
    k_lo, k_hi = min_side + int(inside.min()), min_side + int(inside.max())
    # one point lower: the last point of the first line may already have left it by less than
    # the noise (it cannot be told from the line), so the change may lie before it
    return ChangePoint(True, x0 * scale + centre, float(xk[max(k_lo - 2, 0)] * scale + centre),
                       float(xk[k_hi] * scale + centre), float(b1 / scale), float(b2 / scale),
                       p_value, original, float(rss[j]))


__all__ = ["two_phase_fit"]
