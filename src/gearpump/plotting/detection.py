"""Figures of the cavitation detection (``gearpump cavitation detect --plot DIR``).

Drawn from the detection's dataset and summary (:mod:`gearpump.results.detection`): the
waterfalls against absolute frequency and against mesh order, the band RMS against speed and
against the cavitation number with the onsets, eta_v against speed with the efficiency drop
(and the LP model beside it), the kurtogram and the squared-envelope spectrum of the run with
the lowest cavitation number, and the intensity index against a reference campaign.
"""

from __future__ import annotations

import numpy as np

from gearpump.plotting import new_figure

#: mesh orders shown on the order waterfall [-]
MAX_ORDER = 12.0


def _db(values, floor: float = 1e-30):
    return 10.0 * np.log10(np.maximum(np.asarray(values, dtype=float), floor))


def _groups(ds):
    g = ds["temperature_group"].values
    for j, t in enumerate(ds["group_temperature_k"].values):
        idx = np.flatnonzero(g == j)
        yield j, idx[np.argsort(ds["speed_rpm"].values[idx])], f"{t - 273.15:.0f} °C"


def draw_band_rms(ax, ds, summary, channel=None, against: str = "speed") -> None:
    """Draw the band RMS [dB re the group's first run] against speed or sigma.

    One line per temperature group; each group's onset as a vertical line with its confidence
    interval shaded.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    ds : xarray.Dataset
        The detection's dataset.
    summary : dict
        The detection's summary (its ``--json`` dict).
    channel : str, optional
        The channel (default the first).
    against : str
        ``"speed"`` [rpm] or ``"sigma"`` (the cavitation number, decreasing to the right).
    """
    channels = list(ds["channel"].values)
    channel = channels[0] if channel is None else channel
    k = channels.index(channel)
    rms = ds["band_rms"].values[k]
    x_all = ds["speed_rpm"].values if against == "speed" else ds["cavitation_number"].values
    by_t = summary["onset_speed_rpm_by_temperature"][channel]
    ci_t = summary.get("onset_confidence_rpm_by_temperature", {}).get(channel, [None] * len(by_t))
    sig_t = summary.get("onset_cavitation_number_by_temperature", {}).get(channel,
                                                                         [None] * len(by_t))
    for j, idx, label in _groups(ds):
        (line,) = ax.plot(x_all[idx], _db(rms[idx] ** 2) - _db(rms[idx[0]] ** 2), "o-", ms=3,
                          label=label)
        if against == "speed" and by_t[j] is not None:
            ax.axvline(by_t[j], color=line.get_color(), ls="--", lw=1)
            if ci_t[j] is not None:
                ax.axvspan(ci_t[j][0], ci_t[j][1], color=line.get_color(), alpha=0.12)
        if against != "speed" and sig_t[j] is not None:
            ax.axvline(sig_t[j], color=line.get_color(), ls="--", lw=1)
    lo, hi = summary["band_hz"][channel]
    ax.set_title(f"{channel}: band {lo / 1e3:.1f}-{hi / 1e3:.1f} kHz", fontsize=9)
    ax.set_ylabel("band RMS [dB re first run]")
    if against == "speed":
        ax.set_xlabel("speed [rpm]")
    else:
        ax.set_xlabel("cavitation number σ [-]")
        ax.set_xscale("log")
        ax.invert_xaxis()
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)


