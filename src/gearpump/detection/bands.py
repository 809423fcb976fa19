r"""The detection band of a channel, chosen from the data (docs/cavitation-detection.md, §3).

Cavitation announces itself in the vibro-acoustic signals as bursts of broadband energy from
bubble collapses, which excite the structure's and the fluid's resonances above the mesh
harmonics (Battarra & Mucchi, *Measurement* 2018). The band in which their RMS is read is
therefore placed above every mesh harmonic that stands out of the spectrum of the fastest run
(:func:`harmonic_edge`: the harmonics would otherwise move into the band as the speed rises and
mimic an onset), and within that range where the signal of the run with the lowest cavitation
number is most impulsive (:func:`choose_band`, on the fast kurtogram of Antoni, *MSSP* 21 (2007)
108-124). Pure functions of arrays (SI, Hz).
"""

from __future__ import annotations

import numpy as np

#: a mesh harmonic "stands out" of a spectrum when it is this many times the local median
#: level (10 dB) [-]
HARMONIC_PROMINENCE = 10.0

#: most mesh harmonics looked for above the fundamental [-]
MAX_HARMONIC = 60


def harmonic_edge(frequency, psd, mesh_hz: float) -> float:
    r"""Return the frequency above every mesh harmonic that stands out of a spectrum [Hz].

    Harmonic :math:`k f_m` stands out where the spectrum's largest value within one bin of it
    exceeds :data:`HARMONIC_PROMINENCE` times the median level between the harmonics around it
    (:math:`[(k - 1/2) f_m, (k + 1/2) f_m]`). The edge is :math:`(k_{max} + 1/2) f_m`.
    """
    f = np.asarray(frequency, dtype=float)
    p = np.asarray(psd, dtype=float)
    df = f[1] - f[0]
    top = 1
    for k in range(1, MAX_HARMONIC + 1):
        fk = k * mesh_hz
        if fk + 0.5 * mesh_hz >= f[-1]:
            break
        near = np.abs(f - fk) <= 1.5 * df
        around = (np.abs(f - fk) <= 0.5 * mesh_hz) & ~(np.abs(f - fk) <= 3 * df)
        if near.any() and around.sum() >= 4:
            if p[near].max() > HARMONIC_PROMINENCE * np.median(p[around]):
                top = k
    return (top + 0.5) * mesh_hz


def kurtogram_bands(kurtogram):
    """Yield ``(low [Hz], high [Hz], kurtosis [-])`` of every band of a fast kurtogram.

    Parameters
    ----------
    kurtogram : gearpump.signals.kurtogram.Kurtogram
        Level ``L`` holds :math:`2^L` bands of width :math:`f_s/2^{L+1}`, each filling its
        columns of the common grid.

    Yields
    ------
    tuple of float
        One band.
    """
    values = np.asarray(kurtogram.kurtosis, dtype=float)
    nyquist = 0.5 * float(kurtogram.sample_rate)
    columns = values.shape[1]
    for row, level in enumerate(np.asarray(kurtogram.levels, dtype=float)):
        count = int(round(2.0 ** level))
        width = nyquist / count
        for i in range(count):
            column = min(columns - 1, int((i + 0.5) * columns / count))
            yield i * width, (i + 1) * width, float(values[row, column])


def choose_band(kurtogram, edge: float, nyquist: float) -> tuple[float, float]:
    """Return the kurtogram's most impulsive band whose lower edge is at or above ``edge``.

    Parameters
    ----------
    kurtogram : object
        A fast kurtogram (:func:`gearpump.signals.kurtogram.fast_kurtogram`).
    edge : float
        Lowest admissible lower edge [Hz] (:func:`harmonic_edge`).
    nyquist : float
        Half the sample rate [Hz].

    Returns
    -------
    tuple of float
        (low, high) [Hz]; ``[edge, 0.9 Nyquist]`` where no kurtogram band lies above ``edge``.
    """
    best = None
    for low, high, kurt in kurtogram_bands(kurtogram):
        if low >= edge and low < 0.9 * nyquist and (best is None or kurt > best[2]):
            best = (low, high, kurt)
    if best is None:
        low = min(edge, 0.5 * nyquist)
        return (float(low), float(0.9 * nyquist))
    return (float(best[0]), float(min(best[1], 0.98 * nyquist)))


# ------------------------------------------------------------------------------ detection


__all__ = ["HARMONIC_PROMINENCE", "MAX_HARMONIC", "choose_band", "harmonic_edge",
           "kurtogram_bands"]
