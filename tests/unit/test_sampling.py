"""Probability laws and designs of gearpump.numerics.sampling, against independent references.

Quantiles and CDFs against scipy.stats (its own implementations: norm, truncnorm, lognorm,
triang); moments against numerical quadrature of scipy's densities; 1e5-point Latin hypercube
means and spreads within three standard errors; the designs' defining properties (one point per
stratum, Sobol' nets, Saltelli's cross-sampled blocks, Morris one-at-a-time steps) checked
on the points themselves.
"""

import math
import warnings

import numpy as np
import pytest
from scipy import integrate, stats

from gearpump.errors import DomainError
from gearpump.numerics.sampling import (
    DISTRIBUTIONS,
    SAMPLE_METHODS,
    TAIL,
    UNIT_EPS,
    Distribution,
    morris_points,
    morris_unit_points,
    saltelli_points,
    saltelli_unit_points,
    sample_points,
    unit_samples,
)

U = np.concatenate([[1e-12, 1e-9, 1e-6], np.linspace(1e-4, 1 - 1e-4, 1999), [1 - 1e-6, 1 - 1e-9]])


def _truncated(frozen, low, high):
    """pdf of a scipy law conditioned on [low, high], and its ppf by its own cdf."""
    f_low, f_high = frozen.cdf(low), frozen.cdf(high)
    return (lambda u: frozen.ppf(f_low + u * (f_high - f_low)),
            lambda x: frozen.pdf(x) / (f_high - f_low))


def _truncated_lognormal(median, sigma, low, high):
    """ppf (scipy's truncnorm of ln x, accurate in both tails) and pdf of a truncated lognormal."""
    z = stats.truncnorm(np.log(low / median) / sigma, np.log(high / median) / sigma)
    return (lambda u: median * np.exp(sigma * z.ppf(u)),
            _truncated(stats.lognorm(sigma, scale=median), low, high)[1])


#: (our law, scipy's ppf, scipy's pdf, the cut support) for every kind, with and without
#: truncation; the upper-tail normal checks the mirrored (survival-function) branch
CASES = {
    "uniform": (Distribution("uniform", 8e-6, 14e-6), stats.uniform(8e-6, 6e-6).ppf,
                stats.uniform(8e-6, 6e-6).pdf, (8e-6, 14e-6)),
    "normal": (Distribution("normal", 20e-6, 2e-6), stats.norm(20e-6, 2e-6).ppf,
               stats.norm(20e-6, 2e-6).pdf, (-math.inf, math.inf)),
    "lognormal": (Distribution("lognormal", 0.04, 0.25), stats.lognorm(0.25, scale=0.04).ppf,
                  stats.lognorm(0.25, scale=0.04).pdf, (0.0, math.inf)),
    "triangular": (Distribution("triangular", 1.0, 4.0, 1.8),
                   stats.triang((1.8 - 1) / 3, loc=1.0, scale=3.0).ppf,
                   stats.triang((1.8 - 1) / 3, loc=1.0, scale=3.0).pdf, (1.0, 4.0)),
    "triangular, mode at low end": (Distribution("triangular", 0.0, 2.0, 0.0),
                                    stats.triang(0.0, loc=0.0, scale=2.0).ppf,
                                    stats.triang(0.0, loc=0.0, scale=2.0).pdf, (0.0, 2.0)),
    "triangular, mode at high end": (Distribution("triangular", 0.0, 2.0, 2.0),
                                     stats.triang(1.0, loc=0.0, scale=2.0).ppf,
                                     stats.triang(1.0, loc=0.0, scale=2.0).pdf, (0.0, 2.0)),
    "normal truncated": (Distribution("normal", 20e-6, 2e-6, truncate=(12e-6, 28e-6)),
                         stats.truncnorm(-4, 4, loc=20e-6, scale=2e-6).ppf,
                         stats.truncnorm(-4, 4, loc=20e-6, scale=2e-6).pdf, (12e-6, 28e-6)),
    "normal truncated, asymmetric": (Distribution("normal", 1.0, 0.5, truncate=(0.2, 1.3)),
                                     stats.truncnorm(-1.6, 0.6, loc=1.0, scale=0.5).ppf,
                                     stats.truncnorm(-1.6, 0.6, loc=1.0, scale=0.5).pdf,
                                     (0.2, 1.3)),
    "normal truncated in the upper tail": (Distribution("normal", 0.0, 1.0, truncate=(5.0, 9.0)),
                                           stats.truncnorm(5, 9).ppf, stats.truncnorm(5, 9).pdf,
                                           (5.0, 9.0)),
    "normal truncated below only": (Distribution("normal", 1.0, 1.0, truncate=(0.0, math.inf)),
                                    stats.truncnorm(-1, np.inf, loc=1.0).ppf,
                                    stats.truncnorm(-1, np.inf, loc=1.0).pdf, (0.0, math.inf)),
    "lognormal truncated": (Distribution("lognormal", 2.0, 0.3, truncate=(1.5, 4.0)),
                            *_truncated_lognormal(2.0, 0.3, 1.5, 4.0), (1.5, 4.0)),
    "lognormal truncated in the upper tail": (
        Distribution("lognormal", 2.0, 0.3, truncate=(3.5, 40.0)),
        *_truncated_lognormal(2.0, 0.3, 3.5, 40.0), (3.5, 40.0)),
    "triangular truncated": (Distribution("triangular", 1.0, 4.0, 2.0, truncate=(1.5, 3.0)),
                             *_truncated(stats.triang(1 / 3, loc=1.0, scale=3.0), 1.5, 3.0),
                             (1.5, 3.0)),
    "uniform truncated": (Distribution("uniform", 0.0, 10.0, truncate=(-5.0, 4.0)),
                          stats.uniform(0.0, 4.0).ppf, stats.uniform(0.0, 4.0).pdf, (0.0, 4.0)),
}


