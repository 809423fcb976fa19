"""Sobol' indices, Morris screening and quantile summaries against analytic values.

The Ishigami function (Ishigami & Homma 1990; a = 7, b = 0.1, inputs uniform on [-pi, pi]) has
closed-form partial variances; here they are rebuilt from the one-dimensional moments of the
inputs (integrated numerically) and checked against the published indices (Saltelli et al.,
*Global Sensitivity Analysis: The Primer*, 2008, §4.9: S1 = 0.3139, 0.4424, 0; ST = 0.5576,
0.4424, 0.2437). Morris effects are checked on functions whose effects are known exactly and
against SALib's own estimator for uniform inputs.
"""

import math

import numpy as np
import pytest
from scipy import integrate

from gearpump.errors import DomainError
from gearpump.numerics.sampling import (
    Distribution,
    morris_points,
    morris_unit_points,
    saltelli_points,
)
from gearpump.numerics.sensitivity import (
    MorrisIndices,
    SobolIndices,
    morris_indices,
    quantile_key,
    quantile_summary,
    sobol_indices,
)

A, B = 7.0, 0.1
NAMES = ("x1", "x2", "x3")


def ishigami(x):
    return np.sin(x[:, 0]) + A * np.sin(x[:, 1]) ** 2 + B * x[:, 2] ** 4 * np.sin(x[:, 0])


def _mean_over_box(f):
    """E[f(X)] for X uniform on [-pi, pi], by adaptive quadrature."""
    return integrate.quad(f, -math.pi, math.pi, epsabs=0, epsrel=1e-13)[0] / (2 * math.pi)


def ishigami_indices():
    """S1, ST and S13 from the conditional variances of Y = sin x1 (1 + b x3^4) + a sin^2 x2.

    V1 = Var_x1 E[Y | x1] = (1 + b E x3^4)^2 E sin^2, V2 = a^2 Var sin^2,
    V13 = b^2 Var(x3^4) E sin^2, V3 = V12 = V23 = V123 = 0, V = V1 + V2 + V13.
    """
    e_sin2 = _mean_over_box(lambda t: math.sin(t) ** 2)
    e_sin4 = _mean_over_box(lambda t: math.sin(t) ** 4)
    e_x4 = _mean_over_box(lambda t: t ** 4)
    e_x8 = _mean_over_box(lambda t: t ** 8)
    v1 = (1 + B * e_x4) ** 2 * e_sin2
    v2 = A ** 2 * (e_sin4 - e_sin2 ** 2)
    v13 = B ** 2 * (e_x8 - e_x4 ** 2) * e_sin2
    v = v1 + v2 + v13
    return np.array([v1, v2, 0.0]) / v, np.array([v1 + v13, v2, v13]) / v, v13 / v


def test_the_analytic_ishigami_indices_are_the_published_ones():
    s1, st, s13 = ishigami_indices()
    np.testing.assert_allclose(s1, [0.3139, 0.4424, 0.0], atol=6e-5)
    np.testing.assert_allclose(st, [0.5576, 0.4424, 0.2437], atol=6e-5)
    assert s13 == pytest.approx(0.2437, abs=6e-5)


@pytest.fixture(scope="module")
def ishigami_result():
    laws = [Distribution("uniform", -math.pi, math.pi)] * 3
    n = 2 ** 12
    x = saltelli_points(n, laws, seed=1, second_order=True)
    return sobol_indices(NAMES, ishigami(x), n, second_order=True, seed=0, num_resamples=300)


def test_sobol_indices_of_ishigami_match_the_analytic_ones(ishigami_result):
    s1, st, s13 = ishigami_indices()
    r = ishigami_result
    assert isinstance(r, SobolIndices) and r.names == NAMES
    assert np.all(np.abs(r.first - s1) < 0.03) and np.all(np.abs(r.total - st) < 0.03)
    assert np.all(np.abs(r.first - s1) <= r.first_conf)            # inside the 95 % half-width
    assert np.all(np.abs(r.total - st) <= r.total_conf)
    assert np.all(r.first_conf > 0) and np.all(r.total_conf < 0.1)
    expected = np.zeros((3, 3))
    expected[0, 2] = expected[2, 0] = s13
    assert np.all(np.abs(r.second - expected) < 0.03)
    assert np.all(np.abs(r.second - expected)[~np.eye(3, dtype=bool)]
                  <= r.second_conf[~np.eye(3, dtype=bool)])
    np.testing.assert_array_equal(r.second, r.second.T)


