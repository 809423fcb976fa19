r"""The cavitation speed sweep (issue 12 item 4): the LP model over speeds at each inlet
pressure and oil temperature, with the speeds at which cavitation sets in and at which the
volumetric efficiency drops.

The operating point of each (inlet pressure, temperature) pair is one chain: its speeds run in
increasing order, each point started from the periodic state of the one before
(``run_lp(..., initial=)``, as :func:`gearpump.studies.efficiency.run_map` does), and the chains
are spread over processes (:mod:`gearpump.parallel`). The sweep uses the pump file's
``oil.cavitation_model``; where it is ``"none"`` (no gas, no vapour: nothing can cavitate) it
runs ``"dynamic"`` and says so in :attr:`SweepSetup.notes`.

Two speeds are read off each chain by the pure function :func:`onset_and_drop`:

- the **cavitation onset**: the first speed whose LP result has ``cavitating`` true (free gas
  above the LP model's threshold in a tooth space at its outlet-port opening);
- the **efficiency-drop speed**: the first speed above the speed of the maximum volumetric
  efficiency of the chain at which :math:`\eta_v < (1 - 0.01)\,\max\eta_v`. Below the speed of
  the maximum, :math:`\eta_v` is low because of leakage (a loss that is nearly independent of
  speed, hence a larger fraction of a slow pump's flow), not of filling: those speeds are not
  a drop.

A point whose LP run does not converge (:class:`~gearpump.errors.ConvergenceError`) is
recorded, not fatal: its values are NaN (``null`` in ``--json``), its message is kept in the
result's ``failed_points``, and the next speed of its chain starts from the last converged
state. Such a point is skipped by :func:`onset_and_drop`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from gearpump.budget import check_time
from gearpump.config.schema import PumpInput
from gearpump.errors import ConvergenceError, InputError
from gearpump.lp.cavitation import onset_and_drop  # re-exported: it was defined here

#: relative fall of eta_v below its maximum over a chain that marks the efficiency drop [-]
EFFICIENCY_DROP = 0.01

#: the cavitation model a sweep runs when the pump file's is "none" (no gas: no cavitation)
DEFAULT_SWEEP_MODEL = "dynamic"

#: values of one sweep point, read by name from the LP summary (issue 12 item 3)
POINT_KEYS = ("volumetric_efficiency", "flow_ratio_geometric", "min_pressure_pa",
              "peak_pressure_pa", "gas_volume_fraction_at_outlet_port", "cavitation_number",
              "cavitating", "point_wall_time_s", "cycles")

#: the LP summary's name of a point value, where it differs
_SUMMARY_NAMES = {"point_wall_time_s": "wall_time_s"}

_RPM = 2 * math.pi / 60


@dataclass(frozen=True)
class SweepSetup:
    """The pumps of a sweep, one per (inlet pressure, temperature) chain, before any speed.

    Attributes
    ----------
    pumps : tuple of tuple of PumpInput
        ``pumps[i][j]``: the pump at inlet pressure ``i`` and temperature ``j``.
    inlet_pressures : ndarray
        Absolute inlet pressures (ni,) [Pa].
    temperatures : ndarray
        Oil temperatures (nt,) [K].
    cavitation_model : str
        The cavitation model every point runs.
    notes : tuple of str
        What the sweep changed or cannot do, for the user (the CLI prints them on stderr).
    """

    pumps: tuple
    inlet_pressures: np.ndarray
    temperatures: np.ndarray
    cavitation_model: str
    notes: tuple


def _shown(values) -> str:
    return np.array2string(np.asarray(values, dtype=float), threshold=6, separator=", ")


def sweep_setup(pump: PumpInput, inlet_pressures=None, temperatures=None) -> SweepSetup:
    """The chains' pumps of a sweep (validated), and the notes for the user.

    An inlet pressure sets ``operating.inlet_pressure`` and, where the pump has a
    ``[suction]`` section, ``suction.tank_pressure`` too (the tank is then the inlet
    boundary). A temperature sets ``operating.temperature``: a named oil model follows it, a
    constant-property oil keeps its values (a note says so) and only the gas law sees it.

    Parameters
    ----------
    pump : PumpInput
        The validated pump.
    inlet_pressures : sequence of float, optional
        Absolute inlet pressures [Pa]; default the pump's own (its tank pressure where
        ``[suction]`` gives one).
    temperatures : sequence of float, optional
        Oil temperatures [K]; default the pump's ``operating.temperature``.

    Returns
    -------
    SweepSetup
        One pump per chain, the axes, the cavitation model and the notes.

    Raises
    ------
    InputError
        ``inlet_pressures_pa`` or ``temperatures_k`` outside the pump's valid ranges.
    """
    notes = []
    model = pump.oil.cavitation_model
    if model == "none":
        model = DEFAULT_SWEEP_MODEL
        notes.append(f'oil.cavitation_model is "none" (no gas, nothing cavitates): the sweep '
                     f'uses "{model}"')
        pump = pump.replace({"oil.cavitation_model": model})
    suction = pump.suction
    if inlet_pressures is None:
        own = suction.tank_pressure if suction is not None and suction.tank_pressure is not None \
            else pump.operating.inlet_pressure
        inlet_pressures = [own]
    if temperatures is None:
        temperatures = [pump.operating.temperature]
    else:
        temperatures = list(temperatures)
        if pump.oil.model == "constant":
            notes.append('the oil is "constant" (oil.model): its density, viscosity and bulk '
                         "modulus do not follow the temperature; only the gas law does. Name an "
                         'oil model (e.g. oil.model = "VG46") for oil properties that follow it')
    p_in = np.asarray(inlet_pressures, dtype=float)
    temps = np.asarray(temperatures, dtype=float)
    p_v, p_out = pump.oil.vapour_pressure, pump.operating.outlet_pressure
    if p_in.ndim != 1 or p_in.size == 0 or not np.all(np.isfinite(p_in)) \
            or np.any(p_in <= p_v) or np.any(p_in >= p_out):
        raise InputError("inlet_pressures_pa", _shown(p_in), "absolute inlet pressures must be "
                         f"finite, above the vapour pressure {p_v:.6g} Pa = {p_v / 1e5:.6g} bar "
                         f"(oil.vapour_pressure) and below the outlet pressure {p_out:.6g} Pa = "
                         f"{p_out / 1e5:.6g} bar")
    if suction is not None and np.any(p_in > 1e7):
        raise InputError("inlet_pressures_pa", _shown(p_in),
                         "with [suction] each is a tank pressure: at most 1e+07 Pa (100 bar)")
    if temps.ndim != 1 or temps.size == 0:
        raise InputError("temperatures_k", _shown(temps), "needs a 1-D sequence of temperatures in K")
    pumps = []
    for p in p_in:
        row = []
        for t in temps:
            update = {"operating.inlet_pressure": float(p), "operating.temperature": float(t)}
            if suction is not None:
                update["suction.tank_pressure"] = float(p)
            try:
                row.append(pump.replace(update))
            except InputError as exc:
                key = "temperatures_k" if "temperature" in exc.key else "inlet_pressures_pa"
                shown = _shown(temps if key == "temperatures_k" else p_in)
                raise InputError(key, shown, f"{exc.key} = {exc.value}: {exc.rule}") from None
        pumps.append(tuple(row))
    return SweepSetup(pumps=tuple(pumps), inlet_pressures=p_in, temperatures=temps,
                      cavitation_model=model, notes=tuple(notes))


# ----------------------------------------------------------------------------- points

def _point(pump: PumpInput, initial):
    """(values of one point, its frame-0 state pressures [Pa])."""
    from gearpump.studies.lp import run_lp

    lp = run_lp(pump, workers=1, initial=initial)
    s = lp.summary()
    values = {key: float(s[_SUMMARY_NAMES.get(key, key)]) for key in POINT_KEYS}
    return values, lp.solution.pressures[0].copy()


def failed_values() -> dict:
    """The values recorded for a point that did not converge.

    Returns
    -------
    dict
        Every key of :data:`POINT_KEYS` with NaN (``null`` in ``--json``).
    """
    return dict.fromkeys(POINT_KEYS, math.nan)


def run_chain(pump: PumpInput, speeds_rpm, on_point=None) -> list:
    """The speeds of one chain in turn, each started from the state of the last converged one.

    A :class:`~gearpump.errors.ConvergenceError` is recorded as ``(NaN values, its one-line
    message)``; anything else (a spent budget, an input refusal) ends the sweep.

    Parameters
    ----------
    pump : PumpInput
        The chain's pump (its inlet pressure and temperature set).
    speeds_rpm : sequence of float
        Increasing speeds [rpm].
    on_point : callable, optional
        Called with no argument after each point (a progress bar).

    Returns
    -------
    list of tuple
        ``(values, message)`` per speed: the :data:`POINT_KEYS` values (SI) and None, or NaN
        values and the refusal's line.
    """
    out, state = [], None
    for n in speeds_rpm:
        check_time("the cavitation sweep")
        point = pump.replace({"operating.speed": float(n) * _RPM})
        try:
            values, state = _point(point, state)
            out.append((values, None))
        except ConvergenceError as exc:
            out.append((failed_values(), exc.one_line()))
        if on_point is not None:
            on_point()
    return out


def _chain(job) -> list:
    """:func:`run_chain` of ``(pump, speeds)`` (a worker's job)."""
    return run_chain(*job)


def chain_segments(chains: int, speeds: int, workers: int) -> list:
    """Contiguous speed segments of every chain, so that ``workers`` processes have work.

    With at least as many chains as workers a chain is one segment (all its speeds warm-start
    in turn); with fewer, each chain is cut into ``workers // chains`` segments (at most one
    per speed), each started cold at its first speed and warm along the rest.

    Parameters
    ----------
    chains : int
        Number of (inlet pressure, temperature) chains [-].
    speeds : int
        Speeds per chain [-].
    workers : int
        Worker processes [-].

    Returns
    -------
    list of ndarray
        The speed indices [-] of each segment, in order.
    """
    count = max(1, min(workers // max(chains, 1), speeds))
    return [part for part in np.array_split(np.arange(speeds), count) if part.size]


def run_cavitation_sweep(pump: PumpInput, speeds_rpm, inlet_pressures=None, temperatures=None,
                         workers: int = 1, progress: bool = False):
    """The LP model over increasing speeds at each inlet pressure and temperature.

    The geometry tables are built (or read) first on ``workers`` processes; the chains
    (one per inlet pressure and temperature) then run on ``workers`` processes, their
    speeds in order with the warm start. With fewer chains than workers each chain is cut
    into contiguous speed segments (:func:`chain_segments`), so that a single chain still
    uses every worker.

    Parameters
    ----------
    pump : PumpInput
        The validated pump.
    speeds_rpm : sequence of float
        Increasing driving speeds [rpm].
    inlet_pressures : sequence of float, optional
        Absolute inlet (or, with ``[suction]``, tank) pressures [Pa]; default the pump's.
    temperatures : sequence of float, optional
        Oil temperatures [K]; default the pump's.
    workers : int
        Processes for the chains (1: in turn, in this process).
    progress : bool
        Show a progress bar on stderr (points when in this process, chains on a pool).

    Returns
    -------
    CavitationSweepResult
        The sweep on (inlet_pressure, temperature, speed).
    """
    from tqdm import tqdm

    from gearpump.lp.cache import check_cache_usable
    from gearpump.parallel import map_in_processes
    from gearpump.results.cavitation import CavitationSweepResult
    from gearpump.studies.efficiency import _prepare_tables

    t0 = time.perf_counter()
    speeds = np.asarray(speeds_rpm, dtype=float)
    setup = sweep_setup(pump, inlet_pressures, temperatures)
    chains = [p for row in setup.pumps for p in row]
    parts = chain_segments(len(chains), speeds.size, int(workers))
    jobs = [(p, speeds[part]) for p in chains for part in parts]
    check_time("the geometry tables of the cavitation sweep")
    _prepare_tables(setup.pumps[0][0], workers)
    if int(workers) <= 1 or len(jobs) <= 1:
        with tqdm(total=len(jobs) * speeds.size, disable=not progress, desc="cavitation sweep",
                  unit="point", leave=False) as bar:
            pieces = [run_chain(p, s, bar.update) for p, s in jobs]
    else:
        check_cache_usable()
        pieces = map_in_processes(_chain, jobs, min(int(workers), len(jobs)), progress=progress,
                                  desc="cavitation sweep", unit="segment" if len(parts) > 1 else "chain")
    done = [sum(pieces[c * len(parts):(c + 1) * len(parts)], []) for c in range(len(chains))]
    ni, nt, ns = setup.inlet_pressures.size, setup.temperatures.size, speeds.size
    grids = {key: np.array([[v[key] for v, _ in chain] for chain in done],
                           dtype=float).reshape(ni, nt, ns) for key in POINT_KEYS}
    failed = [{"inlet_pressure_pa": float(setup.inlet_pressures[c // nt]),
               "temperature_k": float(setup.temperatures[c % nt]),
               "speed_rpm": float(speeds[k]), "error": message}
              for c, chain in enumerate(done) for k, (_, message) in enumerate(chain)
              if message is not None]
    onset, drop = onset_and_drop(speeds, grids["cavitating"], grids["volumetric_efficiency"])
    return CavitationSweepResult.build(pump.pump.name, setup, speeds, grids, onset, drop, failed,
                                       time.perf_counter() - t0, pump.operating.outlet_pressure,
                                       pump.kinematics.angular_step, EFFICIENCY_DROP)


__all__ = ["DEFAULT_SWEEP_MODEL", "EFFICIENCY_DROP", "POINT_KEYS", "SweepSetup", "failed_values",
           "chain_segments", "onset_and_drop", "run_cavitation_sweep", "run_chain",
           "sweep_setup"]
