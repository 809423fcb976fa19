r"""Spectral kurtosis and the fast kurtogram.

- Antoni, J. (2006), "The spectral kurtosis: a useful tool for characterising non-stationary
  signals", Mech. Syst. Signal Process. 20(2), 282-307: the STFT estimator, Eq. (14),
  :math:`K(f) = \langle |X(t,f)|^4 \rangle / \langle |X(t,f)|^2 \rangle^2 - 2`.
- Antoni, J. (2007), "Fast computation of the kurtogram for the detection of transient
  faults", Mech. Syst. Signal Process. 21(1), 108-124: the 1/3-binary tree of quasi-analytic
  FIR filters with decimation (§3, Fig. 4), following the author's published MATLAB
  ``Fast_Kurtogram.m`` for the filters (``fir1(16, 0.4)`` shifted to ``fs/8``, its quadrature
  mirror, and ``fir1(24, 0.8/3)`` shifted to ``fs/12, fs/4, 5 fs/12``), the decimation phases
  and the discarded start-up samples.

The kurtosis of a band's complex envelope ``c`` is :math:`E|c|^4/(E|c|^2)^2 - 2` with the mean
of ``c`` removed (0 for circular Gaussian noise); the root level 0 is the real signal itself,
whose kurtosis is :math:`E x^4/(E x^2)^2 - 3` (0 for Gaussian noise), as in Antoni's code.
A band with no energy has kurtosis 0 (no result is NaN).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

from gearpump.signals._blocks import SignalError, as_block, positive

LOG2_3 = float(np.log2(3.0))
#: oversampling of the band envelopes of :func:`direct_kurtogram` [-]
OVERSAMPLE = 4


def _kurtosis(c: np.ndarray) -> float:
    """``E|c|^4/(E|c|^2)^2 - 2`` for complex ``c``, ``- 3`` for real ``c`` (mean removed)."""
    c = c - c.mean()
    p = c.real ** 2 + c.imag ** 2 if np.iscomplexobj(c) else c * c
    energy = p.mean()
    if energy <= 0.0:
        return 0.0
    return float(np.mean(p * p) / energy ** 2 - (2.0 if np.iscomplexobj(c) else 3.0))


def spectral_kurtosis(x, sample_rate: float, nperseg: int = 256, overlap: float = 0.75,
                      window="hann") -> tuple[np.ndarray, np.ndarray]:
    r"""Spectral kurtosis by the short-time Fourier transform (Antoni 2006, Eq. 14).

    .. math:: K(f_j) = \frac{\langle |X_k(f_j)|^4\rangle_k}{\langle |X_k(f_j)|^2\rangle_k^2} - 2

    over the windowed segments ``k``. For stationary Gaussian noise :math:`K \approx 0` at
    the interior bins (at 0 Hz and at Nyquist :math:`X` is real and :math:`K \approx 1`); a
    pure tone gives :math:`-1`; transients raise K in the bands they excite.

    Parameters
    ----------
    x : array_like
        Signal [signal unit].
    sample_rate : float
        Sampling rate [Hz].
    nperseg : int
        STFT segment length [samples].
    overlap : float
        Fraction of a segment shared with the next one [-].
    window : str or tuple
        A window of :func:`scipy.signal.get_window`.

    Returns
    -------
    frequencies : ndarray
        Bin frequencies [Hz].
    kurtosis : ndarray
        Spectral kurtosis [-] (0 where a bin has no energy).
    """
    x = as_block(x)
    fs = positive("sample_rate", sample_rate)
    if int(nperseg) != nperseg or not 4 <= nperseg <= x.size:
        raise SignalError("nperseg", nperseg, f"give an integer in [4, {x.size}]")
    nperseg = int(nperseg)
    step = max(1, nperseg - int(round(overlap * nperseg)))
    w = scipy.signal.get_window(window, nperseg)
    segments = np.lib.stride_tricks.sliding_window_view(x, nperseg)[::step]
    spectra = np.fft.rfft(segments * w, axis=1)
    p = spectra.real ** 2 + spectra.imag ** 2
    s2 = p.mean(axis=0)
    s4 = (p * p).mean(axis=0)
    sk = np.zeros_like(s2)
    ok = s2 > 0.0
    sk[ok] = s4[ok] / s2[ok] ** 2 - 2.0
    return np.fft.rfftfreq(nperseg, 1.0 / fs), sk


@dataclass(frozen=True)
class Kurtogram:
    """Kurtosis of the bands of the 1/3-binary tree, on a common band grid.

    Attributes
    ----------
    levels : ndarray
        Fractional levels [-] ``0, 1, log2 3, 2, 1 + log2 3, ..., nlevel``: a band of level
        ``L`` is ``fs / 2^(L+1)`` wide.
    kurtosis : ndarray
        Shape ``(len(levels), 3 * 2^nlevel)`` [-]: column ``j`` covers
        ``[j, j+1] * fs / (6 * 2^nlevel)``; each band's value fills the columns it covers.
    sample_rate : float
        Sampling rate [Hz].
    """

    levels: np.ndarray
    kurtosis: np.ndarray
    sample_rate: float

    def band_edges(self, row: int, column: int) -> tuple[float, float]:
        """Return the edges of the band that covers ``column`` at level row ``row``.

        Parameters
        ----------
        row : int
            Row of :attr:`levels` [-].
        column : int
            Column of the band grid [-].

        Returns
        -------
        tuple of float
            Lower and upper band edges [Hz].
        """
        width = 0.5 * self.sample_rate / 2.0 ** self.levels[row]
        index = int((column + 0.5) * (0.5 * self.sample_rate / self.kurtosis.shape[1]) // width)
        return index * width, (index + 1) * width

    @property
    def best(self) -> tuple[float, float, float, float]:
        """The band of highest kurtosis (the coarsest one on ties).

        ``(low [Hz], high [Hz], level [-], kurtosis [-])``.
        """
        row, column = np.unravel_index(int(np.argmax(self.kurtosis)), self.kurtosis.shape)
        low, high = self.band_edges(int(row), int(column))
        return low, high, float(self.levels[row]), float(self.kurtosis[row, column])


def _levels(nlevel: int) -> np.ndarray:
    out = [0.0]
    for k in range(1, nlevel):
        out += [float(k), k - 1 + LOG2_3]
    out.append(float(nlevel))
    return np.array(sorted(out))


def _check(x, sample_rate, levels) -> tuple[np.ndarray, float, int]:
    x = as_block(x)
    fs = positive("sample_rate", sample_rate)
    if int(levels) != levels or levels < 1:
        raise SignalError("levels", levels, "must be an integer >= 1")
    levels = int(levels)
    # the deepest band keeps n / 2^levels samples, less the discarded start-up of 17
    if x.size / 2 ** levels < 64 + 17:
        raise SignalError("levels", levels,
                          f"leaves fewer than 64 samples per band of {x.size}: lower it")
    return x, fs, levels


def _filters():
    """Antoni's analysis filters (``Fast_Kurtogram.m``): h, g (2 bands), h1, h2, h3 (3 bands)."""
    n = np.arange(17)
    h = scipy.signal.firwin(17, 0.4) * np.exp(2j * np.pi * n * 0.125)
    m = np.arange(2, 18)                                      # MATLAB n = 2:N+1
    g = h[np.mod(1 - m, 16)] * (-1.0) ** (1 - m)
    n3 = np.arange(25)
    h1 = scipy.signal.firwin(25, 2.0 / 3.0 * 0.4) * np.exp(2j * np.pi * n3 * 0.25 / 3.0)
    h2 = h1 * np.exp(2j * np.pi * n3 / 6.0)
    h3 = h1 * np.exp(2j * np.pi * n3 / 3.0)
    return h, g, (h1, h2, h3)


