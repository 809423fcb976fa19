"""Streamed zero-phase band filtering and streamed moments (RMS, kurtosis, crest factor).

A Butterworth band (Butterworth 1930, "On the theory of filter amplifiers", Wireless
Engineer 7) in second-order sections, run forward and backward (:func:`scipy.signal.sosfiltfilt`,
Gustafsson 1996, IEEE Trans. Signal Process. 44(4)) on blocks by overlap-discard: each block is
filtered together with ``margin`` samples of its neighbours on both sides, and the margins are
discarded. The moments are merged block by block with the pairwise update formulas of Pébay
(2008), "Formulas for robust, one-pass parallel computation of covariances and arbitrary-order
statistical moments", Sandia report SAND2008-6212, Eqs. (2.1)-(3.1) (Welford 1962 for one
sample at a time).
"""

from __future__ import annotations

import numpy as np
import scipy.signal

from gearpump.signals._blocks import SignalError, as_block, positive

#: the impulse response is cut where it stays below this fraction of its peak
DECAY = 1e-12


def design_band(sample_rate: float, low: float, high: float, order: int = 4) -> np.ndarray:
    """Butterworth band-pass in second-order sections.

    A band whose upper edge reaches 0.99 of the Nyquist frequency becomes a high-pass at
    ``low`` (there is nothing above it to reject); ``low <= 0`` makes a low-pass at ``high``.

    Parameters
    ----------
    sample_rate : float
        Sampling rate [Hz].
    low : float
        Lower -3 dB edge [Hz].
    high : float
        Upper -3 dB edge [Hz], ``low < high``.
    order : int
        Butterworth order of each edge [-].

    Returns
    -------
    ndarray
        Second-order sections [-], shape ``(n, 6)``, for :func:`scipy.signal.sosfilt`.
    """
    fs = positive("sample_rate", sample_rate)
    nyquist = 0.5 * fs
    if not (np.isfinite(low) and np.isfinite(high)) or low >= high:
        raise SignalError("low", (low, high), "give low < high [Hz]")
    if high <= 0.0:
        raise SignalError("high", high, "must be > 0 [Hz]")
    if int(order) != order or order < 1:
        raise SignalError("order", order, "must be an integer >= 1")
    lowpass, highpass = low <= 0.0, high >= 0.99 * nyquist
    if lowpass and highpass:
        raise SignalError("low", (low, high), "the band is the whole spectrum: no filter needed")
    if low >= 0.99 * nyquist:
        raise SignalError("low", low, f"must lie below 0.99 of the Nyquist frequency {nyquist} Hz")
    if lowpass:
        return scipy.signal.butter(order, high, btype="lowpass", fs=fs, output="sos")
    if highpass:
        return scipy.signal.butter(order, low, btype="highpass", fs=fs, output="sos")
    return scipy.signal.butter(order, [low, high], btype="bandpass", fs=fs, output="sos")


def impulse_margin(sos: np.ndarray, decay: float = DECAY) -> int:
    """Return the samples after which the impulse response stays below ``decay`` of its peak.

    Parameters
    ----------
    sos : ndarray
        Second-order sections [-], shape ``(n, 6)``.
    decay : float
        Fraction of the peak magnitude [-].

    Returns
    -------
    int
        Margin [samples]: one past the last sample whose magnitude reaches ``decay`` times
        the peak.
    """
    length = 1024
    while True:
        impulse = np.zeros(length)
        impulse[0] = 1.0
        h = np.abs(scipy.signal.sosfilt(sos, impulse))
        above = np.nonzero(h >= decay * h.max())[0]
        last = int(above[-1]) + 1
        if last <= length // 2:
            return last
        if length >= 1 << 24:
            raise SignalError("sos", f"{len(sos)} sections",
                              "the impulse response does not decay within 2^24 samples")
        length *= 4


class ZeroPhaseBandFilter:
    """Zero-phase filtering of a stream by overlap-discard.

    :meth:`add` returns the samples that are final so far: the stream up to ``margin``
    samples before its end. Each output stretch ``[a, b)`` is the centre of
    ``sosfiltfilt(sos, x[a - margin : b + margin], padtype=None)`` (clipped at the start of the
    stream); :meth:`finish` filters the last stretch up to the stream's end. The start-up
    transients of the forward and backward passes of a stretch decay over ``margin`` samples
    before they reach the kept centre, so that the concatenated output equals
    ``sosfiltfilt(sos, x_whole, padtype=None)`` everywhere (ends included, since the first and
    last stretches share the whole signal's ends) up to ``decay`` of the impulse response's
    peak, times the signal level.

    Parameters
    ----------
    sos : ndarray
        Second-order sections [-] (:func:`design_band`).
    margin : int or None
        Overlap on each side [samples]; ``None`` takes :func:`impulse_margin` of ``sos``.
    """

    def __init__(self, sos, margin: int | None = None):
        self.sos = np.atleast_2d(np.asarray(sos, dtype=np.float64))
        if self.sos.ndim != 2 or self.sos.shape[1] != 6:
            raise SignalError("sos", f"shape {self.sos.shape}", "give second-order sections (n, 6)")
        self.margin = impulse_margin(self.sos) if margin is None else int(margin)
        if self.margin < 1:
            raise SignalError("margin", margin, "must be >= 1 sample")
        self._raw = np.empty(0)     # raw samples from index self._raw_start on
        self._raw_start = 0
        self._done = 0              # samples returned so far
        self._received = 0
        self._finished = False

    def _filter_to(self, end: int, stop: int) -> np.ndarray:
        """Filter raw ``[done - margin, stop)`` and return the output ``[done, end)``."""
        start = max(0, self._done - self.margin)
        chunk = self._raw[start - self._raw_start: stop - self._raw_start]
        y = scipy.signal.sosfiltfilt(self.sos, chunk, padtype=None)
        out = y[self._done - start: end - start]
        self._done = end
        keep_from = max(0, self._done - self.margin)
        self._raw = self._raw[keep_from - self._raw_start:].copy()
        self._raw_start = keep_from
        return out

    def add(self, block) -> np.ndarray:
        """Feed the next samples; return the filtered samples final so far.

        Parameters
        ----------
        block : array_like
            The next samples [signal unit].

        Returns
        -------
        ndarray
            Filtered samples [signal unit] that follow those returned before (possibly none).
        """
        if self._finished:
            raise SignalError("block", "after finish()", "start a new filter for a new stream")
        x = as_block(block)
        self._raw = np.concatenate([self._raw, x])
        self._received += x.size
        end = self._received - self.margin
        if end <= self._done:
            return np.empty(0)
        return self._filter_to(end, self._received)

    def finish(self) -> np.ndarray:
        """Return the rest of the filtered stream (its last ``margin`` samples at least).

        Returns
        -------
        ndarray
            Filtered samples [signal unit] up to the end of the stream.
        """
        if self._finished or self._received == self._done:
            self._finished = True
            return np.empty(0)
        self._finished = True
        return self._filter_to(self._received, self._received)


