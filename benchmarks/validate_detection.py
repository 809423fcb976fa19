"""Validation of the cavitation detection on synthetic campaigns (issue 13, "Done when").

For every onset (``--onsets``), noise level (``--noises``) and seed, a campaign of 21 speeds
(1000-6000 rpm, 250 rpm apart) at 40 and 80 degC is written (WAV, ``--duration`` s at
``--sample-rate``) and detected; the error of each channel's onset against the signal
model's truth (``truth.json``: inception per temperature) is collected, with whether the
truth lies in the reported interval and the lead over the efficiency drop. Non-cavitating
campaigns (``--healthy`` seeds) give the false-alarm rate: the share of (campaign, channel,
temperature) with an onset. One campaign is also written in every format, and the onsets of
every format must be identical.

Run:  python benchmarks/validate_detection.py [--onsets 2500,3200,4000] [--noises 0.05,0.5,2]
          [--seeds 2] [--healthy 10] [--duration 1] [--sample-rate 50000]
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import tempfile
import time
from importlib.resources import files
from pathlib import Path

import numpy as np

import gearpump as gp

SPEEDS = np.linspace(1000.0, 6000.0, 21)
STEP = SPEEDS[1] - SPEEDS[0]
CHANNELS = ("acc", "hyd", "p_in", "p_out")
PUMP = str(files("gearpump.data").joinpath("examples/ch3_table6.toml"))


def campaign(folder: Path, onset: float, noise: float, seed: int, cavitating: bool,
             formats, duration, rate):
    truth = gp.synthesize_campaign(folder, PUMP, onset_speed=onset * math.pi / 30,
                                   speeds=SPEEDS * math.pi / 30, temperatures=(313.15, 353.15),
                                   duration=duration, sample_rate=rate, noise=noise,
                                   cavitating=cavitating, seed=seed, formats=formats, workers=2)
    return truth


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--onsets", default="2500,3200,4000")
    ap.add_argument("--noises", default="0.05,0.5,2")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--healthy", type=int, default=10)
    ap.add_argument("--duration", type=float, default=1.0)
    ap.add_argument("--sample-rate", type=float, default=50e3)
    a = ap.parse_args()
    onsets = [float(v) for v in a.onsets.split(",")]
    noises = [float(v) for v in a.noises.split(",")]
    root = Path(tempfile.mkdtemp(prefix="gp-validate-detection-"))
    t0 = time.perf_counter()
    rows = []
    try:
        for onset in onsets:
            for noise in noises:
                for seed in range(a.seeds):
                    folder = root / f"c{onset:.0f}_{noise:g}_{seed}"
                    truth = campaign(folder, onset, noise, 100 + seed, True, ("wav",),
                                     a.duration, a.sample_rate)
                    s = gp.detect_cavitation(folder / "wav" / "campaign.toml", workers=2).summary()
                    for ch in CHANNELS:
                        for j, n_true in enumerate(truth["inception_speed_rpm"]):
                            found = s["onset_speed_rpm_by_temperature"][ch][j]
                            ci = s["onset_confidence_rpm_by_temperature"][ch][j]
                            rows.append({"onset": onset, "noise": noise, "seed": seed, "channel": ch,
                                         "temperature": j, "truth": n_true, "found": found,
                                         "developed": truth["developed_speed_rpm"][j],
                                         "inside": None if ci is None else ci[0] <= n_true <= ci[1],
                                         "lead": s["lead_rpm"][ch],
                                         "drop": s["efficiency_drop_speed_rpm"]})
                    shutil.rmtree(folder)
        print(f"cavitating campaigns: {len(onsets) * len(noises) * a.seeds}, 21 speeds "
              f"({STEP:.0f} rpm apart) x 40/80 degC, {a.duration:g} s at {a.sample_rate / 1e3:g} kHz")
        print("channel  noise   detected   |error| median / max [rpm]   within 1 step   "
              "truth in interval   lead over the drop [rpm] (median)")
        for ch in CHANNELS:
            for noise in noises:
                sel = [r for r in rows if r["channel"] == ch and r["noise"] == noise]
                hit = [r for r in sel if r["found"] is not None]
                err = np.array([r["found"] - r["truth"] for r in hit])
                ref = "developed" if ch == "p_out" else "truth"
                err_ref = np.array([r["found"] - r[ref] for r in hit])
                within = np.mean(np.abs(err_ref) <= STEP) if hit else float("nan")
                inside = np.mean([bool(r["inside"]) for r in hit]) if hit else float("nan")
                leads = [r["lead"] for r in hit if r["lead"] is not None]
                print(f"{ch:7s} {noise:5g}   {len(hit):3d}/{len(sel):3d}   "
                      f"{np.median(np.abs(err)) if hit else float('nan'):8.0f} / "
                      f"{np.max(np.abs(err)) if hit else float('nan'):6.0f}"
                      f"{'  (vs developed)' if ch == 'p_out' else '':16s} {within:8.2f}      "
                      f"{inside:8.2f}          {np.median(leads) if leads else float('nan'):8.0f}")
        alarms, cells = 0, 0
        for seed in range(a.healthy):
            folder = root / f"h{seed}"
            campaign(folder, 3200.0, 0.05, 500 + seed, False, ("wav",), a.duration, a.sample_rate)
            s = gp.detect_cavitation(folder / "wav" / "campaign.toml", workers=2).summary()
            for ch in CHANNELS:
                for v in s["onset_speed_rpm_by_temperature"][ch]:
                    cells += 1
                    alarms += v is not None
            shutil.rmtree(folder)
        print(f"false alarms on {a.healthy} non-cavitating campaigns: {alarms} of {cells} "
              f"(campaign, channel, temperature) cells ({100 * alarms / max(cells, 1):.1f} %)")
        folder = root / "formats"
        campaign(folder, 3200.0, 0.05, 900, True, ("wav", "csv", "h5", "tdms", "uff"),
                 a.duration, a.sample_rate)
        results = {f: gp.detect_cavitation(folder / f / "campaign.toml", workers=2).summary()
                   for f in ("wav", "csv", "h5", "tdms", "uff")}
        wav = results["wav"]
        same = all(r["onset_speed_rpm_by_temperature"] == wav["onset_speed_rpm_by_temperature"]
                   and r["band_rms"] == wav["band_rms"] for r in results.values())
        print(f"formats wav/csv/h5/tdms/uff: onsets and band RMS identical: {same}; onsets "
              f"{json.dumps(results['wav']['onset_speed_rpm_by_temperature'])}")
        print(f"wall time {time.perf_counter() - t0:.0f} s")
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
