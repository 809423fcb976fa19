"""Cavitation detection on synthetic campaigns with a known onset (issue 13 items 3-6).

One cavitating campaign (onset 3200 rpm at 40 degC, 2740 rpm at 80 degC by the signal model's
temperature law) is written in every file format, and its non-cavitating twin (the prototype
built not to cavitate) in WAV; ``detect_cavitation`` must find the truth of
:mod:`gearpump.detection.synthetic` (``truth.json``) within one speed step on the channels that
hear the bubble collapses, nothing before the developed onset on the outlet transducer (it
sees cavitation only through the ripple growth past it), nothing at all on the twin, the same
numbers from every format, and a lead over the efficiency drop.
"""

from __future__ import annotations

import json
import math
import re
from importlib.resources import files

import numpy as np
import pytest

import gearpump as gp
from gearpump.cli.main import main

SPEEDS_RPM = np.linspace(1000.0, 6000.0, 15)          # 357 rpm apart
STEP_RPM = float(SPEEDS_RPM[1] - SPEEDS_RPM[0])
FORMATS = ("wav", "csv", "h5", "tdms", "uff")
#: the channels that hear the collapses (the outlet transducer only sees the ripple growth)
COLLAPSE_CHANNELS = ("acc", "hyd", "p_in")


def _write(folder, cavitating: bool, formats):
    pump = str(files("gearpump.data").joinpath("examples/ch3_table6.toml"))
    return gp.synthesize_campaign(folder, pump, onset_speed=3200 * math.pi / 30,
                                  speeds=SPEEDS_RPM * math.pi / 30,
                                  temperatures=(313.15, 353.15), duration=0.5,
                                  sample_rate=50e3, cavitating=cavitating, formats=formats,
                                  seed=7)


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    root = tmp_path_factory.mktemp("cavitating")
    truth = _write(root, True, FORMATS)
    results = {f: gp.detect_cavitation(root / f / "campaign.toml") for f in FORMATS}
    return root, truth, results


@pytest.fixture(scope="module")
def twin(tmp_path_factory):
    root = tmp_path_factory.mktemp("healthy")
    truth = _write(root, False, ("wav",))
    return root, truth, gp.detect_cavitation(root / "wav" / "campaign.toml")


def test_truth_of_the_signal_model(campaign):
    _, truth, _ = campaign
    assert truth["inception_speed_rpm"][0] == pytest.approx(3200.0)
    assert truth["inception_speed_rpm"][1] < truth["inception_speed_rpm"][0]   # hotter: earlier
    assert all(d > i for d, i in zip(truth["developed_speed_rpm"], truth["inception_speed_rpm"]))


@pytest.mark.parametrize("fmt", FORMATS)
def test_every_format_gives_the_same_detection(campaign, fmt):
    _, _, results = campaign
    a, b = results["wav"].summary(), results[fmt].summary()
    for key in ("onset_speed_rpm", "onset_confidence_rpm", "band_hz", "efficiency_drop_speed_rpm",
                "onset_speed_rpm_by_temperature", "lead_rpm"):
        assert a[key] == b[key], key
    for ch in a["channels"]:
        np.testing.assert_allclose(b["band_rms"][ch], a["band_rms"][ch], rtol=1e-9)


@pytest.mark.parametrize("fmt", FORMATS)
def test_onset_within_one_speed_step_for_each_channel_and_temperature(campaign, fmt):
    _, truth, results = campaign
    s = results[fmt].summary()
    assert s["temperatures_k"] == pytest.approx([313.15, 353.15], abs=0.01)
    for ch in COLLAPSE_CHANNELS:
        for j, n_true in enumerate(truth["inception_speed_rpm"]):
            found = s["onset_speed_rpm_by_temperature"][ch][j]
            assert found is not None, (ch, j)
            assert abs(found - n_true) <= STEP_RPM, (ch, j, found, n_true)
            lo, hi = s["onset_confidence_rpm_by_temperature"][ch][j]
            assert lo <= found <= hi and hi - lo <= 3 * STEP_RPM
        hot, cold = s["onset_speed_rpm_by_temperature"][ch][1], s["onset_speed_rpm_by_temperature"][ch][0]
        assert hot < cold                                  # hot oil cavitates earlier
    # the outlet transducer: nothing before the developed onset (ripple growth only)
    for j, n_dev in enumerate(truth["developed_speed_rpm"]):
        found = s["onset_speed_rpm_by_temperature"]["p_out"][j]
        assert found is None or found >= n_dev - STEP_RPM


