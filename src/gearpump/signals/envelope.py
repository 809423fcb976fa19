r"""The squared envelope spectrum, Welch-averaged over a stream.

Randall, R. B. and Antoni, J. (2011), "Rolling element bearing diagnostics - A tutorial",
Mech. Syst. Signal Process. 25(2), 485-520, §3.3: the spectrum of the squared envelope
:math:`|x + i\,\mathcal H x|^2` of a band-filtered signal shows the repetition rate of the
impacts that excite the band (and its harmonics), where the raw spectrum shows only the band.

Choice: the analytic signal is taken by FFT (:func:`scipy.signal.hilbert`) on each
*unwindowed* Welch segment of the (already band-filtered) stream; the squared envelope of the
segment has its mean removed and is windowed (Hann by default) and transformed like a Welch
segment. The window therefore also tapers the Hilbert transform's circular wrap-around at the
segment ends, and segments are independent of the block sizes (the :class:`WelchAccumulator`
segmentation). The Hilbert transform is left unwindowed because windowing before it would
modulate the envelope by the window itself.
"""

from __future__ import annotations

import numpy as np
import scipy.signal

from gearpump.signals._blocks import (
    SignalError,
    as_block,
    one_sided_density,
    segment_power,
    setup_segments,
)


class EnvelopeSpectrum:
    """Welch-averaged density of the squared envelope of a band-filtered stream.

    Parameters
    ----------
    sample_rate : float
        Sampling rate [Hz].
    nperseg : int
        Segment length [samples]; the resolution is ``sample_rate / nperseg`` [Hz].
    overlap : float
        Fraction of a segment shared with the next one [-].
    window : str or tuple
        A window of :func:`scipy.signal.get_window`, applied to the squared envelope.
    """

    def __init__(self, sample_rate: float, nperseg: int = 8192, overlap: float = 0.5,
                 window="hann"):
        setup_segments(self, sample_rate, nperseg, overlap, window, least=4)

    @property
    def frequencies(self) -> np.ndarray:
        """Envelope frequencies [Hz], ``0 .. fs/2`` in steps of ``fs/nperseg``."""
        return np.fft.rfftfreq(self.nperseg, 1.0 / self.sample_rate)

    def add(self, block) -> None:
        """Feed the next band-filtered samples (any length).

        Parameters
        ----------
        block : array_like
            The next samples of the band-filtered stream [signal unit].
        """
        segments = self._segmenter.add(as_block(block))
        if segments.shape[0]:
            analytic = scipy.signal.hilbert(segments, axis=1)
            squared = analytic.real ** 2 + analytic.imag ** 2
            self._power += segment_power(squared, self.window)
            self.segments += segments.shape[0]

    def spectrum(self) -> np.ndarray:
        """One-sided density of the mean-removed squared envelope.

        Returns
        -------
        ndarray
            Density [signal unit^4/Hz] at :attr:`frequencies`.
        """
        if self.segments == 0:
            raise SignalError("nperseg", self.nperseg, "is longer than the samples fed so far")
        return one_sided_density(self._power.copy(), self.segments, self.window,
                                 self.sample_rate)
