r"""Cavitation detection from measurements over a speed sweep (thesis Chapter 4; issue 13).

The procedure of docs/cavitation-detection.md, on a campaign manifest
(:func:`gearpump.campaign.manifest.load_campaign`):

1. **First pass**, every run in turn (one job per run, ``workers`` processes), every channel
   streamed in blocks: the Welch spectrum of the scaled signal, its RMS and kurtosis, and the
   fast kurtogram (Antoni 2007) of its first ``kurtogram_samples`` samples.
2. **The band** of each channel: the user's (``--band``), else the most impulsive kurtogram band
   of the run with the lowest cavitation number whose lower edge lies above the mesh harmonics
   that stand out of that run's spectrum (:func:`harmonic_edge`), i.e. chosen from the data.
3. **Second pass**: the zero-phase band-filtered signal's RMS and kurtosis and its squared-envelope
   spectrum.
4. **Detection** per channel and per temperature group: the change point of log10(band RMS)
   against speed and against the cavitation number (the two-segment fit of
   :func:`gearpump.signals.changepoint.two_segment_fit`, robust to one outlier run, with its
   confidence interval), and of the band kurtosis against speed; the efficiency drop from the
   measured flows (:func:`gearpump.lp.cavitation.onset_and_drop`); the lead of each channel;
   with a reference campaign, the intensity index (band-RMS ratio at each speed).

The cavitation number of a run is the LP model's (:func:`gearpump.lp.cavitation.cavitation_number`)
with the oil density of the pump file's oil at the run's temperature and inlet pressure; the
volumetric efficiency is the measured flow over the geometric displacement flow :math:`V_g n`.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from gearpump.campaign.manifest import CampaignInput, RunInput, load_campaign
from gearpump.campaign.readers import check_columns, open_signal
from gearpump.config.loader import load_pump_file
from gearpump.detection.bands import choose_band, growth_band, harmonic_edge
from gearpump.detection.onsets import (
    EFFICIENCY_DROP,
    TEMPERATURE_GROUPING,
    TEMPERATURE_MATCH,
    detect_group,
    finite_or_none,
    intensity_index,
    summarise,
    temperature_groups,
)
from gearpump.errors import InputError
from gearpump.fluid.properties import oil_state
from gearpump.kinematics.closed_form import displacement_closed_form
from gearpump.lp.cavitation import cavitation_number
from gearpump.parallel import in_worker, map_in_processes
from gearpump.results.detection import CavitationDetectionResult
from gearpump.signals.bandpass import MomentAccumulator, ZeroPhaseBandFilter, design_band
from gearpump.signals.envelope import EnvelopeSpectrum
from gearpump.signals.kurtogram import fast_kurtogram, spectral_kurtosis
from gearpump.signals.spectra import WelchAccumulator
from gearpump.studies.inputs import gear_pair

#: STFT segment of the spectral kurtosis of the lowest-sigma run [samples]
SK_NPERSEG = 256


@dataclass(frozen=True)
class DetectionSettings:
    """Everything the detection reads besides the campaign (SI; frozen).

    Attributes
    ----------
    band : tuple of float or None
        (low, high) band of every channel [Hz]; None: chosen from the data per channel.
    nperseg : int
        Welch segment length of the spectra and the waterfall [samples].
    envelope_nperseg : int
        Segment length of the squared-envelope spectrum [samples].
    block_size : int
        Samples read per block [samples].
    kurtogram_levels : int
        Levels of the fast kurtogram [-].
    kurtogram_samples : int
        Samples of each run's kurtogram (its first ones) [samples].
    alpha : float
        1 - confidence of the change-point intervals and the significance level [-].
    drop_fraction : float
        Relative fall of eta_v that marks the efficiency drop [-].
    channel_bands : tuple of (str, (float, float))
        Bands of named channels [Hz], before ``band`` and the default.
    band_selection : str
        Default band of a channel (docs/cavitation-detection.md §3): ``"growth"``, the
        kurtogram band above the mesh harmonics whose power rises most above its healthy
        trend at the lowest-sigma run (:func:`gearpump.detection.bands.growth_band`), or
        ``"kurtosis"``, the most impulsive one (:func:`~gearpump.detection.bands.choose_band`).
    """

    band: tuple[float, float] | None = None
    nperseg: int = 4096
    envelope_nperseg: int = 16384
    block_size: int = 1 << 17
    kurtogram_levels: int = 6
    kurtogram_samples: int = 1 << 17
    alpha: float = 0.05
    drop_fraction: float = EFFICIENCY_DROP
    band_selection: str = "growth"
    channel_bands: tuple = ()


@dataclass(frozen=True)
class PumpTraits:
    """What the detection needs of the pump file (SI)."""

    name: str
    teeth: int
    tip_radius: float
    displacement: float            # geometric [m^3/rev]
    vapour_pressure: float         # [Pa]


def pump_traits(pump) -> PumpTraits:
    """Return the teeth, tip radius and geometric displacement of a pump file's driving gear."""
    pair = gear_pair(pump.gears)
    return PumpTraits(name=pump.pump.name, teeth=int(pump.gears.teeth[0]),
                      tip_radius=float(pair.tip_radius[0]),
                      displacement=float(displacement_closed_form(pair)),
                      vapour_pressure=float(pump.oil.vapour_pressure))


