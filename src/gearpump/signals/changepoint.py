r"""Two-segment (broken-stick) regression: where a trend starts to rise.

The continuous hinge model (Hudson 1966, "Fitting segmented curves whose join points have to
be estimated", J. Am. Stat. Assoc. 61, 1097-1129)

.. math:: y = a + b x + c \max(0, x - x_0)

is linear in ``(a, b, c)`` for a fixed join ``x0``; ``x0`` is found by exact least squares on
a fine grid of joins and a golden-section refinement between the best grid point's
neighbours, and its confidence interval is the profile (likelihood-ratio) set of Lerman
(1980), "Fitting segmented regression models by grid search", Appl. Stat. 29(1), 77-84:

.. math:: \{x_0 : \mathrm{RSS}(x_0) \le \mathrm{RSS}_\min
          (1 + F_{1, n-4; 1-\alpha}/(n-4))\}.

Significance against the straight line: the statistic
:math:`F = ((\mathrm{RSS}_1 - \mathrm{RSS}_2)/2) / (\mathrm{RSS}_2/(n-4))`, maximised over
the joins with a rise (``c > 0``). The search over ``x0`` makes the nominal
:math:`F_{2, n-4}` law anti-conservative (Hinkley 1969, Biometrika 56; Davies 1987,
Biometrika 74), so the p-value is a Monte-Carlo one under the null: ``F`` does not depend on
the line's ``a, b`` nor on the noise level (it is a ratio of sums of squares of the line's
residuals), so ``n_null`` draws of Gaussian white noise on the same abscissae give its exact
null law (Dufour and Kiviet 1998, Econometrica 66, Monte-Carlo tests; seeded: the result is
reproducible). A rise is ``found`` when ``p < alpha`` and ``c > 0``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import scipy.optimize
import scipy.stats

from gearpump.signals._blocks import SignalError

GOLDEN = 0.5 * (np.sqrt(5.0) - 1.0)
#: chance that one of the points of pure Gaussian noise is flagged as an outlier [-]
OUTLIER_LEVEL = 0.001


@dataclass(frozen=True)
class ChangePoint:
    """Result of :func:`two_segment_fit`.

    Attributes
    ----------
    found : bool
        A significant rise: ``p_value < alpha`` and ``slope_after > slope_before``.
    x0 : float or None
        Join [unit of x]; ``None`` when not found.
    ci_low, ci_high : float or None
        Profile confidence interval of the join at ``1 - alpha`` [unit of x], clipped to the
        searched range; ``None`` when not found.
    slope_before, slope_after : float
        Slopes ``b`` and ``b + c`` [unit of y / unit of x]; both the straight line's slope
        when not found.
    p_value : float
        Monte-Carlo p-value of the hinge against the straight line [-].
    outlier_index : int or None
        Index (in the caller's order) of the point left out as an outlier, if any.
    rss : float
        Residual sum of squares of the model described (hinge if found, else the line)
        [unit of y^2].
    """

    found: bool
    x0: float | None
    ci_low: float | None
    ci_high: float | None
    slope_before: float
    slope_after: float
    p_value: float
    outlier_index: int | None
    rss: float


class _Design:
    """Projections onto the straight line's complement for one set of abscissae."""

    def __init__(self, x: np.ndarray, joins: np.ndarray):
        self.x = x
        self.q = np.linalg.qr(np.column_stack([np.ones_like(x), x]))[0]
        self.joins = joins
        self.hp = self.perp(np.maximum(0.0, x[None, :] - joins[:, None]))
        self.hh = np.einsum("ij,ij->i", self.hp, self.hp)

    def perp(self, v: np.ndarray) -> np.ndarray:
        """Rows of ``v`` less their projection on ``span(1, x)``."""
        return v - (v @ self.q) @ self.q.T

    def rss(self, y: np.ndarray, joins: np.ndarray | None = None) -> np.ndarray:
        """Hinge RSS at each join, from the residuals themselves (no cancellation); at a join
        whose best hinge would fall (``c <= 0``) the rising model is the straight line, so
        its RSS is the line's (the fit is constrained to a rise, as the test statistic)."""
        if joins is None:
            hp, hh = self.hp, self.hh
        else:
            hp = self.perp(np.maximum(0.0, self.x[None, :] - joins[:, None]))
            hh = np.einsum("ij,ij->i", hp, hp)
        yp = self.perp(y[None, :])[0]
        num = hp @ yp
        c = num / hh
        r = yp[None, :] - c[:, None] * hp
        rising = np.einsum("ij,ij->i", r, r)
        return np.where(num > 0.0, rising, float(yp @ yp))

    def statistic(self, ys: np.ndarray) -> np.ndarray:
        """Max over the grid joins with ``c > 0`` of the hinge-vs-line F, one per row of ys."""
        n = self.x.size
        yp = self.perp(ys)
        rss1 = np.einsum("ij,ij->i", yp, yp)
        num = yp @ self.hp.T                                    # (draws, joins)
        gain = num ** 2 / self.hh[None, :]
        rss2 = np.maximum(rss1[:, None] - gain, 1e-300 + 1e-15 * rss1[:, None])
        f = (gain / 2.0) / (rss2 / (n - 4))
        f = np.where(num > 0.0, f, 0.0)
        return np.where(rss1 > 0.0, f.max(axis=1), 0.0)


@lru_cache(maxsize=64)
def _null_law(x_bytes: bytes, lo: float, hi: float, grid_points: int, n_null: int,
              seed: int) -> np.ndarray:
    """Sorted null statistics for standardised abscissae (cached: one per design)."""
    x = np.frombuffer(x_bytes)
    design = _Design(x, np.linspace(lo, hi, grid_points))
    noise = np.random.default_rng(seed).standard_normal((n_null, x.size))
    return np.sort(design.statistic(noise))


def _golden(f, a: float, b: float, tol: float) -> float:
    """Minimiser of a unimodal ``f`` on ``[a, b]`` by golden-section search (Kiefer 1953)."""
    c, d = b - GOLDEN * (b - a), a + GOLDEN * (b - a)
    fc, fd = f(c), f(d)
    while b - a > tol:
        if fc <= fd:
            b, d, fd = d, c, fc
            c = b - GOLDEN * (b - a)
            fc = f(c)
        else:
            a, c, fc = c, d, fd
            d = a + GOLDEN * (b - a)
            fd = f(d)
    return 0.5 * (a + b)


def _fit(x, y, min_side, grid_points):
    """Grid + golden fit on sorted standardised x: (join, rss, design, grid rss)."""
    lo, hi = x[min_side - 1], x[x.size - min_side]
    design = _Design(x, np.linspace(lo, hi, grid_points))
    grid_rss = design.rss(y)
    i = int(np.argmin(grid_rss))
    a, b = design.joins[max(i - 1, 0)], design.joins[min(i + 1, grid_points - 1)]

    def f(j):
        return float(design.rss(y, np.array([j]))[0])

    join = _golden(f, a, b, 1e-13 * (hi - lo))
    rss = f(join)
    if grid_rss[i] < rss:
        join, rss = float(design.joins[i]), float(grid_rss[i])
    return join, rss, design, grid_rss, f


def _coefficients(x, y, join):
    design = np.column_stack([np.ones_like(x), x, np.maximum(0.0, x - join)])
    return np.linalg.lstsq(design, y, rcond=None)[0]


def _interval(design, grid_rss, f, join, threshold):
    """Hull of the profile set ``RSS <= threshold`` around ``join``, ends by root finding."""
    joins = design.joins
    inside = np.concatenate([joins[grid_rss <= threshold], [join]])
    ends = []
    for end, outside, nearest in ((inside.min(), joins < inside.min(), np.max),
                                  (inside.max(), joins > inside.max(), np.min)):
        if not outside.any():
            ends.append(float(end))
            continue
        neighbour = nearest(joins[outside])         # the grid point next to the set
        ends.append(float(scipy.optimize.brentq(lambda j: f(j) - threshold, neighbour, end,
                                                xtol=1e-14 * (joins[-1] - joins[0]))))
    return ends[0], ends[1]


def checked_xy(x, y, min_side, alpha, n_null) -> tuple[np.ndarray, np.ndarray]:
    """Return ``x, y`` as float arrays, or refuse the arguments a change-point fit shares.

    Parameters
    ----------
    x, y : array_like
        Abscissae and ordinates [any units]: 1-D, of one length, finite.
    min_side : int
        Fewest points on each side [-], an integer >= 2.
    alpha : float
        Level [-], in (0, 1).
    n_null : int
        Monte-Carlo draws [-], an integer >= 19.

    Returns
    -------
    tuple of ndarray
        ``x, y`` as float64 [any units].
    """
    x = np.asarray(x, dtype=np.float64)
    y = np.asarray(y, dtype=np.float64)
    if x.ndim != 1 or x.shape != y.shape:
        raise SignalError("x", f"shape {x.shape} vs {y.shape}", "give 1-D x and y of one length")
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise SignalError("y", "non-finite value", "give finite x and y")
    if int(min_side) != min_side or min_side < 2:
        raise SignalError("min_side", min_side, "must be an integer >= 2")
    if not 0.0 < alpha < 1.0:
        raise SignalError("alpha", alpha, "must lie in (0, 1)")
    if int(n_null) != n_null or n_null < 19:
        raise SignalError("n_null", n_null, "must be an integer >= 19 (a p-value below 0.05)")
    return x, y


def standardised(x, y):
    """Return the sort order, centre and span of ``x`` and the sorted ``(x - centre)/span, y``.

    Parameters
    ----------
    x, y : ndarray
        Abscissae and ordinates [any units], as :func:`checked_xy` gives them.

    Returns
    -------
    tuple
        ``order`` [-], ``centre``, ``scale`` [unit of x], ``xs`` [-], ``ys`` [unit of y].
    """
    order = np.argsort(x, kind="stable")
    centre, scale = float(np.mean(x)), float(np.ptp(x))
    if scale <= 0.0:
        raise SignalError("x", "all equal", "give distinct abscissae")
    return order, centre, scale, (x[order] - centre) / scale, y[order]


def two_segment_fit(x, y, min_side: int = 3, alpha: float = 0.05, robust: bool = True, *,
                    grid_points: int = 401, n_null: int = 4999, seed: int = 0) -> ChangePoint:
    r"""Fit a continuous two-segment line and test it against a straight line.

    Parameters
    ----------
    x : array_like
        Abscissae [any unit], at least two distinct ones on either side of the search range.
    y : array_like
        Ordinates [any unit].
    min_side : int
        The join is searched between the ``min_side``-th points from each end [-], >= 2.
    alpha : float
        Level of the test and of the interval (``1 - alpha`` confidence) [-].
    robust : bool
        Try leaving each point out; the point whose removal lowers the RSS most is flagged
        (and the fit without it returned) when its externally studentised residual
        :math:`|y_i - \hat y_{(i)}| / (s_{(i)} \sqrt{1 + h_i})`, with
        :math:`s_{(i)}^2 = \mathrm{RSS}_{(i)}/(n - 5)`, exceeds the Bonferroni quantile
        :math:`t_{n-5;\,1 - \mathrm{OUTLIER\_LEVEL}/(2n)}` (Cook and Weisberg 1982,
        "Residuals and influence in regression", §2.2.1; Lund 1975, Technometrics 17).
    grid_points : int
        Joins on the search grid [-].
    n_null : int
        Monte-Carlo draws of the null law [-].
    seed : int
        Seed of those draws [-].

    Returns
    -------
    ChangePoint
        The join, its interval, the slopes, the p-value, the outlier and the RSS.
    """
    x, y = checked_xy(x, y, min_side, alpha, n_null)
    if int(grid_points) != grid_points or grid_points < 1:
        raise SignalError("grid_points", grid_points, "must be an integer >= 1")
    grid_points = int(grid_points)
    least = max(2 * int(min_side) + 1, 6)
    if x.size < least:
        raise SignalError("x", f"{x.size} points", f"give at least {least} points")
    order, centre, scale, xs, ys = standardised(x, y)
    if not xs[min_side - 1] < xs[xs.size - min_side]:
        raise SignalError("x", "repeated abscissae", "the search range between the ends is empty")

    keep = np.arange(xs.size)
    outlier = None
    if robust and xs.size - 1 >= least:
        outlier = _leave_one_out(xs, ys, min_side, grid_points)
        if outlier is not None:
            keep = np.delete(keep, outlier)
    xk, yk = xs[keep], ys[keep]
    join, rss, design, grid_rss, f = _fit(xk, yk, min_side, grid_points)
    n = xk.size
    observed = design.statistic(yk[None, :])[0]
    null = _null_law(xk.tobytes(), float(design.joins[0]), float(design.joins[-1]),
                     grid_points, int(n_null), int(seed))
    exceed = null.size - np.searchsorted(null, observed, side="left")
    p_value = float((1 + exceed) / (null.size + 1))
    a, b, c = _coefficients(xk, yk, join)
    original = None if outlier is None else int(order[outlier])
    if not (p_value < alpha and c > 0.0):
        line = np.polyfit(xk, yk, 1)
        rss_line = float(np.sum((yk - np.polyval(line, xk)) ** 2))
        return ChangePoint(False, None, None, None, float(line[0] / scale),
                           float(line[0] / scale), p_value, original, rss_line)
    threshold = rss * (1.0 + scipy.stats.f.ppf(1.0 - alpha, 1, n - 4) / (n - 4))
    low, high = _interval(design, grid_rss, f, join, threshold)
    return ChangePoint(True, float(join * scale + centre), low * scale + centre,
                       high * scale + centre,
                       float(b / scale), float((b + c) / scale), p_value, original, float(rss))


def _leave_one_out(xs, ys, min_side, grid_points) -> int | None:
    """Return the index whose removal lowers the grid RSS most, if it is an outlier."""
    best, best_rss = None, np.inf
    for i in range(xs.size):
        xi, yi = np.delete(xs, i), np.delete(ys, i)
        if not xi[min_side - 1] < xi[xi.size - min_side]:
            continue
        joins = np.linspace(xi[min_side - 1], xi[xi.size - min_side], grid_points)
        rss = _Design(xi, joins).rss(yi)
        if rss.min() < best_rss:
            best, best_rss, best_join = i, float(rss.min()), float(joins[np.argmin(rss)])
    if best is None:
        return None
    xi, yi = np.delete(xs, best), np.delete(ys, best)
    design = np.column_stack([np.ones_like(xi), xi, np.maximum(0.0, xi - best_join)])
    coef, *_ = np.linalg.lstsq(design, yi, rcond=None)
    row = np.array([1.0, xs[best], max(0.0, xs[best] - best_join)])
    leverage = float(row @ np.linalg.solve(design.T @ design, row))
    dof = xi.size - 4
    floor = 1e-9 * max(float(np.ptp(ys)), float(np.max(np.abs(ys))), 1e-300)
    spread = max(np.sqrt(best_rss / dof), floor)
    deleted = abs(ys[best] - row @ coef) / (spread * np.sqrt(1.0 + leverage))
    limit = scipy.stats.t.ppf(1.0 - OUTLIER_LEVEL / (2 * xs.size), dof)
    return best if deleted > limit else None