def test_onset_against_the_cavitation_number(campaign):
    _, truth, results = campaign
    s = results["wav"].summary()
    sigma = np.array(s["cavitation_number"])
    speeds = np.array(s["speeds_rpm"])
    first = np.array(s["run_temperatures_k"]) < 330.0
    # sigma ~ 1/n^2 at one inlet pressure and temperature: sigma at the true onset speed
    s_true = float(np.interp(truth["inception_speed_rpm"][0], speeds[first],
                             sigma[first]))
    for ch in COLLAPSE_CHANNELS:
        found = s["onset_cavitation_number"][ch]
        # the reported onset is the earliest group's (80 degC), at a higher sigma than 40 degC's
        assert found is not None and found > 0.7 * s_true


def test_lead_over_the_efficiency_drop(campaign):
    _, truth, results = campaign
    s = results["wav"].summary()
    drop = s["efficiency_drop_speed_rpm"]
    # the signal model's flow falls past the developed onset: the 1 % drop comes after it
    assert drop is not None and drop >= min(truth["developed_speed_rpm"]) - STEP_RPM
    for ch in COLLAPSE_CHANNELS:
        assert s["lead_rpm"][ch] is not None and s["lead_rpm"][ch] > 0.0


def test_envelope_line_at_the_mesh_frequency(campaign, twin):
    """The collapses are modulated at the mesh frequency: their band's squared envelope has a
    line there in the cavitating campaign (26.6 dB over its floor on the accelerometer), far
    above the twin's (13.9 dB: the beats of the weak mesh harmonics in its band)."""
    s = campaign[2]["wav"].summary()
    h = twin[2].summary()
    assert s["envelope_mesh_line_db"]["acc"] > 10.0
    # the twin's band holds weak mesh harmonics whose beats give a smaller line (the
    # hydrophone's band, 12.5-16.7 kHz, holds stronger ones: 18.0 against 17.7 dB there)
    assert s["envelope_mesh_line_db"]["acc"] > h["envelope_mesh_line_db"]["acc"] + 6.0
    # the spectral kurtosis of the lowest-sigma run is high in the accelerometer's band, where
    # the collapses ring its 23 kHz mode, and near 0 (Gaussian) there in the twin
    ds, dh = campaign[2]["wav"].dataset, twin[2].dataset
    f = ds["sk_frequency"].values
    lo, hi = s["band_hz"]["acc"]
    inside = (f >= lo) & (f <= hi)
    assert ds["spectral_kurtosis"].values[0][inside].max() > 1.0
    assert abs(float(np.median(dh["spectral_kurtosis"].values[0][inside]))) < 0.5


def test_no_onset_on_the_prototype_built_not_to_cavitate(twin):
    _, truth, result = twin
    s = result.summary()
    assert truth["inception_speed_rpm"] == [None, None]
    assert all(v is None for v in s["onset_speed_rpm"].values())
    assert s["efficiency_drop_speed_rpm"] is None


def test_intensity_index_against_the_twin(campaign, twin, tmp_path):
    root, truth, _ = campaign
    result = gp.detect_cavitation(root / "wav" / "campaign.toml",
                                  reference=twin[0] / "wav" / "campaign.toml")
    s = result.summary()
    speeds = np.array(s["speeds_rpm"])
    first = np.array(s["run_temperatures_k"]) < 330.0
    for ch in COLLAPSE_CHANNELS:
        ratio = np.array(s["intensity_index"][ch], dtype=float)
        # below inception the records are the same sources drawn from the same streams
        healthy = first & (speeds < truth["inception_speed_rpm"][0] - STEP_RPM)
        np.testing.assert_allclose(ratio[healthy], 1.0, rtol=1e-6)
        assert s["intensity_index_max"][ch] > 3.0
    path = result.save(tmp_path / "det.nc")
    back = gp.load_result(path)
    assert back.summary() == s


