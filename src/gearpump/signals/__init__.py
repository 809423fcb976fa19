"""Physics-free signal processing for cavitation detection (thesis Chapter 4, issue 13).

Streamed spectra (:mod:`.spectra`), streamed zero-phase band filtering and moments
(:mod:`.bandpass`), the squared envelope spectrum (:mod:`.envelope`), spectral kurtosis and
the fast kurtogram (:mod:`.kurtogram`) and the two-segment change-point fit
(:mod:`.changepoint`). Signals are 1-D float64 blocks fed in order; SI units (seconds, Hz).
Nothing here knows what a pump is: the layer test allows numpy, scipy and the foundation only.
"""

from gearpump.errors import DomainError


class SignalError(DomainError):
    """A signal-processing routine refuses its arguments (a band outside (0, Nyquist), a
    segment longer than the data, too few points for a fit); ``field`` names the argument."""


__all__ = ["SignalError"]
