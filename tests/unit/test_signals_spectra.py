"""Streamed Welch spectra against scipy.signal.welch on the whole signal, RMS by Parseval
against numpy, band power against analytic integrals; and the signals package's imports."""

import ast
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

from gearpump.signals import SignalError
from gearpump.signals.spectra import WelchAccumulator, band_power

FS = 50_000.0


def feed(acc, x, sizes=(1000, 4097, 1)):
    """Feed ``x`` to ``acc`` in blocks cycling through ``sizes``; return what was fed."""
    i, k = 0, 0
    while i < x.size:
        acc.add(x[i:i + sizes[k % len(sizes)]])
        i += sizes[k % len(sizes)]
        k += 1
    return x


@pytest.mark.parametrize("nperseg, overlap, window", [
    (4096, 0.5, "hann"), (1000, 0.75, "hann"), (1023, 0.0, "boxcar"), (512, 0.3, "hamming")])
def test_welch_equals_scipy_on_the_whole_signal(nperseg, overlap, window):
    rng = np.random.default_rng(1)
    t = np.arange(40_000) / FS
    x = rng.normal(size=t.size) + 3.0 * np.sin(2 * np.pi * 1234.5 * t) + 0.7
    acc = WelchAccumulator(FS, nperseg, overlap, window)
    feed(acc, x)
    f, p = scipy.signal.welch(x, FS, window=window, nperseg=nperseg, noverlap=acc.noverlap)
    assert acc.segments == (x.size - nperseg) // (nperseg - acc.noverlap) + 1
    np.testing.assert_allclose(acc.frequencies, f, rtol=1e-15)
    # 1e-12 of each bin; the boxcar's detrended 0 Hz bin is a rounding zero (1e-34 of 1e-4)
    np.testing.assert_allclose(acc.psd(), p, rtol=1e-12, atol=1e-20 * p.max())


def test_block_sizes_do_not_matter():
    x = np.random.default_rng(2).normal(size=20_000)
    one, many = WelchAccumulator(FS, 2048), WelchAccumulator(FS, 2048)
    one.add(x)
    feed(many, x, sizes=(1, 7, 3000, 2047, 2049))
    np.testing.assert_allclose(many.psd(), one.psd(), rtol=1e-13)


def test_rms_is_parseval_exact_for_the_boxcar():
    """Boxcar, no overlap: the PSD's sum is the mean over segments of each one's variance."""
    x = np.random.default_rng(3).normal(size=8 * 1024) * 2.0 + 5.0
    acc = WelchAccumulator(FS, 1024, 0.0, "boxcar")
    feed(acc, x)
    by_hand = np.sqrt(np.mean(x.reshape(8, 1024).var(axis=1)))
    assert acc.rms() == pytest.approx(by_hand, rel=1e-12)


def test_rms_of_a_sine_with_the_hann_window():
    """A sine's mean square is A^2/2 whatever the window (its power leaks, it is not lost)."""
    t = np.arange(50_000) / FS
    acc = WelchAccumulator(FS, 4096)
    feed(acc, 2.0 * np.sin(2 * np.pi * 997.0 * t))
    assert acc.rms() == pytest.approx(np.sqrt(2.0), rel=2e-3)


def test_band_power_of_a_line_and_of_a_linear_density():
    t = np.arange(50_000) / FS
    acc = WelchAccumulator(FS, 4096)
    feed(acc, 2.0 * np.sin(2 * np.pi * 5000.0 * t))
    assert band_power(acc.frequencies, acc.psd(), 4800.0, 5200.0) == pytest.approx(2.0, rel=2e-3)
    f = np.linspace(0.0, 100.0, 11)
    p = 3.0 + 0.5 * f                              # integral of 3 + f/2 from 12.5 to 71.3
    exact = 3.0 * (71.3 - 12.5) + 0.25 * (71.3 ** 2 - 12.5 ** 2)
    assert band_power(f, p, 12.5, 71.3) == pytest.approx(exact, rel=1e-13)
    assert band_power(f, p, 0.0, 100.0) == pytest.approx(np.trapezoid(p, f), rel=1e-14)


def test_refusals():
    with pytest.raises(SignalError, match="nperseg"):
        WelchAccumulator(FS, 4096).psd()
    with pytest.raises(SignalError, match="overlap"):
        WelchAccumulator(FS, 4096, overlap=1.0)
    with pytest.raises(SignalError, match="block"):
        WelchAccumulator(FS, 16).add(np.ones((2, 2)))
    with pytest.raises(SignalError, match="low"):
        band_power([0.0, 1.0, 2.0], [1.0, 1.0, 1.0], 1.5, 1.0)


def test_signals_imports_only_numpy_scipy_and_the_foundation():
    package = Path(__file__).resolve().parents[2] / "src" / "gearpump" / "signals"
    allowed = ("numpy", "scipy", "numba", "__future__", "dataclasses", "functools",
               "gearpump.errors", "gearpump.signals")
    for path in package.glob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module] if isinstance(node, ast.ImportFrom) else [])
            for name in names:
                assert name == "gearpump.signals" or name.startswith(allowed), (path.name, name)
