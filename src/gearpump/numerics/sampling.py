r"""Probability laws of uncertain inputs and the designs that sample them (no pump physics).

A :class:`Distribution` is one input's law: uniform, normal, lognormal or triangular, optionally
truncated to :math:`[l, h]`. Every design is drawn in the open unit cube and mapped to physical
values column by column through the inverse CDF of the (truncated) law (inverse-transform
sampling, Devroye, *Non-Uniform Random Variate Generation*, 1986, §II.2):

.. math::
    x = F^{-1}\bigl(F(l) + u\,[F(h) - F(l)]\bigr), \qquad u \in (0, 1).

The designs are: independent random points (numpy ``Generator``), Latin hypercube (McKay,
Beckman & Conover, *Technometrics* 21 (1979) 239, scipy's ``LatinHypercube``), a scrambled
Sobol' sequence (Owen-scrambled, scipy's ``Sobol``), Saltelli's cross-sampled Sobol' design for
variance-based indices (Saltelli, *Comput. Phys. Commun.* 145 (2002) 280, SALib's
``sample.sobol``) and Morris trajectories for elementary-effect screening (Morris,
*Technometrics* 33 (1991) 161, SALib's ``sample.morris``). Every design is deterministic for
its seed.

All values are SI floats; the module knows nothing of pumps or units.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from gearpump.errors import DomainError

DISTRIBUTIONS = ("uniform", "normal", "lognormal", "triangular")
SAMPLE_METHODS = ("random", "lhs", "sobol", "morris")

#: smallest distance of a unit-cube coordinate from 0 and 1 [-] (1 - 2**-53 is a float)
UNIT_EPS = 2.0 ** -53
#: probability below -3 standard deviations, :math:`\Phi(-3)` [-]; bounds() of the
#: unbounded laws cut this much from each tail
TAIL = 0.5 * math.erfc(3.0 / math.sqrt(2.0))


def _ndtr(z):
    from scipy.special import ndtr

    return ndtr(z)


def _ndtri(p):
    from scipy.special import ndtri

    return ndtri(p)


def _phi(z):
    """Return the standard normal density, 0 at infinite z."""
    z = np.asarray(z, dtype=float)
    with np.errstate(over="ignore", invalid="ignore"):
        out = np.exp(-0.5 * z * z) / math.sqrt(2.0 * math.pi)
    return np.where(np.isfinite(z), out, 0.0)


def _z_phi(z: float) -> float:
    """Return z times the standard normal density at z, 0 at infinite z."""
    return float(z * _phi(z)) if math.isfinite(z) else 0.0


def _finite(field: str, value) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise DomainError(field, value, "must be a real number") from None
    if not math.isfinite(out):
        raise DomainError(field, value, "must be finite")
    return out


def _whole(field: str, value, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise DomainError(field, value, f"must be an integer >= {minimum}")
    if value < minimum:
        raise DomainError(field, value, f"must be >= {minimum}")
    return int(value)


@dataclass(frozen=True)
class Distribution:
    r"""The law of one uncertain input, optionally truncated.

    ``normal`` is :math:`N(a, b^2)`; ``lognormal`` is :math:`a\,e^{bZ}` with :math:`Z \sim
    N(0, 1)` (median :math:`a`, :math:`\ln` standard deviation :math:`b`); ``triangular``
    has support :math:`[a, b]` and mode :math:`c`.

    Attributes
    ----------
    kind : str
        One of :data:`DISTRIBUTIONS`.
    a : float
        uniform and triangular: low end; normal: mean; lognormal: median (> 0) [input's units].
    b : float
        uniform and triangular: high end [input's units]; normal: standard deviation (> 0)
        [input's units]; lognormal: standard deviation of :math:`\ln x` (> 0) [-].
    c : float or None
        triangular: the mode, :math:`a \le c \le b` [input's units]; None for the others.
    truncate : tuple of float or None
        ``(low, high)`` [input's units]: the law conditioned on :math:`low \le x \le high`
        (either end may be infinite); None for no truncation.
    """

    kind: str
    a: float
    b: float
    c: float | None = None
    truncate: tuple[float, float] | None = None

    def __post_init__(self):
        """Check the parameters and store them as floats."""
        if self.kind not in DISTRIBUTIONS:
            raise DomainError("kind", self.kind, f"must be one of {', '.join(DISTRIBUTIONS)}")
        a, b = _finite("a", self.a), _finite("b", self.b)
        object.__setattr__(self, "a", a)
        object.__setattr__(self, "b", b)
        if self.kind in ("uniform", "triangular") and not a < b:
            raise DomainError("b", b, "must exceed {a} (the low end)")
        if self.kind in ("normal", "lognormal") and not b > 0.0:
            raise DomainError("b", b, "must be > 0 (a standard deviation)")
        if self.kind == "lognormal" and not a > 0.0:
            raise DomainError("a", a, "must be > 0 (the median of a lognormal law)")
        if self.kind == "triangular":
            if self.c is None:
                raise DomainError("c", None, "the mode of a triangular law is required")
            c = _finite("c", self.c)
            if not a <= c <= b:
                raise DomainError("c", c, "must lie in [{a}, {b}] (the mode)")
            object.__setattr__(self, "c", c)
        elif self.c is not None:
            raise DomainError("c", self.c, "only a triangular law has a mode")
        if self.truncate is not None:
            try:
                low, high = (float(v) for v in self.truncate)
            except (TypeError, ValueError):
                raise DomainError("truncate", self.truncate,
                                  "must be a pair (low, high) of numbers") from None
            if math.isnan(low) or math.isnan(high) or not low < high:
                raise DomainError("truncate", self.truncate, "must be (low, high) with low < high")
            object.__setattr__(self, "truncate", (low, high))
            if not self._mass() > 0.0:
                raise DomainError("truncate", self.truncate, "holds no probability of the law")

    # --- the untruncated law ----------------------------------------------------------------

    def _standard(self, x):
        """Return the standard score of x for the normal and lognormal laws [-]."""
        x = np.asarray(x, dtype=float)
        if self.kind == "normal":
            return (x - self.a) / self.b
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(x > 0.0, np.log(np.where(x > 0.0, x, 1.0) / self.a) / self.b, -np.inf)

    def _from_standard(self, z):
        z = np.asarray(z, dtype=float)
        if self.kind == "normal":
            return self.a + self.b * z
        return self.a * np.exp(self.b * z)

    def _base_cdf(self, x):
        x = np.asarray(x, dtype=float)
        a, b = self.a, self.b
        if self.kind == "uniform":
            return np.clip((x - a) / (b - a), 0.0, 1.0)
        if self.kind == "triangular":
            c = self.c
            left = (x - a) ** 2 / ((b - a) * (c - a)) if c > a else np.zeros_like(x)
            right = 1.0 - (b - x) ** 2 / ((b - a) * (b - c)) if b > c else np.ones_like(x)
            return np.where(x <= a, 0.0, np.where(x >= b, 1.0, np.where(x <= c, left, right)))
        return _ndtr(self._standard(x))

    def _base_ppf(self, p):
        p = np.asarray(p, dtype=float)
        a, b = self.a, self.b
        if self.kind == "uniform":
            return a + p * (b - a)
        if self.kind == "triangular":
            c = self.c
            split = (c - a) / (b - a)
            left = a + np.sqrt(np.clip(p, 0.0, 1.0) * (b - a) * (c - a))
            right = b - np.sqrt(np.clip(1.0 - p, 0.0, 1.0) * (b - a) * (b - c))
            return np.where(p <= split, left, right)
        return self._from_standard(_ndtri(p))

    def _support(self) -> tuple[float, float]:
        if self.kind in ("uniform", "triangular"):
            return self.a, self.b
        return (-math.inf if self.kind == "normal" else 0.0), math.inf

    def _cut(self) -> tuple[float, float]:
        """Return the support intersected with the truncation [input's units]."""
        low, high = self._support()
        if self.truncate is not None:
            low, high = max(low, self.truncate[0]), min(high, self.truncate[1])
        return low, high

    def _cut_standard(self) -> tuple[float, float]:
        """Return the standard scores of the cut ends [-] (normal and lognormal laws)."""
        low, high = self._cut()
        return float(self._standard(low)), float(self._standard(high))

    def _mass(self) -> float:
        r"""Return the probability of the cut under the untruncated law [-].

        Far above the median it is taken from the upper tails, :math:`\Phi(-z_l) -
        \Phi(-z_h)`, which keep their digits (``1 - small`` would not).
        """
        low, high = self._cut()
        if not low < high:
            return 0.0
        if self.kind in ("uniform", "triangular"):
            return float(self._base_cdf(high) - self._base_cdf(low))
        z_low, z_high = self._cut_standard()
        if z_low > 0.0:
            return float(_ndtr(-z_low) - _ndtr(-z_high))
        return float(_ndtr(z_high) - _ndtr(z_low))

    # --- the (truncated) law ----------------------------------------------------------------

    def cdf(self, x: np.ndarray) -> np.ndarray:
        r"""Cumulative distribution function of the (truncated) law.

        Parameters
        ----------
        x : ndarray
            Values [input's units].

        Returns
        -------
        ndarray
            :math:`P(X \le x)` [-], of the shape of ``x``.
        """
        x = np.asarray(x, dtype=float)
        low, high = self._cut()
        x = np.clip(x, low, high)
        if self.kind in ("uniform", "triangular"):
            f_low, f_high = self._base_cdf(low), self._base_cdf(high)
            out = (self._base_cdf(x) - f_low) / (f_high - f_low)
        else:     # below the median from the lower tail, above it from the upper one
            z, z_low, mass = self._standard(x), self._cut_standard()[0], self._mass()
            out = np.where(z <= 0.0, (_ndtr(z) - _ndtr(z_low)) / mass,
                           (_ndtr(-z_low) - _ndtr(-z)) / mass)
        return np.clip(out, 0.0, 1.0)

    def ppf(self, u: np.ndarray) -> np.ndarray:
        r"""Inverse CDF of the (truncated) law, :math:`F^{-1}(F(l) + u[F(h) - F(l)])`.

        Parameters
        ----------
        u : ndarray
            Probabilities [-] in [0, 1]; strictly inside where the law is unbounded.

        Returns
        -------
        ndarray
            The quantiles [input's units], of the shape of ``u``, inside the truncation.
        """
        u = np.asarray(u, dtype=float)
        bad = ~((u >= 0.0) & (u <= 1.0))
        if bad.any():
            raise DomainError("u", float(u[bad].flat[0]), "must lie in [0, 1] (a probability)")
        low, high = self._cut()
        if self.kind in ("uniform", "triangular"):
            f_low, f_high = self._base_cdf(low), self._base_cdf(high)
            x = self._base_ppf(f_low + u * (f_high - f_low))
        else:
            # F(z) = Phi(z_l) + u m below the median; Phi(-z) = Phi(-z_h) + (1 - u) m above it
            z_low, z_high = self._cut_standard()
            mass = self._mass()
            lower = _ndtr(z_low) + u * mass
            upper = _ndtr(-z_high) + (1.0 - u) * mass
            z = np.where(lower <= 0.5, _ndtri(np.minimum(lower, 0.5)), -_ndtri(np.minimum(upper, 0.5)))
            x = self._from_standard(z)
        x = np.clip(x, low, high)
        x = np.where(u == 0.0, low, np.where(u == 1.0, high, x))     # the ends exactly
        if not np.all(np.isfinite(x)):
            raise DomainError("u", float(u[~np.isfinite(x)].flat[0]),
                              "must lie inside (0, 1): the law is unbounded there")
        return x

    def bounds(self) -> tuple[float, float]:
        r"""Finite range of the law, used by Morris designs and figures.

        uniform and triangular: :math:`[a, b]`; normal: :math:`a \mp 3b`; lognormal:
        :math:`a e^{\mp 3b}` (the quantiles :math:`\Phi(\mp 3)` = 0.00135, 0.99865); a finite
        truncation end that cuts the support replaces the end on its side.

        Returns
        -------
        tuple of float
            ``(low, high)`` [input's units].
        """
        if self.kind in ("uniform", "triangular"):
            low, high = self.a, self.b
        else:
            low, high = (float(v) for v in self._from_standard(np.array([-3.0, 3.0])))
        cut_low, cut_high = self._cut()
        support_low, support_high = self._support()
        if cut_low > support_low:
            low = cut_low
        if cut_high < support_high:
            high = cut_high
        return float(low), float(high)

    def ppf_within_bounds(self, u: np.ndarray) -> np.ndarray:
        r"""Map unit coordinates onto :meth:`bounds` through the law's quantiles.

        :math:`u` becomes the quantile of :math:`F(l_b) + u\,[F(h_b) - F(l_b)]`,
        :math:`(l_b, h_b)` the bounds: linear for a uniform law, :meth:`ppf` itself for a
        bounded or truncated one.

        Parameters
        ----------
        u : ndarray
            Unit-cube coordinates [-] in [0, 1].

        Returns
        -------
        ndarray
            Values [input's units] in :meth:`bounds`, of the shape of ``u``.
        """
        u = np.asarray(u, dtype=float)
        if not np.all((u >= 0.0) & (u <= 1.0)):
            bad = u[~((u >= 0.0) & (u <= 1.0))]
            raise DomainError("u", float(bad.flat[0]), "must lie in [0, 1]")
        p_low, p_high = (float(v) for v in self.cdf(np.array(self.bounds())))
        low, high = self.bounds()
        return np.clip(self.ppf(np.clip(p_low + u * (p_high - p_low), 0.0, 1.0)), low, high)

    def mean(self) -> float:
        """Return the mean of the (truncated) law: analytic, or exact Gauss-Legendre quadrature.

        Returns
        -------
        float
            :math:`E[X]` [input's units].
        """
        return self._moments()[0]

    def std(self) -> float:
        r"""Return the standard deviation of the (truncated) law (methods as :meth:`mean`).

        Returns
        -------
        float
            :math:`\sqrt{\mathrm{Var}\,X}` [input's units].
        """
        return self._moments()[1]

    def _moments(self) -> tuple[float, float]:
        low, high = self._cut()
        a, b = self.a, self.b
        if self.kind == "uniform":
            return 0.5 * (low + high), (high - low) / math.sqrt(12.0)
        if self.kind == "triangular":
            return self._triangular_moments(low, high)
        if self.truncate is None and self.kind == "normal":
            return a, b
        if self.truncate is None:          # lognormal: a e^(b^2/2), a e^(b^2/2) sqrt(e^(b^2) - 1)
            return a * math.exp(0.5 * b * b), a * math.exp(0.5 * b * b) * math.sqrt(math.expm1(b * b))
        z_low, z_high = self._cut_standard()
        mass = self._mass()
        if self.kind == "normal":
            # truncated normal (Johnson, Kotz & Balakrishnan, Continuous Univariate
            # Distributions vol. 1, 2nd ed., 1994, ch. 13 sec. 10.1)
            shift = float(_phi(z_low) - _phi(z_high)) / mass
            spread = _z_phi(z_low) - _z_phi(z_high)
            var = b * b * (1.0 + spread / mass - shift * shift)
            return a + b * shift, math.sqrt(max(var, 0.0))

        # truncated lognormal: E[X^k] = a^k exp(k^2 b^2 / 2) [Phi(z_h - k b) - Phi(z_l - k b)]
        # / mass (the moment generating function of the truncated normal, ibid. ch. 14)
        def moment(k):
            upper = (z_low - k * b) > 0.0            # both ends above the shifted median
            if upper:
                tail = _ndtr(-(z_low - k * b)) - _ndtr(-(z_high - k * b))
            else:
                tail = _ndtr(z_high - k * b) - _ndtr(z_low - k * b)
            return a ** k * math.exp(0.5 * k * k * b * b) * float(tail) / mass

        m1, m2 = moment(1), moment(2)
        return m1, math.sqrt(max(m2 - m1 * m1, 0.0))

    def _triangular_moments(self, low: float, high: float) -> tuple[float, float]:
        """Return the mean and standard deviation of the truncated triangular law.

        The density is linear on each side of the mode, so three-point Gauss-Legendre on each
        piece integrates x f and x^2 f exactly.
        """
        a, b, c = self.a, self.b, self.c
        nodes, weights = np.polynomial.legendre.leggauss(3)
        pieces = [(low, min(c, high)), (max(c, low), high)]
        m0 = m1 = m2 = 0.0
        for lo, hi in pieces:
            if not hi > lo:
                continue
            x = 0.5 * (hi + lo) + 0.5 * (hi - lo) * nodes
            f = np.where(x <= c, 2.0 * (x - a) / ((b - a) * (c - a)) if c > a else 0.0,
                         2.0 * (b - x) / ((b - a) * (b - c)) if b > c else 0.0)
            w = 0.5 * (hi - lo) * weights * f
            m0, m1, m2 = m0 + w.sum(), m1 + (w * x).sum(), m2 + (w * x * x).sum()
        mean = m1 / m0
        return float(mean), float(math.sqrt(max(m2 / m0 - mean * mean, 0.0)))


def _check_distributions(distributions) -> list[Distribution]:
    laws = list(distributions) if isinstance(distributions, Sequence) else None
    if not laws or not all(isinstance(d, Distribution) for d in laws):
        raise DomainError("distributions", distributions,
                          "must be a non-empty sequence of Distribution objects")
    return laws


def _check_seed(seed) -> int:
    return _whole("seed", seed, 0)


def _map(unit: np.ndarray, laws: list[Distribution], within_bounds: bool = False) -> np.ndarray:
    """Map unit-cube columns to physical values through each law."""
    out = np.empty_like(unit, dtype=float)
    for j, law in enumerate(laws):
        out[:, j] = law.ppf_within_bounds(unit[:, j]) if within_bounds else law.ppf(unit[:, j])
    return out


def unit_samples(method: str, n: int, dims: int, seed: int) -> np.ndarray:
    """Draw ``n`` points in the open unit cube, deterministic for the seed.

    ``random``: ``numpy.random.default_rng(seed).random``; ``lhs``: scipy's
    ``LatinHypercube`` (one point in each of the ``n`` strata of every dimension);
    ``sobol``: scipy's scrambled ``Sobol`` sequence, ``random_base2(ceil(log2 n))`` with its
    first ``n`` points kept (balanced when ``n`` is a power of 2). Coordinates are clipped to
    ``[UNIT_EPS, 1 - UNIT_EPS]``.

    Parameters
    ----------
    method : str
        ``"random"``, ``"lhs"`` or ``"sobol"``.
    n : int
        Number of points (>= 1).
    dims : int
        Number of dimensions (>= 1).
    seed : int
        Seed (>= 0).

    Returns
    -------
    ndarray
        Shape (n, dims), coordinates [-] strictly inside (0, 1).
    """
    if method not in ("random", "lhs", "sobol"):
        rule = ("has n (dims + 1) rows: draw it with morris_points" if method == "morris"
                else "must be one of random, lhs, sobol")
        raise DomainError("method", method, rule)
    n, dims, seed = _whole("n", n, 1), _whole("dims", dims, 1), _check_seed(seed)
    if method == "random":
        u = np.random.default_rng(seed).random((n, dims))
    else:
        from scipy.stats import qmc

        if method == "lhs":
            u = qmc.LatinHypercube(d=dims, rng=seed).random(n)
        else:
            u = qmc.Sobol(d=dims, scramble=True, rng=seed).random_base2(
                max(0, math.ceil(math.log2(n))))[:n]
    return np.clip(u, UNIT_EPS, 1.0 - UNIT_EPS)


def sample_points(method: str, n: int, distributions: Sequence[Distribution], seed: int,
                  morris_levels: int = 4, second_order: bool = False) -> np.ndarray:
    """Draw physical samples of the inputs.

    ``random``, ``lhs`` and ``sobol`` (the sequence): ``n`` rows of :func:`unit_samples`
    mapped by each law's :meth:`Distribution.ppf`. ``morris``: :func:`morris_points` with
    ``n`` trajectories (``n (d + 1)`` rows). The Saltelli design of Sobol' indices is
    :func:`saltelli_points`.

    Parameters
    ----------
    method : str
        One of :data:`SAMPLE_METHODS`.
    n : int
        Number of points (random, lhs, sobol) or of trajectories (morris) (>= 1).
    distributions : sequence of Distribution
        One law per input, in column order.
    seed : int
        Seed (>= 0).
    morris_levels : int
        Grid levels of the Morris design (even, >= 2).
    second_order : bool
        Must be False: second-order designs are :func:`saltelli_points`'s.

    Returns
    -------
    ndarray
        Shape (m, d), values [each input's units].
    """
    laws = _check_distributions(distributions)
    if second_order:
        raise DomainError("second_order", second_order,
                          "applies to the Saltelli design only (saltelli_points)")
    if method == "morris":
        return morris_points(n, laws, seed, levels=morris_levels)
    if method not in SAMPLE_METHODS:
        raise DomainError("method", method, f"must be one of {', '.join(SAMPLE_METHODS)}"
                          " (the Saltelli design is saltelli_points)")
    return _map(unit_samples(method, n, len(laws), seed), laws)


def saltelli_unit_points(n: int, dims: int, seed: int, second_order: bool = False) -> np.ndarray:
    """Saltelli's cross-sampled Sobol' design on the unit cube (SALib ``sample.sobol``).

    Rows come in blocks of ``d + 2`` (``2 d + 2`` with second order): A, the d matrices
    :math:`A_B^{(i)}` (and :math:`B_A^{(i)}`), B (Saltelli 2002, Table 1), in SALib's order.

    Parameters
    ----------
    n : int
        Base sample size, a power of 2 (>= 2).
    dims : int
        Number of inputs d (>= 1; >= 2 with second order).
    seed : int
        Seed of the scrambled sequence (>= 0).
    second_order : bool
        Whether the design also serves second-order indices.

    Returns
    -------
    ndarray
        Shape (n (2 d + 2), d) with second order, (n (d + 2), d) without; coordinates [-]
        clipped to ``[UNIT_EPS, 1 - UNIT_EPS]``.
    """
    n = _whole("n", n, 2)
    if n & (n - 1):
        raise DomainError("n", n, "must be a power of 2 (the Saltelli design)")
    dims, seed = _whole("dims", dims, 1), _check_seed(seed)
    if second_order and dims < 2:
        raise DomainError("second_order", second_order, "needs at least 2 inputs")
    from SALib.sample import sobol

    problem = {"num_vars": dims, "names": [f"x{j}" for j in range(dims)],
               "bounds": [[0.0, 1.0]] * dims}
    u = sobol.sample(problem, n, calc_second_order=bool(second_order), scramble=True, seed=seed)
    return np.clip(u, UNIT_EPS, 1.0 - UNIT_EPS)


def saltelli_points(n: int, distributions: Sequence[Distribution], seed: int,
                    second_order: bool = False) -> np.ndarray:
    """Saltelli's design (:func:`saltelli_unit_points`) mapped by each law's ppf.

    Parameters
    ----------
    n : int
        Base sample size, a power of 2 (>= 2).
    distributions : sequence of Distribution
        One law per input, in column order.
    seed : int
        Seed (>= 0).
    second_order : bool
        Whether the design also serves second-order indices.

    Returns
    -------
    ndarray
        Shape (n (2 d + 2), d) with second order, (n (d + 2), d) without [each input's units].
    """
    laws = _check_distributions(distributions)
    return _map(saltelli_unit_points(n, len(laws), seed, second_order), laws)


def morris_unit_points(n_trajectories: int, dims: int, seed: int, levels: int = 4) -> np.ndarray:
    r"""Morris trajectories on the unit grid ``k / (levels - 1)`` (SALib ``sample.morris``).

    Each trajectory has ``d + 1`` rows; consecutive rows differ in one coordinate, by
    :math:`\Delta = p / (2 (p - 1))` for ``p`` levels, and each coordinate moves once.

    Parameters
    ----------
    n_trajectories : int
        Number of trajectories r (>= 1).
    dims : int
        Number of inputs d (>= 1).
    seed : int
        Seed (>= 0).
    levels : int
        Grid levels p (even, >= 2).

    Returns
    -------
    ndarray
        Shape (r (d + 1), d), coordinates [-] on the grid, 0 and 1 included.
    """
    r, dims, seed = _whole("n_trajectories", n_trajectories, 1), _whole("dims", dims, 1), \
        _check_seed(seed)
    levels = _check_levels(levels)
    from SALib.sample import morris

    problem = {"num_vars": dims, "names": [f"x{j}" for j in range(dims)],
               "bounds": [[0.0, 1.0]] * dims}
    return morris.sample(problem, r, num_levels=levels, seed=seed)


def _check_levels(levels) -> int:
    levels = _whole("levels", levels, 2)
    if levels % 2:
        raise DomainError("levels", levels, "must be even (Morris's symmetric grid)")
    return levels


def morris_points(n_trajectories: int, distributions: Sequence[Distribution], seed: int,
                  levels: int = 4) -> np.ndarray:
    """Morris trajectories (:func:`morris_unit_points`) mapped onto each law's bounds().

    The grid coordinate :math:`u` becomes :meth:`Distribution.ppf_within_bounds`: the
    quantile of :math:`F(l_b) + u[F(h_b) - F(l_b)]`, linear for a uniform law; the same
    arguments give the same unit design and the same points.

    Parameters
    ----------
    n_trajectories : int
        Number of trajectories r (>= 1).
    distributions : sequence of Distribution
        One law per input, in column order.
    seed : int
        Seed (>= 0).
    levels : int
        Grid levels (even, >= 2).

    Returns
    -------
    ndarray
        Shape (r (d + 1), d) [each input's units].
    """
    laws = _check_distributions(distributions)
    unit = morris_unit_points(n_trajectories, len(laws), seed, levels)
    return _map(unit, laws, within_bounds=True)
