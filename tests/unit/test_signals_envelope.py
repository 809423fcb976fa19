"""The squared envelope spectrum of an amplitude-modulated carrier against its analytic lines
(Randall and Antoni 2011, §3.3), and of a pure tone (no line)."""

import numpy as np
import pytest

from gearpump.signals import SignalError
from gearpump.signals.envelope import EnvelopeSpectrum
from gearpump.signals.spectra import band_power

FS = 50_000.0
T = np.arange(50_000) / FS
DEPTH = 0.5


def spectrum(x, sizes=(1000, 4097, 1)):
    env = EnvelopeSpectrum(FS, 8192)
    i, k = 0, 0
    while i < x.size:
        env.add(x[i:i + sizes[k % len(sizes)]])
        i += sizes[k % len(sizes)]
        k += 1
    return env.frequencies, env.spectrum()


def am_carrier(noise=0.05, seed=0):
    rng = np.random.default_rng(seed)
    carrier = np.cos(2 * np.pi * 5000.0 * T)
    return (1 + DEPTH * np.cos(2 * np.pi * 120.0 * T)) * carrier + noise * rng.normal(size=T.size)


def test_am_carrier_shows_its_modulation_line_and_harmonic():
    """|(1 + m cos wt) e^{i w_c t}|^2 = 1 + m^2/2 + 2m cos wt + (m^2/2) cos 2wt: lines of power
    2 m^2 at 120 Hz and m^4/8 at 240 Hz."""
    f, s = spectrum(am_carrier())
    df = f[1]
    band = (f > 20.0) & (f < 2000.0)
    peak = f[band][np.argmax(s[band])]
    assert abs(peak - 120.0) <= df
    floor = np.median(s[band])
    harmonic = (f > 240.0 - 2 * df) & (f < 240.0 + 2 * df)
    assert s[harmonic].max() > 100.0 * floor
    assert band_power(f, s, 100.0, 140.0) == pytest.approx(2 * DEPTH ** 2, rel=0.02)
    assert band_power(f, s, 220.0, 260.0) == pytest.approx(DEPTH ** 4 / 8, rel=0.05)


def test_pure_tone_has_no_envelope_line():
    rng = np.random.default_rng(1)
    f, s = spectrum(np.cos(2 * np.pi * 5000.0 * T) + 0.05 * rng.normal(size=T.size))
    band = (f > 20.0) & (f < 2000.0)
    assert s[band].max() < 10.0 * np.median(s[band])
    _, s_am = spectrum(am_carrier(seed=1))
    assert s_am[band].max() > 1e3 * s[band].max()


def test_block_sizes_do_not_matter():
    x = am_carrier()
    whole = EnvelopeSpectrum(FS, 8192)
    whole.add(x)
    np.testing.assert_allclose(spectrum(x)[1], whole.spectrum(), rtol=1e-12,
                               atol=1e-14 * whole.spectrum().max())


def test_refusals():
    with pytest.raises(SignalError, match="nperseg"):
        EnvelopeSpectrum(FS, 8192).spectrum()
    with pytest.raises(SignalError, match="overlap"):
        EnvelopeSpectrum(FS, 8192, overlap=-0.1)
