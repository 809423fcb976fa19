"""Benchmark of the cavitation detection (issue 13): 40 runs x 4 channels x 10 s at 100 kHz.

1. Writes (once, untimed) a synthetic campaign of ``--runs`` runs (two temperatures, speeds
   1000-6000 rpm) of ``--duration`` s at ``--sample-rate``, float32 WAV: 640 MB for the
   issue's 40 x 4 x 10 s x 100 kHz, into ``--folder`` (default /tmp/gearpump-bench-detection).
2. Times ``gearpump.api.detect_cavitation(campaign, workers=2)`` (median over ``--repeats``)
   and reports the peak resident memory of the parent and of the largest worker
   (``resource.getrusage``), against the issue's <= 60 s and <= 2 GB.
3. The ratio against a straightforward reference on the same runs, in this process on one
   core: each file read whole (``soundfile.read``), ``scipy.signal.welch``, the default band
   taken from the package's result, ``scipy.signal.sosfiltfilt`` on the whole signal, RMS and
   ``scipy.stats.kurtosis``, and the envelope spectrum from ``scipy.signal.hilbert`` of the
   whole filtered signal. It is run on ``--ref-runs`` runs and scaled to the campaign (it is
   linear in the runs); its band RMS is compared with the package's.

Run:  python benchmarks/bench_detection.py [--runs 40] [--duration 10] [--repeats 3]
          [--ref-runs 4] [--folder DIR] [--keep]
"""

from __future__ import annotations

import argparse
import math
import resource
import shutil
import statistics
import time
from importlib.resources import files
from pathlib import Path

import numpy as np
import soundfile as sf
from scipy import signal, stats

from gearpump.api import detect_cavitation, synthesize_campaign
from gearpump.campaign.manifest import load_campaign


def write_campaign(folder: Path, runs: int, duration: float, rate: float) -> Path:
    manifest = folder / "wav" / "campaign.toml"
    if manifest.exists():
        camp = load_campaign(manifest)
        if len(camp.runs) == runs and abs(sf.info(str(camp.runs[0].file)).duration - duration) < 1e-6:
            return manifest
        shutil.rmtree(folder)
    n_speeds = runs // 2
    speeds = np.linspace(1000.0, 6000.0, n_speeds) * math.pi / 30
    t0 = time.perf_counter()
    pump = str(files("gearpump.data").joinpath("examples/ch3_table6.toml"))
    synthesize_campaign(folder, pump, onset_speed=3200 * math.pi / 30, speeds=speeds,
                        temperatures=(313.15, 353.15), duration=duration, sample_rate=rate,
                        formats=("wav",), workers=2, progress=True)
    size = sum(p.stat().st_size for p in (folder / "wav" / "runs").iterdir())
    print(f"   wrote {runs} runs ({size / 1e6:.0f} MB) in {time.perf_counter() - t0:.1f} s")
    return manifest


def reference(manifest: Path, bands, count: int) -> tuple[float, np.ndarray]:
    """The straightforward pipeline on the first ``count`` runs; (seconds, band RMS (ch, run))."""
    camp = load_campaign(manifest)
    t0 = time.perf_counter()
    rms = np.zeros((len(camp.channels), count))
    for i, run in enumerate(camp.runs[:count]):
        data, fs = sf.read(str(run.file), dtype="float64", always_2d=True)
        for k, ch in enumerate(camp.channels):
            x = data[:, ch.column] * ch.scale
            signal.welch(x, fs, nperseg=4096)
            stats.kurtosis(x, fisher=False)
            sos = signal.butter(4, bands[ch.name], btype="bandpass", fs=fs, output="sos")
            y = signal.sosfiltfilt(sos, x)
            rms[k, i] = math.sqrt(float(np.mean(y * y)))
            stats.kurtosis(y, fisher=False)
            env = np.abs(signal.hilbert(y)) ** 2
            signal.welch(env - env.mean(), fs, nperseg=16384)
    return time.perf_counter() - t0, rms


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--runs", type=int, default=40)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--sample-rate", type=float, default=100e3)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--ref-runs", type=int, default=4)
    ap.add_argument("--folder", default="/tmp/gearpump-bench-detection")
    ap.add_argument("--keep", action="store_true", help="keep the campaign folder")
    a = ap.parse_args()
    folder = Path(a.folder)
    print(f"0. campaign: {a.runs} runs x 4 channels x {a.duration:g} s at {a.sample_rate / 1e3:g} kHz")
    manifest = write_campaign(folder, a.runs, a.duration, a.sample_rate)
    times = []
    result = None
    for _ in range(a.repeats):
        t0 = time.perf_counter()
        result = detect_cavitation(manifest, workers=2)
        times.append(time.perf_counter() - t0)
    med = statistics.median(times)
    parent = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    child = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024
    print(f"1. detect_cavitation, 2 workers: median {med:.1f} s over {a.repeats} "
          f"(min {min(times):.1f}, max {max(times):.1f}); issue 13 asks <= 60 s: "
          f"{'met' if med <= 60 else 'NOT met'}")
    print(f"   peak resident memory: parent {parent:.0f} MB, largest worker {child:.0f} MB, "
          f"parent + 2 workers <= {parent + 2 * child:.0f} MB; issue 13 asks <= 2048 MB: "
          f"{'met' if parent + 2 * child <= 2048 else 'NOT met'}")
    s = result.summary()
    print(f"   onsets [rpm]: {s['onset_speed_rpm']}")
    bands = {ch: tuple(b) for ch, b in s["band_hz"].items()}
    count = min(a.ref_runs, a.runs)
    t_ref, rms = reference(manifest, bands, count)
    scaled = t_ref * a.runs / count
    ours = np.array([s["band_rms"][ch][:count] for ch in s["channels"]])
    dev = float(np.max(np.abs(ours / rms - 1.0)))
    print(f"2. reference (whole files, scipy, one core) on {count} runs: {t_ref:.1f} s, "
          f"{scaled:.1f} s scaled to {a.runs} runs; ratio reference / package "
          f"{scaled / med:.2f}; band RMS differ by at most {dev:.1e} (relative)")
    if not a.keep:
        shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
