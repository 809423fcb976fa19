r"""Cavitation detection from measurements (``gearpump cavitation detect``; issue 13).

Per run: speed, temperature, inlet and outlet pressures, the measured flow, the volumetric
efficiency :math:`Q/(V_g n)`, the cavitation number :math:`\sigma` and the mesh frequency. Per
channel and run: RMS and kurtosis of the signal and of its band-filtered form, the Welch
spectrum (the waterfall) and, with a reference campaign, the intensity index. Per channel:
the band, the squared-envelope spectrum and the kurtogram of the run with the lowest
:math:`\sigma`; per channel and temperature group the onsets and the lead
(:mod:`gearpump.studies.detection`, docs/cavitation-detection.md).
"""

from __future__ import annotations

import json

from gearpump.results.protocol import DatasetResult

#: keys of ``gearpump cavitation detect --json`` (issue 13 item 4; extend, never rename)
DETECT_JSON_KEYS = ("onset_speed_rpm", "onset_cavitation_number", "onset_confidence_rpm",
                    "efficiency_drop_speed_rpm", "lead_rpm", "temperatures_k",
                    "onset_speed_rpm_by_temperature", "band_hz", "runs", "wall_time_s")


class CavitationDetectionResult(DatasetResult):
    """Cavitation detection of one campaign: features on (channel, run), onsets per channel.

    The summary (the ``--json`` dict) is kept as JSON in the dataset's ``detection``
    attribute; the arrays hold everything the figures draw.
    """

    def _summary(self) -> dict:
        return json.loads(self.dataset.attrs["detection"])

    # ------------------------------------------------------------------ figures
    def _draw(self, ax, channel: str | None = None, against: str = "speed", **kw) -> None:
        """Band RMS [dB re its lowest run] against speed (or sigma) per temperature group,
        the onset and its confidence interval marked."""
        from gearpump.plotting.detection import draw_band_rms

        draw_band_rms(ax, self.dataset, self.summary(), channel, against)

    def _figure(self, **kw):
        from gearpump.plotting import new_figure

        channels = list(self.dataset["channel"].values)
        fig, axes = new_figure(2, len(channels), figsize=(4.2 * len(channels), 7.5), squeeze=False)
        for k, ch in enumerate(channels):
            self._draw(axes[0][k], channel=ch, against="speed")
            self._draw(axes[1][k], channel=ch, against="sigma")
        fig.tight_layout()
        return fig

    def plot_files(self, folder) -> list:
        """Write every figure of the detection into ``folder`` (atomically): band_rms.png,
        waterfall.png, waterfall_orders.png, efficiency.png, kurtogram.png, envelope.png and,
        with a reference, intensity.png."""
        from pathlib import Path

        from gearpump.plotting import save_figure
        from gearpump.plotting.detection import figures

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        written = [save_figure(self.plot(), folder / "band_rms.png")]
        for name, fig in figures(self.dataset, self.summary()):
            written.append(save_figure(fig, folder / f"{name}.png"))
        return written


__all__ = ["DETECT_JSON_KEYS", "CavitationDetectionResult"]
