"""The synthetic cavitation campaign (gearpump.detection.synthetic) against independent checks.

Every expected value is computed here, with numpy/scipy, from the physics the model states
(docs/_synthetic_campaign_model.md): the mesh frequency z n/60, the cavitation number by hand,
band-pass kurtosis and the squared-envelope spectrum, Poisson counting statistics, the
closed-form intensity and efficiency laws. Records are 1 s at 50 kHz.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.signal import butter, hilbert, sosfiltfilt, welch
from scipy.stats import kurtosis

from gearpump.detection.synthetic import (
    CHANNEL_MODELS,
    CHANNELS,
    CampaignSpec,
    PumpTraits,
    developed_speed,
    inception_sigma,
    inception_speed,
    intensity,
    run_sigma,
    synthesize_run,
    volumetric_efficiency,
)
from gearpump.detection.synthetic_sources import (
    collapse_times,
    coloured_noise,
    mesh_tones,
    modal_response,
)

RPM = math.pi / 30.0
T40, T80 = 313.15, 353.15
PUMP = PumpTraits(teeth=12, tip_radius=0.0175, displacement=10e-6, density=870.0,
                  vapour_pressure=2000.0)
SPEC = CampaignSpec(onset_speed=3200 * RPM, speeds=(1000 * RPM, 5000 * RPM),
                    temperatures=(T40, T80), duration=1.0, sample_rate=50e3)
FS = SPEC.sample_rate


def band(signal, low, high):
    sos = butter(4, [low, high], "bandpass", fs=FS, output="sos")
    return sosfiltfilt(sos, np.asarray(signal, dtype=float))


def resonance_band(signal):
    """The band about the casing's 8 kHz mode."""
    return band(signal, 6.5e3, 9.5e3)


def test_the_mesh_line_is_at_z_n_over_60_with_shaft_sidebands():
    n_rpm = 2000.0
    run = synthesize_run(PUMP, SPEC, n_rpm * RPM, T40, 0)
    f_mesh, f_shaft = 12 * n_rpm / 60.0, n_rpm / 60.0
    for name, ratio in (("acc", 5.0), ("p_out", 30.0)):
        f, p = welch(run.signals[name].astype(float), fs=FS, nperseg=16384)
        df = f[1]
        window = (f > 100.0) & (f < 1.5 * f_mesh)
        assert abs(f[window][np.argmax(p[window])] - f_mesh) <= df
        at = lambda freq: p[int(round(freq / df)) - 1: int(round(freq / df)) + 2].max()  # noqa: E731,B023
        for side in (f_mesh - f_shaft, f_mesh + f_shaft):
            between = at(side + 0.5 * f_shaft) if side > f_mesh else at(side - 0.5 * f_shaft)
            assert at(side) > ratio * between, (name, side)   # a line, not the floor


def test_the_tone_table_matches_the_direct_sum():
    t = np.arange(2000) / FS
    amps = np.array([2.0, 1.0, 0.5, 0.25])
    got = mesh_tones(t, 33.0, 12, amps, np.random.default_rng(3), 0.3, 0.2)
    alpha, beta, phi = np.random.default_rng(3).uniform(0.0, 2 * math.pi, (3, amps.size))
    theta = 2 * math.pi * 33.0 * t
    want = sum(a * (1 + 0.3 * np.cos(theta + al)) * np.cos(k * 12 * theta + ph
                                                             + 0.2 * np.sin(theta + be))
               for k, a, al, be, ph in zip(range(1, 5), amps, alpha, beta, phi))
    assert np.max(np.abs(got - want)) < 2e-3 * np.max(np.abs(want))


def test_the_resonance_band_is_gaussian_below_inception_and_impulsive_above():
    low = synthesize_run(PUMP, SPEC, 0.6 * SPEC.onset_speed, T40, 1)
    high = synthesize_run(PUMP, SPEC, 1.3 * SPEC.onset_speed, T40, 2)
    assert low.collapses == 0 and high.collapses > 100
    assert abs(kurtosis(resonance_band(low.signals["acc"]), fisher=False) - 3.0) < 0.3
    assert kurtosis(resonance_band(high.signals["acc"]), fisher=False) > 4.0
    assert abs(kurtosis(band(low.signals["acc"], 20e3, 24.5e3), fisher=False) - 3.0) < 0.3
    assert kurtosis(band(high.signals["acc"], 20e3, 24.5e3), fisher=False) > 4.0
    hyd = band(high.signals["hyd"], 11e3, 14.5e3)     # about the line's 12.8 kHz mode
    assert kurtosis(hyd, fisher=False) > 4.0


