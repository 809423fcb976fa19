"""A synthetic cavitation campaign written to disk (``gearpump cavitation synth``; issue 13 item 6).

The signals are those of :mod:`gearpump.detection.synthetic` (the signal model and its
sources: docs/cavitation-detection.md, "The synthetic campaign"); this module takes the pump's
traits from a pump file, runs the model on every (temperature, speed) of the campaign on
``workers`` processes, and writes each run in every asked format with the writers of
:mod:`gearpump.campaign.writers` (the same float32 samples in each, so that every format gives
the same detection), a manifest per format and ``truth.json`` with the model's inception and
developed-cavitation speeds per temperature.

Layout of ``OUTDIR``: ``pump.toml`` (a copy of the pump file), ``truth.json``, and per format
``<format>/campaign.toml`` with ``<format>/runs/r<NNN>.<suffix>``.
"""

from __future__ import annotations

import json
import math
import shutil
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from gearpump.campaign.writers import write_manifest, write_signal
from gearpump.config.loader import load_pump_file
from gearpump.detection.synthetic import (
    CHANNELS,
    CampaignSpec,
    PumpTraits,
    developed_speed,
    inception_speed,
    synthesize_run,
)
from gearpump.errors import InputError
from gearpump.fluid.properties import oil_state
from gearpump.kinematics.closed_form import displacement_closed_form
from gearpump.parallel import map_in_processes
from gearpump.results.io import write_text_atomic
from gearpump.studies.inputs import gear_pair

#: file suffix of each format name of ``--formats``
FORMATS = {"wav": ".wav", "csv": ".csv", "h5": ".h5", "tdms": ".tdms", "uff": ".uff"}

#: the scale of every channel in the written files: SI units per file unit
_SCALES = {"accelerometer": "1 m/s^2", "hydrophone": "1 Pa", "pressure": "1 Pa"}


def synthetic_traits(pump, temperature: float, inlet_pressure: float) -> PumpTraits:
    """The pump traits of the signal model from a pump file (its driving gear, its oil at the
    reference temperature and the inlet pressure)."""
    pair = gear_pair(pump.gears)
    rho = float(oil_state(pump.oil, temperature, inlet_pressure).density)
    return PumpTraits(teeth=int(pump.gears.teeth[0]), tip_radius=float(pair.tip_radius[0]),
                      displacement=float(displacement_closed_form(pair)), density=rho,
                      vapour_pressure=float(pump.oil.vapour_pressure))


def _run_job(job) -> dict:
    traits, spec, speed, temperature, index, targets = job
    run = synthesize_run(traits, spec, speed, temperature, index)
    data = np.column_stack([run.signals[name] for name, _ in CHANNELS]).astype(np.float32)
    for path in targets:
        write_signal(Path(path), data, spec.sample_rate)
    return {"speed": run.speed, "temperature": run.temperature, "sigma": run.sigma,
            "intensity": run.intensity, "flow": run.flow,
            "volumetric_efficiency": run.volumetric_efficiency}


def write_synthetic_campaign(outdir, pump_path, spec: CampaignSpec, formats=("wav",),
                             workers: int = 1, progress: bool = False,
                             name: str | None = None) -> dict:
    """Write a synthetic campaign; return what ``--json`` prints (the truth and the files).

    Parameters
    ----------
    outdir : str or Path
        Folder to write into (created; files already there of the same names are replaced).
    pump_path : str or Path
        The pump file whose gears and oil the signals follow (copied as ``pump.toml``).
    spec : CampaignSpec
        The campaign (speeds, temperatures, pressures, duration, sample rate, noise, seed).
    formats : sequence of str
        Keys of :data:`FORMATS`.
    workers : int
        Processes over the runs.
    progress : bool
        Show a progress bar.
    name : str, optional
        The campaign's name in the manifests.

    Returns
    -------
    dict
        ``manifests`` (paths), ``inception_speed_rpm`` and ``developed_speed_rpm`` per
        temperature (null where none), ``temperatures_k``, ``speeds_rpm``, ``runs``,
        ``cavitating``, ``wall_time_s``.
    """
    t0 = time.perf_counter()
    for f in formats:
        if f not in FORMATS:
            raise InputError("formats", ",".join(formats),
                             f"unknown format {f!r}; expected some of {', '.join(FORMATS)}")
    pump_path = Path(pump_path)
    pump = load_pump_file(pump_path)
    t_ref = spec.reference_temperature or spec.temperatures[0]
    spec = replace(spec, reference_temperature=t_ref)
    traits = synthetic_traits(pump, t_ref, spec.inlet_pressure)
    out = Path(outdir)
    out.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(pump_path, out / "pump.toml.part")
    (out / "pump.toml.part").replace(out / "pump.toml")
    points = [(t, s) for t in spec.temperatures for s in spec.speeds]
    for f in formats:
        (out / f / "runs").mkdir(parents=True, exist_ok=True)
    jobs = [(traits, spec, s, t, i, [str(out / f / "runs" / f"r{i:03d}{FORMATS[f]}")
                                     for f in formats])
            for i, (t, s) in enumerate(points)]
    runs = map_in_processes(_run_job, jobs, workers, progress=progress, desc="synthetic runs",
                            unit="run")
    title = name or (f"synthetic campaign, onset {spec.onset_speed * 30 / math.pi:.0f} rpm"
                     if spec.cavitating else "synthetic campaign, no cavitation")
    channels = [{"name": n, "kind": k, "column": c, "scale": _SCALES[k]}
                for c, (n, k) in enumerate(CHANNELS)]
    manifests = []
    for f in formats:
        rows = [{"file": f"runs/r{i:03d}{FORMATS[f]}", "speed": f"{r['speed'] * 30 / math.pi:.6f} rpm",
                 "temperature": f"{r['temperature']:.6f} K",
                 "inlet_pressure": f"{spec.inlet_pressure:.6f} Pa",
                 "outlet_pressure": f"{spec.outlet_pressure:.6f} Pa",
                 "flow": f"{r['flow']:.9e} m^3/s", "sample_rate": f"{spec.sample_rate:.6f} Hz"}
                for i, r in enumerate(runs)]
        manifests.append(str(write_manifest(out / f / "campaign.toml", title, "../pump.toml",
                                            channels, rows)))

    def rpm(v):
        return None if v is None else float(v) * 30 / math.pi

    truth = {"manifests": manifests, "cavitating": bool(spec.cavitating),
             "temperatures_k": [float(t) for t in spec.temperatures],
             "speeds_rpm": [float(s) * 30 / math.pi for s in spec.speeds],
             "inception_speed_rpm": [rpm(inception_speed(traits, spec, t))
                                     for t in spec.temperatures],
             "developed_speed_rpm": [rpm(developed_speed(traits, spec, t))
                                     for t in spec.temperatures],
             "runs": len(runs),
             "run_cavitation_number": [r["sigma"] for r in runs],
             "run_intensity": [r["intensity"] for r in runs],
             "run_volumetric_efficiency": [r["volumetric_efficiency"] for r in runs],
             "sample_rate_hz": float(spec.sample_rate), "duration_s": float(spec.duration),
             "noise": float(spec.noise), "seed": int(spec.seed)}
    truth["wall_time_s"] = time.perf_counter() - t0
    write_text_atomic(out / "truth.json", json.dumps(truth, indent=1) + "\n")
    return truth


__all__ = ["FORMATS", "synthetic_traits", "write_synthetic_campaign"]
