r"""Global sensitivity of a study's outputs: Sobol' indices, Morris screening and quantiles.

**Sobol' indices** (Sobol', *Math. Comput. Simul.* 55 (2001) 271) split the variance of an
output :math:`Y = f(X_1, \dots, X_d)` of independent inputs:

.. math::
    S_i = \frac{V[E(Y \mid X_i)]}{V(Y)}, \qquad
    S_{Ti} = \frac{E[V(Y \mid X_{\sim i})]}{V(Y)}, \qquad
    S_{ij} = \frac{V[E(Y \mid X_i, X_j)]}{V(Y)} - S_i - S_j .

They are estimated on the rows of :func:`gearpump.numerics.sampling.saltelli_points`, in
order, by SALib's ``analyze.sobol``: Saltelli et al., *Comput. Phys. Commun.* 181 (2010) 259,
eq. (b) of Table 2 for :math:`S_i` and Jansen's estimator (ibid., eq. (f)) for
:math:`S_{Ti}`; the 95 % half-widths come from a bootstrap of the base rows.

**Morris screening** (Morris, *Technometrics* 33 (1991) 161; Campolongo, Cariboni & Saltelli,
*Environ. Model. Softw.* 22 (2007) 1509) averages the elementary effects of each input along
``r`` one-at-a-time trajectories. Here an effect is taken in the input's physical units and
scaled by the width :math:`w_i = h_i - l_i` of its
:meth:`~gearpump.numerics.sampling.Distribution.bounds`,

.. math::
    EE_i = \frac{f(\dots, x_i + \Delta x_i, \dots) - f(\dots, x_i, \dots)}{\Delta x_i}\, w_i,
    \qquad \mu^*_i = \frac{1}{r}\sum |EE_i|, \quad \mu_i = \frac{1}{r}\sum EE_i, \quad
    \sigma_i = \mathrm{std}(EE_i),

so that :math:`EE_i` has the output's units and, for :math:`y = \sum c_i x_i`, equals
:math:`c_i w_i` whatever the law (for uniform laws it is SALib's unscaled effect).

Knows nothing of pumps; all values are SI floats.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gearpump.errors import DomainError
from gearpump.numerics.sampling import Distribution, _check_distributions, _check_levels, _whole

#: z of a two-sided 95 % normal interval [-]
Z95 = 1.959963984540054


@dataclass(frozen=True)
class SobolIndices:
    """First, total and (optionally) second-order Sobol' indices of one output.

    Attributes
    ----------
    names : tuple of str
        The inputs, in column order.
    first : ndarray
        :math:`S_i` [-], shape (d,).
    first_conf : ndarray
        Bootstrap 95 % half-width of ``first`` [-].
    total : ndarray
        :math:`S_{Ti}` [-], shape (d,).
    total_conf : ndarray
        Bootstrap 95 % half-width of ``total`` [-].
    second : ndarray or None
        :math:`S_{ij}` [-], shape (d, d), symmetric, 0 on the diagonal (which is no index);
        None without second order.
    second_conf : ndarray or None
        Bootstrap 95 % half-width of ``second`` [-], same layout; None without second order.
    """

    names: tuple[str, ...]
    first: np.ndarray
    first_conf: np.ndarray
    total: np.ndarray
    total_conf: np.ndarray
    second: np.ndarray | None = None
    second_conf: np.ndarray | None = None


@dataclass(frozen=True)
class MorrisIndices:
    r"""Morris elementary-effect statistics of one output (effects scaled by bounds() widths).

    Attributes
    ----------
    names : tuple of str
        The inputs, in column order.
    mu_star : ndarray
        :math:`\mu^*_i`, mean absolute effect [output's units], shape (d,).
    mu_star_conf : ndarray
        Bootstrap 95 % half-width of ``mu_star`` [output's units].
    sigma : ndarray
        Standard deviation of the effects (ddof = 1) [output's units].
    mu : ndarray
        Mean effect, with sign [output's units].
    """

    names: tuple[str, ...]
    mu_star: np.ndarray
    mu_star_conf: np.ndarray
    sigma: np.ndarray
    mu: np.ndarray


def _check_names(names) -> tuple[str, ...]:
    if isinstance(names, str) or not isinstance(names, Sequence) or not names \
            or not all(isinstance(n, str) and n for n in names):
        raise DomainError("names", names, "must be a non-empty sequence of input names")
    if len(set(names)) != len(names):
        raise DomainError("names", list(names), "must not repeat a name")
    return tuple(names)


def _check_outputs(outputs, rows: int) -> np.ndarray:
    y = np.asarray(outputs, dtype=float)
    if y.ndim == 2 and y.shape[1] == 1:
        y = y[:, 0]
    if y.ndim != 1:
        raise DomainError("outputs", f"shape {y.shape}", "must be one value per row of the design")
    if y.size != rows:
        raise DomainError("outputs", f"{y.size} values",
                          f"must be {rows}, one per row of the design")
    bad = np.flatnonzero(~np.isfinite(y))
    if bad.size:
        shown = ", ".join(str(i) for i in bad[:5]) + (" ..." if bad.size > 5 else "")
        raise DomainError("outputs", f"{bad.size} failed values (rows {shown})",
                          "must all be finite: the indices need every row of the design")
    if not np.ptp(y) > 0.0:
        raise DomainError("outputs", float(y[0]), "is constant: the indices are undefined")
    return y


def sobol_indices(names: Sequence[str], outputs: np.ndarray, n: int, second_order: bool = False,
                  seed: int = 0, num_resamples: int = 1000) -> SobolIndices:
    """Sobol' indices of one output from the rows of the Saltelli design, in order.

    Parameters
    ----------
    names : sequence of str
        The d inputs, in the design's column order.
    outputs : ndarray
        The output at each row of ``saltelli_points(n, ..., second_order)`` [output's units],
        n (d + 2) values (n (2 d + 2) with second order), all finite.
    n : int
        The base sample size of the design (>= 2).
    second_order : bool
        Whether the design (and the result) has second-order indices.
    seed : int
        Seed of the bootstrap (>= 0).
    num_resamples : int
        Bootstrap resamples of the confidence half-widths (>= 10).

    Returns
    -------
    SobolIndices
        The indices [-] with their 95 % half-widths.
    """
    names = _check_names(names)
    d = len(names)
    n = _whole("n", n, 2)
    seed, num_resamples = _whole("seed", seed, 0), _whole("num_resamples", num_resamples, 10)
    if second_order and d < 2:
        raise DomainError("second_order", second_order, "needs at least 2 inputs")
    y = _check_outputs(outputs, n * (2 * d + 2 if second_order else d + 2))
    from SALib.analyze import sobol

    problem = {"num_vars": d, "names": list(names), "bounds": [[0.0, 1.0]] * d}
    found = sobol.analyze(problem, y, calc_second_order=bool(second_order),
                          num_resamples=num_resamples, conf_level=0.95, seed=seed)
    second = second_conf = None
    if second_order:
        second, second_conf = (_symmetric(found[k]) for k in ("S2", "S2_conf"))
    return SobolIndices(names, np.asarray(found["S1"], float), np.asarray(found["S1_conf"], float),
                        np.asarray(found["ST"], float), np.asarray(found["ST_conf"], float),
                        second, second_conf)


def _symmetric(upper: np.ndarray) -> np.ndarray:
    """SALib's upper-triangular (NaN elsewhere) matrix made symmetric, 0 on the diagonal."""
    m = np.triu(np.nan_to_num(np.asarray(upper, dtype=float)), k=1)
    return m + m.T


def _is_unit_grid(points: np.ndarray, levels: int) -> bool:
    grid = points * (levels - 1)
    return bool(np.all((points >= 0.0) & (points <= 1.0))
                and np.allclose(grid, np.round(grid), rtol=0.0, atol=1e-9))


def morris_indices(names: Sequence[str], unit_points_or_points: np.ndarray, outputs: np.ndarray,
                   distributions: Sequence[Distribution], levels: int = 4, seed: int = 0,
                   num_resamples: int = 1000) -> MorrisIndices:
    r"""Morris statistics of one output, effects in physical units scaled by bounds() widths.

    See the module docstring: :math:`EE_i = (\Delta y / \Delta x_i)\, w_i`, with
    :math:`\Delta x_i` the physical step of input i and :math:`w_i` the width of its
    ``bounds()``.

    Parameters
    ----------
    names : sequence of str
        The d inputs, in column order.
    unit_points_or_points : ndarray
        The design, shape (r (d + 1), d): the physical rows of ``morris_points`` [each input's
        units], or the unit rows of ``morris_unit_points`` [-] (read as such when every value
        lies on the grid k / (levels - 1) in [0, 1]; they are then mapped as morris_points
        maps them).
    outputs : ndarray
        The output at each row [output's units], all finite.
    distributions : sequence of Distribution
        The inputs' laws (their bounds() give the widths).
    levels : int
        Grid levels of the design (even, >= 2).
    seed : int
        Seed of the bootstrap (>= 0).
    num_resamples : int
        Bootstrap resamples of ``mu_star_conf`` (>= 10).

    Returns
    -------
    MorrisIndices
        mu*, its 95 % half-width, sigma and mu [output's units].
    """
    names = _check_names(names)
    laws = _check_distributions(distributions)
    d = len(names)
    if len(laws) != d:
        raise DomainError("distributions", f"{len(laws)} laws", f"must be one per name ({d})")
    levels = _check_levels(levels)
    seed, num_resamples = _whole("seed", seed, 0), _whole("num_resamples", num_resamples, 10)
    x = np.asarray(unit_points_or_points, dtype=float)
    if x.ndim != 2 or x.shape[1] != d or x.shape[0] % (d + 1) or x.shape[0] < d + 1:
        raise DomainError("unit_points_or_points", f"shape {x.shape}",
                          f"must have r ({d} + 1) rows of {d} columns (Morris trajectories)")
    if _is_unit_grid(x, levels):
        x = np.column_stack([law.ppf_within_bounds(x[:, j]) for j, law in enumerate(laws)])
    y = _check_outputs(outputs, x.shape[0])
    r = x.shape[0] // (d + 1)
    widths = np.array([law.bounds()[1] - law.bounds()[0] for law in laws])
    steps = np.diff(x.reshape(r, d + 1, d), axis=1)                  # (r, d, d)
    dy = np.diff(y.reshape(r, d + 1), axis=1)                         # (r, d)
    moved = steps != 0.0
    if not (np.all(moved.sum(axis=2) == 1) and np.all(moved.sum(axis=1) == 1)):
        raise DomainError("unit_points_or_points", f"{r} trajectories",
                          "each step must move exactly one input and each input move once")
    which = moved.argmax(axis=2)                                      # input moved at each step
    dx = np.take_along_axis(steps, which[..., None], axis=2)[..., 0]
    effects = np.empty((d, r))
    rows = np.arange(r)[:, None]
    effects[which, rows] = dy / dx * widths[which]
    mu_star = np.abs(effects).mean(axis=1)
    sigma = effects.std(axis=1, ddof=1) if r > 1 else np.zeros(d)
    rng = np.random.default_rng(seed)
    picks = rng.integers(r, size=(num_resamples, r))
    resampled = np.abs(effects)[:, picks].mean(axis=2)                # (d, num_resamples)
    conf = Z95 * resampled.std(axis=1, ddof=1)
    return MorrisIndices(names, mu_star, conf, sigma, effects.mean(axis=1))


def quantile_key(probability: float) -> str:
    """Key of a quantile in :func:`quantile_summary`: ``q`` and the percent, two digits.

    0.05 -> ``"q05"``, 0.5 -> ``"q50"``, 1 -> ``"q100"``; a percent that is no integer keeps
    its decimals with ``p`` for the point (0.999 -> ``"q99p9"``, 0.001 -> ``"q00p1"``).

    Parameters
    ----------
    probability : float
        In [0, 1] [-].

    Returns
    -------
    str
        The key.
    """
    p = float(probability)
    if not 0.0 <= p <= 1.0:
        raise DomainError("probabilities", probability, "must lie in [0, 1]")
    percent = round(100.0 * p, 10)
    whole = math.floor(percent)
    if percent == whole:
        return f"q{whole:02d}"
    return f"q{whole:02d}p" + f"{percent - whole:.10f}".rstrip("0")[2:]


def quantile_summary(values: np.ndarray,
                     probabilities: Sequence[float] = (0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99)
                     ) -> dict:
    """Count, mean, spread, extremes and quantiles of the finite values of one output.

    Non-finite values (a failed point's NaN) are left out and counted as ``n_missing``.
    Quantiles are numpy's default (linear interpolation between order statistics,
    Hyndman & Fan, *Am. Stat.* 50 (1996) 361, definition 7).

    Parameters
    ----------
    values : ndarray
        The output's values [output's units], any shape.
    probabilities : sequence of float
        The quantiles' probabilities [-] in [0, 1], distinct keys (see :func:`quantile_key`).

    Returns
    -------
    dict
        ``n``, ``n_missing`` (ints), ``mean``, ``std`` (ddof = 1; 0 for one value), ``min``,
        ``max`` and one ``q..`` key per probability [output's units]; with no finite value
        every statistic is None.
    """
    v = np.asarray(values, dtype=float).ravel()
    keys = [quantile_key(p) for p in probabilities]
    if len(set(keys)) != len(keys):
        raise DomainError("probabilities", list(probabilities), "must not repeat a quantile")
    finite = v[np.isfinite(v)]
    out = {"n": int(finite.size), "n_missing": int(v.size - finite.size)}
    if not finite.size:
        return {**out, **dict.fromkeys(["mean", "std", "min", "max", *keys])}
    out.update(mean=float(finite.mean()),
               std=float(finite.std(ddof=1)) if finite.size > 1 else 0.0,
               min=float(finite.min()), max=float(finite.max()))
    if keys:
        found = np.quantile(finite, [float(p) for p in probabilities])
        out.update({k: float(q) for k, q in zip(keys, found)})
    return out
