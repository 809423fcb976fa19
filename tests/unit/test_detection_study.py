"""The detection study's per-run numbers against hand computations (issue 13 item 2): the
cavitation number and eta_v of a run, and the scaled RMS, kurtosis, spectrum peak and band RMS
of a known signal written to a file and read back through the manifest."""

from __future__ import annotations

import math
from importlib.resources import files

import numpy as np
import pytest

from gearpump.campaign.manifest import load_campaign
from gearpump.campaign.writers import write_manifest, write_signal
from gearpump.config.loader import load_pump_file
from gearpump.fluid.properties import oil_state
from gearpump.studies.detection import (
    DetectionSettings,
    first_pass,
    pump_traits,
    run_conditions,
    second_pass,
)

PUMP = str(files("gearpump.data").joinpath("examples/ch3_table6.toml"))
FS = 20000.0


@pytest.fixture(scope="module")
def campaign(tmp_path_factory):
    folder = tmp_path_factory.mktemp("known")
    t = np.arange(int(FS)) / FS                        # 1 s
    rng = np.random.default_rng(0)
    tone = 0.5 * np.sin(2 * np.pi * 1250.0 * t)       # file units
    noise = rng.normal(0.0, 0.1, t.size)
    data = np.column_stack([tone, noise]).astype(np.float32)
    write_signal(folder / "r0.wav", data, FS)
    runs = [{"file": "r0.wav", "speed": f"{n} rpm", "temperature": "40 degC",
             "inlet_pressure": "1 bar", "outlet_pressure": "21 bar", "flow": "1.2 L/min",
             "sample_rate": "20 kHz"} for n in (1500, 2000, 2500)]
    channels = [{"name": "acc", "kind": "accelerometer", "column": 0, "scale": "2 m/s^2"},
                {"name": "hyd", "kind": "hydrophone", "column": 1, "scale": "3 kPa"}]
    path = write_manifest(folder / "c.toml", "known", PUMP, channels, runs)
    return load_campaign(path), data.astype(float)


def test_sigma_and_eta_v_of_a_run_by_hand(campaign):
    camp, _ = campaign
    pump = load_pump_file(PUMP)
    traits = pump_traits(pump)
    run = camp.runs[1]                                     # 2000 rpm, 40 degC, 1 bar, 1.2 L/min
    c = run_conditions(pump, traits, run)
    omega = 2000 * math.pi / 30
    rho = oil_state(pump.oil, 313.15, 1e5).density
    sigma = (1e5 - pump.oil.vapour_pressure) / (0.5 * rho * (omega * traits.tip_radius) ** 2)
    assert c["sigma"] == pytest.approx(sigma, rel=1e-12)
    assert c["eta_v"] == pytest.approx(1.2e-3 / 60 / (traits.displacement * 2000 / 60), rel=1e-12)
    assert c["mesh_hz"] == pytest.approx(pump.gears.teeth[0] * 2000 / 60)


def test_scaled_features_of_a_known_signal(campaign):
    camp, data = campaign
    s = DetectionSettings(nperseg=2048, block_size=3000)
    first = first_pass((camp.runs[0], camp.channels, s, True))
    acc = 2.0 * data[:, 0]                                # the manifest's scale, m/s^2
    hyd = 3000.0 * data[:, 1]                             # Pa
    assert first["rms"][0] == pytest.approx(math.sqrt(np.mean(acc ** 2)), rel=1e-9)
    assert first["rms"][1] == pytest.approx(math.sqrt(np.mean(hyd ** 2)), rel=1e-9)
    assert first["kurtosis"][0] == pytest.approx(1.5, abs=1e-3)      # a sine
    assert first["kurtosis"][1] == pytest.approx(3.0, abs=0.1)       # Gaussian
    f = first["frequency"]
    assert abs(f[np.argmax(first["psd"][0])] - 1250.0) <= f[1]
    # the band RMS of the tone channel in a band around it: the tone's, 2 x 0.5 / sqrt 2
    second = second_pass((camp.runs[0], camp.channels, ((1000.0, 1500.0), (5000.0, 7000.0)), s))
    assert second["band_rms"][0] == pytest.approx(1.0 / math.sqrt(2.0), rel=2e-3)
    # white noise: the band holds the filter's noise bandwidth, integral of |H|^4 (forward and
    # backward) over (FS/2), of the power: 0.90 x the nominal 2 kHz for order 4
    from scipy.signal import butter, sosfreqz

    w, h = sosfreqz(butter(4, (5000.0, 7000.0), btype="bandpass", fs=FS, output="sos"),
                    worN=1 << 16, fs=FS)
    enbw = float(np.sum(np.abs(h) ** 4) * (w[1] - w[0]))
    assert 0.85 < enbw / 2000.0 < 0.95
    expected = math.sqrt(np.mean(hyd ** 2)) * math.sqrt(enbw / (FS / 2))
    assert second["band_rms"][1] == pytest.approx(expected, rel=0.03)