def run_conditions(pump, traits: PumpTraits, run: RunInput) -> dict:
    """Shaft and mesh frequencies, cavitation number and eta_v of one run (SI, [Hz])."""
    shaft = run.speed / (2.0 * math.pi)
    rho = float(oil_state(pump.oil, run.temperature, run.inlet_pressure).density)
    sigma = cavitation_number(run.inlet_pressure, traits.vapour_pressure, rho, run.speed,
                              traits.tip_radius)
    eta = math.nan if run.flow is None else run.flow / (traits.displacement * shaft)
    return {"shaft_hz": shaft, "mesh_hz": traits.teeth * shaft, "sigma": sigma, "eta_v": eta,
            "density": rho}


# ------------------------------------------------------------------------------ the passes

def _signal_blocks(run: RunInput, channels, settings: DetectionSettings):
    """Open a run's file and yield (sample rate, blocks of the scaled channels)."""
    key = f"runs[{run.index}].file"
    sig = open_signal(run.file, run.sample_rate, key)
    check_columns(sig, {c.name: c.column for c in channels}, lambda n: f"channels.{n}.column")
    return sig


def first_pass(job) -> dict:
    """Welch spectrum, RMS and kurtosis of every channel of one run (a job), and with
    ``kurtogram`` true the fast kurtogram of its first ``kurtogram_samples`` samples."""
    run, channels, settings, kurtogram = job
    sig = _signal_blocks(run, channels, settings)
    with sig:
        fs = float(sig.sample_rate)
        cols = [c.column for c in channels]
        scale = np.array([c.scale for c in channels])
        welch = [WelchAccumulator(fs, nperseg=min(settings.nperseg, sig.n_samples))
                 for _ in channels]
        moments = [MomentAccumulator() for _ in channels]
        keep = min(settings.kurtogram_samples, sig.n_samples) if kurtogram else 0
        head = np.empty((keep, len(channels)))
        filled = 0
        for block in sig.blocks(cols, settings.block_size):
            block = block * scale
            for k in range(len(channels)):
                welch[k].add(block[:, k])
                moments[k].add(block[:, k])
            if filled < keep:
                take = min(keep - filled, block.shape[0])
                head[filled:filled + take] = block[:take]
                filled += take
        n_samples = sig.n_samples
    out = {"sample_rate": fs, "n_samples": int(n_samples), "frequency": welch[0].frequencies,
           "psd": np.array([w.psd() for w in welch]),
           "rms": np.array([m.rms() for m in moments]),
           "kurtosis": np.array([m.kurtosis() for m in moments]), "kurtograms": []}
    if kurtogram:
        # the deepest band keeps keep / 2^levels samples: at least 81 (signals.kurtogram)
        levels = max(1, min(settings.kurtogram_levels, int(math.log2(max(keep, 162) / 81.0))))
        out["spectral_kurtosis"] = []
        for k in range(len(channels)):
            out["kurtograms"].append(fast_kurtogram(head[:filled, k], fs, levels))
            sk_f, sk = spectral_kurtosis(head[:filled, k], fs, nperseg=SK_NPERSEG)
            out["sk_frequency"] = sk_f
            out["spectral_kurtosis"].append(sk)
    return out