@pytest.mark.parametrize("case", CASES)
def test_ppf_matches_scipy_at_many_probabilities(case):
    law, ppf, _, (low, high) = CASES[case]
    ours, ref = law.ppf(U), ppf(U)
    scale = law.std()
    np.testing.assert_allclose(ours, ref, rtol=5e-10, atol=1e-10 * scale)
    assert np.all(np.diff(ours) >= 0.0)
    assert ours.min() >= low and ours.max() <= high


@pytest.mark.parametrize("case", CASES)
def test_cdf_inverts_ppf(case):
    law = CASES[case][0]
    np.testing.assert_allclose(law.cdf(law.ppf(U[3:-2])), U[3:-2], rtol=1e-7, atol=1e-10)


@pytest.mark.parametrize("case", CASES)
def test_mean_and_std_against_quadrature_of_scipy_density(case):
    law, ppf, pdf, (low, high) = CASES[case]
    # integrate where the density lives (ppf of the tails keeps quad on the mass)
    lo, hi = max(low, float(ppf(1e-15))), min(high, float(ppf(1 - 1e-15)))
    points = [law.c] if law.c is not None and lo < law.c < hi else None
    mass = integrate.quad(pdf, lo, hi, points=points, epsabs=0, epsrel=1e-12, limit=200)[0]
    m1 = integrate.quad(lambda x: x * pdf(x), lo, hi, points=points, epsabs=0, epsrel=1e-12,
                        limit=200)[0] / mass
    m2 = integrate.quad(lambda x: (x - m1) ** 2 * pdf(x), lo, hi, points=points, epsabs=0,
                        epsrel=1e-12, limit=200)[0] / mass
    assert law.mean() == pytest.approx(m1, rel=1e-9, abs=1e-9 * math.sqrt(m2))
    assert law.std() == pytest.approx(math.sqrt(m2), rel=1e-7)


def test_truncated_normal_mean_against_quadrature_of_its_own_definition():
    """E[X | l <= X <= h] as the ratio of two integrals of the normal density (no truncnorm)."""
    law = Distribution("normal", 20e-6, 2e-6, truncate=(15e-6, 30e-6))
    density = stats.norm(20e-6, 2e-6).pdf
    num = integrate.quad(lambda x: x * density(x), 15e-6, 30e-6, epsabs=0, epsrel=1e-13)[0]
    den = integrate.quad(density, 15e-6, 30e-6, epsabs=0, epsrel=1e-13)[0]
    assert law.mean() == pytest.approx(num / den, rel=1e-12)
    assert law.mean() > 20e-6                      # the lower cut is the nearer: mean moves up


