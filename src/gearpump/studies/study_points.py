"""The points of a study: expansion, content hash, and the analysis each point runs.

- :func:`expand_points` turns a :class:`~gearpump.config.study.StudyInput` into its points:
  the ``[sample]`` design (rows) times the ``[grid]`` (a full factorial), each a validated pump.
  Every point is built before any runs, so one invalid point refuses the study naming the key
  and the point.
- :func:`point_key` is the content hash of a point: SHA-256 of the canonical JSON of the
  resolved pump (SI, every section; the file's path and the identification texts left out),
  the analysis, its options and the package version. Two points that would compute the same
  thing share a key, whatever file or study they came from.
- :func:`evaluate_point` runs one point's analysis in a worker and returns its record:
  ``outputs`` (the summary of the analysis, nested keys joined with dots, numbers and
  strings), ``timing`` (wall times, kept apart because they differ run to run), or the error
  of a failed point.
"""

from __future__ import annotations

import hashlib
import json
import math
import re
import time
from dataclasses import dataclass

import numpy as np

from gearpump._version import __version__
from gearpump.config.schema import PumpInput
from gearpump.config.study import StudyInput, sample_rows
from gearpump.errors import InputError

__all__ = ["STUDY_KEYS", "StudyPoint", "apply_updates", "design_rows", "evaluate_point", "expand_points",
           "flatten_summary", "point_key", "value_at"]

#: version of the hashed payload's layout (bump it when the payload changes shape)
KEY_FORMAT = 1

#: argument of the numerics' designs, indices and optimiser -> the study-file key behind it
#: (their refusals are shown under these names; tests/unit/test_inputs_adapter.py checks that
#: every field a core refusal names has one here or in ``studies.inputs``)
STUDY_KEYS: dict[str, str] = {
    **dict.fromkeys(("a", "b", "c", "kind", "truncate", "distributions", "names", "u",
                     "unit_points_or_points"), "sample"),
    "n": "sample.n", "seed": "sample.seed", "levels": "sample.levels",
    "second_order": "sample.second_order", "method": "sample.method",
    **dict.fromkeys(("bounds", "name", "low", "high", "step"), "optimise.parameters"),
    **dict.fromkeys(("objectives", "sense", "senses", "weights"), "optimise.objectives"),
    "sampler": "optimise.sampler",
    **dict.fromkeys(("evaluate", "progress"), "optimise"),
    **dict.fromkeys(("outputs", "values", "probabilities"), "study.outputs"),
}

_INDEXED = re.compile(r"^(.*)\[(\d+)\]$")


@dataclass(frozen=True)
class StudyPoint:
    """One point of a study.

    Attributes
    ----------
    index : tuple of int
        Its position: ``(sample row, grid index, ...)`` (the sample row only with a
        ``[sample]`` table, a grid index per ``[grid]`` axis).
    updates : tuple of (str, object)
        The pump-file keys the point sets (after ``[set]``), values as applied.
    pump : PumpInput
        The validated pump of the point.
    key : str
        Its content hash.
    """

    index: tuple
    updates: tuple
    pump: PumpInput
    key: str

    @property
    def label(self) -> str:
        """A short name of the point for messages: ``point (3, 1)``."""
        return f"point {tuple(int(i) for i in self.index)}"


# ----------------------------------------------------------------------------- pump edits

def value_at(pump: PumpInput, key: str):
    """Return the SI value of a pump-file key (``"casing.radial_clearance[1]"`` an item).

    A per-gear value whose two items are equal is returned as one number.

    Parameters
    ----------
    pump : PumpInput
        The pump.
    key : str
        The dotted key.

    Returns
    -------
    object
        The value (float, int, str, tuple, or None when unset).
    """
    match = _INDEXED.match(key)
    base = match.group(1) if match else key
    node = pump
    for part in base.split("."):
        node = getattr(node, part, None) if node is not None else None
    if match:
        return None if node is None else node[int(match.group(2))]
    if isinstance(node, tuple) and len(node) == 2 and node[0] == node[1]:
        return node[0]
    return node


def apply_updates(pump: PumpInput, updates) -> PumpInput:
    """Return ``pump`` with dotted keys set, validated (an indexed key sets one item).

    Parameters
    ----------
    pump : PumpInput
        The base pump.
    updates : iterable of (str, object)
        Keys and values: strings with units, or numbers in the key's SI unit.

    Returns
    -------
    PumpInput
        The validated copy.

    Raises
    ------
    InputError
        The pump file's refusal, naming the key.
    """
    merged: dict = {}
    for key, value in updates:
        match = _INDEXED.match(key)
        if not match:
            merged[key] = value
            continue
        base, item = match.group(1), int(match.group(2))
        current = merged.get(base)
        if current is None:
            node = pump
            for part in base.split("."):
                node = getattr(node, part)
            current = list(node) if isinstance(node, (tuple, list)) else [node, node]
        if item >= len(current):
            raise InputError(key, value, f"has {len(current)} items (index {item} is past them)")
        current = list(current)
        current[item] = value
        merged[base] = current
    return pump.replace(merged) if merged else pump


