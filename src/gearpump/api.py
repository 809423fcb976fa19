"""The Python API of gearpump: one function per analysis, each returning a result object.

>>> import gearpump as gp
>>> pump = gp.load_pump("examples/ch3_table6.toml")                  # validated, frozen
>>> pump2 = pump.replace({"operating.speed": "1500 rpm"})           # same rules as --set
>>> lp = gp.run_lp(pump2)
>>> loads = gp.run_loads(lp, method="CM")                            # no second LP solve
>>> fig = lp.plot()                                                  # a Figure; no backend set

Every result follows one protocol (:mod:`gearpump.results.protocol`): ``summary()`` is the
dict that the matching ``gearpump COMMAND --json`` prints (less ``"files"``), ``to_xarray()``,
``save(path)`` (``.nc`` or ``.json``, atomic), ``Cls.load(path)`` and ``plot(ax=None)``.

Units: SI everywhere (m, Pa, Pa s, N, rad/s); an argument whose name ends in ``_rpm`` is in
revolutions per minute. A bad input raises :class:`gearpump.errors.InputError` naming the
argument (or pump-file key), the value and the rule; the CLI prints the same line.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from gearpump.errors import InputError

if TYPE_CHECKING:
    from gearpump.config.schema import PumpInput
    from gearpump.results.bearing import BearingResult
    from gearpump.results.cavitation import CavitationSweepResult
    from gearpump.results.detection import CavitationDetectionResult
    from gearpump.results.drag import DragFitResult
    from gearpump.results.dynamics import ModalResult, SweepResult
    from gearpump.results.efficiency_map import EfficiencyMapResult
    from gearpump.results.geometry import GeometryResult
    from gearpump.results.loads import LoadsResult
    from gearpump.results.lp import LPResult
    from gearpump.results.micromotion import MicromotionResult
    from gearpump.results.validation import ValidationResult

RPM = 2 * math.pi / 60          # rad/s per rpm
LOAD_METHODS = ("CM", "PM1", "PM2")

#: most speeds, outlet pressures and operating points one sweep may ask for [-]
MAX_SPEEDS = 5000
MAX_PRESSURES = 200
MAX_POINTS = 20000
MAX_SPEED_RPM = 30000.0
MAX_OUTLET_PRESSURE = 2000e5    # [Pa]
#: most LP points of one efficiency map, and viscosities on its third axis [-]
MAX_MAP_POINTS = 2000
MAX_VISCOSITIES = 20

#: plausible ranges of the journal-bearing inputs, SI (low, high, as shown in the message)
BEARING_BOUNDS = {"diameter": (1e-3, 2.0, "[1 mm, 2 m]"),
                  "viscosity": (1e-4, 100.0, "[0.1, 1e5] mPa*s"),
                  "speed": (RPM, 30000 * RPM, "[1, 30000] rpm"),
                  "load": (0.0, 1e8, "(0, 100] MN")}
BEARING_INPUTS = ("diameter", "length", "radial_clearance", "viscosity", "speed", "load")


def _pump_keys(func):
    """Wrap ``func`` so that the core's refusals show under pump-file keys.

    :func:`gearpump.studies.inputs.edge_keys`: ``gears.backlash = ...``, not ``backlash``.
    """
    @functools.wraps(func)
    def wrapper(*args, **kwargs):
        from gearpump.studies.inputs import PUMP_KEYS, edge_keys

        with edge_keys(PUMP_KEYS):
            return func(*args, **kwargs)
    return wrapper


# ----------------------------------------------------------------------------- inputs

def load_pump(path: str | Path, overrides: Iterable[str] = ()) -> PumpInput:
    """Read, validate and freeze a TOML pump file.

    Parameters
    ----------
    path : str or Path
        The pump file (every dimensional value with its unit, e.g. ``"40 mm"``).
    overrides : iterable of str
        ``"dotted.key=value"`` strings, exactly as ``--set`` takes them.

    Returns
    -------
    PumpInput
        Frozen; change it with :meth:`PumpInput.replace`.
    """
    from gearpump.config import load_pump_file

    return load_pump_file(path, overrides=overrides)


@_pump_keys
def check_pump(pump: PumpInput):
    """Check a pump: derived quantities and warnings, no analysis (``gearpump check``).

    Parameters
    ----------
    pump : PumpInput
        The validated pump.

    Returns
    -------
    CheckReport
        ``to_dict()`` is the dict ``gearpump check --json`` prints.
    """
    from gearpump.studies.geometry import check_pump as check

    return check(pump)


# ----------------------------------------------------------------------------- geometry, LP

@_pump_keys
def run_geometry(pump: PumpInput, progress: bool = False) -> GeometryResult:
    """Compute the gear-pair geometry and the kinematics over a revolution (thesis §3.2-3.3).

    Parameters
    ----------
    pump : PumpInput
        The validated pump (``kinematics.angular_step`` [rad] sets the resolution).
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    GeometryResult
        ``result.kinematics`` is the :class:`~gearpump.results.kinematics.KinematicsResult`:
        tooth-space volumes [m^3], kinematic flow [m^3/s] and trapped volume [m^3] against the
        driving-gear angle [rad].
    """
    from gearpump.studies.geometry import run_geometry as run

    return run(pump, progress=progress)


@_pump_keys
def run_lp(pump: PumpInput, use_cache: bool = True, progress: bool = False,
           workers: int = 1) -> LPResult:
    """Solve the lumped-parameter fluid model at the pump's operating point (thesis §3.5-3.7).

    Parameters
    ----------
    pump : PumpInput
        The validated pump (operating point, clearances, oil, LP settings).
    use_cache : bool
        Read the geometry tables from ``$GEARPUMP_CACHE`` when present.
    progress : bool
        Show progress bars on stderr.
    workers : int
        Processes that build the geometry tables when they are not cached (1: none; the CLI
        uses every core).

    Returns
    -------
    LPResult
        Tooth-space pressures [Pa], delivery flow [m^3/s], volumetric efficiency [-] and
        ripple [Pa]; it keeps the periodic solution, so :func:`run_loads` needs no second solve.

    Raises
    ------
    ConvergenceError
        When no finite periodic state is found.
    """
    from gearpump.studies.efficiency import add_efficiency
    from gearpump.studies.lp import run_lp as run

    return add_efficiency(run(pump, progress=progress, use_cache=use_cache, workers=workers))


def run_efficiency(lp: LPResult) -> dict:
    """Compute the shaft torque, its budget and the efficiencies of an LP result.

    :func:`run_lp` already adds them to its result's summary; this returns them alone.

    Parameters
    ----------
    lp : LPResult
        A result of :func:`run_lp` in this session (it keeps its LP solution).

    Returns
    -------
    dict
        ``shaft_torque_nm`` [N m], ``hydromechanical_efficiency`` [-] (ISO 4409, the
        displacement the LP summary reports), ``overall_efficiency`` [-] (η_v η_hm) and
        ``torque_budget_nm`` (pressure, tip_shear, face_shear, bearings, mesh_friction, drag
        [N m], at the driving shaft), with the bearing eccentricity ratios [-].
    """
    from gearpump.studies.efficiency import efficiency

    if getattr(lp, "solution", None) is None or getattr(lp, "pump", None) is None:
        raise InputError("lp", type(lp).__name__, "holds no LP solution (a loaded result?); "
                         "pass the result of gearpump.run_lp(pump)")
    return efficiency(lp)


def run_map(pump: PumpInput, speeds_rpm: Sequence[float],
            outlet_pressures_pa: Sequence[float], viscosities: Sequence[float] | None = None,
            workers: int = 1, progress: bool = False) -> EfficiencyMapResult:
    """Run the LP model and the shaft torque over speeds x outlet pressures: an efficiency map.

    Parameters
    ----------
    pump : PumpInput
        The validated pump.
    speeds_rpm : sequence of float
        Driving speeds [rpm].
    outlet_pressures_pa : sequence of float
        Absolute outlet pressures [Pa], each above the inlet pressure.
    viscosities : sequence of float, optional
        Dynamic viscosities [Pa s] of a constant-property oil, a third axis of the map.
    workers : int
        Processes for the points (1: in turn, in this process; the CLI uses every core).
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    EfficiencyMapResult
        η_v, η_hm, η_t [-] and the shaft torque [N m] with its budget on (speed, outlet
        pressure, and viscosity when given).
    """
    from gearpump.studies.efficiency import run_map as run

    speeds = _checked_speeds(speeds_rpm, "speeds_rpm")
    pressures = _checked_pressures(outlet_pressures_pa, pump.operating.inlet_pressure)
    visc = None
    if viscosities is not None:
        visc = np.atleast_1d(np.asarray(viscosities, dtype=float))
        if (visc.ndim != 1 or visc.size == 0 or visc.size > MAX_VISCOSITIES
                or not np.all(np.isfinite(visc)) or np.any(visc < 1e-4) or np.any(visc > 100.0)):
            raise InputError("viscosities", _shown(viscosities), f"needs 1 to {MAX_VISCOSITIES} "
                             "dynamic viscosities in [1e-4, 100] Pa s")
    points = speeds.size * pressures.size * (1 if visc is None else visc.size)
    if points > MAX_MAP_POINTS:
        raise InputError("speeds_rpm", f"{speeds.size} speeds", f"with {pressures.size} pressures"
                         f" makes {points} LP points; at most {MAX_MAP_POINTS}")
    return run(pump, speeds, pressures, visc, workers=workers, progress=progress)


#: most inlet pressures and temperatures of one cavitation sweep [-]
MAX_SWEEP_AXIS = 20


def run_cavitation_sweep(pump: PumpInput, speeds_rpm: Sequence[float],
                         inlet_pressures_pa: Sequence[float] | None = None,
                         temperatures_k: Sequence[float] | None = None, workers: int = 1,
                         progress: bool = False) -> CavitationSweepResult:
    """Run the cavitation speed sweep: the LP model over speeds, inlet pressures, temperatures.

    Where cavitation sets in and where the volumetric efficiency drops (issue 12 item 4).

    The cavitation model is the pump's ``oil.cavitation_model``; where it is "none" the sweep
    runs "dynamic" (``result.notes`` says so, the summary's ``cavitation_model`` holds it).

    Parameters
    ----------
    pump : PumpInput
        The validated pump.
    speeds_rpm : sequence of float
        Strictly increasing driving speeds [rpm].
    inlet_pressures_pa : sequence of float, optional
        Absolute inlet pressures [Pa] (with ``[suction]``: tank pressures); default the pump's.
    temperatures_k : sequence of float, optional
        Oil temperatures [K]; default the pump's (a constant-property oil keeps its values).
    workers : int
        Processes for the (inlet pressure, temperature) chains (1: in this process).
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    CavitationSweepResult
        η_v, flow ratio, lowest and highest pressures [Pa], outlet-port gas fraction and
        cavitation number [-] on (inlet pressure, temperature, speed); onset and
        efficiency-drop speeds [rpm] on (inlet pressure, temperature).
    """
    from gearpump.studies.cavitation import run_cavitation_sweep as run

    speeds = _checked_speeds(speeds_rpm, "speeds_rpm")
    if speeds.size > 1 and not np.all(np.diff(speeds) > 0):
        raise InputError("speeds_rpm", _shown(speeds_rpm), "speeds must be strictly increasing "
                         "(each point starts from the one before)")
    axes = []
    for key, values in (("inlet_pressures_pa", inlet_pressures_pa),
                        ("temperatures_k", temperatures_k)):
        if values is None:
            axes.append(None)
            continue
        arr = np.atleast_1d(np.asarray(values, dtype=float))
        if arr.ndim != 1 or not 1 <= arr.size <= MAX_SWEEP_AXIS or not np.all(np.isfinite(arr)) \
                or np.any(arr <= 0):
            raise InputError(key, _shown(values), f"needs 1 to {MAX_SWEEP_AXIS} finite values > 0 "
                             f"({'absolute pressures in Pa' if key[0] == 'i' else 'temperatures in K'})")
        axes.append(arr)
    points = speeds.size * int(np.prod([1 if a is None else a.size for a in axes]))
    if points > MAX_MAP_POINTS:
        raise InputError("speeds_rpm", f"{speeds.size} speeds", f"with the inlet pressures and "
                         f"temperatures makes {points} LP points; at most {MAX_MAP_POINTS}")
    return run(pump, speeds, axes[0], axes[1], workers=workers, progress=progress)


@_pump_keys
def run_loads(lp: LPResult, method: str = "CM") -> LoadsResult:
    """Compute the pressure force and torque on both gears from an LP result (thesis §3.4.4).

    The forces are normalised by ``2 r_a dp b`` and the torques by ``b dp (r_a^2 - r_f^2) / 2``
    (thesis Eqns 68-69).

    Parameters
    ----------
    lp : LPResult
        A result of :func:`run_lp` or :func:`run_micromotion` in this session (a result
        loaded from a file holds no LP solution).
    method : {"CM", "PM1", "PM2"}
        CM: control-volume pressures on their own flanks; PM1: the mesh ignored; PM2: the mesh
        only while two contacts trap a volume.

    Returns
    -------
    LoadsResult
        Force [N], torque [N m], axial force [N] and tilting torque [N m] per gear and frame.
    """
    from gearpump.loads.pressure_methods import gear_loads
    from gearpump.results.loads import LoadsResult
    from gearpump.studies.inputs import gear_pair

    if method not in LOAD_METHODS:
        raise InputError("method", method, "must be one of " + ", ".join(LOAD_METHODS))
    sol, pump = getattr(lp, "solution", None), getattr(lp, "pump", None)
    if sol is None or pump is None:
        raise InputError("lp", type(lp).__name__, "holds no LP solution (a loaded result?); "
                         "pass the result of gearpump.run_lp(pump)")
    pair = gear_pair(pump.gears)
    eta = pump.lp.hydromechanical_efficiency
    return LoadsResult.from_loads(gear_loads(sol, pair, method, eta), sol, pair, pump)


@_pump_keys
def run_micromotion(pump: PumpInput, use_cache: bool = True,
                    progress: bool = False, workers: int = 1) -> MicromotionResult:
    """Solve the LP model coupled with the gear-centre motion on the journal bearings.

    Parameters
    ----------
    pump : PumpInput
        The validated pump, with a ``[bearings]`` section (diameter, length, clearance [m]).
    use_cache : bool
        Read the geometry tables from ``$GEARPUMP_CACHE`` when present.
    progress : bool
        Show progress bars on stderr.
    workers : int
        Processes that build the geometry tables when they are not cached (1: none).

    Returns
    -------
    MicromotionResult
        The LP result of the coupled solution, with the gear-centre offsets [m], bearing
        eccentricity ratios [-], minimum film thickness [m] and tip clearances [m].
    """
    from gearpump.studies.micromotion import run_micromotion as run

    return run(pump, progress=progress, use_cache=use_cache, workers=workers).result


@_pump_keys
def run_validation(pump: PumpInput, tests_path: str | Path, micromotion: bool = False,
                   workers: int = 1, progress: bool = False) -> ValidationResult:
    """Compare predicted and measured volumetric efficiency for each row of a test CSV.

    Parameters
    ----------
    pump : PumpInput
        The nominal pump; each row sets its clearances [m], speed, pressure and temperature.
    tests_path : str or Path
        CSV with units in the headers (see ``gearpump validate --help``).
    micromotion : bool
        Couple the gear micromotion in every prediction.
    workers : int
        Worker processes (1: the rows in turn, in this process).
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    ValidationResult
        Errors (predicted - measured) [-] and the sensitivity of eta_v to each clearance [1/m].
    """
    from gearpump.studies.validation import pumps_for_rows, read_tests
    from gearpump.studies.validation import run_validation as run

    pumps_for_rows(pump, read_tests(tests_path), tests_path)   # refuse a bad table before any work
    return run(pump, tests_path, micromotion=micromotion, progress=progress, workers=workers)


@_pump_keys
def fit_drag(pump: PumpInput, tests_path: str | Path) -> DragFitResult:
    """Fit the drag law ``c = a1 w^-a2 + a3`` [N s/m] to performance tests (thesis Eqns 16-18).

    Parameters
    ----------
    pump : PumpInput
        The pump (base radii [m] and displacement of its gears).
    tests_path : str or Path
        CSV: speed, delta_p, torque, and optionally flow with volumetric_efficiency.

    Returns
    -------
    DragFitResult
        ``a1`` [N s/m], ``a2`` [-], ``a3`` [N s/m] with standard errors, and the data.
    """
    from gearpump.studies.drag import fit_drag as fit

    return fit(pump, tests_path)


# ----------------------------------------------------------------------------- Chapter 2

@_pump_keys
def run_modal(pump: PumpInput, speeds_rpm: Sequence[float] | None = None) -> ModalResult:
    """Compute the modes of the linearised 6-DOF model at the operating point (thesis ch. 2).

    Parameters
    ----------
    pump : PumpInput
        The validated pump with its ``[dynamics]`` section.
    speeds_rpm : sequence of float, optional
        Speeds [rpm] of the Campbell diagram (default 500-6000 rpm, 56 points).

    Returns
    -------
    ModalResult
        Natural frequencies [Hz], mode shapes, mesh participation [-] and the Campbell data.
    """
    from gearpump.studies.dynamics import run_modal as run

    if speeds_rpm is not None:
        speeds_rpm = _checked_speeds(speeds_rpm, "speeds_rpm")
    return run(pump, speeds_rpm=speeds_rpm)


@_pump_keys
def run_dynamics(pump: PumpInput, speeds_rpm: Sequence[float] | None = None,
                 outlet_pressures_pa: Sequence[float] | None = None, trap: str | None = None,
                 progress: bool = False) -> SweepResult:
    """Run the Chapter 2 forced response over speeds x outlet pressures.

    Parameters
    ----------
    pump : PumpInput
        The validated pump with its ``[dynamics]`` section.
    speeds_rpm : sequence of float, optional
        Driving speeds [rpm]; default the pump file's speed.
    outlet_pressures_pa : sequence of float, optional
        Absolute outlet pressures [Pa], each above the inlet pressure; default the pump file's.
    trap : str, optional
        ``"none"`` or a trap case of the pump file (``"W"``, ``"M"``, ``"T"``).
    progress : bool
        Show a progress bar on stderr.

    Returns
    -------
    SweepResult
        Mesh-force and bearing-force RMS [N], DTE RMS [m] and convergence per point.
    """
    from gearpump.studies.dynamics import run_sweep

    op = pump.operating
    given = speeds_rpm is not None
    speeds = (_checked_speeds(speeds_rpm, "speeds_rpm") if given
              else np.array([op.speed / RPM]))
    pressures = (_checked_pressures(outlet_pressures_pa, op.inlet_pressure)
                 if outlet_pressures_pa is not None else np.array([op.outlet_pressure]))
    if speeds.size * pressures.size > MAX_POINTS:
        raise InputError("speeds_rpm", f"{speeds.size} speeds", f"with {pressures.size} pressures "
                         f"makes {speeds.size * pressures.size} points; at most {MAX_POINTS}")
    return run_sweep(pump, speeds, pressures, trap=trap, progress=progress,
                     speed_key="speeds_rpm" if given else "operating.speed", trap_key="trap")


def _checked_speeds(values, key: str) -> np.ndarray:
    speeds = np.atleast_1d(np.asarray(values, dtype=float))
    if speeds.ndim != 1 or speeds.size == 0:
        raise InputError(key, _shown(values), "needs a 1-D sequence of speeds in rpm")
    if speeds.size > MAX_SPEEDS:
        raise InputError(key, _shown(values), f"asks for {speeds.size} speeds; at most {MAX_SPEEDS}")
    if not np.all(np.isfinite(speeds)) or np.any(speeds <= 0) or np.any(speeds > MAX_SPEED_RPM):
        raise InputError(key, _shown(values), f"speeds must be finite, > 0 and at most "
                         f"{MAX_SPEED_RPM:g} rpm")
    return speeds


def _checked_pressures(values, inlet: float) -> np.ndarray:
    key = "outlet_pressures_pa"
    p = np.atleast_1d(np.asarray(values, dtype=float))
    if p.ndim != 1 or p.size == 0:
        raise InputError(key, _shown(values), "needs a 1-D sequence of absolute pressures in Pa")
    if p.size > MAX_PRESSURES:
        raise InputError(key, _shown(values), f"lists {p.size} pressures; at most {MAX_PRESSURES}")
    if not np.all(np.isfinite(p)) or np.any(p > MAX_OUTLET_PRESSURE):
        raise InputError(key, _shown(values), "outlet pressures must be finite and at most 2000 bar")
    if np.any(p <= inlet):
        raise InputError(key, _shown(values), "outlet pressures (absolute) must exceed the inlet "
                         f"pressure {inlet:.6g} Pa")
    return p


def _shown(values) -> str:
    text = np.array2string(np.asarray(values), threshold=6, separator=", ")
    return text if len(text) < 120 else text[:117] + "..."


# ----------------------------------------------------------------------------- bearings

def run_bearing(diameter: float, length: float, radial_clearance: float, viscosity: float,
                speed_rpm: float, load: float) -> BearingResult:
    """Solve a finite plain journal bearing under a steady load.

    Finite-difference Reynolds equation over a 360 deg film with Reynolds cavitation; the
    stiffness and damping are its linearisation at the equilibrium.

    Parameters
    ----------
    diameter, length, radial_clearance : float
        Journal diameter D [m], bearing length L [m], radial clearance C [m].
    viscosity : float
        Dynamic viscosity [Pa s].
    speed_rpm : float
        Journal speed [rpm].
    load : float
        Steady load W [N].

    Returns
    -------
    BearingResult
        Eccentricity ratio [-], attitude angle, minimum film thickness [m], Sommerfeld
        number [-], stiffness [N/m] and damping [N s/m] in the load frame.
    """
    values = {"diameter": diameter, "length": length, "radial_clearance": radial_clearance,
              "viscosity": viscosity, "speed": _number("speed_rpm", speed_rpm) * RPM, "load": load}
    keys = {name: name for name in values} | {"speed": "speed_rpm"}
    shown = dict(values, speed=speed_rpm)
    return solve_journal_bearing(values, shown, keys)


def _number(key: str, value) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise InputError(key, repr(value), "must be a number in SI units (speed in rpm)")
    return float(value)


def solve_journal_bearing(values: dict, shown: dict, keys: dict) -> BearingResult:
    """Check the SI ``values`` of :data:`BEARING_INPUTS` and solve the bearing.

    A refusal names ``keys[name]`` and ``shown[name]`` (the CLI passes its flags and the text
    typed, :func:`run_bearing` its argument names and values).
    """
    from gearpump.bearings.journal import JournalBearing, solve_bearing
    from gearpump.results.bearing import BearingResult

    si = {}
    for name in BEARING_INPUTS:
        value = _number(keys[name], values[name])
        if not (math.isfinite(value) and value > 0):
            raise InputError(keys[name], shown[name], "must be > 0")
        si[name] = value
    for name, (low, high, text) in BEARING_BOUNDS.items():
        if not low <= si[name] <= high:
            raise InputError(keys[name], shown[name], f"must lie in {text}")
    key, value = keys["radial_clearance"], shown["radial_clearance"]
    if si["radial_clearance"] >= 0.05 * si["diameter"]:
        raise InputError(key, value, "must be below 5 % of the diameter (a thin film)")
    if si["radial_clearance"] < 1e-5 * si["diameter"]:
        raise InputError(key, value, "must be at least 1e-5 x the diameter")
    ratio = si["length"] / si["diameter"]
    if not 0.05 <= ratio <= 5.0:
        raise InputError(keys["length"], shown["length"], f"L/D = {ratio:.4g} must lie in [0.05, "
                         "5] (the range of the Reynolds solver and of its corrected closed forms)")
    bearing = JournalBearing(si["diameter"], si["length"], si["radial_clearance"], si["viscosity"])
    try:
        point = solve_bearing(bearing, si["speed"], si["load"])
    except ValueError:
        raise InputError(keys["load"], shown["load"], "is too high for this bearing: the film "
                         "would need an eccentricity ratio above 0.985; raise the speed, the size "
                         "or the viscosity") from None
    return BearingResult(bearing=bearing, point=point)


# ----------------------------------------------------------------------------- files

def detect_cavitation(campaign: str | Path, reference: str | Path | None = None,
                      band_hz: tuple[float, float] | None = None, workers: int = 1,
                      model: str = "off", progress: bool = False,
                      settings=None) -> CavitationDetectionResult:
    """Detect the cavitation onset of every channel of a measured speed sweep (issue 13).

    The procedure of docs/cavitation-detection.md: Welch spectra, the band of each channel
    (the user's, else above the mesh harmonics where the kurtogram is highest), the zero-phase
    band RMS and kurtosis, their change point against speed and against the cavitation
    number with a confidence interval, the efficiency drop from the measured flows, the lead,
    and the intensity index against a reference campaign.

    Parameters
    ----------
    campaign : str or Path
        The campaign manifest (TOML; its format in docs/cavitation-detection.md).
    reference : str or Path, optional
        A reference campaign with the same channels (e.g. the prototype built not to cavitate).
    band_hz : tuple of float, optional
        (low, high) band of every channel [Hz]; default chosen per channel from the data.
    workers : int
        Processes over the runs (1: in this process).
    model : str
        ``"on"``, ``"auto"`` (when the pump file names a cavitation model) or ``"off"``: the LP
        cavitation sweep beside the measurement.
    progress : bool
        Show progress bars on stderr.
    settings : gearpump.studies.detection.DetectionSettings, optional
        The procedure's settings (``band_hz`` overrides its band).

    Returns
    -------
    CavitationDetectionResult
        Its ``summary()`` is the ``--json`` dict (``onset_speed_rpm`` per channel, ...).
    """
    from dataclasses import replace

    from gearpump.studies.detection import DetectionSettings
    from gearpump.studies.detection import detect_cavitation as detect

    if model not in ("on", "auto", "off"):
        raise InputError("model", model, 'must be "on", "auto" or "off"')
    settings = settings or DetectionSettings()
    if band_hz is not None:
        low, high = (float(v) for v in band_hz)
        if not (math.isfinite(low) and math.isfinite(high) and 0 < low < high):
            raise InputError("band_hz", _shown(band_hz), "needs finite 0 < low < high [Hz]")
        settings = replace(settings, band=(low, high))
    return detect(campaign, reference, settings, workers=workers, progress=progress,
                  model=model)


def synthesize_campaign(outdir: str | Path, pump_path: str | Path, onset_speed: float,
                        speeds: Sequence[float], temperatures: Sequence[float],
                        inlet_pressure: float = 1.0e5, outlet_pressure: float = 21.0e5,
                        duration: float = 2.0, sample_rate: float = 100e3, noise: float = 0.05,
                        cavitating: bool = True, seed: int = 1, formats=("wav",),
                        workers: int = 1, progress: bool = False) -> dict:
    """Write a synthetic cavitation campaign with a known onset (issue 13 item 6; SI inputs).

    Parameters
    ----------
    outdir : str or Path
        Folder to write into.
    pump_path : str or Path
        Pump file whose gears and oil the signals follow.
    onset_speed : float
        Inception speed at the first temperature and ``inlet_pressure`` [rad/s].
    speeds : sequence of float
        Run speeds [rad/s].
    temperatures : sequence of float
        Oil temperatures [K]; each with every speed.
    inlet_pressure, outlet_pressure : float
        Absolute pressures [Pa].
    duration : float
        Length of each run [s].
    sample_rate : float
        [Hz].
    noise : float
        Sensor noise as a fraction of each channel's floor [-].
    cavitating : bool
        False: the prototype built not to cavitate.
    seed : int
        Random seed.
    formats : sequence of str
        Any of ``wav``, ``csv``, ``h5``, ``tdms``, ``uff``.
    workers : int
        Processes over the runs.
    progress : bool
        Show a progress bar.

    Returns
    -------
    dict
        The truth (inception and developed speeds per temperature [rpm]) and the manifests.
    """
    from gearpump.detection.synthetic import CampaignSpec
    from gearpump.studies.synthesis import write_synthetic_campaign

    spec = CampaignSpec(onset_speed=float(onset_speed), speeds=tuple(float(v) for v in speeds),
                        temperatures=tuple(float(t) for t in temperatures),
                        inlet_pressure=float(inlet_pressure),
                        outlet_pressure=float(outlet_pressure), duration=float(duration),
                        sample_rate=float(sample_rate), noise=float(noise),
                        cavitating=bool(cavitating), seed=int(seed))
    return write_synthetic_campaign(outdir, pump_path, spec, formats=formats, workers=workers,
                                    progress=progress)


def load_result(path: str | Path):
    """Load any result saved by ``result.save(path)``, as an object of its own class."""
    import json

    import xarray as xr

    from gearpump.results import protocol

    path = Path(path)
    if path.suffix.lower() == ".json":
        try:
            name = json.loads(path.read_text(encoding="utf-8")).get(protocol.CLASS_ATTR)
        except (OSError, ValueError, AttributeError) as exc:
            raise InputError("FILE", str(path), f"is not a saved gearpump result ({exc})") from None
    else:
        try:
            with xr.open_dataset(path, engine="h5netcdf") as ds:
                name = ds.attrs.get(protocol.CLASS_ATTR)
        except (OSError, ValueError) as exc:
            raise InputError("FILE", str(path), f"is not a NetCDF result ({exc})") from None
    classes = result_classes()
    if name not in classes:
        raise InputError("FILE", str(path), "names no gearpump result class; load it with "
                         "the class, e.g. gearpump.LPResult.load(path)")
    return classes[name].load(path)


def result_classes() -> dict:
    """Return every result class of the protocol, by name."""
    from gearpump.results.bearing import BearingResult
    from gearpump.results.cavitation import CavitationSweepResult
    from gearpump.results.detection import CavitationDetectionResult
    from gearpump.results.drag import DragFitResult
    from gearpump.results.dynamics import ModalResult, SweepResult
    from gearpump.results.efficiency_map import EfficiencyMapResult
    from gearpump.results.geometry import GeometryResult
    from gearpump.results.kinematics import KinematicsResult
    from gearpump.results.loads import LoadsResult
    from gearpump.results.lp import LPResult
    from gearpump.results.micromotion import MicromotionResult
    from gearpump.results.study import OptimisationResult, StudyResult
    from gearpump.results.validation import ValidationResult

    return {cls.__name__: cls for cls in (StudyResult, OptimisationResult,
        GeometryResult, KinematicsResult, ModalResult, SweepResult, LPResult, LoadsResult,
        MicromotionResult, BearingResult, ValidationResult, DragFitResult, EfficiencyMapResult,
        CavitationSweepResult, CavitationDetectionResult)}