def test_the_envelope_of_the_resonance_band_carries_the_mesh_frequency():
    speed = 1.3 * SPEC.onset_speed
    run = synthesize_run(PUMP, SPEC, speed, T40, 3)
    # the 23 kHz mode (0.46 ms decay) rings shorter than a mesh period (1.2 ms); the 8 kHz
    # mode's 1 ms ringing smears the modulation (found in 3 to 8 seeds of 15 at 1 s)
    env = np.abs(hilbert(band(run.signals["acc"], 20e3, 24.5e3))) ** 2
    spectrum = np.abs(np.fft.rfft(env - env.mean()))
    f = np.fft.rfftfreq(env.size, 1.0 / FS)
    f_mesh = 12 * (speed / RPM) / 60.0
    window = (f > 20.0) & (f < 1.5 * f_mesh)
    assert abs(f[window][np.argmax(spectrum[window])] - f_mesh) <= f[1]


def test_the_collapse_rate_and_its_mesh_modulation():
    rng = np.random.default_rng(11)
    rate, m, f_mesh, duration = 400.0, 0.8, 640.0, 100.0      # 64000 mesh periods
    times = collapse_times(rate, m, f_mesh, duration, rng, phase=0.7)
    expected = rate * duration
    assert abs(times.size - expected) < 3.0 * math.sqrt(expected)
    # the density (1 + m cos)/T: E[cos(2 pi f_m t + phase)] = m/2 over the collapses
    c = np.cos(2 * math.pi * f_mesh * times + 0.7)
    assert abs(c.mean() - m / 2) < 3.0 * c.std() / math.sqrt(times.size)
    assert np.all(np.diff(times) >= 0) and times.min() >= 0 and times.max() < duration


def test_a_developed_run_collapses_once_per_mesh_period():
    speed = 1.3 * SPEC.onset_speed           # past the developed onset (1.15 n_i)
    run = synthesize_run(PUMP, SPEC, speed, T40, 4)
    expected = SPEC.collapses_per_mesh * 12 * (speed / RPM) / 60.0 * SPEC.duration
    assert abs(run.collapses - expected) < 3.0 * math.sqrt(expected) + 1.0


def test_the_cavitation_number_and_the_inception_truth():
    rho = 870.0
    by_hand = (1.0e5 - 2000.0) / (0.5 * rho * (3200 * RPM * 0.0175) ** 2)
    assert run_sigma(PUMP, SPEC, 3200 * RPM, T40) == pytest.approx(by_hand, rel=1e-12)
    assert inception_speed(PUMP, SPEC, T40) == pytest.approx(3200 * RPM, rel=1e-12)
    hot = 870.0 * (1.0 - 6.5e-4 * 40.0)                 # a hotter oil is lighter
    assert run_sigma(PUMP, SPEC, 3200 * RPM, T80) == pytest.approx(by_hand * rho / hot, rel=1e-12)
    for temp in (T40, T80):
        start = inception_speed(PUMP, SPEC, temp)
        assert run_sigma(PUMP, SPEC, start, temp) == pytest.approx(
            inception_sigma(PUMP, SPEC, temp), rel=1e-12)


def test_hotter_oil_cavitates_earlier_and_over_a_wider_range():
    n40, n80 = (inception_speed(PUMP, SPEC, t) for t in (T40, T80))
    w40, w80 = (developed_speed(PUMP, SPEC, t) - inception_speed(PUMP, SPEC, t)
                for t in (T40, T80))
    assert n80 < n40 and w80 > w40
    assert 0.10 <= 1.0 - n80 / n40 <= 0.20
    assert 1.5 <= w80 / w40 <= 2.0
    # the documented defaults: omega_d/omega_i = 1 + 0.15 at T_ref, 1 + 0.15 (1 + 0.02 x 40) hot
    assert w40 / n40 == pytest.approx(0.15, rel=1e-12)
    assert w80 / n80 == pytest.approx(0.15 * 1.8, rel=1e-12)
    hot = replace(SPEC, reference_temperature=T40)      # the same law from another order
    assert inception_speed(PUMP, hot, T80) == pytest.approx(n80, rel=1e-12)