class MomentAccumulator:
    r"""Count, mean and central moment sums ``M2, M3, M4`` of a stream, and its peak.

    A block's own sums (two-pass) are merged with those so far by Pébay (2008), Eq. (3.1):
    with :math:`\delta = \bar x_B - \bar x_A`, :math:`n = n_A + n_B`,

    .. math::
        M_2 &= M_{2A} + M_{2B} + \delta^2 n_A n_B / n \\
        M_3 &= M_{3A} + M_{3B} + \delta^3 n_A n_B (n_A - n_B)/n^2
               + 3\delta (n_A M_{2B} - n_B M_{2A})/n \\
        M_4 &= M_{4A} + M_{4B} + \delta^4 n_A n_B (n_A^2 - n_A n_B + n_B^2)/n^3
               + 6\delta^2 (n_A^2 M_{2B} + n_B^2 M_{2A})/n^2
               + 4\delta (n_A M_{3B} - n_B M_{3A})/n
    """

    def __init__(self):
        self.count = 0
        self.mean = 0.0
        self.m2 = 0.0
        self.m3 = 0.0
        self.m4 = 0.0
        self.peak = 0.0

    def add(self, block) -> None:
        """Merge the next samples into the sums.

        Parameters
        ----------
        block : array_like
            The next samples [signal unit].
        """
        x = as_block(block)
        nb = x.size
        if nb == 0:
            return
        mb = float(x.mean())
        d = x - mb
        d2 = d * d
        m2b, m3b, m4b = float(d2.sum()), float((d2 * d).sum()), float((d2 * d2).sum())
        self.peak = max(self.peak, float(np.max(np.abs(x))))
        na = self.count
        if na == 0:
            self.count, self.mean, self.m2, self.m3, self.m4 = nb, mb, m2b, m3b, m4b
            return
        n = na + nb
        delta = mb - self.mean
        m2a, m3a = self.m2, self.m3
        self.m4 = (self.m4 + m4b + delta ** 4 * na * nb * (na * na - na * nb + nb * nb) / n ** 3
                   + 6.0 * delta ** 2 * (na * na * m2b + nb * nb * m2a) / n ** 2
                   + 4.0 * delta * (na * m3b - nb * m3a) / n)
        self.m3 = (m3a + m3b + delta ** 3 * na * nb * (na - nb) / n ** 2
                   + 3.0 * delta * (na * m2b - nb * m2a) / n)
        self.m2 = m2a + m2b + delta ** 2 * na * nb / n
        self.mean += delta * nb / n
        self.count = n

    def _need(self, least: int) -> None:
        if self.count < least:
            raise SignalError("block", f"{self.count} samples", f"feed at least {least} samples")

    def rms(self) -> float:
        r"""Root mean square (not the standard deviation): :math:`\sqrt{\bar x^2 + M_2/n}`.

        Returns
        -------
        float
            RMS [signal unit].
        """
        self._need(1)
        return float(np.sqrt(self.mean ** 2 + self.m2 / self.count))

    def std(self) -> float:
        r"""Return the population standard deviation :math:`\sqrt{M_2/n}` (``ddof=0``).

        Returns
        -------
        float
            Standard deviation [signal unit].
        """
        self._need(1)
        return float(np.sqrt(self.m2 / self.count))

    def kurtosis(self) -> float:
        """Pearson kurtosis :math:`n M_4 / M_2^2` (3 for a Gaussian, 1.5 for a sine).

        A constant stream (``M2 = 0``) has no kurtosis; it is refused.

        Returns
        -------
        float
            Kurtosis [-].
        """
        self._need(2)
        if self.m2 <= 0.0:
            raise SignalError("block", "constant stream", "a constant signal has no kurtosis")
        return float(self.count * self.m4 / self.m2 ** 2)

    def crest_factor(self) -> float:
        r"""Peak over RMS, :math:`\max|x| / x_\mathrm{rms}` (:math:`\sqrt 2` for a sine).

        Returns
        -------
        float
            Crest factor [-].
        """
        rms = self.rms()
        if rms <= 0.0:
            raise SignalError("block", "zero stream", "an all-zero signal has no crest factor")
        return float(self.peak / rms)