# ----------------------------------------------------------------------------- hashing

def _canonical(value):
    if isinstance(value, float):
        if not math.isfinite(value):
            return repr(value)
        return value
    if isinstance(value, dict):
        return {str(k): _canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    return value


def point_key(pump: PumpInput, analysis: str, options: dict | None = None) -> str:
    """Return the content hash of a point: what it computes, not where it came from.

    Parameters
    ----------
    pump : PumpInput
        The resolved pump.
    analysis : str
        The analysis it runs.
    options : dict, optional
        The analysis's options (SI).

    Returns
    -------
    str
        64 hex digits: SHA-256 of the canonical JSON of ``{format, version, analysis,
        options, pump}`` (sorted keys, no spaces; the pump without ``source``, ``pump.name``
        and ``pump.description``).
    """
    data = pump.model_dump(mode="python", exclude={"source": True,
                                                   "pump": {"name", "description"}})
    payload = {"format": KEY_FORMAT, "version": __version__, "analysis": analysis,
               "options": _canonical(dict(sorted((options or {}).items()))),
               "pump": _canonical(data)}
    text = json.dumps(payload, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()


# ----------------------------------------------------------------------------- expansion

def design_rows(study: StudyInput) -> np.ndarray:
    """Return the ``[sample]`` design: SI values, shape (rows, sampled keys).

    Parameters
    ----------
    study : StudyInput
        The study (with a ``[sample]`` table).

    Returns
    -------
    numpy.ndarray
        One row per sample, one column per sampled key (file order).
    """
    from gearpump.numerics import sampling
    from gearpump.studies.inputs import edge_keys

    spec = study.sample
    laws = [p.distribution for p in spec.parameters]
    with edge_keys(STUDY_KEYS):
        if spec.method == "sobol":
            rows = sampling.saltelli_points(spec.n, laws, spec.seed,
                                            second_order=spec.second_order)
        elif spec.method == "morris":
            rows = sampling.morris_points(spec.n, laws, spec.seed, levels=spec.levels)
        else:
            method = "sobol" if spec.method == "sobol_sequence" else spec.method
            rows = sampling.sample_points(method, spec.n, laws, spec.seed)
    rows = np.asarray(rows, dtype=float)
    if rows.shape != (sample_rows(spec), len(laws)):
        raise RuntimeError(f"the {spec.method} design has shape {rows.shape}, not "
                           f"{(sample_rows(spec), len(laws))}")
    return rows


def _grid_indices(study: StudyInput):
    sizes = [len(axis.values) for axis in study.grid]
    return list(np.ndindex(*sizes)) if sizes else [()]


def base_pump(study: StudyInput) -> PumpInput:
    """Return the study's pump with its ``[set]`` keys applied.

    Parameters
    ----------
    study : StudyInput
        The study.

    Returns
    -------
    PumpInput
        The validated base pump.

    Raises
    ------
    InputError
        A refusal of the pump file, or of a ``[set]`` key.
    """
    from gearpump.config import load_pump_file

    pump = load_pump_file(study.pump_path)
    try:
        return apply_updates(pump, study.fixed)
    except InputError as exc:
        raise InputError(f'set."{exc.key}"', exc.value, exc.rule) from None


def expand_points(study: StudyInput, pump: PumpInput | None = None) -> list[StudyPoint]:
    """Return every point of the study, each validated (sample rows x grid, row-major).

    Parameters
    ----------
    study : StudyInput
        The study.
    pump : PumpInput, optional
        The base pump (default :func:`base_pump`).

    Returns
    -------
    list of StudyPoint
        The points, in the order of the study's dimensions.

    Raises
    ------
    InputError
        The first invalid point: ``KEY (point (i, j)) = VALUE: RULE``.
    """
    pump = base_pump(study) if pump is None else pump
    options = study.options_dict
    rows = design_rows(study) if study.sample is not None else None
    sampled = [p.key for p in study.sample.parameters] if study.sample is not None else []
    points = []
    for row in range(len(rows) if rows is not None else 1):
        head = (row,) if rows is not None else ()
        sample_updates = [(k, float(rows[row, j])) for j, k in enumerate(sampled)]
        for cell in _grid_indices(study):
            updates = tuple(sample_updates + [(axis.key, axis.values[i])
                                              for axis, i in zip(study.grid, cell)])
            index = head + tuple(cell)
            try:
                resolved = apply_updates(pump, updates)
            except InputError as exc:
                raise InputError(f"{exc.key} (point {tuple(int(i) for i in index)})",
                                 exc.value, exc.rule) from None
            points.append(StudyPoint(index, updates, resolved,
                                     point_key(resolved, study.analysis, options)))
    return points


# ----------------------------------------------------------------------------- evaluation

def flatten_summary(summary: dict, prefix: str = "") -> tuple[dict, dict]:
    """Split a result summary into outputs and timings, nested keys joined with dots.

    Parameters
    ----------
    summary : dict
        The ``summary()`` of a result.
    prefix : str
        Prefix of the keys (used in recursion).

    Returns
    -------
    outputs : dict
        Numbers, booleans, strings and lists of numbers.
    timing : dict
        The wall times (keys ending in ``time_s``), which differ from run to run.
    """
    outputs, timing = {}, {}
    for name, value in summary.items():
        key = f"{prefix}{name}"
        if isinstance(value, dict):
            sub_out, sub_time = flatten_summary(value, f"{key}.")
            outputs.update(sub_out)
            timing.update(sub_time)
        elif key.endswith("time_s") or name == "files":
            if isinstance(value, (int, float)):
                timing[key] = float(value)
        elif isinstance(value, (bool, int, float, str)) or value is None:
            outputs[key] = float(value) if isinstance(value, np.floating) else value
        elif isinstance(value, (list, tuple, np.ndarray)):
            array = np.asarray(value)
            if array.dtype.kind in "fiub" and array.ndim <= 2:
                outputs[key] = array.tolist()
    return outputs, timing


def _speeds_rpm(options: dict, name: str, default):
    values = options.get(name)
    return default if values is None else [v * 30.0 / math.pi for v in values]


def _summary(analysis: str, pump: PumpInput, options: dict) -> dict:
    """Run one analysis on one pump (in this process) and return its summary."""
    if analysis == "none":
        return {}
    if analysis == "geometry":
        from gearpump.studies.geometry import run_geometry

        return run_geometry(pump).summary()
    if analysis == "modal":
        from gearpump.studies.dynamics import run_modal

        return run_modal(pump).summary()
    if analysis == "dynamics":
        from gearpump.studies.dynamics import run_sweep

        op = pump.operating
        return run_sweep(pump, np.array([op.speed * 30.0 / math.pi]),
                         np.array([op.outlet_pressure]), trap=options.get("trap"),
                         trap_key="options.trap").summary()
    if analysis in ("lp", "loads"):
        from gearpump.studies.efficiency import add_efficiency
        from gearpump.studies.lp import run_lp

        lp = add_efficiency(run_lp(pump, use_cache=True))
        if analysis == "lp":
            return lp.summary()
        from gearpump.loads.pressure_methods import gear_loads
        from gearpump.results.loads import LoadsResult
        from gearpump.studies.inputs import gear_pair

        method = options.get("method", "CM")
        if method not in ("CM", "PM1", "PM2"):
            raise InputError("options.method", method, "must be one of CM, PM1, PM2")
        pair = gear_pair(pump.gears)
        loads = LoadsResult.from_loads(gear_loads(lp.solution, pair, method,
                                                  pump.lp.hydromechanical_efficiency),
                                       lp.solution, pair, pump)
        return loads.summary()
    if analysis == "map":
        from gearpump.studies.efficiency import run_map

        if "speeds" not in options or "outlet_pressures" not in options:
            raise InputError("options", "<missing>", "the map analysis needs options.speeds "
                             "and options.outlet_pressures")
        visc = options.get("viscosities")
        return run_map(pump, np.array(_speeds_rpm(options, "speeds", None)),
                       np.array(options["outlet_pressures"]),
                       None if visc is None else np.array(visc)).summary()
    if analysis == "cavitation-sweep":
        from gearpump.studies.cavitation import run_cavitation_sweep

        if "speeds" not in options:
            raise InputError("options.speeds", "<missing>", "the cavitation sweep needs speeds")
        inlet, temps = options.get("inlet_pressures"), options.get("temperatures")
        return run_cavitation_sweep(
            pump, np.array(_speeds_rpm(options, "speeds", None)),
            None if inlet is None else np.array(inlet),
            None if temps is None else np.array(temps)).summary()
    raise InputError("study.analysis", analysis, "is not an analysis of a study")


def _error_line(exc: BaseException) -> str:
    if isinstance(exc, InputError):
        return exc.one_line()
    return f"{type(exc).__name__}: {exc}"


def evaluate_point(key: str, payload) -> dict:
    """Run one point and return its record (a failure is recorded, never raised).

    Parameters
    ----------
    key : str
        The point's content hash.
    payload : tuple
        ``(analysis, options, pump, coordinates)``: the analysis name, its options (SI), the
        validated pump, and the point's study coordinates (recorded for people reading the
        store).

    Returns
    -------
    dict
        ``{"status": "done", "outputs", "timing", ...}`` or ``{"status": "failed", "error",
        ...}``.
    """
    analysis, options, pump, coordinates = payload
    start = time.perf_counter()
    record = {"key": key, "analysis": analysis, "version": __version__,
              "coordinates": coordinates, "pump": pump.pump.name}
    try:
        outputs, timing = flatten_summary(_summary(analysis, pump, dict(options)))
        record.update(status="done", outputs=outputs, timing=timing)
    except (KeyboardInterrupt, SystemExit):
        raise
    except MemoryError:
        record.update(status="failed", error="MemoryError: the point needs more memory than "
                      "is available")
    except Exception as exc:  # a failed point is recorded with its error; the study goes on
        record.update(status="failed", error=_error_line(exc))
    record["wall_time_s"] = time.perf_counter() - start
    return record