def test_cli_json_keys_plots_and_out(campaign, tmp_path, capsys):
    root, _, _ = campaign
    code = main(["cavitation", "detect", str(root / "wav" / "campaign.toml"), "--json",
                 "--plot", str(tmp_path / "figs"), "--out", str(tmp_path / "d.nc"),
                 "--workers", "1"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    for key in ("onset_speed_rpm", "onset_cavitation_number", "onset_confidence_rpm",
                "efficiency_drop_speed_rpm", "lead_rpm", "temperatures_k",
                "onset_speed_rpm_by_temperature", "band_hz", "runs", "wall_time_s"):
        assert key in data
    assert data["runs"] == 30 and set(data["onset_speed_rpm"]) == {"acc", "hyd", "p_in", "p_out"}
    names = {p.name for p in (tmp_path / "figs").iterdir()}
    assert {"band_rms.png", "waterfall.png", "waterfall_orders.png", "efficiency.png",
            "kurtogram.png", "envelope.png"} <= names
    assert (tmp_path / "d.nc").stat().st_size > 0


def test_user_band_is_used(campaign):
    root, _, _ = campaign
    s = gp.detect_cavitation(root / "wav" / "campaign.toml", band_hz=(20e3, 24e3)).summary()
    assert all(b == [20e3, 24e3] for b in s["band_hz"].values())


def test_cli_band_per_channel(campaign, capsys):
    root, _, _ = campaign
    manifest = str(root / "wav" / "campaign.toml")
    code = main(["cavitation", "detect", manifest, "--band", "p_out=0.5:10kHz", "--band",
                 "20:24kHz", "--json", "--workers", "1"])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["band_hz"]["p_out"] == [500.0, 10000.0]
    assert data["band_hz"]["acc"] == data["band_hz"]["hyd"] == [20000.0, 24000.0]
    code = main(["cavitation", "detect", manifest, "--band", "flow=1:2kHz"])
    err = capsys.readouterr().err
    assert code == 2 and err.startswith('error: --band = "flow": names no channel')


@pytest.mark.parametrize("argv, key", [
    (["--band", "45:20kHz"], "--band"),
    (["--band", "20:45"], "--band"),
    (["--band", "20:45kg"], "--band"),
])
def test_cli_refuses_bad_flags_in_one_line(campaign, capsys, argv, key):
    root, _, _ = campaign
    code = main(["cavitation", "detect", str(root / "wav" / "campaign.toml"), *argv])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and err.startswith(f"error: {key} = ")


def test_cli_refuses_a_bad_manifest_in_one_line(campaign, tmp_path, capsys):
    root, _, _ = campaign
    text = (root / "wav" / "campaign.toml").read_text(encoding="utf-8")
    bad = tmp_path / "bad.toml"
    text = re.sub(r'(speed = "[0-9.]+) rpm"', r'\1"', text, count=1)   # a bare number
    bad.write_text(text.replace('pump = "../pump.toml"', f'pump = "{root / "pump.toml"}"')
                   .replace('file = "runs/', f'file = "{root / "wav" / "runs"}/'),
                   encoding="utf-8")
    code = main(["cavitation", "detect", str(bad)])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1 and err.startswith("error: runs[0].speed = ")


def test_model_beside_the_measurement(tmp_path):
    """--model on: the LP cavitation sweep at the campaign's pressures, temperature groups and
    speeds is kept beside the measurement (its flow ratio drawn on the efficiency figure)."""
    pump = str(files("gearpump.data").joinpath("examples/ch3_table6.toml"))
    gp.synthesize_campaign(tmp_path / "m", pump, onset_speed=3200 * math.pi / 30,
                           speeds=np.array([2000.0, 3000.0, 4000.0]) * math.pi / 30,
                           temperatures=(313.15,), duration=0.1, sample_rate=20e3)
    result = gp.detect_cavitation(tmp_path / "m" / "wav" / "campaign.toml", model="on")
    s, ds = result.summary(), result.dataset
    ratio = ds["model_flow_ratio"].values
    assert ratio.shape == (1, 3) and np.all((ratio > 0.8) & (ratio < 1.0))
    assert ds["model_speed"].values.tolist() == pytest.approx([2000.0, 3000.0, 4000.0])
    assert len(s["model_onset_speed_rpm_by_temperature"]) == 1
    assert "efficiency.png" in {p.name for p in result.plot_files(tmp_path / "f")}


def test_cli_synth_writes_a_campaign(tmp_path, capsys):
    code = main(["cavitation", "synth", str(tmp_path / "s"), "--speeds", "1000:3000:3",
                 "--temperatures", "40degC", "--duration", "0.1s", "--sample-rate", "20kHz",
                 "--formats", "wav,h5", "--workers", "1", "--json"])
    assert code == 0
    data = json.loads(capsys.readouterr().out)
    assert data["runs"] == 3 and len(data["manifests"]) == 2
    assert (tmp_path / "s" / "truth.json").exists() and (tmp_path / "s" / "pump.toml").exists()