@pytest.mark.parametrize("case", ["uniform", "normal", "lognormal", "triangular", "normal truncated",
                                  "lognormal truncated", "triangular truncated",
                                  "normal truncated, asymmetric"])
def test_latin_hypercube_moments_within_three_standard_errors(case):
    law = CASES[case][0]
    n = 100_000
    x = sample_points("lhs", n, [law, CASES["normal"][0]], seed=7)[:, 0]
    sigma = law.std()
    fourth = np.mean((x - x.mean()) ** 4) / sigma ** 4
    assert abs(x.mean() - law.mean()) < 3 * sigma / math.sqrt(n)
    assert abs(x.std(ddof=1) - sigma) < 3 * sigma * math.sqrt((fourth - 1) / (4 * n))


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_truncated_normal_bounds_are_never_crossed(method):
    laws = [CASES["normal truncated"][0], CASES["normal truncated in the upper tail"][0]]
    x = sample_points(method, 100_000, laws, seed=3)
    for j, law in enumerate(laws):
        low, high = law.truncate
        assert x[:, j].min() >= low and x[:, j].max() <= high
        assert law.ppf(np.array([0.0, UNIT_EPS, 1 - UNIT_EPS, 1.0])).tolist()[0] == low


def test_bounds_of_each_kind():
    assert Distribution("uniform", 1.0, 3.0).bounds() == (1.0, 3.0)
    assert Distribution("triangular", 1.0, 3.0, 2.5).bounds() == (1.0, 3.0)
    assert Distribution("normal", 5.0, 0.5).bounds() == pytest.approx((3.5, 6.5), rel=1e-15)
    ln = stats.lognorm(0.2, scale=3.0)
    assert Distribution("lognormal", 3.0, 0.2).bounds() == pytest.approx(
        (ln.ppf(0.00134989803163), ln.ppf(1 - 0.00134989803163)), rel=1e-9)
    assert TAIL == pytest.approx(stats.norm.cdf(-3.0), rel=1e-14)
    assert Distribution("normal", 20.0, 2.0, truncate=(12.0, 28.0)).bounds() == (12.0, 28.0)
    # a one-sided truncation: its finite end, and mean - 3 std on the open side
    assert Distribution("normal", 1.0, 1.0, truncate=(-math.inf, 2.0)).bounds() == (-2.0, 2.0)
    # a truncation wider than a bounded support does not widen it
    assert Distribution("uniform", 0.0, 1.0, truncate=(-1.0, 0.5)).bounds() == (0.0, 0.5)


def test_ppf_within_bounds_spans_the_bounds():
    for law in (Distribution("uniform", 2.0, 5.0), Distribution("normal", 1.0, 2.0),
                Distribution("lognormal", 1.0, 0.5), Distribution("normal", 0, 1, truncate=(0, 1))):
        low, high = law.bounds()
        ends = law.ppf_within_bounds(np.array([0.0, 1.0]))
        np.testing.assert_allclose(ends, [low, high], rtol=1e-9, atol=1e-12)
    u = np.linspace(0, 1, 7)
    np.testing.assert_allclose(Distribution("uniform", 2.0, 5.0).ppf_within_bounds(u), 2 + 3 * u,
                               rtol=1e-15)
    # normal: the grid's probabilities run from Phi(-3) to Phi(3)
    np.testing.assert_allclose(Distribution("normal", 0, 1).ppf_within_bounds(np.array([0.5])), [0.0],
                               atol=1e-12)


# --- the unit-cube designs ---------------------------------------------------------------------

@pytest.mark.parametrize("n", [1, 7, 64, 1000])
def test_lhs_puts_exactly_one_point_in_each_stratum(n):
    u = unit_samples("lhs", n, 5, seed=11)
    for j in range(5):
        assert sorted(np.floor(u[:, j] * n).astype(int)) == list(range(n))


