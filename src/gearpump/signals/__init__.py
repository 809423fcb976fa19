"""Physics-free signal processing for cavitation detection (thesis Chapter 4, issue 13).

Streamed spectra (:mod:`.spectra`), streamed zero-phase band filtering and moments
(:mod:`.bandpass`), the squared envelope spectrum (:mod:`.envelope`), spectral kurtosis and
the fast kurtogram (:mod:`.kurtogram`) and the two-segment change-point fit
(:mod:`.changepoint`). Signals are 1-D float64 blocks fed in order; SI units (seconds, Hz).
Nothing here knows what a pump is: the layer test allows numpy, scipy and the foundation only.
"""

from gearpump.signals._blocks import SignalError
from gearpump.signals.bandpass import (
    MomentAccumulator,
    ZeroPhaseBandFilter,
    design_band,
    impulse_margin,
)
from gearpump.signals.changepoint import ChangePoint, two_segment_fit
from gearpump.signals.envelope import EnvelopeSpectrum
from gearpump.signals.kurtogram import (
    Kurtogram,
    direct_kurtogram,
    fast_kurtogram,
    spectral_kurtosis,
)
from gearpump.signals.spectra import WelchAccumulator, band_power
from gearpump.signals.two_phase import two_phase_fit

__all__ = [
    "ChangePoint", "EnvelopeSpectrum", "Kurtogram", "MomentAccumulator", "SignalError",
    "WelchAccumulator", "ZeroPhaseBandFilter", "band_power", "design_band", "direct_kurtogram",
    "fast_kurtogram", "impulse_margin", "spectral_kurtosis", "two_phase_fit", "two_segment_fit",
]
