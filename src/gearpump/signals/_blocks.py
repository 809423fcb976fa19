"""Shared plumbing of the streamed estimators: block checks and Welch segmentation.

A :class:`Segmenter` keeps the samples that a later segment still needs between calls, so
that segments start at ``0, step, 2 step, ...`` of the whole stream whatever the block sizes
(the segmentation of :func:`scipy.signal.welch`).
"""

from __future__ import annotations

import numpy as np
import scipy.signal

from gearpump.errors import DomainError


class SignalError(DomainError):
    """A signal-processing routine refuses its arguments.

    A band outside (0, Nyquist), a segment longer than the data, too few points for a fit;
    ``field`` names the argument.
    """


def as_block(block) -> np.ndarray:
    """Return ``block`` as a 1-D float64 array; refuse other shapes and non-finite samples."""
    x = np.asarray(block, dtype=np.float64)
    if x.ndim != 1:
        raise SignalError("block", f"shape {x.shape}", "give a 1-D block of samples")
    if not np.all(np.isfinite(x)):
        raise SignalError("block", "non-finite sample", "give finite samples only")
    return x


def positive(name: str, value: float) -> float:
    """Return ``value`` as a float after checking that it is finite and > 0."""
    v = float(value)
    if not np.isfinite(v) or v <= 0.0:
        raise SignalError(name, value, "must be a finite number > 0")
    return v


class Segmenter:
    """Cut a stream into segments of ``nperseg`` samples starting every ``step`` samples.

    Parameters
    ----------
    nperseg : int
        Segment length [samples].
    step : int
        Distance between segment starts [samples], ``1 <= step <= nperseg``.
    """

    def __init__(self, nperseg: int, step: int):
        self.nperseg = int(nperseg)
        self.step = int(step)
        self._tail = np.empty(0)

    def add(self, x: np.ndarray) -> np.ndarray:
        """Return the complete segments that ``x`` finishes, shape ``(k, nperseg)`` (a copy)."""
        buf = np.concatenate([self._tail, x]) if self._tail.size else x
        if buf.size < self.nperseg:
            self._tail = buf.copy()
            return np.empty((0, self.nperseg))
        count = (buf.size - self.nperseg) // self.step + 1
        view = np.lib.stride_tricks.sliding_window_view(buf, self.nperseg)[::self.step][:count]
        segments = np.array(view)
        self._tail = buf[count * self.step:].copy()
        return segments


def segment_power(segments: np.ndarray, window: np.ndarray) -> np.ndarray:
    """Sum over segments of ``|rfft(window * (segment - mean))|^2`` (one row per segment)."""
    detrended = segments - segments.mean(axis=1, keepdims=True)
    spectra = np.fft.rfft(detrended * window, axis=1)
    return (spectra.real ** 2 + spectra.imag ** 2).sum(axis=0)


def one_sided_density(power_sum: np.ndarray, count: int, window: np.ndarray,
                      sample_rate: float) -> np.ndarray:
    """Return the one-sided density of :func:`scipy.signal.welch` from segment powers.

    ``P = 2 |X|^2 / (fs sum(w^2))``, averaged over segments, not doubled at 0 Hz (nor at the
    Nyquist bin of an even segment) (Welch 1967; scipy's ``scaling="density"``).
    """
    psd = power_sum / (count * sample_rate * np.sum(window ** 2))
    n = window.size
    if n % 2:
        psd[1:] *= 2.0
    else:
        psd[1:-1] *= 2.0
    return psd


def setup_segments(obj, sample_rate, nperseg, overlap, window, least: int) -> None:
    """Give a Welch-type accumulator its checked rate, segment, overlap, window and segmenter.

    Sets ``sample_rate`` [Hz], ``nperseg``, ``noverlap`` [samples], ``window``, the segmenter,
    the power sum and the segment count on ``obj``; refuses an ``nperseg`` below ``least``, an
    overlap outside [0, 1) or one that leaves no step.
    """
    obj.sample_rate = positive("sample_rate", sample_rate)
    if int(nperseg) != nperseg or nperseg < least:
        raise SignalError("nperseg", nperseg, f"must be an integer >= {least}")
    if not 0.0 <= overlap < 1.0:
        raise SignalError("overlap", overlap, "must lie in [0, 1)")
    obj.nperseg = int(nperseg)
    obj.noverlap = int(round(overlap * obj.nperseg))
    if obj.noverlap >= obj.nperseg:
        raise SignalError("overlap", overlap, "leaves no step between segments")
    obj.window = scipy.signal.get_window(window, obj.nperseg)
    obj._segmenter = Segmenter(obj.nperseg, obj.nperseg - obj.noverlap)
    obj._power = np.zeros(obj.nperseg // 2 + 1)
    obj.segments = 0