def test_sobol_is_a_balanced_net():
    k = 10
    u = unit_samples("sobol", 2 ** k, 3, seed=5)
    for j in range(3):       # every 1-D projection: one point per interval of length 2^-k
        assert sorted(np.floor(u[:, j] * 2 ** k).astype(int)) == list(range(2 ** k))
    # the first two Sobol' dimensions form a (0, k, 2)-net: one point in each 2^-5 x 2^-5 box
    boxes = np.floor(u[:, 0] * 32).astype(int) * 32 + np.floor(u[:, 1] * 32).astype(int)
    assert np.bincount(boxes, minlength=1024).tolist() == [1] * 1024


def test_sobol_of_any_n_is_warning_free_and_a_prefix_of_the_power_of_two():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        u = unit_samples("sobol", 100, 2, seed=4)
    assert u.shape == (100, 2)
    np.testing.assert_array_equal(u, unit_samples("sobol", 128, 2, seed=4)[:100])


@pytest.mark.parametrize("method", ["random", "lhs", "sobol"])
def test_unit_samples_are_deterministic_distinct_and_open(method):
    a, b = unit_samples(method, 256, 4, seed=1), unit_samples(method, 256, 4, seed=1)
    np.testing.assert_array_equal(a, b)
    c = unit_samples(method, 256, 4, seed=2)
    assert not np.any(np.all(a == c, axis=1))            # no point repeats across seeds
    assert a.shape == (256, 4) and a.min() > 0.0 and a.max() < 1.0
    assert abs(a.mean() - 0.5) < 0.05


def test_sample_points_maps_each_column_by_its_own_law():
    """The LHS stratification survives the mapping: cdf of each column, one per stratum."""
    laws = [CASES["lognormal"][0], CASES["triangular"][0], CASES["normal truncated"][0]]
    x = sample_points("lhs", 500, laws, seed=9)
    for j, law in enumerate(laws):
        strata = np.floor(law.cdf(x[:, j]) * 500 + 1e-9).astype(int)
        assert sorted(strata) == list(range(500)), j
    assert x[:, 0].min() > 0 and 1.0 <= x[:, 1].min() and x[:, 1].max() <= 4.0


# --- Saltelli and Morris ---------------------------------------------------------------------

@pytest.mark.parametrize("second_order", [False, True])
def test_saltelli_blocks_are_a_b_and_their_cross_samples(second_order):
    n, d = 16, 3
    laws = [Distribution("uniform", -1.0, 1.0), CASES["normal"][0], CASES["triangular"][0]]
    x = saltelli_points(n, laws, seed=2, second_order=second_order)
    per = 2 * d + 2 if second_order else d + 2
    assert x.shape == (n * per, d)
    blocks = x.reshape(n, per, d)
    a, b = blocks[:, 0], blocks[:, -1]
    for i in range(d):
        ab = blocks[:, 1 + i]                        # A with column i from B
        np.testing.assert_array_equal(ab[:, i], b[:, i])
        np.testing.assert_array_equal(np.delete(ab, i, 1), np.delete(a, i, 1))
        if second_order:
            ba = blocks[:, 1 + d + i]                # B with column i from A
            np.testing.assert_array_equal(ba[:, i], a[:, i])
            np.testing.assert_array_equal(np.delete(ba, i, 1), np.delete(b, i, 1))
    np.testing.assert_array_equal(x, saltelli_points(n, laws, seed=2, second_order=second_order))
    assert not np.array_equal(x, saltelli_points(n, laws, seed=3, second_order=second_order))


def test_saltelli_unit_design_is_open():
    u = saltelli_unit_points(64, 4, seed=0)
    assert u.min() > 0.0 and u.max() < 1.0


@pytest.mark.parametrize("levels", [2, 4, 6])
def test_morris_steps_move_one_input_by_delta_of_its_range(levels):
    laws = [Distribution("uniform", 0.0, 3.0), Distribution("uniform", -2e-6, 2e-6),
            CASES["normal"][0], CASES["lognormal"][0]]
    d, r = len(laws), 12
    x = morris_points(r, laws, seed=4, levels=levels)
    assert x.shape == (r * (d + 1), d)
    unit = morris_unit_points(r, d, seed=4, levels=levels)
    grid = unit * (levels - 1)
    np.testing.assert_allclose(grid, np.round(grid), atol=1e-12)
    delta = levels / (2 * (levels - 1))
    steps = np.diff(x.reshape(r, d + 1, d), axis=1)
    moved = steps != 0
    assert np.all(moved.sum(axis=2) == 1) and np.all(moved.sum(axis=1) == 1)
    for j in (0, 1):                                   # uniform: the step is delta x width
        width = laws[j].bounds()[1] - laws[j].bounds()[0]
        np.testing.assert_allclose(np.abs(steps[..., j][moved[..., j]]), delta * width, rtol=1e-12)
    for j, law in enumerate(laws):
        low, high = law.bounds()
        assert x[:, j].min() >= low - 1e-15 and x[:, j].max() <= high + 1e-15
    np.testing.assert_array_equal(x, morris_points(r, laws, seed=4, levels=levels))


