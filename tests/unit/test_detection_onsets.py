"""Onsets, efficiency drop, lead, intensity and the band choice of the cavitation detection
(issue 13 items 2-3), each against a hand computation on constructed data."""

from __future__ import annotations

import math

import numpy as np
import pytest

from gearpump.detection.bands import choose_band, harmonic_edge
from gearpump.detection.onsets import (
    detect_group,
    intensity_index,
    summarise,
    temperature_groups,
)


def _hinge(n, n0, slope_after, floor=1.0):
    """Band RMS that grows as n^1.5 below n0 and, in log-log, ``slope_after`` steeper above."""
    return floor * (n / n[0]) ** 1.5 * (np.maximum(n, n0) / n0) ** slope_after


def test_onset_of_a_broken_stick_and_its_interval():
    n = np.linspace(1000.0, 6000.0, 21)
    rng = np.random.default_rng(3)
    rms = _hinge(n, 3400.0, 12.0) * 10 ** rng.normal(0.0, 0.01, n.size)
    sigma = 400.0 / (n / 1000.0) ** 2
    out = detect_group(n, sigma, rms, np.full(n.size, 3.0), np.full(n.size, math.nan))
    assert abs(out["onset_speed_rpm"] - 3400.0) <= 250.0          # one speed step
    lo, hi = out["onset_confidence_rpm"]
    assert lo <= out["onset_speed_rpm"] <= hi and lo <= 3400.0 <= hi
    # against sigma: the onset's sigma is sigma at the onset speed (sigma ~ 1/n^2)
    s0 = 400.0 / (3400.0 / 1000.0) ** 2
    assert abs(out["onset_cavitation_number"] - s0) / s0 < 0.1
    assert out["efficiency_drop_speed_rpm"] is None and out["lead_rpm"] is None


def test_no_rise_no_onset():
    n = np.linspace(1000.0, 6000.0, 21)
    rng = np.random.default_rng(5)
    rms = (n / 1000.0) ** 1.5 * 10 ** rng.normal(0.0, 0.01, n.size)   # a power law: no onset
    out = detect_group(n, 1.0 / n ** 2, rms, np.full(n.size, 3.0), np.full(n.size, math.nan))
    assert out["onset_speed_rpm"] is None and out["onset_confidence_rpm"] is None


def test_drop_and_lead_by_hand():
    n = np.linspace(1000.0, 6000.0, 21)                      # 250 rpm apart
    eta = 0.95 + 0.005 * (n - 1000.0) / 5000.0               # rising with speed (leakage)
    eta = np.where(n > 4500.0, eta - 0.01 * (n - 4500.0) / 250.0, eta)
    rms = _hinge(n, 3000.0, 12.0)
    out = detect_group(n, 1.0 / n ** 2, rms, np.full(n.size, 3.0), eta)
    # max at 4500 rpm (0.9535); 1 % below it is 0.94397: 4750 rpm gives 0.9437
    assert out["efficiency_drop_speed_rpm"] == 4750.0
    assert out["lead_rpm"] == pytest.approx(4750.0 - out["onset_speed_rpm"])
    assert out["lead_rpm"] > 1000.0


def test_one_outlier_run_does_not_move_the_onset():
    n = np.linspace(1000.0, 6000.0, 21)
    rms = _hinge(n, 4000.0, 12.0)
    clean = detect_group(n, 1.0 / n ** 2, rms, np.full(n.size, 3.0), np.full(n.size, math.nan))
    bad = rms.copy()
    bad[4] *= 30.0                                           # one run with a loose sensor
    dirty = detect_group(n, 1.0 / n ** 2, bad, np.full(n.size, 3.0), np.full(n.size, math.nan))
    assert dirty["onset_speed_rpm"] == pytest.approx(clean["onset_speed_rpm"], abs=250.0)
    assert dirty["outlier_run"] == 4


def test_intensity_index_by_hand():
    ref_n = np.array([1000.0, 2000.0, 3000.0])
    ref = np.array([1.0, 2.0, 4.0])
    n = np.array([1500.0, 3000.0, 3500.0])
    rms = np.array([math.sqrt(2.0) * 3.0, 8.0, 1.0])
    out = intensity_index(n, rms, ref_n, ref)
    assert out[0] == pytest.approx(3.0)          # log-linear: the reference is sqrt(2) there
    assert out[1] == pytest.approx(2.0)
    assert math.isnan(out[2])                    # outside the reference: no extrapolation


def test_temperature_groups():
    groups = temperature_groups([313.2, 353.1, 313.0, 352.9, 313.5])
    assert [g.tolist() for g in groups] == [[2, 0, 4], [3, 1]]


def test_summary_takes_the_earliest_group():
    per = [{"onset_speed_rpm": 3500.0, "onset_confidence_rpm": [3300.0, 3700.0],
            "onset_cavitation_number": 30.0, "lead_rpm": 1000.0, "lead_cavitation_number": 10.0,
            "onset_speed_rpm_kurtosis": None, "efficiency_drop_speed_rpm": 4500.0},
           {"onset_speed_rpm": 3000.0, "onset_confidence_rpm": [2800.0, 3200.0],
            "onset_cavitation_number": 40.0, "lead_rpm": 1500.0, "lead_cavitation_number": 12.0,
            "onset_speed_rpm_kurtosis": 3100.0, "efficiency_drop_speed_rpm": 4500.0}]
    s = summarise([{"acc": per[0]}, {"acc": per[1]}], ["acc"], [313.15, 353.15],
                  [(2e4, 3e4)], 40, 1.5)
    assert s["onset_speed_rpm"]["acc"] == 3000.0
    assert s["onset_confidence_rpm"]["acc"] == [2800.0, 3200.0]
    assert s["lead_rpm"]["acc"] == 1500.0
    assert s["onset_speed_rpm_by_temperature"]["acc"] == [3500.0, 3000.0]
    assert s["band_hz"]["acc"] == [2e4, 3e4]
    assert s["efficiency_drop_speed_rpm"] == 4500.0