def _map(func, jobs, workers: int, progress: bool, desc: str) -> list:
    """``[func(job) for job in jobs]``: on ``workers`` processes, or here when 1."""
    if workers > 1 and len(jobs) > 1 and not in_worker():
        return map_in_processes(func, jobs, workers, progress=progress, desc=desc, unit="run")
    from tqdm import tqdm

    return [func(job) for job in tqdm(jobs, disable=not progress, desc=desc, unit="run",
                                      leave=False)]


def second_pass(job) -> dict:
    """Band RMS, band kurtosis and squared-envelope spectrum of every channel of one run."""
    run, channels, bands, settings = job
    sig = _signal_blocks(run, channels, settings)
    with sig:
        fs = float(sig.sample_rate)
        cols = [c.column for c in channels]
        scale = np.array([c.scale for c in channels])
        filters = [ZeroPhaseBandFilter(design_band(fs, lo, hi)) for lo, hi in bands]
        moments = [MomentAccumulator() for _ in channels]
        envelopes = [EnvelopeSpectrum(fs, nperseg=min(settings.envelope_nperseg, sig.n_samples))
                     for _ in channels]

        def feed(k, part):
            if part.size:
                moments[k].add(part)
                envelopes[k].add(part)

        for block in sig.blocks(cols, settings.block_size):
            block = block * scale
            for k in range(len(channels)):
                feed(k, filters[k].add(block[:, k]))
        for k in range(len(channels)):
            feed(k, filters[k].finish())
    return {"band_rms": np.array([m.rms() for m in moments]),
            "band_kurtosis": np.array([m.kurtosis() for m in moments]),
            "envelope_frequency": envelopes[0].frequencies,
            "envelope": np.array([e.spectrum() for e in envelopes])}


# ------------------------------------------------------------------------------ the band

@dataclass(frozen=True)
class CampaignFeatures:
    """The features of every run and channel of one campaign (arrays on (channel, run))."""

    campaign: CampaignInput
    traits: PumpTraits
    conditions: list
    first: list
    second: list
    bands: tuple