def fast_kurtogram(x, sample_rate: float, levels: int) -> Kurtogram:
    """Fast kurtogram (Antoni 2007): band kurtoses on the 1/3-binary tree.

    Each node's complex signal holds its band in ``[0, fs_node/2]``. A binary split filters
    it by ``h`` (lower half) and ``g`` (upper half), keeps every second sample (odd phase) and
    shifts the upper half down by multiplying with :math:`(-1)^{n+1}`; a ternary split filters
    by ``h1, h2, h3`` and keeps every third sample. The first 16 samples of each band (the
    filter's start-up, Antoni's ``a(Lh:end)``) are left out of its kurtosis.

    Parameters
    ----------
    x : array_like
        Real signal [signal unit].
    sample_rate : float
        Sampling rate [Hz].
    levels : int
        Number of binary levels ``nlevel`` [-].

    Returns
    -------
    Kurtogram
        Levels ``0, 1, 1.58, 2, 2.58, ..., nlevel`` and the band kurtoses.
    """
    x, fs, nlevel = _check(x, sample_rate, levels)
    h, g, thirds = _filters()
    skip = len(h) - 1
    width = 3 * 2 ** nlevel
    rows = {0.0: [_kurtosis(x)]}

    def third_split(c):
        return [_kurtosis(scipy.signal.lfilter(f, 1.0, c)[2::3][skip:]) for f in thirds]

    def descend(c, level):
        """Split ``c`` (a band of level ``level``) and record its children."""
        low = scipy.signal.lfilter(h, 1.0, c)[1::2]
        high = scipy.signal.lfilter(g, 1.0, c)[1::2]
        high = high * (-1.0) ** (np.arange(1, high.size + 1))
        for child in (low, high):
            rows.setdefault(float(level + 1), []).append(_kurtosis(child[skip:]))
            if level + 1 < nlevel - 1:
                rows.setdefault(level + 1 + LOG2_3, []).extend(third_split(child))
            if level + 1 < nlevel:
                descend(child, level + 1)

    x0 = x - x.mean()
    rows[LOG2_3] = third_split(x0.astype(np.complex128))
    descend(x0.astype(np.complex128), 0)
    levels_out = _levels(nlevel)
    grid = np.empty((levels_out.size, width))
    for i, level in enumerate(levels_out):
        values = rows[min(rows, key=lambda k: abs(k - level))]
        grid[i] = np.repeat(values, width // len(values))
    return Kurtogram(levels_out, grid, fs)


def direct_kurtogram(x, sample_rate: float, levels: int) -> Kurtogram:
    """Compute the band grid of :func:`fast_kurtogram` by ideal FFT band-passes.

    The FFT bins of the band ``[f_lo, f_hi)`` (positive frequencies only: the analytic
    signal's band) are shifted to 0 Hz and transformed back, zero-padded to ``OVERSAMPLE``
    times their number: the band's complex envelope, sampled at ``OVERSAMPLE`` times its
    bandwidth (a modulation and a constant factor leave the kurtosis unchanged). An
    independent second method: no FIR filters, no transition bands, no aliasing.

    Parameters
    ----------
    x : array_like
        Real signal [signal unit].
    sample_rate : float
        Sampling rate [Hz].
    levels : int
        Number of binary levels ``nlevel`` [-].

    Returns
    -------
    Kurtogram
        Levels and band kurtoses on the grid of :func:`fast_kurtogram`.
    """
    x, fs, nlevel = _check(x, sample_rate, levels)
    x = x - x.mean()
    spectrum = np.fft.fft(x)
    bins = np.arange(x.size)                 # bin j is j fs / n (the negative half unused)
    levels_out = _levels(nlevel)
    width = 3 * 2 ** nlevel
    grid = np.empty((levels_out.size, width))
    grid[0] = _kurtosis(x)
    for i, level in enumerate(levels_out[1:], start=1):
        count = int(round(2.0 ** level))
        band = 0.5 * x.size / count          # band width [bins]
        values = []
        for k in range(count):
            inside = spectrum[(bins >= k * band) & (bins < (k + 1) * band)]
            values.append(_kurtosis(np.fft.ifft(inside, n=OVERSAMPLE * inside.size)))
        grid[i] = np.repeat(values, width // count)
    return Kurtogram(levels_out, grid, fs)
