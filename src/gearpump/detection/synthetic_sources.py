r"""Signal sources of the synthetic cavitation campaign (docs/_synthetic_campaign_model.md).

Pure, vectorised functions of SI floats and arrays, each drawing its randomness from the
generator it is given:

- :func:`mesh_tones`: the mesh harmonics :math:`k f_m` with shaft-rate amplitude and phase
  modulation (sidebands at :math:`k f_m \pm f_s`), from one shaft revolution tabulated and
  interpolated (the signal is periodic in the shaft angle);
- :func:`coloured_noise`: Gaussian noise shaped in the frequency domain (the broadband floor);
- :func:`collapse_times`: the bubble collapses, a Poisson process whose rate is modulated at
  the mesh frequency, :math:`\lambda(t) = \bar\lambda\,(1 + m\cos(2\pi f_m t + \phi))`
  (drawn by thinning, Lewis & Shedler 1979);
- :func:`modal_response`: the impulse response of lightly damped modes (casing, line) or of a
  transducer's second-order low pass;
- :func:`impulse_train_response`: collapses of random amplitudes convolved with a response.

It also holds the levels of each sensor (:data:`CHANNEL_MODELS`, :func:`tone_amplitudes`,
:func:`floor_rms`); :mod:`gearpump.detection.synthetic` holds the cavitation laws and puts
the sources together.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.signal import oaconvolve

#: table points per highest shaft order in :func:`mesh_tones` (linear interpolation error
#: at the highest order about (pi/32)^2/2 = 0.5 % of that order's small amplitude) [-]
_POINTS_PER_ORDER = 32
#: grid of the complex envelope of each mesh harmonic over one revolution, and the shaft
#: orders kept about each harmonic [-]
_ENVELOPE_GRID = 16
_ENVELOPE_ORDERS = 6


def mesh_tones(times: np.ndarray, shaft_frequency: float, teeth: int, amplitudes: np.ndarray,
               rng: np.random.Generator, am_index: float = 0.3,
               pm_index: float = 0.2) -> np.ndarray:
    r"""Return the mesh-harmonic tones with shaft-rate modulation [units of amplitudes].

    .. math::
        s(t) = \sum_{k=1}^{K} A_k\,[1 + a\cos(\theta + \alpha_k)]
               \cos(k z \theta + \phi_k + b \sin(\theta + \beta_k)),
        \qquad \theta = 2\pi f_s t,

    with random phases :math:`\alpha_k, \beta_k, \phi_k` (uniform). The amplitude and phase
    modulation at the shaft rate (run-out, eccentricity, one tooth stiffer than the others)
    put sidebands at :math:`k f_m \pm f_s` (Randall, *Vibration-based condition monitoring*,
    2011, §3.6 on gear-mesh modulation). :math:`s` is periodic in :math:`\theta`: one
    revolution is tabulated (its shaft-order lines placed in one inverse FFT) and
    interpolated.

    Parameters
    ----------
    times : ndarray
        Sample times [s].
    shaft_frequency : float
        Shaft rotation frequency :math:`f_s` [Hz].
    teeth : int
        Teeth of the gear on the shaft :math:`z` (mesh frequency :math:`z f_s`).
    amplitudes : ndarray
        :math:`A_k`, k = 1..K (SI units of the channel).
    rng : numpy.random.Generator
        Source of the phases.
    am_index, pm_index : float
        Amplitude modulation index :math:`a` [-] and phase modulation index :math:`b` [rad].

    Returns
    -------
    ndarray
        :math:`s(t)`, like ``times`` (units of amplitudes).
    """
    amplitudes = np.asarray(amplitudes, dtype=float)
    alpha, beta, phi = rng.uniform(0.0, 2 * math.pi, (3, amplitudes.size))
    if amplitudes.size == 0:
        return np.zeros_like(times, dtype=float)
    # the complex envelope of each harmonic is band-limited in the shaft orders (the phase
    # modulation's Bessel lines J_j(b) fall below 1e-6 beyond |j| = 4 for b <= 0.3): its
    # Fourier lines, from an FFT over a short grid, go to the orders k z + j of one revolution
    reach = min(_ENVELOPE_ORDERS, teeth - 1)
    grid = 2 * math.pi * np.arange(_ENVELOPE_GRID) / _ENVELOPE_GRID
    envelope = (amplitudes[:, None] * (1.0 + am_index * np.cos(grid[None, :] + alpha[:, None]))
                * np.exp(1j * (pm_index * np.sin(grid[None, :] + beta[:, None]) + phi[:, None])))
    lines = np.fft.fft(envelope, axis=1) / _ENVELOPE_GRID
    j = np.fft.fftfreq(_ENVELOPE_GRID, 1.0 / _ENVELOPE_GRID).astype(int)
    keep = np.abs(j) <= reach
    orders = (np.arange(1, amplitudes.size + 1)[:, None] * teeth + j[None, keep]).ravel()
    points = 1 << max(10, int(math.ceil(math.log2(_POINTS_PER_ORDER * (orders.max() + 1)))))
    spectrum = np.zeros(points // 2 + 1, dtype=complex)
    np.add.at(spectrum, orders, lines[:, keep].ravel() * (points / 2))
    table = np.fft.irfft(spectrum, points)
    table = np.append(table, table[0])
    revolutions = np.mod(shaft_frequency * times, 1.0)
    return np.interp(revolutions * points, np.arange(points + 1), table)


def coloured_noise(n_samples: int, sample_rate: float, corner: float, rms: float,
                   rng: np.random.Generator) -> np.ndarray:
    r"""Return Gaussian noise with a first-order low-pass spectrum, scaled to its RMS [SI].

    Amplitude shape :math:`|H(f)| = (1 + (f/f_c)^2)^{-1/2}` (flat below the corner, falling
    as :math:`1/f` above: the flow-turbulence and bearing floor), applied to white Gaussian
    noise in the frequency domain (one real FFT each way); the realisation is then scaled to
    exactly ``rms`` about a zero mean.

    Parameters
    ----------
    n_samples : int
        Samples [-].
    sample_rate : float
        Sampling frequency [Hz].
    corner : float
        Corner frequency :math:`f_c` [Hz].
    rms : float
        RMS of the result (SI units of the channel).
    rng : numpy.random.Generator
        Source of the noise.

    Returns
    -------
    ndarray
        (n_samples,) noise (SI units of the channel).
    """
    white = rng.standard_normal(n_samples)
    spectrum = np.fft.rfft(white)
    freq = np.fft.rfftfreq(n_samples, 1.0 / sample_rate)
    spectrum *= 1.0 / np.sqrt(1.0 + (freq / corner) ** 2)
    spectrum[0] = 0.0
    out = np.fft.irfft(spectrum, n_samples)
    scale = np.sqrt(np.mean(out * out))
    return out * (rms / scale) if scale > 0.0 else out


def collapse_times(rate: float, modulation: float, mesh_frequency: float, duration: float,
                   rng: np.random.Generator, phase: float = 0.0) -> np.ndarray:
    r"""Return the times of the bubble collapses in ``[0, duration)`` [s], sorted.

    An inhomogeneous Poisson process of intensity

    .. math::
        \lambda(t) = \bar\lambda\,[1 + m\cos(2\pi f_m t + \phi)]

    (the cavities collapse as each tooth space opens to the delivery, once per mesh period;
    Battarra & Mucchi, *Measurement* 2018, on the collapse at the outlet opening), drawn by
    thinning: a homogeneous process of rate :math:`\bar\lambda(1 + m)` whose events are kept
    with probability :math:`\lambda(t)/(\bar\lambda(1+m))` (Lewis & Shedler, *Naval Res.
    Logist. Q.* 26, 1979). The expected count is :math:`\bar\lambda T` plus the partial
    mesh period's :math:`\bar\lambda m[\sin(2\pi f_m T + \phi) - \sin\phi]/(2\pi f_m)`.

    Parameters
    ----------
    rate : float
        Mean rate :math:`\bar\lambda` [1/s] (0: none).
    modulation : float
        Modulation depth :math:`m`, in [0, 1] [-].
    mesh_frequency : float
        Modulation frequency :math:`f_m` [Hz].
    duration : float
        Length of the record :math:`T` [s].
    rng : numpy.random.Generator
        Source of the process.
    phase : float
        Phase :math:`\phi` of the modulation at t = 0 [rad].

    Returns
    -------
    ndarray
        Collapse times [s].
    """
    if not 0.0 <= modulation <= 1.0:
        raise ValueError(f"modulation = {modulation!r}: must be in [0, 1]")
    if rate < 0.0 or duration < 0.0:
        raise ValueError(f"rate = {rate!r}, duration = {duration!r}: must be >= 0")
    peak = rate * (1.0 + modulation)
    count = rng.poisson(peak * duration)
    t = np.sort(rng.uniform(0.0, duration, count))
    keep = rng.uniform(0.0, 1.0 + modulation, count) < (
        1.0 + modulation * np.cos(2 * math.pi * mesh_frequency * t + phase))
    return t[keep]


def modal_response(sample_rate: float, modes: tuple[tuple[float, float, float], ...],
                   decay_lengths: float = 7.0) -> np.ndarray:
    r"""Return the impulse response of a set of modes, scaled to a unit peak [-].

    .. math::
        h(t) = \sum_j g_j\, e^{-\zeta_j\omega_j t}\sin(\omega_j\sqrt{1-\zeta_j^2}\,t),
        \qquad \omega_j = 2\pi f_j,

    the response of single-degree-of-freedom modes to a unit impulse (an impulse exciting a
    structure's resonances: Randall & Antoni, *MSSP* 25, 2011, §2 on the impulsive signals of
    faults). With one mode of :math:`\zeta \approx 0.7` it is a transducer's second-order low
    pass. The record lasts ``decay_lengths`` time constants :math:`1/(\zeta\omega)` of the
    slowest mode.

    Parameters
    ----------
    sample_rate : float
        Sampling frequency [Hz].
    modes : tuple of (float, float, float)
        ``(frequency [Hz], damping ratio [-], gain [-])`` of each mode.
    decay_lengths : float
        Length of the record in time constants of the slowest mode [-].

    Returns
    -------
    ndarray
        :math:`h` sampled at ``sample_rate``, :math:`\max|h| = 1` [-].
    """
    slowest = max(1.0 / (zeta * 2 * math.pi * f) for f, zeta, _ in modes)
    t = np.arange(int(math.ceil(decay_lengths * slowest * sample_rate)) + 1) / sample_rate
    h = np.zeros_like(t)
    for f, zeta, gain in modes:
        w = 2 * math.pi * f
        h += gain * np.exp(-zeta * w * t) * np.sin(w * math.sqrt(1.0 - zeta * zeta) * t)
    return h / np.max(np.abs(h))


def impulse_train_response(times: np.ndarray, amplitudes: np.ndarray, response: np.ndarray,
                           n_samples: int, sample_rate: float) -> np.ndarray:
    r"""Return :math:`\sum_i a_i h(t - t_i)` on ``n_samples`` samples [units of amplitudes].

    Each collapse is put on its nearest sample (10 µs at 100 kHz, a small fraction of the
    fastest mode's period) and the train is convolved with ``response`` by overlap-add
    (:func:`scipy.signal.oaconvolve`). ``times`` may start before 0 (by up to the response's
    length) so that the record begins already ringing, as a stationary process does.

    Parameters
    ----------
    times : ndarray
        Collapse times [s], in ``[-len(response)/sample_rate, n_samples/sample_rate)``.
    amplitudes : ndarray
        Amplitude of each collapse (SI units of the channel).
    response : ndarray
        Impulse response, sampled at ``sample_rate`` [-].
    n_samples : int
        Samples of the result [-].
    sample_rate : float
        Sampling frequency [Hz].

    Returns
    -------
    ndarray
        (n_samples,) response (units of amplitudes).
    """
    lead = response.size
    index = np.rint(np.asarray(times) * sample_rate).astype(np.int64) + lead
    inside = (index >= 0) & (index < n_samples + lead)
    train = np.bincount(index[inside], weights=np.asarray(amplitudes)[inside],
                        minlength=n_samples + lead)
    if not train.any():
        return np.zeros(n_samples)
    return oaconvolve(train, response)[lead:lead + n_samples]


# --- the levels of each sensor (docs/_synthetic_campaign_model.md, §4) ---

#: the speed and the pressure rise at which the channel levels below are stated
#: (1500 rpm [rad/s], 20 bar [Pa])
REFERENCE_SPEED = 50.0 * math.pi
REFERENCE_LOAD = 20.0e5


@dataclass(frozen=True)
class ChannelModel:
    r"""The levels of one sensor (docs/_synthetic_campaign_model.md, table of channels).

    Attributes
    ----------
    tone : float
        Mesh fundamental :math:`A_1` at the reference speed and load (SI units of the channel).
    tone_speed_exponent : float
        :math:`p` in :math:`A_k \propto (\omega/\omega_{ref})^p` [-].
    tone_order_exponent : float
        :math:`q` in :math:`A_k \propto k^{-q}` [-].
    bandwidth : float
        Highest tone frequency the sensor passes [Hz].
    floor : float
        Broadband floor RMS at the reference speed (SI units of the channel).
    floor_corner : float
        Corner of the floor's low-pass shape [Hz].
    modes : tuple
        ``(frequency [Hz], damping ratio [-], gain [-])`` rung by each collapse.
    impulse : float
        Median collapse peak at the developed onset, in floor RMS at the inception speed [-].
    """

    tone: float
    tone_speed_exponent: float
    tone_order_exponent: float
    bandwidth: float
    floor: float
    floor_corner: float
    modes: tuple[tuple[float, float, float], ...] = ()
    impulse: float = 0.0


#: floor RMS grows as (omega/omega_ref)^1.5 (flow-noise power ~ u^3) [-]
FLOOR_SPEED_EXPONENT = 1.5

CHANNEL_MODELS = {
    # casing modes near 8, 23 and 31 kHz, 1.5-2.5 % damping
    "acc": ChannelModel(3.0, 2.0, 2.0, 50e3, 1.0, 2e3,
                        ((8e3, 0.02, 0.6), (23e3, 0.015, 1.0), (31e3, 0.025, 0.8)), 6.0),
    # line and mounting modes; 30.5 kHz ~ the (1,1) transverse mode 1.84 c/(pi D) of a 25 mm
    # bore at c = 1300 m/s
    "hyd": ChannelModel(1500.0, 1.5, 2.0, 50e3, 300.0, 1e3,
                        ((5.2e3, 0.03, 0.5), (12.8e3, 0.02, 1.0), (30.5e3, 0.02, 0.6)), 6.0),
    # piezoresistive transducer: a second-order low pass near 5 kHz
    "p_in": ChannelModel(800.0, 1.0, 1.5, 5e3, 100.0, 500.0, ((5e3, 0.7, 1.0),), 6.0),
    # ripple ~ 2 % of the pressure rise at the reference point
    "p_out": ChannelModel(0.02 * REFERENCE_LOAD, 1.0, 1.5, 5e3, 1500.0, 500.0),
}



def tone_amplitudes(model: ChannelModel, speed: float, load: float, mesh_frequency: float,
                    sample_rate: float) -> np.ndarray:
    r"""Return :math:`A_k = A_1 (\Delta p/\Delta p_{ref})(\omega/\omega_{ref})^p k^{-q}` [SI].

    For the harmonics :math:`k f_m` up to the sensor bandwidth and 0.45 x the sample rate.

    Parameters
    ----------
    model : ChannelModel
        The sensor's levels.
    speed : float
        Driving-gear speed :math:`\omega` [rad/s].
    load : float
        Pressure rise :math:`\Delta p` [Pa].
    mesh_frequency : float
        :math:`f_m` [Hz].
    sample_rate : float
        Sampling frequency [Hz].

    Returns
    -------
    ndarray
        :math:`A_k`, k = 1..K (SI units of the channel).
    """
    top = min(model.bandwidth, 0.45 * sample_rate)
    k = np.arange(1, int(top // mesh_frequency) + 1)
    level = model.tone * (load / REFERENCE_LOAD) * (speed / REFERENCE_SPEED) ** (
        model.tone_speed_exponent)
    return level * k ** (-model.tone_order_exponent)


def floor_rms(model: ChannelModel, speed: float) -> float:
    r"""Return the floor RMS :math:`F_{ref}(\omega/\omega_{ref})^{1.5}` [SI units of the channel].

    Parameters
    ----------
    model : ChannelModel
        The sensor's levels.
    speed : float
        Driving-gear speed :math:`\omega` [rad/s].

    Returns
    -------
    float
        RMS of the broadband floor (SI units of the channel).
    """
    return model.floor * (speed / REFERENCE_SPEED) ** FLOOR_SPEED_EXPONENT


__all__ = ["CHANNEL_MODELS", "ChannelModel", "FLOOR_SPEED_EXPONENT", "REFERENCE_LOAD",
           "REFERENCE_SPEED", "coloured_noise", "collapse_times", "floor_rms",
           "impulse_train_response", "mesh_tones", "modal_response", "tone_amplitudes"]