def test_harmonic_edge_above_the_lines_that_stand_out():
    fs, nfft = 100e3, 4096
    f = np.fft.rfftfreq(nfft, 1.0 / fs)
    mesh = 1700.0
    psd = np.full(f.size, 1e-6) * (1.0 + 0.1 * np.sin(f / 300.0))
    for k in range(1, 8):                          # 7 harmonics 100x above the floor
        psd[np.argmin(np.abs(f - k * mesh))] = 1e-4
    psd[np.argmin(np.abs(f - 9 * mesh))] = 3e-6    # the 9th only 3x: does not stand out
    assert harmonic_edge(f, psd, mesh) == pytest.approx(7.5 * mesh)


def test_band_choice_above_the_edge():
    from gearpump.signals.kurtogram import Kurtogram

    levels = np.array([0.0, 1.0, math.log2(3.0), 2.0])   # 1, 2, 3 and 4 bands of 0-50 kHz
    kurt = np.zeros((4, 12))
    kurt[3] = np.repeat([9.0, 4.0, 6.0, 1.0], 3)          # level 2: 12.5 kHz bands
    kurt[2] = np.repeat([2.0, 7.0, 0.5], 4)               # level log2 3: 16.7 kHz bands
    kg = Kurtogram(levels=levels, kurtosis=kurt, sample_rate=100e3)
    assert choose_band(kg, 20e3, 50e3) == (25e3, 37.5e3)    # 0-12.5 kHz holds the harmonics
    assert choose_band(kg, 16e3, 50e3) == pytest.approx((50e3 / 3, 100e3 / 3))
    low, high = choose_band(kg, 45e3, 50e3)                 # nothing above: the fallback
    assert (low, high) == (25e3, 45e3)


def test_growth_band_picks_the_band_that_rises_above_its_trend():
    """Five runs whose spectra grow as n^2 everywhere, the fastest with an extra resonance
    at 30 kHz: the band holding it is chosen, not the most impulsive one of the kurtogram."""
    from gearpump.detection.bands import growth_band
    from gearpump.signals.kurtogram import Kurtogram

    f = np.linspace(0.0, 50e3, 2049)
    speeds = np.array([1000.0, 2000.0, 3000.0, 4000.0, 5000.0])
    psds = np.array([(n / 1000.0) ** 2 * np.ones_like(f) for n in speeds])
    psds[4] += 50.0 * np.exp(-0.5 * ((f - 30e3) / 500.0) ** 2)
    levels = np.array([0.0, 1.0, math.log2(3.0), 2.0])
    kurt = np.zeros((4, 12))
    kurt[3] = np.repeat([0.0, 0.0, 1.0, 9.0], 3)          # most impulsive: 37.5-50 kHz
    kg = Kurtogram(levels=levels, kurtosis=kurt, sample_rate=100e3)
    band = growth_band(kg, f, psds, speeds, worst=4, healthy=np.array([0, 1, 2]), edge=5e3,
                       min_width=1e3)
    assert band[0] <= 30e3 <= band[1] and band[1] - band[0] <= 12.5e3 + 1e-6


def test_one_loud_run_is_no_onset_two_in_a_row_are():
    from gearpump.detection.onsets import departure

    x = np.log10(np.linspace(1000.0, 6000.0, 21))
    y = 1.5 * x + 0.002 * np.sin(7 * x)
    one = y.copy()
    one[10] += 0.3                                      # +6 dB on one run, then back on trend
    assert departure(x, one, 0.05, 3.0 / 20) is None
    two = y.copy()
    two[18:] += 0.3                                     # the last three runs 6 dB up
    x0, lo, hi = departure(x, two, 0.05, 3.0 / 20)
    assert (lo, hi) == (x[17], x[18]) and lo <= x0 <= hi
    small = y.copy()
    small[15:] += 0.1                                   # 2 dB: below the effect floor
    assert departure(x, small, 0.05, 3.0 / 20) is None


def test_scatter_alone_gives_few_onsets():
    """A healthy trend with 3 dB run-to-run scatter, 100 draws: the departure scan alone tests
    every run and fires in about one draw in five (multiple tests); confirmed by the two-phase
    test it fires in few (3 of 100 measured)."""
    from gearpump.detection.onsets import departure

    n = np.linspace(1000.0, 6000.0, 21)
    alarms = scans = 0
    for seed in range(60):
        rms = (n / 1000.0) ** 1.5 * 10 ** np.random.default_rng(seed).normal(0.0, 0.15, n.size)
        out = detect_group(n, 1.0 / n ** 2, rms, np.full(n.size, 3.0), np.full(n.size, math.nan))
        alarms += out["onset_speed_rpm"] is not None
        scans += departure(np.log10(n), np.log10(rms), 0.05, 3.0 / 20) is not None
    assert alarms <= 6 and scans >= 6