def test_sample_points_dispatches_morris():
    laws = [Distribution("uniform", 0.0, 1.0), Distribution("normal", 0.0, 1.0)]
    np.testing.assert_array_equal(sample_points("morris", 5, laws, seed=1, morris_levels=6),
                                  morris_points(5, laws, seed=1, levels=6))
    assert set(SAMPLE_METHODS) == {"random", "lhs", "sobol", "morris"}
    assert set(DISTRIBUTIONS) == {"uniform", "normal", "lognormal", "triangular"}


# --- refusals name their argument ------------------------------------------------------------

REFUSALS = [
    ("kind", lambda: Distribution("beta", 0.0, 1.0)),
    ("b", lambda: Distribution("uniform", 2.0, 1.0)),
    ("b", lambda: Distribution("normal", 0.0, -1.0)),
    ("a", lambda: Distribution("lognormal", 0.0, 0.1)),
    ("a", lambda: Distribution("normal", math.nan, 1.0)),
    ("c", lambda: Distribution("triangular", 0.0, 1.0)),
    ("c", lambda: Distribution("triangular", 0.0, 1.0, 2.0)),
    ("c", lambda: Distribution("normal", 0.0, 1.0, 0.5)),
    ("truncate", lambda: Distribution("normal", 0.0, 1.0, truncate=(1.0, 0.0))),
    ("truncate", lambda: Distribution("uniform", 0.0, 1.0, truncate=(2.0, 3.0))),
    ("truncate", lambda: Distribution("normal", 0.0, 1.0, truncate=(50.0, 60.0))),
    ("u", lambda: Distribution("normal", 0.0, 1.0).ppf(np.array([0.5, 1.5]))),
    ("u", lambda: Distribution("normal", 0.0, 1.0).ppf(np.array([0.0]))),
    ("method", lambda: unit_samples("halton", 4, 2, 0)),
    ("method", lambda: unit_samples("morris", 4, 2, 0)),
    ("method", lambda: sample_points("saltelli", 4, [Distribution("uniform", 0, 1)], 0)),
    ("n", lambda: unit_samples("lhs", 0, 2, 0)),
    ("dims", lambda: unit_samples("lhs", 4, 0, 0)),
    ("seed", lambda: unit_samples("lhs", 4, 2, -1)),
    ("seed", lambda: unit_samples("lhs", 4, 2, 1.5)),
    ("n", lambda: saltelli_points(12, [Distribution("uniform", 0, 1)], 0)),
    ("second_order", lambda: saltelli_points(8, [Distribution("uniform", 0, 1)], 0, True)),
    ("second_order", lambda: sample_points("lhs", 8, [Distribution("uniform", 0, 1)], 0,
                                           second_order=True)),
    ("levels", lambda: morris_points(4, [Distribution("uniform", 0, 1)], 0, levels=5)),
    ("n_trajectories", lambda: morris_points(0, [Distribution("uniform", 0, 1)], 0)),
    ("distributions", lambda: sample_points("lhs", 4, [], 0)),
    ("distributions", lambda: sample_points("lhs", 4, [(0.0, 1.0)], 0)),
]


@pytest.mark.parametrize("field,call", REFUSALS, ids=[f"{f}-{i}" for i, (f, _) in enumerate(REFUSALS)])
def test_each_refusal_names_its_argument(field, call):
    with pytest.raises(DomainError) as caught:
        call()
    assert caught.value.field == field
    assert caught.value.one_line().startswith(f"{field} = ")