def _waterfall(ds, orders: bool):
    channels = list(ds["channel"].values)
    fig, axes = new_figure(1, len(channels), figsize=(4.2 * len(channels), 4.2), squeeze=False)
    f = ds["frequency"].values
    order = np.argsort(ds["speed_rpm"].values, kind="stable")
    speeds = ds["speed_rpm"].values[order]
    for k, ch in enumerate(channels):
        ax = axes[0][k]
        psd = ds["psd"].values[k][order]
        if orders:
            grid = np.linspace(0.0, MAX_ORDER, 600)
            mesh = ds["mesh_frequency_hz"].values[order]
            img = np.array([np.interp(grid * m, f, p, right=np.nan) for m, p in zip(mesh, psd)])
            x = grid
            ax.set_xlabel("mesh order [-]")
        else:
            img, x = psd, f / 1e3
            ax.set_xlabel("frequency [kHz]")
        ax.pcolormesh(x, np.arange(speeds.size), _db(img), shading="auto", cmap="viridis")
        step = max(1, speeds.size // 8)
        ax.set_yticks(np.arange(0, speeds.size, step))
        ax.set_yticklabels([f"{s:.0f}" for s in speeds[::step]], fontsize=7)
        ax.set_ylabel("run speed [rpm]")
        ax.set_title(f"{ch}: PSD [dB]", fontsize=9)
    fig.tight_layout()
    return fig


def _efficiency(ds, summary):
    fig, ax = new_figure(figsize=(7, 4.5))
    eta = ds["volumetric_efficiency"].values
    drops = summary.get("efficiency_drop_speed_rpm_by_temperature", [])
    for j, idx, label in _groups(ds):
        (line,) = ax.plot(ds["speed_rpm"].values[idx], eta[idx], "o-", ms=3,
                          label=f"measured, {label}")
        if j < len(drops) and drops[j] is not None:
            ax.axvline(drops[j], color=line.get_color(), ls=":", lw=1.5)
        if "model_flow_ratio" in ds:
            ax.plot(ds["model_speed"].values, ds["model_flow_ratio"].values[j], "--",
                    color=line.get_color(), label=f"LP model, {label}")
    for ch, onset in summary["onset_speed_rpm"].items():
        if onset is not None:
            ax.axvline(onset, color="0.4", lw=0.8)
            ax.annotate(ch, (onset, ax.get_ylim()[0]), fontsize=7, rotation=90, va="bottom")
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("η_v = Q / (V_g n) [-]")
    ax.set_title("volumetric efficiency (dotted: 1 % drop; grey: channel onsets)", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def _kurtogram(ds):
    channels = list(ds["channel"].values)
    fig, axes = new_figure(1, len(channels), figsize=(4.2 * len(channels), 3.8), squeeze=False)
    nyq = 0.5 * float(ds.attrs["sample_rate_hz"])
    levels = ds["kurtogram_level"].values
    for k, ch in enumerate(channels):
        ax = axes[0][k]
        kg = ds["kurtogram"].values[k]
        edges = np.linspace(0.0, nyq, kg.shape[1] + 1) / 1e3
        mesh = ax.pcolormesh(edges, np.arange(levels.size + 1) - 0.5, kg, shading="flat",
                             cmap="magma")
        fig.colorbar(mesh, ax=ax, label="kurtosis of the complex envelope [-]")
        ax.set_yticks(np.arange(levels.size))
        ax.set_yticklabels([f"{v:.1f}" for v in levels], fontsize=7)
        ax.invert_yaxis()
        ax.set_xlabel("frequency [kHz]")
        ax.set_ylabel("level")
        lo, hi = ds["band_hz"].values[k]
        ax.axvspan(lo / 1e3, hi / 1e3, fill=False, ec="c", lw=1.5)
        ax.set_title(f"{ch}: fast kurtogram, lowest-σ run (cyan: band)", fontsize=9)
    fig.tight_layout()
    return fig


def _envelope(ds):
    channels = list(ds["channel"].values)
    fig, axes = new_figure(1, len(channels), figsize=(4.2 * len(channels), 3.8), squeeze=False)
    f = ds["envelope_frequency"].values
    worst = int(np.argmin(ds["cavitation_number"].values))
    mesh = float(ds["mesh_frequency_hz"].values[worst])
    for k, ch in enumerate(channels):
        ax = axes[0][k]
        show = f <= 3.5 * mesh
        ax.plot(f[show], ds["envelope"].values[k][show], lw=0.8)
        for h in (1, 2, 3):
            ax.axvline(h * mesh, color="r", ls=":", lw=0.8)
        shaft = mesh / float(ds.attrs.get("teeth", 1) or 1)
        if shaft < mesh:
            ax.axvline(shaft, color="g", ls=":", lw=0.8)
        ax.set_yscale("log")
        ax.set_xlabel("frequency [Hz] (red: mesh harmonics, green: shaft)")
        ax.set_title(f"{ch}: squared-envelope spectrum of the band", fontsize=9)
    fig.tight_layout()
    return fig


def _intensity(ds):
    channels = list(ds["channel"].values)
    fig, ax = new_figure(figsize=(7, 4.5))
    order = np.argsort(ds["speed_rpm"].values)
    for k, ch in enumerate(channels):
        ax.plot(ds["speed_rpm"].values[order], ds["intensity_index"].values[k][order], "o-",
                ms=3, label=ch)
    ax.axhline(1.0, color="k", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("speed [rpm]")
    ax.set_ylabel("band RMS / reference band RMS [-]")
    ax.set_title("cavitation intensity index against the reference campaign", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def figures(ds, summary) -> list:
    """Return the detection's figures besides the band-RMS one.

    Parameters
    ----------
    ds : xarray.Dataset
        The detection's dataset.
    summary : dict
        The detection's summary.

    Returns
    -------
    list of tuple
        (file stem, Figure) pairs.
    """
    out = [("waterfall", _waterfall(ds, orders=False)),
           ("waterfall_orders", _waterfall(ds, orders=True)),
           ("efficiency", _efficiency(ds, summary)), ("kurtogram", _kurtogram(ds)),
           ("envelope", _envelope(ds))]
    if "intensity_index" in ds:
        out.append(("intensity", _intensity(ds)))
    return out


__all__ = ["draw_band_rms", "figures"]
