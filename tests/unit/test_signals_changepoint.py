"""The two-segment fit: an exact broken stick, the coverage of the profile interval (Lerman
1980), the false-alarm rate of the Monte-Carlo test on pure noise, one gross outlier."""

import dataclasses

import numpy as np
import pytest
import scipy.stats

from gearpump.signals import SignalError
from gearpump.signals.changepoint import ChangePoint, two_segment_fit

X23 = np.linspace(0.0, 22.0, 23)
JOIN = 13.37


def hinge(x, a=1.0, b=0.01, c=0.1, x0=JOIN):
    return a + b * x + c * np.maximum(0.0, x - x0)


def test_exact_broken_stick_is_recovered():
    fit = two_segment_fit(X23, hinge(X23))
    assert fit.found and fit.outlier_index is None
    assert fit.x0 == pytest.approx(JOIN, abs=1e-9)
    assert fit.slope_before == pytest.approx(0.01, abs=1e-10)
    assert fit.slope_after == pytest.approx(0.11, abs=1e-10)
    assert fit.ci_low <= JOIN <= fit.ci_high and fit.ci_high - fit.ci_low < 1e-6
    assert fit.rss < 1e-20 and fit.p_value < 0.01


def test_unsorted_input_and_a_shifted_scaled_abscissa():
    order = np.random.default_rng(0).permutation(23)
    x = 1e3 * X23[order] + 5e4
    fit = two_segment_fit(x, hinge(X23[order]))
    assert fit.x0 == pytest.approx(1e3 * JOIN + 5e4, abs=1e-6)
    assert fit.slope_after == pytest.approx(0.11e-3, rel=1e-8)


def test_profile_interval_covers_the_true_join():
    """sigma = 0.05 over 23 points, 100 seeded draws: the 95 % interval holds the join in at
    least 90 of them (measured: 93 of seeds 0-99)."""
    covered = 0
    for seed in range(100):
        y = hinge(X23) + 0.05 * np.random.default_rng(seed).normal(size=X23.size)
        fit = two_segment_fit(X23, y)
        covered += fit.found and fit.ci_low <= JOIN <= fit.ci_high
    assert covered >= 90


def test_false_alarm_rate_on_a_noisy_straight_line():
    """Pure noise on a linear trend, 20 points, 200 seeded draws: at most 5 % found at
    alpha = 0.05 (8 of seeds 0-199; 4.45 % of 4000 draws), and the p-values are not merely
    conservative: 20 % +- 2.6 sigma of them fall below 0.2."""
    x = np.linspace(0.0, 1.0, 20)
    fits = [two_segment_fit(x, 2.0 + 3.0 * x + np.random.default_rng(s).normal(size=20))
            for s in range(200)]
    assert sum(f.found for f in fits) <= 10
    assert 25 <= sum(f.p_value < 0.2 for f in fits) <= 55


def test_monte_carlo_p_value_against_the_exact_law_of_one_join():
    """With a single join on the grid the hinge is a fixed regressor: the statistic
    ``(gain/2) / (RSS_2/(n-4))`` is ``F (n-3) / (2 (n-4))`` with ``F ~ F(1, n-3)``, and the
    one-sided (c > 0) p-value is half the F tail. The Monte-Carlo p-value must agree."""
    x = np.linspace(0.0, 1.0, 20)
    n = x.size
    design = np.column_stack([np.ones(n), x])
    p_values = []
    for seed in range(10):
        rng = np.random.default_rng(100 + seed)
        y = 1.0 + 0.5 * x + 0.6 * np.maximum(0.0, x - x[7]) + 0.1 * rng.normal(size=n)
        fit = two_segment_fit(x, y, min_side=8, robust=False, grid_points=1, n_null=20_000)
        line = np.linalg.lstsq(design, y, rcond=None)[0]
        rss1 = np.sum((y - design @ line) ** 2)
        full = np.column_stack([design, np.maximum(0.0, x - x[7])])    # the only join
        coef = np.linalg.lstsq(full, y, rcond=None)[0]
        rss2 = np.sum((y - full @ coef) ** 2)
        f1 = (rss1 - rss2) / (rss2 / (n - 3))
        exact = 0.5 * scipy.stats.f.sf(f1, 1, n - 3) if coef[2] > 0 else 1.0
        p_values.append(exact)
        assert fit.p_value == pytest.approx(exact, abs=4 * np.sqrt(exact * (1 - exact) / 20_000)
                                            + 1e-4)
    assert sum(0.001 < p < 0.5 for p in p_values) >= 5      # the check is not all at the ends


def test_interval_ends_are_where_the_profile_rss_reaches_lerman_threshold():
    """At each end of the interval the hinge RSS (by lstsq here) equals
    RSS_min (1 + F_{1, n-4; 0.95}/(n-4)), and inside it lies below."""
    y = hinge(X23) + 0.05 * np.random.default_rng(21).normal(size=X23.size)
    fit = two_segment_fit(X23, y)
    n = X23.size

    def rss(x0):
        design = np.column_stack([np.ones(n), X23, np.maximum(0.0, X23 - x0)])
        return np.sum((y - design @ np.linalg.lstsq(design, y, rcond=None)[0]) ** 2)

    assert rss(fit.x0) == pytest.approx(fit.rss, rel=1e-10)
    threshold = fit.rss * (1 + scipy.stats.f.ppf(0.95, 1, n - 4) / (n - 4))
    assert fit.ci_low < fit.x0 < fit.ci_high
    for end in (fit.ci_low, fit.ci_high):
        assert rss(end) == pytest.approx(threshold, rel=1e-9)
    assert all(rss(j) <= threshold for j in np.linspace(fit.ci_low, fit.ci_high, 50)[1:-1])


def test_one_gross_outlier_is_left_out():
    rng = np.random.default_rng(12)
    y = hinge(X23) + 0.05 * rng.normal(size=X23.size)
    clean = two_segment_fit(X23, y)
    dirty = y.copy()
    dirty[6] += 10 * 0.05
    fit = two_segment_fit(X23, dirty)
    assert fit.outlier_index == 6
    spacing = (X23[-3] - X23[2]) / 400
    assert abs(fit.x0 - clean.x0) <= spacing
    naive = two_segment_fit(X23, dirty, robust=False)
    assert naive.outlier_index is None


def test_no_rise_is_not_found():
    noise = 0.05 * np.random.default_rng(13).normal(size=X23.size)
    for y in (1.0 + 0.02 * X23 + noise, hinge(X23, c=-0.1) + noise):     # a line, a fall
        fit = two_segment_fit(X23, y)
        assert not fit.found
        assert fit.x0 is None and fit.ci_low is None and fit.ci_high is None
        assert fit.slope_before == fit.slope_after
        values = [v for v in dataclasses.astuple(fit) if isinstance(v, float)]
        assert np.all(np.isfinite(values))


def test_result_is_frozen_and_refusals():
    fit = two_segment_fit(X23, hinge(X23))
    assert isinstance(fit, ChangePoint)
    with pytest.raises(dataclasses.FrozenInstanceError):
        fit.x0 = 1.0
    with pytest.raises(SignalError):
        two_segment_fit(X23[:5], hinge(X23[:5]))
    with pytest.raises(SignalError):
        two_segment_fit(X23, hinge(X23), min_side=1)
    with pytest.raises(SignalError):
        two_segment_fit(np.ones(23), hinge(X23))