def test_sobol_indices_of_an_additive_function_without_second_order():
    """y = sum c_i x_i with independent inputs: S_i = ST_i = c_i^2 Var x_i / sum."""
    laws = [Distribution("uniform", 0.0, 2.0), Distribution("normal", 1.0, 0.5),
            Distribution("triangular", 0.0, 3.0, 1.0)]
    c = np.array([1.0, -3.0, 0.5])
    n = 2 ** 11
    x = saltelli_points(n, laws, seed=4)
    assert x.shape == (n * (3 + 2), 3)
    r = sobol_indices(("a", "b", "c"), x @ c, n, seed=1, num_resamples=200)
    var = c ** 2 * np.array([law.std() ** 2 for law in laws])
    np.testing.assert_allclose(r.first, var / var.sum(), atol=0.02)
    np.testing.assert_allclose(r.total, var / var.sum(), atol=0.02)
    assert r.second is None and r.second_conf is None


def test_morris_effects_of_a_linear_function_are_coefficient_times_width_exactly():
    laws = [Distribution("uniform", 0.0, 2.0), Distribution("normal", 1.0, 0.5),
            Distribution("lognormal", 3e-5, 0.2), Distribution("triangular", -1.0, 1.0, 0.3),
            Distribution("normal", 20e-6, 2e-6, truncate=(15e-6, 28e-6))]
    c = np.array([3.0, -2.0, 4e4, 0.5, -1e5])
    x = morris_points(15, laws, seed=2)
    result = morris_indices([f"x{i}" for i in range(5)], x, x @ c, laws)
    widths = np.array([law.bounds()[1] - law.bounds()[0] for law in laws])
    assert isinstance(result, MorrisIndices)
    np.testing.assert_allclose(result.mu_star, np.abs(c) * widths, rtol=1e-9)
    np.testing.assert_allclose(result.mu, c * widths, rtol=1e-9)
    np.testing.assert_allclose(result.sigma, 0.0, atol=1e-9 * np.abs(c * widths).max())
    np.testing.assert_allclose(result.mu_star_conf, 0.0, atol=1e-9 * np.abs(c * widths).max())


def test_morris_finds_the_inert_input_and_ranks_the_others():
    """y = 10 x0 + 2 x1^2 + x3 on [0, 1]^4 (x2 inert): mu* = 10, in [4/3, 8/3], 0, 1."""
    laws = [Distribution("uniform", 0.0, 1.0)] * 4
    x = morris_points(40, laws, seed=8)
    y = 10 * x[:, 0] + 2 * x[:, 1] ** 2 + x[:, 3]
    r = morris_indices(["a", "b", "inert", "d"], x, y, laws)
    assert r.mu_star[2] == 0.0 and r.sigma[2] == 0.0
    assert list(np.argsort(-r.mu_star)) == [0, 1, 3, 2]
    assert r.mu_star[0] == pytest.approx(10.0, rel=1e-12)
    assert 4 / 3 - 1e-12 <= r.mu_star[1] <= 8 / 3 + 1e-12 and r.sigma[1] > 0


def test_morris_equals_salib_for_uniform_inputs():
    """For uniform laws the scaled physical effect is SALib's unscaled one (dy / Delta)."""
    from SALib.analyze import morris as salib_morris

    laws = [Distribution("uniform", 0.0, 2.0), Distribution("uniform", -1.0, 1.0),
            Distribution("uniform", 5.0, 6.0)]
    x = morris_points(30, laws, seed=5, levels=6)
    y = x[:, 0] ** 2 + np.sin(3 * x[:, 1]) * x[:, 0] + 0.1 * x[:, 2]
    ours = morris_indices(["a", "b", "c"], x, y, laws, levels=6)
    problem = {"num_vars": 3, "names": ["a", "b", "c"], "bounds": [[0, 2], [-1, 1], [5, 6]]}
    ref = salib_morris.analyze(problem, x, y, num_levels=6, seed=0)
    for key in ("mu_star", "mu", "sigma"):
        np.testing.assert_allclose(getattr(ours, key), np.asarray(ref[key], float), rtol=1e-12,
                                   atol=1e-12)
    np.testing.assert_allclose(ours.mu_star_conf, np.asarray(ref["mu_star_conf"], float), rtol=0.3,
                               atol=1e-12)


def test_morris_accepts_the_unit_design():
    laws = [Distribution("normal", 1.0, 0.2), Distribution("lognormal", 2.0, 0.1)]
    unit = morris_unit_points(10, 2, seed=3)
    x = morris_points(10, laws, seed=3)
    y = np.exp(x[:, 0]) * x[:, 1]
    from_unit = morris_indices(["a", "b"], unit, y, laws)
    from_points = morris_indices(["a", "b"], x, y, laws)
    np.testing.assert_array_equal(from_unit.mu_star, from_points.mu_star)
    np.testing.assert_array_equal(from_unit.sigma, from_points.sigma)


# --- quantile summaries --------------------------------------------------------------------

