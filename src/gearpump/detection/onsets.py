r"""Onsets over a speed sweep: change points, efficiency drop, lead and intensity (issue 13).

Per channel and temperature group (docs/cavitation-detection.md, §4):

- **incipient onset**: where :math:`\log_{10}` of the band RMS against :math:`\log_{10}` of the
  speed (and against :math:`-\log_{10}\sigma`) leaves its healthy trend for two runs in a row
  (:func:`departure`), confirmed by the two-phase test against one line
  (:func:`gearpump.signals.two_phase.two_phase_fit`, after Quandt 1958 and Hinkley 1969), and
  the band kurtosis likewise;
- **efficiency drop**: the first speed past the maximum of the measured :math:`\eta_v` at which it
  is below :math:`(1 - f)\max\eta_v`, the definition of the LP sweep (issue 12,
  :func:`gearpump.lp.cavitation.onset_and_drop`);
- **lead**: drop speed minus onset speed (and onset :math:`\sigma` minus drop :math:`\sigma`);
- **intensity index**: band RMS over the reference campaign's at the same speed.

Pure functions of arrays; speeds in rpm as the JSON reports them.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import scipy.stats

from gearpump.lp.cavitation import onset_and_drop
from gearpump.signals.two_phase import two_phase_fit

#: relative fall of eta_v below its maximum that marks the efficiency drop (as issue 12's sweep)
EFFICIENCY_DROP = 0.01

#: runs whose temperatures differ by less than this are one group [K]
TEMPERATURE_GROUPING = 2.0

#: a reference run counts for a temperature group within this [K]
TEMPERATURE_MATCH = 5.0

#: fewest runs of a group for a change-point fit (3 on each side and one between) [-]
MIN_RUNS = 7

#: smallest rise of the band RMS above the healthy trend, at the fastest run, that counts as an
#: onset [dB]: a doubling of the band power. Long records estimate a band RMS to a small
#: fraction of a dB, so a healthy pump's slightly curved trend is statistically "significant";
#: 3 dB is above the run-to-run repeatability of vibration levels on a rig (1-2 dB) [dB]
MIN_RISE_DB = 3.0

#: the same for the band kurtosis (Gaussian 3) [-]
MIN_KURTOSIS_RISE = 1.0


def temperature_groups(temperatures) -> list[np.ndarray]:
    """Return the indices of the runs of each temperature group, by increasing temperature.

    Parameters
    ----------
    temperatures : array_like
        Run temperatures [K]; runs within :data:`TEMPERATURE_GROUPING` of a group's first
        (coldest) run belong to it.

    Returns
    -------
    list of ndarray
        Run indices of each group [-].
    """
    t = np.asarray(temperatures, dtype=float)
    order = np.argsort(t, kind="stable")
    groups, current = [], [order[0]]
    for i in order[1:]:
        if t[i] - t[current[0]] < TEMPERATURE_GROUPING:
            current.append(i)
        else:
            groups.append(np.array(current))
            current = [i]
    groups.append(np.array(current))
    return groups


#: smallest residual scatter of the healthy trend [log10 units]: 0.1 dB, the repeatability of a
#: band level estimated from a long record (a perfect line would flag any wiggle) [-]
TREND_SCATTER_FLOOR = 0.1 / 20.0


def departure(x, y, alpha: float, min_rise: float):
    r"""Return the first departure of sorted ``y`` from the straight line of the points before.

    For each run :math:`k \ge 3`, the line fitted on runs :math:`0..k-1` (the healthy trend)
    predicts run :math:`k`; run :math:`k` departs when it lies above the prediction by more
    than both ``min_rise`` and the one-sided :math:`1-\alpha` prediction bound
    :math:`t_{k-2}\,s\sqrt{1 + h_k}` (:math:`s` the trend's residual scatter, at least
    :data:`TREND_SCATTER_FLOOR`; :math:`h_k` the leverage of :math:`x_k`), and so does the run
    after it (one outlier run is not an onset). The onset lies between runs :math:`k-1` and
    :math:`k`: where the trend meets the line through the first two departing runs, clipped to
    that interval (their midpoint without a second run).

    Parameters
    ----------
    x, y : ndarray
        Sorted abscissae and ordinates [any units].
    alpha : float
        One-sided level of the prediction bound [-].
    min_rise : float
        Smallest departure [unit of y].

    Returns
    -------
    tuple or None
        ``(x0, x_{k-1}, x_k)`` or None where no run departs.
    """
    n = x.size
    for k in range(3, n):
        a, b, scatter, mean, sxx, used = _trend(x[:k], y[:k])
        t = scipy.stats.t.ppf(1.0 - alpha, max(used - 2, 1))
        test = np.arange(k, min(k + 2, n))             # this run and the one after
        lever = 1.0 / used + (x[test] - mean) ** 2 / sxx
        bound = np.maximum(min_rise, t * scatter * np.sqrt(1.0 + lever))
        excess = y[test] - (a + b * x[test])
        if not np.all(excess > bound):
            continue                      # on the trend, or one run above it and the next back
        lo, hi = x[k - 1], x[k]
        if k + 1 < n and x[k + 1] > x[k]:
            slope = (y[k + 1] - y[k]) / (x[k + 1] - x[k])
            if slope != b:
                meet = (y[k] - slope * x[k] - a) / (b - slope)
                return float(np.clip(meet, lo, hi)), float(lo), float(hi)
        return float(0.5 * (lo + hi)), float(lo), float(hi)
    return None


def _trend(xs, ys):
    """Return the healthy trend of ``xs, ys``.

    Its line, residual scatter (floored), the mean and the spread of its abscissae and the
    number of points used; one outlier left out when its studentised deleted residual exceeds
    the Bonferroni quantile at 0.1 % (Cook & Weisberg 1982, as
    :func:`gearpump.signals.two_phase.two_phase_fit`).
    """
    keep = np.ones(xs.size, bool)
    if xs.size >= 5:
        worst, worst_stat = None, 0.0
        for i in range(xs.size):
            m = np.arange(xs.size) != i
            b, a = np.polyfit(xs[m], ys[m], 1)
            r = ys[m] - (a + b * xs[m])
            dof = xs.size - 3
            spread = max(math.sqrt(float(r @ r) / dof), TREND_SCATTER_FLOOR)
            xm = xs[m]
            lever = 1.0 / xm.size + (xs[i] - xm.mean()) ** 2 / float(np.sum((xm - xm.mean()) ** 2))
            stat = abs(ys[i] - (a + b * xs[i])) / (spread * math.sqrt(1.0 + lever))
            if stat > worst_stat:
                worst, worst_stat = i, stat
        if worst_stat > scipy.stats.t.ppf(1.0 - 0.001 / (2 * xs.size), xs.size - 3):
            keep[worst] = False
    xk, yk = xs[keep], ys[keep]
    b, a = np.polyfit(xk, yk, 1)
    r = yk - (a + b * xk)
    dof = xk.size - 2
    scatter = math.sqrt(float(r @ r) / dof) if dof > 0 else 0.0
    return (a, b, max(scatter, TREND_SCATTER_FLOOR), float(xk.mean()),
            float(np.sum((xk - xk.mean()) ** 2)), int(xk.size))


def _fit(x, y, alpha, min_rise):
    """Return the onset of sorted y against x, or None where too few runs for a fit.

    A departure from the healthy trend (:func:`departure`) confirmed by the two-phase test
    (p < alpha against one line).
    """
    if len(x) < MIN_RUNS:
        return None
    x = np.asarray(x, float)
    y = np.asarray(y, float)
    cp = two_phase_fit(x, y, alpha=alpha)
    found = departure(x, y, alpha, min_rise) if cp.p_value < alpha else None
    if found is None:
        return replace(cp, found=False, x0=None, ci_low=None, ci_high=None)
    x0, lo, hi = found
    return replace(cp, found=True, x0=x0, ci_low=lo, ci_high=hi)


def detect_group(speeds_rpm, sigma, band_rms, band_kurtosis, eta_v, alpha: float = 0.05,
                 drop_fraction: float = EFFICIENCY_DROP) -> dict:
    r"""Return the onsets, the efficiency drop and the lead of one channel over one group.

    The change points are fitted in logarithmic coordinates: :math:`\log_{10}` of the band
    RMS against :math:`\log_{10} n` (the levels of a healthy pump grow as a power of the
    speed, a straight line there) and against :math:`-\log_{10}\sigma`
    (:math:`\sigma \propto n^{-2}` at one inlet pressure: the same axis, reversed); the band
    kurtosis against :math:`\log_{10} n`. Onsets and intervals are mapped back to rpm and
    :math:`\sigma`.

    Parameters
    ----------
    speeds_rpm, sigma, band_rms, band_kurtosis, eta_v : array_like
        Per run of the group: speed [rpm], cavitation number [-], band RMS [channel unit],
        band kurtosis [-], measured volumetric efficiency [-] (NaN where not measured).
    alpha : float
        1 - confidence of the intervals, and the significance level [-].
    drop_fraction : float
        Relative fall of eta_v below its maximum that marks the drop [-].

    Returns
    -------
    dict
        ``onset_speed_rpm``, ``onset_confidence_rpm`` ([low, high]), ``onset_cavitation_number``,
        ``onset_confidence_cavitation_number``, ``onset_speed_rpm_kurtosis``, ``outlier_run``
        (index in the group's runs as given), ``p_value``, ``efficiency_drop_speed_rpm``,
        ``lead_rpm``, ``lead_cavitation_number``; None where there is none.
    """
    order = np.argsort(speeds_rpm, kind="stable")
    n = np.asarray(speeds_rpm, float)[order]
    s = np.asarray(sigma, float)[order]
    y = np.log10(np.maximum(np.asarray(band_rms, float)[order], 1e-300))
    kurt = np.asarray(band_kurtosis, float)[order]
    log_n = np.log10(n)
    out = {"onset_speed_rpm": None, "onset_confidence_rpm": None, "onset_cavitation_number": None,
           "onset_confidence_cavitation_number": None, "onset_speed_rpm_kurtosis": None,
           "outlier_run": None, "p_value": None}
    cp = _fit(log_n, y, alpha, MIN_RISE_DB / 20.0)
    if cp is not None:
        out["p_value"] = float(cp.p_value)
        if cp.found:
            out["onset_speed_rpm"] = float(10.0 ** cp.x0)
            out["onset_confidence_rpm"] = [float(10.0 ** cp.ci_low), float(10.0 ** cp.ci_high)]
            if cp.outlier_index is not None:
                out["outlier_run"] = int(order[cp.outlier_index])
    if np.all(s > 0.0):
        x_s = -np.log10(s)                          # rising as sigma falls
        o = np.argsort(x_s, kind="stable")
        cps = _fit(x_s[o], y[o], alpha, MIN_RISE_DB / 20.0)
        if cps is not None and cps.found:
            out["onset_cavitation_number"] = float(10.0 ** -cps.x0)
            out["onset_confidence_cavitation_number"] = [float(10.0 ** -cps.ci_high),
                                                         float(10.0 ** -cps.ci_low)]
    cpk = _fit(log_n, kurt, alpha, MIN_KURTOSIS_RISE)
    if cpk is not None and cpk.found:
        out["onset_speed_rpm_kurtosis"] = float(10.0 ** cpk.x0)
    eta = np.asarray(eta_v, float)[order]
    drop = None
    if np.isfinite(eta).sum() >= 3:
        _, d = onset_and_drop(n, np.zeros(n.size), eta, drop_fraction)
        drop = None if math.isnan(float(d)) else float(d)
    out["efficiency_drop_speed_rpm"] = drop
    out["lead_rpm"] = (None if drop is None or out["onset_speed_rpm"] is None
                       else drop - out["onset_speed_rpm"])
    if drop is not None and out["onset_cavitation_number"] is not None:
        s_drop = float(np.interp(drop, n, s))
        out["lead_cavitation_number"] = out["onset_cavitation_number"] - s_drop
    else:
        out["lead_cavitation_number"] = None
    return out


def intensity_index(speeds_rpm, band_rms, ref_speeds_rpm, ref_band_rms) -> np.ndarray:
    """Return the band-RMS ratio to the reference campaign at each speed.

    Parameters
    ----------
    speeds_rpm, band_rms : array_like
        The campaign's run speeds [rpm] and band RMS [channel unit].
    ref_speeds_rpm, ref_band_rms : array_like
        The reference's [rpm], [channel unit], interpolated log-linearly over speed.

    Returns
    -------
    ndarray
        The ratio [-]; NaN outside the reference's speed range (no extrapolation).
    """
    order = np.argsort(ref_speeds_rpm)
    rs = np.asarray(ref_speeds_rpm, float)[order]
    ry = np.log(np.asarray(ref_band_rms, float)[order])
    n = np.asarray(speeds_rpm, float)
    inside = (n >= rs[0] - 1e-9) & (n <= rs[-1] + 1e-9)
    ratio = np.asarray(band_rms, float) / np.exp(np.interp(n, rs, ry))
    return np.where(inside, ratio, np.nan)


# ------------------------------------------------------------------------------ the study

def finite_or_none(v):
    """Return ``v`` as a float, or None for NaN, infinity or None (JSON null).

    Parameters
    ----------
    v : float or None
        A value [any unit].

    Returns
    -------
    float or None
        The value [same unit].
    """
    if v is None:
        return None
    v = float(v)
    return v if math.isfinite(v) else None


def _first(values):
    """Return the smallest of the non-None values with its index, or (None, None)."""
    best = (None, None)
    for i, v in enumerate(values):
        if v is not None and (best[0] is None or v < best[0]):
            best = (v, i)
    return best


def summarise(groups: list, channels: list, group_temperatures, bands, runs: int,
              wall_time: float) -> dict:
    """Return the ``--json`` keys from the per-group detections.

    Over several temperature groups a channel's onset is its earliest group onset (the
    highest speed that is free of cavitation at every tested temperature), with that group's
    confidence interval, cavitation number and lead; the efficiency drop is the earliest
    group drop.

    Parameters
    ----------
    groups : list of dict
        ``groups[g][channel]``: :func:`detect_group`'s dict of group ``g`` ([rpm], [-]).
    channels : list of str
        The channel names.
    group_temperatures : sequence of float
        Mean temperature of each group [K].
    bands : sequence of tuple
        (low, high) band of each channel [Hz].
    runs : int
        Number of runs [-].
    wall_time : float
        Wall time of the detection [s].

    Returns
    -------
    dict
        The summary's detection keys (SI, speeds in rpm).
    """
    out = {k: {} for k in ("onset_speed_rpm", "onset_cavitation_number", "onset_confidence_rpm",
                           "lead_rpm", "onset_speed_rpm_by_temperature",
                           "onset_confidence_rpm_by_temperature", "lead_rpm_by_temperature",
                           "onset_cavitation_number_by_temperature", "onset_speed_rpm_kurtosis",
                           "lead_cavitation_number", "band_hz")}
    for k, ch in enumerate(channels):
        per = [groups[g][ch] for g in range(len(groups))]
        onset, g_star = _first([d["onset_speed_rpm"] for d in per])
        out["onset_speed_rpm"][ch] = onset
        out["onset_confidence_rpm"][ch] = None if g_star is None else per[g_star]["onset_confidence_rpm"]
        out["onset_cavitation_number"][ch] = (None if g_star is None
                                              else per[g_star]["onset_cavitation_number"])
        out["lead_rpm"][ch] = None if g_star is None else per[g_star]["lead_rpm"]
        out["lead_cavitation_number"][ch] = (None if g_star is None
                                             else per[g_star]["lead_cavitation_number"])
        out["onset_speed_rpm_by_temperature"][ch] = [d["onset_speed_rpm"] for d in per]
        out["onset_confidence_rpm_by_temperature"][ch] = [d["onset_confidence_rpm"] for d in per]
        out["onset_cavitation_number_by_temperature"][ch] = [d["onset_cavitation_number"]
                                                             for d in per]
        out["lead_rpm_by_temperature"][ch] = [d["lead_rpm"] for d in per]
        out["onset_speed_rpm_kurtosis"][ch] = _first([d["onset_speed_rpm_kurtosis"]
                                                      for d in per])[0]
        out["band_hz"][ch] = [float(bands[k][0]), float(bands[k][1])]
    drops = [groups[g][channels[0]]["efficiency_drop_speed_rpm"] for g in range(len(groups))]
    out["efficiency_drop_speed_rpm"] = _first(drops)[0]
    out["efficiency_drop_speed_rpm_by_temperature"] = drops
    out["temperatures_k"] = [float(t) for t in group_temperatures]
    out["runs"] = int(runs)
    out["wall_time_s"] = float(wall_time)
    return out


__all__ = ["EFFICIENCY_DROP", "MIN_KURTOSIS_RISE", "MIN_RISE_DB", "MIN_RUNS",
           "TEMPERATURE_GROUPING", "TEMPERATURE_MATCH",
           "detect_group", "finite_or_none", "intensity_index", "summarise", "temperature_groups"]