def campaign_features(campaign: CampaignInput, pump, settings: DetectionSettings,
                      workers: int = 1, progress: bool = False, bands=None) -> CampaignFeatures:
    """Run both passes over a campaign (``bands`` given: the first pass's band choice is
    skipped and those bands are used, as for a reference campaign)."""
    traits = pump_traits(pump)
    channels = campaign.channels
    conditions = [run_conditions(pump, traits, r) for r in campaign.runs]
    worst = int(np.argmin([c["sigma"] for c in conditions]))
    first = _map(first_pass, [(r, channels, settings, i == worst and bands is None)
                              for i, r in enumerate(campaign.runs)],
                 workers, progress, "spectra")
    rates = {round(f["sample_rate"], 6) for f in first}
    if len(rates) > 1:
        raise InputError("runs", campaign.path.name,
                         f"runs have different sample rates {sorted(rates)} Hz; one campaign "
                         "needs one rate (its spectra are compared bin by bin)")
    fs = first[0]["sample_rate"]
    if bands is None:
        chosen = []
        speeds = np.array([r.speed for r in campaign.runs])
        top = int(np.argmax(speeds))
        temps = np.array([r.temperature for r in campaign.runs])
        group = np.flatnonzero(np.abs(temps - temps[worst]) < TEMPERATURE_GROUPING)
        group = group[np.argsort(speeds[group], kind="stable")]
        healthy = group[:max(3, group.size // 3)]
        given = {name: b for name, b in settings.channel_bands}
        for k, channel in enumerate(channels):
            band = given.get(channel.name, settings.band)
            if band is not None:
                low, high = band
                if not 0 < low < high < 0.5 * fs:
                    raise InputError("band_hz", f"{low:g}:{high:g} Hz", "needs 0 < low < high < "
                                     f"the Nyquist frequency {0.5 * fs:g} Hz")
                chosen.append((float(low), float(high)))
                continue
            edge = harmonic_edge(first[top]["frequency"], first[top]["psd"][k],
                                 conditions[top]["mesh_hz"])
            kurtogram = first[worst]["kurtograms"][k]
            if settings.band_selection == "kurtosis" or group.size < 4:
                chosen.append(choose_band(kurtogram, edge, 0.5 * fs))
            else:
                psds = np.array([f["psd"][k] for f in first])
                chosen.append(growth_band(kurtogram, first[0]["frequency"], psds, speeds, worst,
                                          healthy, edge, 2.0 * conditions[top]["mesh_hz"]))
        bands = tuple(chosen)
    second = _map(second_pass, [(r, channels, bands, settings) for r in campaign.runs],
                  workers, progress, "bands")
    return CampaignFeatures(campaign, traits, conditions, first, second, tuple(bands))


def envelope_line_db(frequency, spectrum, line_hz: float) -> float | None:
    """Height of an envelope-spectrum line over the spectrum's median level [dB].

    The largest value within one bin of ``line_hz`` over the median of the spectrum up to
    3.5 times the line (a line at the mesh or shaft frequency: the collapses are modulated at
    them, docs/cavitation-detection.md §2); None where the line is beyond the spectrum.
    """
    f = np.asarray(frequency, dtype=float)
    p = np.asarray(spectrum, dtype=float)
    df = f[1] - f[0]
    if line_hz + df >= f[-1] or line_hz <= df:
        return None
    near = np.abs(f - line_hz) <= 1.01 * df
    floor = float(np.median(p[(f > 0) & (f <= 3.5 * line_hz)]))
    if floor <= 0.0:
        return None
    return float(10.0 * np.log10(max(float(p[near].max()), 1e-300) / floor))


def detection_result(feats, ref, settings, modelled, wall_time: float):
    """Assemble the result of :func:`detect_cavitation` from the campaign's features."""

    camp = feats.campaign
    channels = [c.name for c in camp.channels]
    runs = camp.runs
    speed = np.array([r.speed * 30 / math.pi for r in runs])
    temp = np.array([r.temperature for r in runs])
    sigma = np.array([c["sigma"] for c in feats.conditions])
    eta = np.array([c["eta_v"] for c in feats.conditions])
    band_rms = np.array([[s["band_rms"][k] for s in feats.second] for k in range(len(channels))])
    band_kurt = np.array([[s["band_kurtosis"][k] for s in feats.second]
                          for k in range(len(channels))])
    groups_idx = temperature_groups(temp)
    group_of = np.zeros(len(runs), dtype=int)
    for g, idx in enumerate(groups_idx):
        group_of[idx] = g
    detections = []
    for idx in groups_idx:
        detections.append({ch: detect_group(speed[idx], sigma[idx], band_rms[k][idx],
                                            band_kurt[k][idx], eta[idx], settings.alpha,
                                            settings.drop_fraction)
                           for k, ch in enumerate(channels)})
    for g, idx in enumerate(groups_idx):      # outlier indices back to campaign runs
        for ch in channels:
            o = detections[g][ch]["outlier_run"]
            if o is not None:
                detections[g][ch]["outlier_run"] = int(idx[o])
    group_t = [float(temp[idx].mean()) for idx in groups_idx]
    summary = summarise(detections, channels, group_t, feats.bands, len(runs), wall_time)
    summary.update({
        "campaign": camp.name, "pump": feats.traits.name, "channels": channels,
        "channel_kinds": [c.kind for c in camp.channels],
        "speeds_rpm": speed.tolist(), "run_temperatures_k": temp.tolist(),
        "cavitation_number": sigma.tolist(),
        "volumetric_efficiency": [finite_or_none(v) for v in eta],
        "band_rms": {ch: band_rms[k].tolist() for k, ch in enumerate(channels)},
        "band_kurtosis": {ch: band_kurt[k].tolist() for k, ch in enumerate(channels)},
        "outlier_run": {ch: [detections[g][ch]["outlier_run"] for g in range(len(groups_idx))]
                        for ch in channels},
        "p_value": {ch: [detections[g][ch]["p_value"] for g in range(len(groups_idx))]
                    for ch in channels},
        "sample_rate_hz": float(feats.first[0]["sample_rate"]),
        "efficiency_drop_fraction": float(settings.drop_fraction),
        "confidence": 1.0 - float(settings.alpha),
    })
    fr = feats.first[0]["frequency"]
    data = {
        "speed_rpm": (("run",), speed, {"units": "rpm", "long_name": "driving-gear speed"}),
        "temperature_k": (("run",), temp, {"units": "K", "long_name": "oil temperature"}),
        "inlet_pressure_pa": (("run",), np.array([r.inlet_pressure for r in runs]),
                              {"units": "Pa", "long_name": "absolute inlet pressure"}),
        "outlet_pressure_pa": (("run",), np.array([r.outlet_pressure for r in runs]),
                               {"units": "Pa", "long_name": "absolute outlet pressure"}),
        "flow_m3_per_s": (("run",), np.array([math.nan if r.flow is None else r.flow
                                              for r in runs]),
                          {"units": "m^3/s", "long_name": "measured mean delivery flow "
                                                           "(NaN: not measured)"}),
        "volumetric_efficiency": (("run",), eta, {"units": "1", "long_name":
                                  "measured flow / (geometric displacement x speed)"}),
        "cavitation_number": (("run",), sigma, {"units": "1", "long_name":
                              "(p_in - p_v)/(rho (omega r_a)^2 / 2)"}),
        "mesh_frequency_hz": (("run",), np.array([c["mesh_hz"] for c in feats.conditions]),
                              {"units": "Hz"}),
        "temperature_group": (("run",), group_of, {"units": "1"}),
        "rms": (("channel", "run"), np.array([[f["rms"][k] for f in feats.first]
                                              for k in range(len(channels))]),
                {"units": "channel unit", "long_name": "RMS of the signal"}),
        "kurtosis": (("channel", "run"), np.array([[f["kurtosis"][k] for f in feats.first]
                                                   for k in range(len(channels))]),
                     {"units": "1", "long_name": "kurtosis of the signal (Gaussian 3)"}),
        "band_rms": (("channel", "run"), band_rms,
                     {"units": "channel unit", "long_name": "RMS of the zero-phase band-filtered signal"}),
        "band_kurtosis": (("channel", "run"), band_kurt,
                          {"units": "1", "long_name": "kurtosis of the band-filtered signal"}),
        "psd": (("channel", "run", "frequency"),
                np.array([[f["psd"][k] for f in feats.first]
                          for k in range(len(channels))], dtype=np.float32),
                {"units": "channel unit^2/Hz", "long_name": "Welch power spectral density"}),
        "band_hz": (("channel", "edge"), np.array(feats.bands, dtype=float), {"units": "Hz"}),
        "group_temperature_k": (("group",), np.array(group_t), {"units": "K"}),
    }
    worst = int(np.argmin(sigma))
    sec = feats.second[worst]
    data["envelope"] = (("channel", "envelope_frequency"), np.asarray(sec["envelope"]),
                        {"units": "channel unit^4/Hz", "long_name":
                         "squared-envelope spectrum of the band, run with the lowest sigma"})
    lines = {name: {} for name in ("envelope_mesh_line_db", "envelope_shaft_line_db")}
    for k, ch in enumerate(channels):
        for key, freq in (("envelope_mesh_line_db", feats.conditions[worst]["mesh_hz"]),
                          ("envelope_shaft_line_db", feats.conditions[worst]["shaft_hz"])):
            lines[key][ch] = envelope_line_db(sec["envelope_frequency"], sec["envelope"][k],
                                              freq)
    summary.update(lines)
    data["spectral_kurtosis"] = (("channel", "sk_frequency"),
                                 np.asarray(feats.first[worst]["spectral_kurtosis"]),
                                 {"units": "1", "long_name": "spectral kurtosis (STFT, Antoni "
                                                             "2006) of the lowest-sigma run"})
    kg = [feats.first[worst]["kurtograms"][k] for k in range(len(channels))]
    data["kurtogram"] = (("channel", "kurtogram_level", "kurtogram_band"),
                         np.array([np.nan_to_num(np.asarray(g.kurtosis, float), nan=0.0)
                                   for g in kg]),
                         {"units": "1", "long_name": "fast kurtogram of the run with the "
                                                     "lowest sigma (0 past a level's bands)"})
    coords = {"run": np.arange(len(runs)), "channel": channels,
              "frequency": ("frequency", fr, {"units": "Hz"}),
              "envelope_frequency": ("envelope_frequency", sec["envelope_frequency"],
                                     {"units": "Hz"}),
              "kurtogram_level": ("kurtogram_level", np.asarray(kg[0].levels, float)),
              "edge": ["low", "high"], "group": np.arange(len(groups_idx)),
              "sk_frequency": ("sk_frequency", feats.first[worst]["sk_frequency"],
                               {"units": "Hz"})}
    if ref is not None:
        rs = np.array([r.speed * 30 / math.pi for r in ref.campaign.runs])
        rt = np.array([r.temperature for r in ref.campaign.runs])
        ratio = np.full(band_rms.shape, np.nan)
        for k in range(len(channels)):
            rb = np.array([s["band_rms"][k] for s in ref.second])
            for g, idx in enumerate(groups_idx):
                near = np.abs(rt - group_t[g]) < TEMPERATURE_MATCH
                if near.sum() >= 2:
                    ratio[k, idx] = intensity_index(speed[idx], band_rms[k][idx], rs[near],
                                                    rb[near])
        data["intensity_index"] = (("channel", "run"), ratio, {"units": "1", "long_name":
                                   "band RMS / reference band RMS at the same speed"})
        summary["intensity_index"] = {ch: [finite_or_none(v) for v in ratio[k]]
                                      for k, ch in enumerate(channels)}
        summary["intensity_index_max"] = {
            ch: (finite_or_none(np.nanmax(ratio[k])) if np.isfinite(ratio[k]).any() else None)
            for k, ch in enumerate(channels)}
        summary["reference"] = ref.campaign.name
    if modelled is not None:
        ms = modelled.summary()
        data["model_flow_ratio"] = (("group", "model_speed"),
                                    np.asarray(modelled.dataset["flow_ratio_geometric"].values[0],
                                               float),
                                    {"units": "1", "long_name": "LP model Q/(V_g n)"})
        coords["model_speed"] = ("model_speed", np.asarray(ms["speeds_rpm"], float),
                                 {"units": "rpm"})
        summary["model_onset_speed_rpm_by_temperature"] = ms["onset_speed_rpm"][0]
        summary["model_efficiency_drop_speed_rpm_by_temperature"] = (
            ms["efficiency_drop_speed_rpm"][0])
    attrs = {"campaign": camp.name, "pump": feats.traits.name,
             "sample_rate_hz": float(feats.first[0]["sample_rate"]),
             "teeth": int(feats.traits.teeth),
             "detection": json.dumps(summary), "channel_units":
             json.dumps({c.name: c.unit for c in camp.channels})}
    return CavitationDetectionResult(xr.Dataset(data, coords=coords, attrs=attrs))



def detect_cavitation(path, reference=None, settings: DetectionSettings | None = None,
                      workers: int = 1, progress: bool = False, model: str = "off"):
    """Detect the cavitation onset of every channel of a campaign (issue 13).

    Parameters
    ----------
    path : str or Path
        The campaign manifest (TOML).
    reference : str or Path, optional
        A reference campaign (e.g. the prototype built not to cavitate) for the intensity index.
    settings : DetectionSettings, optional
        The procedure's settings.
    workers : int
        Processes over the runs.
    progress : bool
        Show progress bars.
    model : str
        ``"on"``: run the LP cavitation sweep of the pump file at the campaign's inlet pressure
        and temperatures and keep its onset and eta_v beside the measurement; ``"auto"``: only
        where the pump file's ``oil.cavitation_model`` is not "none"; ``"off"``.

    Returns
    -------
    CavitationDetectionResult
        Features, onsets and figures.
    """
    t0 = time.perf_counter()
    settings = settings or DetectionSettings()
    campaign = load_campaign(path)
    names = [c.name for c in campaign.channels]
    for name, _ in settings.channel_bands:
        if name not in names:
            raise InputError("band_hz", name, f"names no channel of the campaign; it has "
                             f"{', '.join(names)}")
    pump = load_pump_file(campaign.pump)
    feats = campaign_features(campaign, pump, settings, workers, progress)
    ref = None
    if reference is not None:
        ref_campaign = load_campaign(reference)
        names = [c.name for c in ref_campaign.channels]
        missing = [c.name for c in campaign.channels if c.name not in names]
        if missing:
            raise InputError("reference", str(reference),
                             f"has no channel {missing[0]!r}; the reference needs the "
                             "campaign's channels")
        ref_campaign = replace(ref_campaign, channels=tuple(ref_campaign.channel(c.name)
                                                            for c in campaign.channels))
        ref_pump = load_pump_file(ref_campaign.pump)
        ref = campaign_features(ref_campaign, ref_pump, settings, workers, progress,
                                bands=feats.bands)
    modelled = None
    if model == "on" or (model == "auto" and pump.oil.cavitation_model != "none"):
        modelled = model_sweep(pump, campaign, workers)
    return detection_result(feats, ref, settings, modelled, wall_time=time.perf_counter() - t0)


#: angular step of the LP model beside the measurement [deg] and its most speeds [-]
MODEL_STEP_DEG, MODEL_SPEEDS = 1.0, 12


def model_sweep(pump, campaign: CampaignInput, workers: int = 1):
    """The LP cavitation sweep (issue 12) at the campaign's mean inlet and outlet pressures,
    its temperature groups and up to :data:`MODEL_SPEEDS` speeds spread evenly over its range,
    at a :data:`MODEL_STEP_DEG` step (the overlay is a trend beside the measurement)."""
    from gearpump.studies.cavitation import run_cavitation_sweep

    speeds = np.array([r.speed * 30 / math.pi for r in campaign.runs])
    temps = [float(np.mean([campaign.runs[i].temperature for i in g]))
             for g in temperature_groups([r.temperature for r in campaign.runs])]
    grid = np.linspace(speeds.min(), speeds.max(),
                       min(MODEL_SPEEDS, max(3, np.unique(speeds).size)))
    p_in = float(np.mean([r.inlet_pressure for r in campaign.runs]))
    p_out = float(np.mean([r.outlet_pressure for r in campaign.runs]))
    pump = pump.replace({"operating.outlet_pressure": f"{p_out:.6f} Pa",
                         "kinematics.angular_step": f"{MODEL_STEP_DEG:g} deg"})
    return run_cavitation_sweep(pump, grid, [p_in], temps, workers=workers)


__all__ = ["CampaignFeatures", "DetectionSettings", "PumpTraits", "campaign_features",
           "detect_cavitation", "detection_result", "envelope_line_db", "first_pass",
           "model_sweep", "pump_traits", "run_conditions", "second_pass"]