def test_quantile_summary_of_a_known_sample_and_against_numpy():
    values = np.r_[np.arange(1.0, 102.0)[::-1], np.nan, np.nan, np.inf]
    s = quantile_summary(values)
    # definition 7 on 1..101: the p-quantile is 1 + 100 p exactly
    assert {k: s[k] for k in ("q01", "q05", "q25", "q50", "q75", "q95", "q99")} == \
        {"q01": 2.0, "q05": 6.0, "q25": 26.0, "q50": 51.0, "q75": 76.0, "q95": 96.0, "q99": 100.0}
    assert (s["n"], s["n_missing"], s["min"], s["max"], s["mean"]) == (101, 3, 1.0, 101.0, 51.0)
    assert s["std"] == pytest.approx(math.sqrt(101 * 102 / 12), rel=1e-14)  # n(n+1)/12, ddof 1
    rng = np.random.default_rng(0)
    x = rng.lognormal(size=997)
    probabilities = (0.001, 0.1, 0.333, 0.5, 0.9, 0.999)
    s = quantile_summary(x, probabilities)
    for p in probabilities:
        assert s[quantile_key(p)] == np.quantile(x, p)


def test_quantile_keys():
    assert [quantile_key(p) for p in (0.01, 0.05, 0.5, 0.95, 0.99, 1.0, 0.0)] == \
        ["q01", "q05", "q50", "q95", "q99", "q100", "q00"]
    assert quantile_key(0.999) == "q99p9" and quantile_key(0.001) == "q00p1"
    assert quantile_key(0.025) == "q02p5"


def test_quantile_summary_without_finite_values():
    s = quantile_summary(np.array([np.nan, np.nan]), (0.5,))
    assert s == {"n": 0, "n_missing": 2, "mean": None, "std": None, "min": None, "max": None,
                 "q50": None}
    assert quantile_summary(np.array([3.0]), (0.5,))["std"] == 0.0


# --- refusals --------------------------------------------------------------------------------

UNIFORM = [Distribution("uniform", 0.0, 1.0)] * 2
GOOD_SOBOL = saltelli_points(8, UNIFORM, 0)
GOOD_Y = GOOD_SOBOL.sum(axis=1) ** 2
GOOD_MORRIS = morris_points(4, UNIFORM, 0)
MORRIS_Y = GOOD_MORRIS[:, 0] + GOOD_MORRIS[:, 1] ** 2


def _with_nan(y, row=3):
    y = y.copy()
    y[row] = np.nan
    return y


REFUSALS = [
    ("outputs", lambda: sobol_indices(["a", "b"], _with_nan(GOOD_Y), 8)),
    ("outputs", lambda: sobol_indices(["a", "b"], GOOD_Y[:-1], 8)),
    ("outputs", lambda: sobol_indices(["a", "b"], GOOD_Y, 8, second_order=True)),
    ("outputs", lambda: sobol_indices(["a", "b"], np.ones_like(GOOD_Y), 8)),
    ("names", lambda: sobol_indices(["a", "a"], GOOD_Y, 8)),
    ("names", lambda: sobol_indices("ab", GOOD_Y, 8)),
    ("n", lambda: sobol_indices(["a", "b"], GOOD_Y, 1)),
    ("num_resamples", lambda: sobol_indices(["a", "b"], GOOD_Y, 8, num_resamples=1)),
    ("second_order", lambda: sobol_indices(["a"], GOOD_Y, 8, second_order=True)),
    ("outputs", lambda: morris_indices(["a", "b"], GOOD_MORRIS, _with_nan(MORRIS_Y), UNIFORM)),
    ("unit_points_or_points", lambda: morris_indices(["a", "b"], GOOD_MORRIS[:-1], MORRIS_Y[:-1],
                                                     UNIFORM)),
    ("unit_points_or_points", lambda: morris_indices(["a", "b"], np.roll(GOOD_MORRIS, 1, axis=0),
                                                     MORRIS_Y, UNIFORM)),     # not trajectories
    ("distributions", lambda: morris_indices(["a", "b"], GOOD_MORRIS, MORRIS_Y, UNIFORM[:1])),
    ("levels", lambda: morris_indices(["a", "b"], GOOD_MORRIS, MORRIS_Y, UNIFORM, levels=3)),
    ("probabilities", lambda: quantile_summary(np.ones(3), (0.5, 1.5))),
    ("probabilities", lambda: quantile_summary(np.ones(3), (0.5, 0.5))),
]


@pytest.mark.parametrize("field,call", REFUSALS, ids=[f"{f}-{i}" for i, (f, _) in enumerate(REFUSALS)])
def test_each_refusal_names_its_argument(field, call):
    with pytest.raises(DomainError) as caught:
        call()
    assert caught.value.field == field