def test_the_intensity_starts_at_inception_and_is_one_at_the_developed_onset():
    n_i = inception_speed(PUMP, SPEC, T40)
    assert intensity(PUMP, SPEC, 0.97 * n_i, T40) == 0.0
    assert intensity(PUMP, SPEC, 1.03 * n_i, T40) > 0.0
    assert intensity(PUMP, SPEC, developed_speed(PUMP, SPEC, T40), T40) == pytest.approx(1.0)
    # sigma ~ 1/n^2: x = ((n/n_i)^2 - 1)/((1 + w)^2 - 1)
    assert intensity(PUMP, SPEC, 1.1 * n_i, T40) == pytest.approx(0.21 / (1.15**2 - 1))


def test_the_volumetric_efficiency_rises_with_speed_and_drops_past_the_developed_onset():
    n_d = developed_speed(PUMP, SPEC, T40)
    c = SPEC.leakage_coefficient
    load = SPEC.outlet_pressure - SPEC.inlet_pressure
    below = np.linspace(1500 * RPM, 0.999 * n_d, 7)
    etas = [volumetric_efficiency(PUMP, SPEC, s, T40) for s in below]
    assert np.all(np.diff(etas) > 0)
    assert all(0.93 <= e <= 0.99 for e in etas)
    assert etas == pytest.approx([1.0 - c * load / s for s in below], rel=1e-12)
    past = 1.2 * n_d
    lossless = 1.0 - c * load / past
    assert volumetric_efficiency(PUMP, SPEC, past, T40) <= 0.98 * lossless
    run = synthesize_run(PUMP, SPEC, past, T40, 5)
    geometric = 10e-6 * (past / RPM) / 60.0
    assert run.flow / geometric == pytest.approx(run.volumetric_efficiency, rel=4 * 0.002)


def test_the_prototype_built_not_to_cavitate_has_no_impulses():
    quiet = replace(SPEC, cavitating=False)
    assert inception_speed(PUMP, quiet, T40) is None and developed_speed(PUMP, quiet, T80) is None
    for k, factor in enumerate((0.5, 1.0, 1.3, 1.6)):
        run = synthesize_run(PUMP, quiet, factor * SPEC.onset_speed, T80, k)
        assert run.collapses == 0 and run.intensity == 0.0
        assert abs(kurtosis(resonance_band(run.signals["acc"]), fisher=False) - 3.0) < 0.3
    n_d = developed_speed(PUMP, SPEC, T40)
    eta_quiet = volumetric_efficiency(PUMP, quiet, 1.2 * n_d, T40)
    assert eta_quiet == pytest.approx(1.0 - SPEC.leakage_coefficient * 20e5 / (1.2 * n_d))
    # the same streams: identical records below inception, impulses only above
    a = synthesize_run(PUMP, quiet, 0.8 * SPEC.onset_speed, T40, 7)
    b = synthesize_run(PUMP, SPEC, 0.8 * SPEC.onset_speed, T40, 7)
    for name, _ in CHANNELS:
        np.testing.assert_array_equal(a.signals[name], b.signals[name])


def test_the_inlet_transducer_sees_the_collapses_through_its_bandwidth():
    speed = 1.3 * SPEC.onset_speed
    quiet = synthesize_run(PUMP, replace(SPEC, cavitating=False), speed, T40, 6)
    loud = synthesize_run(PUMP, SPEC, speed, T40, 6)
    spikes = loud.signals["p_in"].astype(float) - quiet.signals["p_in"].astype(float)
    assert np.std(spikes) > 0.3 * np.std(quiet.signals["p_in"])
    f, p = welch(spikes, fs=FS, nperseg=4096)
    # a second-order low pass at 5 kHz: -40 dB/decade above it
    assert np.interp(20e3, f, p) < 0.02 * np.interp(1e3, f, p)


