"""Streamed Welch power spectral density and band power.

Welch, P. D. (1967), "The use of fast Fourier transform for the estimation of power
spectra: a method based on time averaging over short, modified periodograms", IEEE Trans.
Audio Electroacoust. 15(2), 70-73. The accumulator reproduces :func:`scipy.signal.welch`
(``scaling="density"``, ``detrend="constant"``, ``average="mean"``) on the concatenation of
the blocks it was fed, whatever their sizes.
"""

from __future__ import annotations

import numpy as np

from gearpump.signals._blocks import (
    SignalError,
    as_block,
    one_sided_density,
    segment_power,
    setup_segments,
)


class WelchAccumulator:
    r"""Welch's averaged periodogram, fed block by block.

    Segment ``k`` covers samples ``[k step, k step + nperseg)`` of the whole stream, with
    ``step = nperseg - noverlap`` and ``noverlap = round(overlap nperseg)``; each segment has
    its mean removed, is multiplied by the window and transformed. The density is

    .. math:: P(f_j) = \frac{c_j}{K f_s \sum_n w_n^2}
              \sum_{k=1}^{K} \Big|\sum_n w_n (x_{k,n} - \bar x_k) e^{-2\pi i j n/N}\Big|^2

    with :math:`c_j = 2` except at 0 Hz (and at the Nyquist bin of an even ``nperseg``),
    :math:`c_j = 1` there (Welch 1967).

    Parameters
    ----------
    sample_rate : float
        Sampling rate [Hz].
    nperseg : int
        Segment length [samples].
    overlap : float
        Fraction of a segment shared with the next one [-], ``0 <= overlap < 1``.
    window : str or tuple
        A window of :func:`scipy.signal.get_window` (periodic, as in ``welch``).
    """

    def __init__(self, sample_rate: float, nperseg: int = 4096, overlap: float = 0.5,
                 window="hann"):
        setup_segments(self, sample_rate, nperseg, overlap, window, least=2)

    @property
    def frequencies(self) -> np.ndarray:
        """Frequencies of the density's bins [Hz], ``0 .. fs/2`` in steps of ``fs/nperseg``."""
        return np.fft.rfftfreq(self.nperseg, 1.0 / self.sample_rate)

    def add(self, block) -> None:
        """Feed the next samples (any length; the unfinished segment is kept).

        Parameters
        ----------
        block : array_like
            The next samples of the stream [signal unit].
        """
        segments = self._segmenter.add(as_block(block))
        if segments.shape[0]:
            self._power += segment_power(segments, self.window)
            self.segments += segments.shape[0]

    def psd(self) -> np.ndarray:
        """One-sided power spectral density of the segments so far.

        Returns
        -------
        ndarray
            Density [signal unit^2/Hz] at :attr:`frequencies`.
        """
        if self.segments == 0:
            raise SignalError("nperseg", self.nperseg, "is longer than the samples fed so far")
        return one_sided_density(self._power.copy(), self.segments, self.window,
                                 self.sample_rate)

    def rms(self) -> float:
        r"""Root mean square of the mean-removed signal from the density (Parseval).

        .. math:: x_\mathrm{rms}^2 = \sum_j P(f_j)\,\Delta f,\quad \Delta f = f_s/N

        The rectangle sum over the bins is Parseval's identity for the window-weighted
        segments: it is the mean square of ``w (x - mean)`` divided by the mean of ``w^2``,
        exact for the boxcar window and a local average for the others.

        Returns
        -------
        float
            RMS [signal unit].
        """
        return float(np.sqrt(np.sum(self.psd()) * self.sample_rate / self.nperseg))


def band_power(freq, psd, low: float, high: float) -> float:
    """Integral of a density over ``[low, high]``, by the trapezoid rule.

    The grid is clipped to the band: the density is interpolated linearly at ``low`` and
    ``high`` and the trapezoid rule runs over those two ends and the grid points between them,
    so that the result is exact for a density linear between grid points.

    Parameters
    ----------
    freq : array_like
        Increasing frequency grid [Hz].
    psd : array_like
        Density on ``freq`` [unit^2/Hz].
    low : float
        Lower band edge [Hz], within the grid.
    high : float
        Upper band edge [Hz], ``low < high``, within the grid.

    Returns
    -------
    float
        Power in the band [unit^2].
    """
    f = np.asarray(freq, dtype=np.float64)
    p = np.asarray(psd, dtype=np.float64)
    if f.ndim != 1 or f.shape != p.shape or f.size < 2 or np.any(np.diff(f) <= 0.0):
        raise SignalError("freq", f"shape {f.shape}", "give an increasing grid the shape of psd")
    if not (f[0] <= low < high <= f[-1]):
        raise SignalError("low", (low, high), f"give {f[0]} <= low < high <= {f[-1]} [Hz]")
    inside = (f > low) & (f < high)
    grid = np.concatenate([[low], f[inside], [high]])
    values = np.interp(grid, f, p)
    return float(np.trapezoid(values, grid))
