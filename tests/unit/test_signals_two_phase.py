"""Two-phase regression with a jump (signals/two_phase.py) against constructed data whose
change point is known, and its false-alarm rate on pure noise."""

from __future__ import annotations

import numpy as np
import pytest

from gearpump.signals.two_phase import two_phase_fit


def test_a_step_lies_between_the_two_points_around_it():
    x = np.arange(20.0)
    y = 0.1 * x + np.where(x > 11.5, 3.0, 0.0)          # a step of 3 between x = 11 and 12
    cp = two_phase_fit(x, y, robust=False)
    assert cp.found and 11.0 <= cp.x0 <= 12.0
    assert cp.ci_low == 10.0 and cp.ci_high == 12.0      # no noise: that split, one point below
    assert cp.slope_before == pytest.approx(0.1) and cp.slope_after == pytest.approx(0.1)


def test_a_continuous_hinge_is_where_its_lines_meet():
    x = np.linspace(0.0, 10.0, 21)                        # 0.5 apart
    y = 1.0 + 0.2 * x + 2.0 * np.maximum(0.0, x - 6.2)
    cp = two_phase_fit(x, y, robust=False)
    assert cp.found and cp.x0 == pytest.approx(6.2, abs=1e-9)   # the meeting point, exact
    assert cp.slope_after == pytest.approx(2.2)


def test_noise_gives_few_false_alarms():
    """Pure noise on a line, 20 points: found in at most ~alpha of the draws (Monte-Carlo
    p-value; 200 draws: 10 expected at 5 %, 18 is 2.7 standard deviations above)."""
    x = np.linspace(1.0, 2.0, 20)
    found = sum(two_phase_fit(x, 0.3 * x + np.random.default_rng(s).normal(0.0, 1.0, 20),
                              robust=False).found for s in range(200))
    assert found <= 18
    # and the test has power: a step of 4 noise levels is found in most draws
    hits = sum(two_phase_fit(x, np.where(x > 1.5, 4.0, 0.0)
                             + np.random.default_rng(s).normal(0.0, 1.0, 20), robust=False).found
               for s in range(50))
    assert hits >= 40                                  # 88 % measured (44 of 50)


def test_a_fall_is_no_onset():
    x = np.arange(15.0)
    y = np.where(x > 7.5, -3.0, 0.0) + 0.01 * np.sin(x)
    assert not two_phase_fit(x, y).found


def test_one_outlier_far_from_the_change_is_left_out():
    x = np.arange(21.0)
    rng = np.random.default_rng(1)
    y = np.where(x > 13.5, 2.0 + 0.3 * (x - 13.5), 0.0) + rng.normal(0.0, 0.02, x.size)
    clean = two_phase_fit(x, y)
    y_bad = y.copy()
    y_bad[4] += 1.5                                     # 75 noise levels: a loose sensor
    dirty = two_phase_fit(x, y_bad)
    assert dirty.outlier_index == 4
    assert dirty.x0 == pytest.approx(clean.x0, abs=1.0)


def test_a_point_in_the_transition_is_not_an_outlier():
    x = np.arange(16.0)
    y = np.where(x > 8.0, 20.0, 0.0)
    y[8] = 10.0                                         # half-way up its step
    cp = two_phase_fit(x, y + 0.01 * np.cos(3 * x))
    assert cp.found and cp.outlier_index is None and 7.0 <= cp.x0 <= 9.0


def test_refusals():
    from gearpump.signals import SignalError

    with pytest.raises(SignalError):
        two_phase_fit(np.arange(5.0), np.arange(5.0))          # too few points
    with pytest.raises(SignalError):
        two_phase_fit(np.ones(10), np.arange(10.0))            # equal abscissae
    with pytest.raises(SignalError):
        two_phase_fit(np.arange(10.0), np.full(10, np.nan))