def test_the_records_are_deterministic_per_seed_and_run():
    speed = 1.2 * SPEC.onset_speed
    a = synthesize_run(PUMP, SPEC, speed, T40, 3)
    b = synthesize_run(PUMP, SPEC, speed, T40, 3)
    c = synthesize_run(PUMP, SPEC, speed, T40, 4)
    d = synthesize_run(PUMP, replace(SPEC, seed=2), speed, T40, 3)
    for name, _ in CHANNELS:
        assert a.signals[name].dtype == np.float32 and a.signals[name].shape == (50000,)
        np.testing.assert_array_equal(a.signals[name], b.signals[name])
        assert not np.array_equal(a.signals[name], c.signals[name])
        assert not np.array_equal(a.signals[name], d.signals[name])
    assert a.flow == b.flow != c.flow


def test_the_pressure_means_the_noise_level_and_the_outlet_ripple():
    speed = 0.8 * SPEC.onset_speed
    clean = synthesize_run(PUMP, replace(SPEC, noise=0.0), speed, T40, 8)
    noisy = synthesize_run(PUMP, replace(SPEC, noise=0.5), speed, T40, 8)
    assert np.mean(clean.signals["p_in"]) == pytest.approx(1.0e5, rel=1e-3)
    assert np.mean(clean.signals["p_out"]) == pytest.approx(21.0e5, rel=1e-4)
    for name, _ in CHANNELS:
        diff = noisy.signals[name].astype(float) - clean.signals[name].astype(float)
        floor = CHANNEL_MODELS[name].floor * (speed / (1500 * RPM)) ** 1.5
        assert np.std(diff) == pytest.approx(0.5 * floor, rel=0.03), name
    # the outlet ripple grows past the developed onset (gas carried into the delivery)
    n_d = developed_speed(PUMP, SPEC, T40)
    quiet = replace(SPEC, cavitating=False)
    ripple = [np.std(synthesize_run(PUMP, s, 1.3 * n_d, T40, 9).signals["p_out"])
              for s in (quiet, SPEC)]
    assert ripple[1] > 1.2 * ripple[0]


def test_the_floor_shape_and_the_modal_response():
    rng = np.random.default_rng(5)
    noise = coloured_noise(200_000, FS, 2e3, 1.7, rng)
    assert np.sqrt(np.mean(noise**2)) == pytest.approx(1.7, rel=1e-12)
    f, p = welch(noise, fs=FS, nperseg=4096)
    at = lambda freq: np.interp(freq, f, p)  # noqa: E731
    assert at(2e3) / at(200.0) == pytest.approx(0.5 * (1 + 0.01), rel=0.1)   # -3 dB
    assert at(20e3) / at(200.0) == pytest.approx(1.01 / 101.0, rel=0.15)
    # one mode: peak at f, half-power bandwidth 2 zeta f
    h = modal_response(FS, ((8e3, 0.02, 1.0),))
    assert np.max(np.abs(h)) == pytest.approx(1.0)
    spectrum = np.abs(np.fft.rfft(h, 1 << 20)) ** 2
    fr = np.fft.rfftfreq(1 << 20, 1.0 / FS)
    assert fr[np.argmax(spectrum)] == pytest.approx(8e3 * math.sqrt(1 - 2 * 0.02**2), rel=1e-3)
    half = fr[spectrum >= 0.5 * spectrum.max()]
    assert half.max() - half.min() == pytest.approx(2 * 0.02 * 8e3, rel=0.05)


@pytest.mark.parametrize("change", [
    {"noise": -0.1}, {"rate_modulation": 1.2}, {"duration": 0.0},
    {"outlet_pressure": 0.5e5}, {"speeds": ()}, {"developed_width": 0.0},
    {"temperatures": (313.15, 213.15)},           # sigma_i(T) would be <= 0 at beta = 0.01/K
])
def test_bad_campaign_values_are_refused(change):
    with pytest.raises(ValueError):
        replace(SPEC, **change)


def test_bad_pump_values_are_refused():
    with pytest.raises(ValueError):
        PumpTraits(teeth=2, tip_radius=0.0175, displacement=1e-5, density=870.0,
                   vapour_pressure=2000.0)
    with pytest.raises(ValueError):
        run_sigma(replace(PUMP, vapour_pressure=2e5), SPEC, 100.0, T40)
