"""Band design against its -3 dB edges, the streamed zero-phase filter against
scipy.signal.sosfiltfilt on the whole signal, the streamed moments against numpy/scipy.stats
and the analytic kurtoses of a sine (3/2) and of Gaussian noise (3)."""

import numpy as np
import pytest
import scipy.signal
import scipy.stats

from gearpump.signals import SignalError
from gearpump.signals.bandpass import (
    MomentAccumulator,
    ZeroPhaseBandFilter,
    design_band,
    impulse_margin,
)

FS = 50_000.0
SIZES = (1000, 4097, 1)


def blocks(x, sizes=SIZES):
    i, k = 0, 0
    while i < x.size:
        yield x[i:i + sizes[k % len(sizes)]]
        i += sizes[k % len(sizes)]
        k += 1


def stream(filt, x, sizes=SIZES):
    out = [filt.add(b) for b in blocks(x, sizes)]
    return np.concatenate(out + [filt.finish()])


def gain(sos, f):
    return np.abs(scipy.signal.sosfreqz(sos, worN=[f], fs=FS)[1][0])


def test_band_edges_are_at_minus_3_db():
    sos = design_band(FS, 15_000.0, 21_000.0, order=4)
    for edge in (15_000.0, 21_000.0):
        assert gain(sos, edge) == pytest.approx(np.sqrt(0.5), rel=1e-6)
    warped = [2 * FS * np.tan(np.pi * f / FS) for f in (15_000.0, 21_000.0)]   # bilinear
    centre = FS / np.pi * np.arctan(np.sqrt(warped[0] * warped[1]) / (2 * FS))
    assert gain(sos, centre) == pytest.approx(1.0, rel=1e-9)
    assert gain(sos, 5_000.0) < 1e-3 and gain(sos, 24_000.0) < 1e-2
    high = design_band(FS, 10_000.0, 0.995 * FS / 2)      # reaches Nyquist: a high-pass
    assert gain(high, 10_000.0) == pytest.approx(np.sqrt(0.5), rel=1e-6)
    assert gain(high, 24_900.0) == pytest.approx(1.0, rel=1e-3)
    low = design_band(FS, 0.0, 2_000.0)
    assert gain(low, 2_000.0) == pytest.approx(np.sqrt(0.5), rel=1e-6)
    assert gain(low, 1.0) == pytest.approx(1.0, rel=1e-6)


def test_design_refusals():
    for low, high in ((2000.0, 1000.0), (1000.0, 1000.0), (0.0, 25_000.0), (24_900.0, 30_000.0)):
        with pytest.raises(SignalError):
            design_band(FS, low, high)


@pytest.mark.parametrize("low, high", [(15_000.0, 21_000.0), (100.0, 300.0), (0.0, 2_000.0)])
def test_streamed_filter_equals_the_whole_signal_filter(low, high):
    """Everywhere, ends included, to 1e-9 of the output's RMS (the margin cuts the impulse
    response at 1e-12 of its peak)."""
    x = np.random.default_rng(4).normal(size=50_000) + 0.3
    sos = design_band(FS, low, high)
    filt = ZeroPhaseBandFilter(sos)
    y = stream(filt, x)
    whole = scipy.signal.sosfiltfilt(sos, x, padtype=None)
    assert y.size == x.size
    assert np.max(np.abs(y - whole)) < 1e-9 * np.sqrt(np.mean(whole ** 2))


def test_a_stream_shorter_than_the_margin_is_filtered_whole():
    x = np.random.default_rng(14).normal(size=50)
    sos = design_band(FS, 1000.0, 2000.0)
    filt = ZeroPhaseBandFilter(sos)
    assert filt.add(x).size == 0
    np.testing.assert_allclose(filt.finish(), scipy.signal.sosfiltfilt(sos, x, padtype=None),
                               rtol=1e-12, atol=1e-15)
    assert filt.finish().size == 0
    with pytest.raises(SignalError):
        filt.add(x)


def test_a_short_margin_breaks_the_equality():
    """The check above can fail: a quarter of the decay margin leaves visible seams."""
    x = np.random.default_rng(5).normal(size=30_000)
    sos = design_band(FS, 100.0, 300.0)
    y = stream(ZeroPhaseBandFilter(sos, margin=impulse_margin(sos) // 4), x)
    whole = scipy.signal.sosfiltfilt(sos, x, padtype=None)
    assert np.max(np.abs(y - whole)) > 1e-6 * np.sqrt(np.mean(whole ** 2))


def test_margin_is_where_the_impulse_response_has_decayed():
    sos = design_band(FS, 1000.0, 2000.0)
    m = impulse_margin(sos)
    impulse = np.zeros(4 * m)
    impulse[0] = 1.0
    h = np.abs(scipy.signal.sosfilt(sos, impulse))
    assert h[m:].max() < 1e-12 * h.max() <= h[m - 1]


def test_streamed_moments_equal_numpy_and_scipy_stats():
    rng = np.random.default_rng(6)
    x = np.concatenate([rng.standard_t(5, size=30_000) * 3.0 + 7.0, rng.normal(size=5001)])
    acc = MomentAccumulator()
    for b in blocks(x):
        acc.add(b)
    assert acc.count == x.size
    assert acc.mean == pytest.approx(x.mean(), rel=1e-12)
    assert acc.rms() == pytest.approx(np.sqrt(np.mean(x ** 2)), rel=1e-10)
    assert acc.std() == pytest.approx(x.std(), rel=1e-10)
    assert acc.m3 / acc.count == pytest.approx(scipy.stats.moment(x, 3), rel=1e-10)
    assert acc.kurtosis() == pytest.approx(scipy.stats.kurtosis(x, fisher=False), rel=1e-10)
    assert acc.crest_factor() == pytest.approx(np.max(np.abs(x)) / np.sqrt(np.mean(x ** 2)),
                                               rel=1e-12)


def test_sine_and_gaussian_kurtosis():
    t = np.arange(50_000) / FS
    sine = MomentAccumulator()
    for b in blocks(np.sin(2 * np.pi * 1250.0 * t)):     # 40 samples a period: the peak is hit
        sine.add(b)
    assert sine.kurtosis() == pytest.approx(1.5, rel=1e-9)
    assert sine.crest_factor() == pytest.approx(np.sqrt(2.0), rel=1e-9)
    assert sine.rms() == pytest.approx(np.sqrt(0.5), rel=1e-9)
    n = 50_000
    gauss = MomentAccumulator()
    for b in blocks(np.random.default_rng(7).normal(size=n)):
        gauss.add(b)
    assert abs(gauss.kurtosis() - 3.0) < 3.0 * np.sqrt(24.0 / n)


def test_filter_then_moments_of_a_band_limited_burst():
    """The chain the detector uses: a burst in the band raises the band's kurtosis."""
    rng = np.random.default_rng(8)
    t = np.arange(50_000) / FS
    x = rng.normal(size=t.size)
    x[20_000:20_400] += 20.0 * np.sin(2 * np.pi * 18_000.0 * t[:400])
    filt, acc = ZeroPhaseBandFilter(design_band(FS, 16_000.0, 20_000.0)), MomentAccumulator()
    for b in blocks(x):
        acc.add(filt.add(b))
    acc.add(filt.finish())
    assert acc.count == x.size
    assert acc.kurtosis() > 10.0


def test_moment_refusals():
    with pytest.raises(SignalError):
        MomentAccumulator().rms()
    acc = MomentAccumulator()
    acc.add(np.ones(10))
    with pytest.raises(SignalError):
        acc.kurtosis()
