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

    Parameters
    ----------
    frequency : array_like
        Welch frequencies [Hz], evenly spaced from 0.
    psd : array_like
        The spectrum [unit^2/Hz].
    mesh_hz : float
        Mesh frequency of the run [Hz].

    Returns
    -------
    float
        The edge [Hz].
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


def growth_band(kurtogram, frequency, psds, speeds, worst: int, healthy, edge: float,
                min_width: float) -> tuple[float, float]:
    r"""Return the kurtogram band whose power rises most above its healthy trend.

    Candidates: the bands of the fast kurtogram's grid with their lower edge at or above
    ``edge`` (:func:`harmonic_edge`), below 0.9 Nyquist and at least ``min_width`` wide (two
    mesh periods of the fastest run: a band then always holds two or more harmonics, and
    their sweep through it as the speed rises stays smooth). For each, the band power
    :math:`P_b` of every run from its Welch spectrum; a power law
    :math:`\log P_b = a + b \log n` fitted over the ``healthy`` runs (the slowest of the
    group of the run with the lowest cavitation number); the score is
    :math:`\log P_b - (a + b\log n)` at the run ``worst``. At developed cavitation the most
    *impulsive* band (the kurtogram's maximum) is often one with little energy, above every
    resonance, where the onset shows late; the band that *grows* most is the resonance the
    collapses excite (docs/cavitation-detection.md, §3).

    Parameters
    ----------
    kurtogram : gearpump.signals.kurtogram.Kurtogram
        The band grid (of the run ``worst``).
    frequency : ndarray
        Welch frequencies [Hz].
    psds : ndarray
        Welch spectra of every run of one channel (runs, frequencies) [unit^2/Hz].
    speeds : ndarray
        Run speeds [any unit].
    worst : int
        The run with the lowest cavitation number [-].
    healthy : ndarray
        Indices of the runs of the trend, at least 3 [-].
    edge : float
        Lowest admissible lower edge [Hz].
    min_width : float
        Narrowest admissible band [Hz].

    Returns
    -------
    tuple of float
        (low, high) [Hz]; :func:`choose_band`'s fallback where no band qualifies.
    """
    f = np.asarray(frequency, dtype=float)
    nyquist = 0.5 * float(kurtogram.sample_rate)
    log_n = np.log10(np.asarray(speeds, dtype=float))
    best = None
    for low, high, kurt in kurtogram_bands(kurtogram):
        if low < edge or low >= 0.9 * nyquist or high - low < min_width - 1e-9:
            continue
        inside = (f >= low) & (f < high)
        if inside.sum() < 2:
            continue
        power = np.maximum(np.asarray(psds, dtype=float)[:, inside].sum(axis=1), 1e-300)
        line = np.polyfit(log_n[healthy], np.log10(power[healthy]), 1)
        score = float(np.log10(power[worst]) - np.polyval(line, log_n[worst]))
        if best is None or (score, kurt) > (best[0], best[3]):
            best = (score, low, high, kurt)
    if best is None:
        return choose_band(kurtogram, edge, nyquist)
    return float(best[1]), float(min(best[2], 0.98 * nyquist))


__all__ = ["HARMONIC_PROMINENCE", "MAX_HARMONIC", "choose_band", "growth_band", "harmonic_edge",
           "kurtogram_bands"]
