"""Spectral kurtosis against its analytic values (Gaussian 0, tone -1; Antoni 2006) and the
fast kurtogram (Antoni 2007) against a second method: the same band grid by ideal FFT
band-passes of the analytic signal."""

import numpy as np
import pytest

from gearpump.signals import SignalError
from gearpump.signals.kurtogram import direct_kurtogram, fast_kurtogram, spectral_kurtosis

FS = 50_000.0
N = 2 ** 16


def resonance(seed=3, noise=2.0, frequency=18_000.0):
    """A resonance at ``frequency`` [Hz] (2 kHz half-power bandwidth) rung by random impulses
    (300/s), in Gaussian noise ``noise`` times its RMS."""
    rng = np.random.default_rng(seed)
    t = np.arange(int(0.01 * FS)) / FS
    ring = np.exp(-np.pi * 2000.0 * t) * np.sin(2 * np.pi * frequency * t)
    impulses = np.where(rng.random(N) < 300.0 / FS, rng.normal(size=N), 0.0)
    x = np.convolve(impulses, ring)[:N]
    return x / x.std() + noise * rng.normal(size=N)


def test_spectral_kurtosis_of_noise_and_of_a_tone():
    rng = np.random.default_rng(9)
    f, sk = spectral_kurtosis(rng.normal(size=N), FS, 256)
    interior = (f > 500.0) & (f < 24_500.0)
    assert np.abs(sk[interior]).max() < 0.3
    assert abs(sk[interior].mean()) < 0.02
    bin_ = 40 * FS / 256                       # a tone on bin 40: |X| constant, SK = -1
    _, sk_tone = spectral_kurtosis(np.cos(2 * np.pi * bin_ * np.arange(N) / FS), FS, 256)
    assert sk_tone[40] == pytest.approx(-1.0, abs=1e-9)


def test_spectral_kurtosis_finds_the_resonance():
    f, sk = spectral_kurtosis(resonance(), FS, 256)
    assert 17_000.0 <= f[np.argmax(sk)] <= 19_000.0


def test_levels_and_grid():
    k = fast_kurtogram(resonance(), FS, 4)
    np.testing.assert_allclose(k.levels, [0, 1, np.log2(3), 2, 1 + np.log2(3), 3,
                                          2 + np.log2(3), 4])
    assert k.kurtosis.shape == (8, 3 * 2 ** 4)
    assert np.all(np.isfinite(k.kurtosis))
    for row, level in enumerate(k.levels):      # each band's value fills its columns
        bands = int(round(2 ** level))
        assert len(np.unique(k.kurtosis[row])) <= bands
        assert np.all(np.diff(k.kurtosis[row].reshape(bands, -1), axis=1) == 0.0)


@pytest.mark.parametrize("levels", [4, 6])
def test_fast_and_direct_kurtograms_pick_the_resonance_band(levels):
    x = resonance()
    fast, direct = fast_kurtogram(x, FS, levels), direct_kurtogram(x, FS, levels)
    low, high, level, kurt = fast.best
    assert low <= 18_000.0 <= high
    assert kurt > 3.0
    d_low, d_high, d_level, d_kurt = direct.best
    same = (low, high, level) == (d_low, d_high, d_level)
    adjacent = level == d_level and (high == d_low or low == d_high)
    assert same or (adjacent and kurt == pytest.approx(d_kurt, rel=0.1))


@pytest.mark.parametrize("frequency", [3_000.0, 7_300.0, 11_000.0, 22_500.0])
def test_the_best_band_follows_the_resonance_through_the_tree(frequency):
    """Low and high halves, binary and ternary splits keep their bands in order: both
    methods' best band holds the resonance (they may pick different levels: the FIR bands'
    kurtosis runs 20-35 % above the brick-wall bands', whose sinc tails smear the bursts)."""
    x = resonance(frequency=frequency)
    for method in (fast_kurtogram, direct_kurtogram):
        low, high, _, kurt = method(x, FS, 5).best
        assert low <= frequency <= high and kurt > 3.0, method.__name__


def test_gaussian_noise_has_no_impulsive_band():
    x = np.random.default_rng(10).normal(size=N)
    for method in (fast_kurtogram, direct_kurtogram):
        k = method(x, FS, 6)
        assert np.abs(k.kurtosis).max() < 0.3, method.__name__


def test_real_level_zero_and_complex_bands_use_their_gaussian_values():
    """Level 0 is the real signal (Gaussian 3 subtracted), a band's envelope is complex
    (Gaussian 2): a Laplace signal's excess kurtosis 3 appears at level 0 in both methods."""
    x = np.random.default_rng(11).laplace(size=N)
    expected = np.mean(x ** 4) / np.mean(x ** 2) ** 2 - 3.0
    for method in (fast_kurtogram, direct_kurtogram):
        assert method(x - x.mean(), FS, 3).kurtosis[0, 0] == pytest.approx(expected, rel=1e-2)


def test_silence_gives_zeros_not_nan():
    k = fast_kurtogram(np.zeros(N), FS, 3)
    assert np.all(k.kurtosis == 0.0)


def test_refusals():
    with pytest.raises(SignalError, match="levels"):
        fast_kurtogram(np.ones(1000), FS, 8)
    with pytest.raises(SignalError, match="nperseg"):
        spectral_kurtosis(np.ones(100), FS, 256)
