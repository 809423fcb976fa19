r"""The synthetic cavitation campaign: what the sensors of a speed sweep would record.

An external gear pump on a test rig, swept in speed, with four sensors (:data:`CHANNELS`):
a casing accelerometer ``acc`` [m/s^2], a line hydrophone ``hyd`` [Pa, dynamic: zero mean],
and the inlet and outlet pressure transducers ``p_in``, ``p_out`` [Pa, absolute]. The model, its constants and
their sources are in docs/_synthetic_campaign_model.md. In short, per run:

- the cavitation number :math:`\sigma` of :func:`gearpump.lp.cavitation.cavitation_number`
  with the oil density at the run's temperature (:func:`run_sigma`);
- the inception value :math:`\sigma_i(T) = \sigma_{i,ref}\,(1 + \beta (T - T_{ref}))`, set by
  the inception speed at the reference temperature, and the developed onset
  :math:`\omega_d = \omega_i (1 + w(T))`, :math:`w(T) = w_{ref}(1 + \gamma (T - T_{ref}))`:
  a hotter oil cavitates earlier and over a wider speed range (Battarra & Mucchi,
  *Measurement* 2018; Brennen, *Cavitation and Bubble Dynamics*, 1995, §1.6-1.7 on the
  dissolved air and the vapour pressure raising the inception number);
- the intensity :math:`x = (\sigma_i/\sigma - 1)/(\sigma_i/\sigma_d - 1)` (0 at inception, 1 at
  the developed onset): the collapse rate :math:`\bar\lambda = \nu f_m \min(x, 1)` and the
  median collapse amplitude :math:`\propto \sqrt{x}`;
- the signals: mesh tones with sidebands, a coloured floor, collapse impulses ringing the
  casing or line modes (or filtered by the transducer), white sensor noise;
- the volumetric efficiency :math:`\eta_v = (1 - c\,\Delta p/\omega)(1 - \kappa
  \max(\sigma_d/\sigma - 1, 0))` and the measured flow.

``cavitating=False`` is the prototype built not to cavitate: no collapses and no flow drop,
every other source drawn from the same random streams. No file I/O; SI throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from gearpump.detection.synthetic_sources import (
    CHANNEL_MODELS,
    REFERENCE_LOAD,
    collapse_times,
    coloured_noise,
    floor_rms,
    impulse_train_response,
    mesh_tones,
    modal_response,
    tone_amplitudes,
)
from gearpump.lp.cavitation import cavitation_number

#: the sensors: name and kind (the campaign manifest's ``kind``)
CHANNELS = (("acc", "accelerometer"), ("hyd", "hydrophone"), ("p_in", "pressure"),
            ("p_out", "pressure"))

@dataclass(frozen=True)
class PumpTraits:
    """What the signal model needs of the pump.

    Attributes
    ----------
    teeth : int
        Teeth of the driving gear (mesh frequency = teeth x shaft frequency).
    tip_radius : float
        Driving-gear tip radius [m].
    displacement : float
        Geometric displacement [m^3/rev].
    density : float
        Oil density at the campaign's reference temperature [kg/m^3].
    vapour_pressure : float
        Oil vapour pressure [Pa].
    thermal_expansion : float
        Volumetric expansion coefficient a, rho(T) = density (1 - a (T - T_ref)) [1/K].
    """

    teeth: int
    tip_radius: float
    displacement: float
    density: float
    vapour_pressure: float
    thermal_expansion: float = 6.5e-4

    def __post_init__(self):
        if int(self.teeth) != self.teeth or self.teeth < 3:
            raise ValueError(f"teeth = {self.teeth!r}: must be an integer >= 3")
        for name in ("tip_radius", "displacement", "density"):
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be > 0")
        for name in ("vapour_pressure", "thermal_expansion"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be >= 0")


@dataclass(frozen=True)
class CampaignSpec:
    r"""A synthetic speed sweep and the constants of its cavitation model.

    Attributes
    ----------
    onset_speed : float
        Inception speed at the reference temperature and the inlet pressure [rad/s].
    speeds : tuple of float
        Run speeds [rad/s].
    temperatures : tuple of float
        Oil temperatures [K]; every speed is run at each.
    inlet_pressure, outlet_pressure : float
        Absolute pressures [Pa].
    duration : float
        Length of each record [s].
    sample_rate : float
        Sampling frequency [Hz].
    noise : float
        White sensor noise RMS, as a fraction of each channel's floor RMS [-].
    cavitating : bool
        False: the prototype built not to cavitate.
    reference_temperature : float or None
        :math:`T_{ref}` [K]; None: ``temperatures[0]``.
    seed : int
        Root of the random streams.
    inception_temperature_coefficient : float
        :math:`\beta` in :math:`\sigma_i(T)` [1/K].
    developed_width : float
        :math:`w_{ref} = \omega_d/\omega_i - 1` at :math:`T_{ref}` [-].
    width_temperature_coefficient : float
        :math:`\gamma` in :math:`w(T)` [1/K].
    collapses_per_mesh : float
        :math:`\nu`: mean collapses per mesh period from the developed onset on [-].
    rate_modulation : float
        :math:`m`, depth of the collapse rate's modulation at the mesh frequency [-].
    amplitude_spread : float
        Standard deviation of the log of the collapse amplitudes [-].
    leakage_coefficient : float
        :math:`c` in :math:`\eta_{v,0} = 1 - c\,\Delta p/\omega` [rad/(s Pa)].
    flow_drop_coefficient : float
        :math:`\kappa`, loss of filling per unit :math:`\sigma_d/\sigma - 1` [-].
    flow_noise : float
        Relative RMS of the flow measurement [-].
    outlet_ripple_growth : float
        Outlet ripple growth per unit intensity past the developed onset [-].
    """

    onset_speed: float
    speeds: tuple[float, ...]
    temperatures: tuple[float, ...]
    inlet_pressure: float = 1.0e5
    outlet_pressure: float = 21.0e5
    duration: float = 2.0
    sample_rate: float = 100e3
    noise: float = 0.05
    cavitating: bool = True
    reference_temperature: float | None = None
    seed: int = 1
    inception_temperature_coefficient: float = 0.01
    developed_width: float = 0.15
    width_temperature_coefficient: float = 0.02
    collapses_per_mesh: float = 1.0
    rate_modulation: float = 0.8
    amplitude_spread: float = 0.5
    leakage_coefficient: float = 0.05 * (100.0 * math.pi / 3.0) / REFERENCE_LOAD
    flow_drop_coefficient: float = 0.1
    flow_noise: float = 0.002
    outlet_ripple_growth: float = 0.5

    def __post_init__(self):
        object.__setattr__(self, "speeds", tuple(float(s) for s in self.speeds))
        object.__setattr__(self, "temperatures", tuple(float(t) for t in self.temperatures))
        if not self.speeds or not self.temperatures:
            raise ValueError("speeds, temperatures: need at least one value each")
        positive = ("onset_speed", "inlet_pressure", "duration", "sample_rate",
                    "developed_width")
        for name in positive:
            if not getattr(self, name) > 0.0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be > 0")
        if not all(s > 0.0 for s in self.speeds) or not all(t > 0.0 for t in self.temperatures):
            raise ValueError("speeds, temperatures: every value must be > 0")
        if not self.outlet_pressure >= self.inlet_pressure:
            raise ValueError(f"outlet_pressure = {self.outlet_pressure!r}: must be >= "
                             "inlet_pressure")
        if self.duration * self.sample_rate < 64:
            raise ValueError(f"duration = {self.duration!r}: needs >= 64 samples")
        if not 0.0 <= self.rate_modulation <= 1.0:
            raise ValueError(f"rate_modulation = {self.rate_modulation!r}: must be in [0, 1]")
        for name in ("noise", "collapses_per_mesh", "amplitude_spread", "leakage_coefficient",
                     "flow_drop_coefficient", "flow_noise", "outlet_ripple_growth"):
            if not getattr(self, name) >= 0.0:
                raise ValueError(f"{name} = {getattr(self, name)!r}: must be >= 0")
        for name in ("inception_temperature_coefficient", "width_temperature_coefficient"):
            for temp in self.temperatures:
                if not 1.0 + getattr(self, name) * (temp - self.reference) > 0.0:
                    raise ValueError(f"temperatures = {temp!r}: 1 + {name} (T - T_ref) "
                                     "must be > 0")

    @property
    def reference(self) -> float:
        """The reference temperature :math:`T_{ref}` [K]."""
        if self.reference_temperature is None:
            return self.temperatures[0]
        return float(self.reference_temperature)


def density_at(pump: PumpTraits, spec: CampaignSpec, temperature: float) -> float:
    r"""Return :math:`\rho(T) = \rho_{ref}(1 - a(T - T_{ref}))` [kg/m^3].

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign (its reference temperature).
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float
        Density [kg/m^3].
    """
    rho = pump.density * (1.0 - pump.thermal_expansion * (temperature - spec.reference))
    if not rho > 0.0:
        raise ValueError(f"temperature = {temperature!r}: density would be <= 0")
    return rho


def run_sigma(pump: PumpTraits, spec: CampaignSpec, speed: float, temperature: float) -> float:
    r"""Return the cavitation number of a run (:func:`gearpump.lp.cavitation.cavitation_number`) [-].

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign (its inlet pressure).
    speed : float
        Driving-gear speed [rad/s].
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float
        :math:`\sigma = (p_{in} - p_v)/(\tfrac12\rho(T)(\omega r_a)^2)` [-].
    """
    if not spec.inlet_pressure > pump.vapour_pressure:
        raise ValueError(f"inlet_pressure = {spec.inlet_pressure!r}: must exceed the vapour "
                         "pressure")
    return cavitation_number(spec.inlet_pressure, pump.vapour_pressure,
                             density_at(pump, spec, temperature), speed, pump.tip_radius)


def _temperature_factor(coefficient: float, spec: CampaignSpec, temperature: float,
                        name: str) -> float:
    factor = 1.0 + coefficient * (temperature - spec.reference)
    if not factor > 0.0:
        raise ValueError(f"temperature = {temperature!r}: {name} factor would be <= 0")
    return factor


def inception_sigma(pump: PumpTraits, spec: CampaignSpec, temperature: float) -> float:
    r"""Return :math:`\sigma_i(T) = \sigma(\omega_{onset}, T_{ref})(1 + \beta(T - T_{ref}))` [-].

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign (onset speed, :math:`\beta`).
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float
        Inception cavitation number [-].
    """
    ref = run_sigma(pump, spec, spec.onset_speed, spec.reference)
    return ref * _temperature_factor(spec.inception_temperature_coefficient, spec,
                                     temperature, "inception")


def _speed_at_sigma(pump: PumpTraits, spec: CampaignSpec, sigma: float,
                    temperature: float) -> float:
    """The speed whose cavitation number is ``sigma`` (sigma ~ 1/omega^2) [rad/s]."""
    rho = density_at(pump, spec, temperature)
    margin = spec.inlet_pressure - pump.vapour_pressure
    return math.sqrt(margin / (0.5 * rho * sigma)) / pump.tip_radius


def inception_speed(pump: PumpTraits, spec: CampaignSpec, temperature: float) -> float | None:
    """Return the true inception speed at ``temperature`` [rad/s], None when not cavitating.

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign.
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float or None
        The speed where the cavitation number reaches :func:`inception_sigma` [rad/s].
    """
    if not spec.cavitating:
        return None
    return _speed_at_sigma(pump, spec, inception_sigma(pump, spec, temperature), temperature)


def developed_speed(pump: PumpTraits, spec: CampaignSpec, temperature: float) -> float | None:
    r"""Return the developed onset :math:`\omega_i(1 + w_{ref}(1 + \gamma(T - T_{ref})))` [rad/s].

    Where the volumetric efficiency starts to drop; None when not cavitating.

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign.
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float or None
        Developed-cavitation onset speed [rad/s].
    """
    start = inception_speed(pump, spec, temperature)
    if start is None:
        return None
    width = spec.developed_width * _temperature_factor(
        spec.width_temperature_coefficient, spec, temperature, "width")
    return start * (1.0 + width)


def intensity(pump: PumpTraits, spec: CampaignSpec, speed: float, temperature: float) -> float:
    r"""Return the cavitation intensity :math:`x = (\sigma_i/\sigma - 1)/(\sigma_i/\sigma_d - 1)` [-].

    0 at and above the inception number (and for a non-cavitating pump), 1 at the developed
    onset, growing past it.

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign.
    speed : float
        Driving-gear speed [rad/s].
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float
        :math:`x \ge 0` [-].
    """
    if not spec.cavitating:
        return 0.0
    sigma = run_sigma(pump, spec, speed, temperature)
    sigma_i = inception_sigma(pump, spec, temperature)
    sigma_d = run_sigma(pump, spec, developed_speed(pump, spec, temperature), temperature)
    return max(sigma_i / sigma - 1.0, 0.0) / (sigma_i / sigma_d - 1.0)


def volumetric_efficiency(pump: PumpTraits, spec: CampaignSpec, speed: float,
                          temperature: float) -> float:
    r"""Return :math:`\eta_v = (1 - c\,\Delta p/\omega)(1 - \kappa\max(\sigma_d/\sigma - 1, 0))` [-].

    Leakage nearly constant in absolute terms, so its share falls with speed (REAL-PUMPS.md);
    past the developed onset the tooth spaces fill incompletely (the drop capped at 50 %).

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign.
    speed : float
        Driving-gear speed [rad/s].
    temperature : float
        Oil temperature [K].

    Returns
    -------
    float
        Volumetric efficiency [-].
    """
    load = spec.outlet_pressure - spec.inlet_pressure
    eta = 1.0 - spec.leakage_coefficient * load / speed
    if spec.cavitating:
        sigma = run_sigma(pump, spec, speed, temperature)
        sigma_d = run_sigma(pump, spec, developed_speed(pump, spec, temperature), temperature)
        eta *= 1.0 - min(spec.flow_drop_coefficient * max(sigma_d / sigma - 1.0, 0.0), 0.5)
    return eta


@dataclass(frozen=True)
class SyntheticRun:
    r"""One synthetic run.

    Attributes
    ----------
    speed : float
        Driving-gear speed [rad/s].
    temperature : float
        Oil temperature [K].
    sigma : float
        Cavitation number [-].
    intensity : float
        Cavitation intensity (0 below inception, 1 at the developed onset) [-].
    flow : float
        Measured mean delivered flow (with its measurement noise) [m^3/s].
    volumetric_efficiency : float
        True volumetric efficiency [-].
    signals : dict
        Channel name -> float32 (n_samples,) record in SI units ([m/s^2], [Pa]).
    collapses : int
        Bubble collapses in the record [-].
    collapse_rate : float
        Their mean rate :math:`\bar\lambda` [1/s].
    """

    speed: float
    temperature: float
    sigma: float
    intensity: float
    flow: float
    volumetric_efficiency: float
    signals: dict[str, np.ndarray]
    collapses: int = 0
    collapse_rate: float = 0.0


def synthesize_run(pump: PumpTraits, spec: CampaignSpec, speed: float, temperature: float,
                   run_index: int) -> SyntheticRun:
    r"""Return the four records and the flow of one run (deterministic).

    Seeded by ``numpy.random.SeedSequence([spec.seed, run_index])``, spawned into one stream
    per source, so that a non-cavitating campaign shares every other source with its
    cavitating twin. The collapses are common to all sensors (one amplitude each, scaled per
    channel).

    Parameters
    ----------
    pump : PumpTraits
        The pump.
    spec : CampaignSpec
        The campaign.
    speed : float
        Driving-gear speed [rad/s].
    temperature : float
        Oil temperature [K].
    run_index : int
        Index of the run in the campaign (its random streams).

    Returns
    -------
    SyntheticRun
        The run.
    """
    if not speed > 0.0:
        raise ValueError(f"speed = {speed!r}: must be > 0")
    fs = spec.sample_rate
    n = int(round(spec.duration * fs))
    t = np.arange(n) / fs
    shaft = speed / (2 * math.pi)
    mesh = pump.teeth * shaft
    load = spec.outlet_pressure - spec.inlet_pressure
    sigma = run_sigma(pump, spec, speed, temperature)
    x = intensity(pump, spec, speed, temperature)
    streams = [np.random.default_rng(s)
               for s in np.random.SeedSequence([spec.seed, run_index]).spawn(3 * len(CHANNELS) + 3)]

    # the collapses: common to every sensor
    responses = {}
    for name, _ in CHANNELS:
        modes = tuple(m for m in CHANNEL_MODELS[name].modes if m[0] < 0.475 * fs)
        if modes:
            responses[name] = modal_response(fs, modes)
    lead = max(r.size for r in responses.values()) / fs if responses else 0.0
    rate = spec.collapses_per_mesh * mesh * min(x, 1.0)
    phase = streams[0].uniform(0.0, 2 * math.pi)
    times = collapse_times(rate, spec.rate_modulation, mesh, spec.duration + lead, streams[0],
                           phase) - lead
    amps = np.sqrt(x) * streams[1].lognormal(0.0, spec.amplitude_spread, times.size)

    signals = {}
    for c, (name, _) in enumerate(CHANNELS):
        model = CHANNEL_MODELS[name]
        tones_rng, floor_rng, noise_rng = streams[3 + 3 * c: 6 + 3 * c]
        tones = mesh_tones(t, shaft, pump.teeth,
                           tone_amplitudes(model, speed, load, mesh, fs), tones_rng)
        if name == "p_out":
            tones *= 1.0 + spec.outlet_ripple_growth * max(x - 1.0, 0.0)
        floor = floor_rms(model, speed)
        out = tones + coloured_noise(n, fs, model.floor_corner, floor, floor_rng)
        out += spec.noise * floor * noise_rng.standard_normal(n)
        if name in responses and times.size:
            scale = model.impulse * floor_rms(model, spec.onset_speed)
            out += impulse_train_response(times, scale * amps, responses[name], n, fs)
        if name == "p_in":
            out += spec.inlet_pressure
        elif name == "p_out":
            out += spec.outlet_pressure
        signals[name] = out.astype(np.float32)

    eta = volumetric_efficiency(pump, spec, speed, temperature)
    flow = eta * pump.displacement * shaft * (1.0 + spec.flow_noise * streams[2].standard_normal())
    return SyntheticRun(speed=float(speed), temperature=float(temperature), sigma=sigma,
                        intensity=x, flow=float(flow), volumetric_efficiency=eta,
                        signals=signals, collapses=int(np.count_nonzero(times >= 0.0)),
                        collapse_rate=rate)


__all__ = ["CHANNELS", "CHANNEL_MODELS", "CampaignSpec", "PumpTraits",
           "SyntheticRun", "density_at", "developed_speed", "inception_sigma",
           "inception_speed", "intensity", "run_sigma", "synthesize_run",
           "volumetric_efficiency"]
