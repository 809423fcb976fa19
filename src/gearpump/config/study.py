"""Study files: a TOML file that names a pump, an analysis and the points to run it at.

:func:`load_study` reads one (issue 14 item 1) and returns a frozen :class:`StudyInput`. Every
broken rule is one :class:`gearpump.errors.InputError` naming the key as the user wrote it
(``grid."operating.speed"``, ``sample."casing.radial_clearance".std``), the value and the rule.

The tables of a study file:

- ``[study]``: ``name``, ``pump`` (a path relative to the study file), ``analysis`` (one of
  :data:`ANALYSES`), ``outputs`` (summary keys of the analysis), optional ``store`` (the
  result store's folder; default ``<study file stem>.store`` beside the study file);
- ``[set]``: pump-file keys set on every point, as ``--set`` does (``"kinematics.angular_step"
  = "0.5 deg"``);
- ``[options]``: the analysis's own settings (:data:`OPTION_UNITS`);
- ``[grid]``: a full factorial: each pump-file key takes a list of values or
  ``{start, stop, num}`` (``num`` values evenly spaced, ends included);
- ``[sample]``: ``method`` (:data:`STUDY_SAMPLE_METHODS`), ``n``, ``seed``, and each sampled
  key's distribution ``{dist, ...}`` with values in units;
- ``[optimise]``: ``trials``, ``batch``, ``seed``, ``sampler``, ``objectives`` (a list of
  ``{output, sense, aggregate}``), ``[optimise.parameters]`` (``{low, high[, step]}`` per key)
  and ``[optimise.over]`` (a grid of operating points every trial is run at).

A key may name one item of a per-gear value: ``"casing.radial_clearance[1]"``. The keys and
the values are checked here against the pump schema's units; applying them to the pump (and so
every pump-file rule) is :mod:`gearpump.studies.study`'s work, before any point runs.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from gearpump.config.diagnostics import _field_at, _unit_in
from gearpump.config.loader import read_toml_file
from gearpump.config.schema import PumpInput
from gearpump.config.units import describe_unit, parse_quantity
from gearpump.errors import InputError
from gearpump.numerics.sampling import Distribution

__all__ = ["ANALYSES", "OPTION_UNITS", "STUDY_SAMPLE_METHODS", "GridAxis", "ObjectiveSpec",
           "OptimiseSpec", "ParameterBound", "SampleSpec", "SampledParameter", "StudyInput",
           "key_unit", "load_study", "point_count", "sample_rows", "study_from_dict"]

#: the analyses a study point may run (``"none"`` computes nothing: it checks the study's
#: expansion and measures the runner)
ANALYSES = ("none", "geometry", "modal", "dynamics", "lp", "loads", "map", "cavitation-sweep")

#: ``[sample] method``: plain Monte Carlo, Latin hypercube, a scrambled Sobol' sequence (all
#: of ``n`` points), the Saltelli design for Sobol' indices (``n (d + 2)`` points), Morris
#: trajectories (``n (d + 1)`` points)
STUDY_SAMPLE_METHODS = ("random", "lhs", "sobol_sequence", "sobol", "morris")

#: ``[options]`` of each analysis -> the SI unit of each option ("" dimensionless, None text)
OPTION_UNITS: dict[str, dict[str, str | None]] = {
    "none": {}, "geometry": {}, "modal": {}, "lp": {},
    "dynamics": {"trap": None},
    "loads": {"method": None},
    "map": {"speeds": "rad/s", "outlet_pressures": "Pa", "viscosities": "Pa*s"},
    "cavitation-sweep": {"speeds": "rad/s", "inlet_pressures": "Pa", "temperatures": "K"},
}

#: most points one study may expand to, and most values on one grid axis
MAX_STUDY_POINTS = 100000
MAX_AXIS_VALUES = 10000

_STUDY_KEYS = ("name", "pump", "analysis", "outputs", "store")
_TOP_KEYS = ("study", "set", "options", "grid", "sample", "optimise")
_SENSES = ("minimise", "maximise")
_AGGREGATES = ("mean", "max", "min", "sum")
_SAMPLERS = ("auto", "tpe", "nsga2", "random")
_DIST_KEYS = {"uniform": ("low", "high"), "normal": ("mean", "std"),
              "lognormal": ("median", "sigma"), "triangular": ("low", "mode", "high")}
_KEY = re.compile(r"^([a-z_][a-z0-9_]*(?:\.[a-z_][a-z0-9_]*)+)(?:\[(\d+)\])?$")


# ----------------------------------------------------------------------------- frozen inputs

@dataclass(frozen=True)
class GridAxis:
    """One axis of a full-factorial grid.

    Attributes
    ----------
    key : str
        The pump-file key (``"operating.speed"``, ``"casing.radial_clearance[1]"``).
    values : tuple
        The values as written (strings with units, or plain numbers), in order.
    si_values : tuple of float
        The same values in the key's SI unit (for coordinates and figures).
    unit : str
        The key's SI unit ("" for a dimensionless key).
    """

    key: str
    values: tuple
    si_values: tuple
    unit: str


@dataclass(frozen=True)
class SampledParameter:
    """One sampled pump-file key and its distribution (SI).

    Attributes
    ----------
    key : str
        The pump-file key.
    distribution : Distribution
        Its law, in the key's SI unit.
    unit : str
        The key's SI unit.
    """

    key: str
    distribution: Distribution
    unit: str


@dataclass(frozen=True)
class SampleSpec:
    """The ``[sample]`` table.

    Attributes
    ----------
    method : str
        One of :data:`STUDY_SAMPLE_METHODS`.
    n : int
        Samples (``random``, ``lhs``, ``sobol_sequence``), base samples of the Saltelli design
        (``sobol``, a power of 2) or trajectories (``morris``).
    seed : int
        Seed of the design.
    parameters : tuple of SampledParameter
        The sampled keys, in file order.
    levels : int
        Morris grid levels.
    second_order : bool
        Saltelli design with the second-order rows.
    """

    method: str
    n: int
    seed: int
    parameters: tuple
    levels: int = 4
    second_order: bool = False


@dataclass(frozen=True)
class ParameterBound:
    """One design variable of ``[optimise.parameters]`` (SI).

    Attributes
    ----------
    key : str
        The pump-file key.
    low, high : float
        Bounds in the key's SI unit.
    step : float or None
        A discrete step (values ``low + k step``) [SI unit of the key], or None for a
        continuous variable.
    unit : str
        The key's SI unit.
    """

    key: str
    low: float
    high: float
    step: float | None
    unit: str


@dataclass(frozen=True)
class ObjectiveSpec:
    """One objective: an output of the analysis, aggregated over the operating points.

    Attributes
    ----------
    output : str
        A summary key of the analysis.
    sense : str
        ``"minimise"`` or ``"maximise"``.
    aggregate : str
        ``"mean"``, ``"max"``, ``"min"`` or ``"sum"`` over ``[optimise.over]``.
    """

    output: str
    sense: str
    aggregate: str


@dataclass(frozen=True)
class OptimiseSpec:
    """The ``[optimise]`` table.

    Attributes
    ----------
    parameters : tuple of ParameterBound
        The design variables.
    objectives : tuple of ObjectiveSpec
        One or more objectives.
    over : tuple of GridAxis
        The operating points each trial runs at (a full factorial; empty: the pump's own).
    trials : int
        Trials in all.
    batch : int
        Trials asked at once (fixed, so that a rerun asks the same trials).
    seed : int
        Seed of the sampler.
    sampler : str
        ``"auto"`` (TPE for one objective, NSGA-II for several), ``"tpe"``, ``"nsga2"`` or
        ``"random"``.
    """

    parameters: tuple
    objectives: tuple
    over: tuple
    trials: int
    batch: int
    seed: int
    sampler: str


@dataclass(frozen=True)
class StudyInput:
    """A validated study file (SI inside).

    Attributes
    ----------
    name : str
        The study's name.
    path : Path
        The study file.
    pump_path : Path
        The pump file (absolute).
    analysis : str
        One of :data:`ANALYSES`.
    outputs : tuple of str
        Summary keys collected by ``study collect``.
    store : Path
        The result store's folder.
    fixed : tuple of (str, object)
        Pump-file keys set on every point (``[set]``), values as written.
    options : tuple of (str, object)
        The analysis's options, SI (lists become tuples).
    grid : tuple of GridAxis
        The full-factorial axes, in file order.
    sample : SampleSpec or None
        The sampled keys.
    optimise : OptimiseSpec or None
        The optimisation problem.
    raw : Mapping
        The study file's tables as read (not compared).
    """

    name: str
    path: Path
    pump_path: Path
    analysis: str
    outputs: tuple
    store: Path
    fixed: tuple = ()
    options: tuple = ()
    grid: tuple = ()
    sample: SampleSpec | None = None
    optimise: OptimiseSpec | None = None
    raw: Mapping = field(default_factory=dict, compare=False, repr=False)

    @property
    def options_dict(self) -> dict:
        """The analysis options as a dict (SI)."""
        return dict(self.options)


# ----------------------------------------------------------------------------- helpers

def key_unit(key: str, where: str | None = None) -> str:
    """Return the SI unit of a pump-file key, checking that the key exists.

    Parameters
    ----------
    key : str
        A dotted pump-file key, optionally with an item index (``"gears.profile_shift[0]"``).
    where : str, optional
        The study-file key to name in a refusal (default ``key``).

    Returns
    -------
    str
        The SI unit of the key's value ("" when it is dimensionless or not a number).

    Raises
    ------
    InputError
        When the key is not a pump-file key.
    """
    where = where or key
    match = _KEY.match(key)
    if match is None:
        raise InputError(where, key, "is not a dotted pump-file key such as "
                         '"operating.speed" or "casing.radial_clearance[1]"')
    location = tuple(match.group(1).split("."))
    found = _field_at(location, PumpInput)
    if found is None:
        raise InputError(where, key, "is not a key of the pump file (see docs/pump-file.md)")
    unit = _unit_in([*found.metadata, found.annotation])
    return unit or ""


def _unknown(table: Mapping, allowed, prefix: str) -> None:
    for name in table:
        if name not in allowed:
            raise InputError(f"{prefix}{name}" if prefix else str(name), table[name],
                             "unknown key; expected one of " + ", ".join(allowed))


def _table(raw: object, key: str) -> Mapping:
    if not isinstance(raw, Mapping):
        raise InputError(key, raw, "must be a table")
    return raw


def _quoted(key: str) -> str:
    return f'"{key}"'


def _si(where: str, raw: object, unit: str) -> float:
    """Return a value of a key with ``unit`` in SI (a plain number when the key has no unit)."""
    if unit:
        return parse_quantity(where, raw, unit)
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise InputError(where, raw, "is dimensionless: write a plain number")
    if not math.isfinite(raw):
        raise InputError(where, raw, "must be a finite number")
    return float(raw)


def _difference(where: str, raw: object, unit: str) -> float:
    """Return a spread (std, step) in SI: a temperature spread in degC means kelvin."""
    if unit == "K" and isinstance(raw, str):
        text = raw.replace("degC", "K").replace("°C", "K").replace("delta_degC", "K")
        return parse_quantity(where, text, unit)
    return _si(where, raw, unit)


def _integer(where: str, raw: object, low: int, high: int) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int):
        raise InputError(where, raw, "must be a whole number")
    if not low <= raw <= high:
        raise InputError(where, raw, f"must be in [{low}, {high}]")
    return raw


def _choice(where: str, raw: object, allowed) -> str:
    if raw not in allowed:
        raise InputError(where, raw, "must be one of " + ", ".join(allowed))
    return raw


# ----------------------------------------------------------------------------- tables

def _axis(prefix: str, key: str, raw: object) -> GridAxis:
    where = f"{prefix}.{_quoted(key)}"
    unit = key_unit(key, where)
    if isinstance(raw, Mapping):
        _unknown(raw, ("start", "stop", "num"), f"{where}.")
        for name in ("start", "stop", "num"):
            if name not in raw:
                raise InputError(f"{where}.{name}", "<missing>", "a range needs start, stop and num")
        num = _integer(f"{where}.num", raw["num"], 1, MAX_AXIS_VALUES)
        start = _si(f"{where}.start", raw["start"], unit)
        stop = _si(f"{where}.stop", raw["stop"], unit)
        si = tuple(start + (stop - start) * i / (num - 1) for i in range(num)) if num > 1 \
            else (start,)
        si = si[:-1] + (stop,) if num > 1 else si
        return GridAxis(key, tuple(si), si, unit)
    if not isinstance(raw, list) or not raw:
        raise InputError(where, raw, "must be a non-empty list of values or "
                         "{start, stop, num}")
    if len(raw) > MAX_AXIS_VALUES:
        raise InputError(where, f"{len(raw)} values", f"at most {MAX_AXIS_VALUES}")
    si = tuple(_si(f"{where}[{i}]", value, unit) for i, value in enumerate(raw))
    if len(set(si)) != len(si):
        raise InputError(where, raw, "holds a value twice")
    return GridAxis(key, tuple(raw), si, unit)


def _distribution(where: str, raw: object, unit: str) -> Distribution:
    raw = _table(raw, where)
    kind = _choice(f"{where}.dist", raw.get("dist", "<missing>"), tuple(_DIST_KEYS))
    names = _DIST_KEYS[kind]
    _unknown(raw, ("dist", *names, "truncate"), f"{where}.")
    for name in names:
        if name not in raw:
            raise InputError(f"{where}.{name}", "<missing>",
                             f"a {kind} distribution needs " + ", ".join(names))
    truncate = None
    if "truncate" in raw:
        pair = raw["truncate"]
        if not isinstance(pair, list) or len(pair) != 2:
            raise InputError(f"{where}.truncate", pair, "must be a list [low, high]")
        truncate = (_si(f"{where}.truncate[0]", pair[0], unit),
                    _si(f"{where}.truncate[1]", pair[1], unit))
        if not truncate[0] < truncate[1]:
            raise InputError(f"{where}.truncate", pair, "low must be below high")
    if kind == "uniform":
        a, b = _si(f"{where}.low", raw["low"], unit), _si(f"{where}.high", raw["high"], unit)
        if not a < b:
            raise InputError(f"{where}.high", raw["high"], "must be above low")
        return Distribution("uniform", a, b, truncate=truncate)
    if kind == "normal":
        mean = _si(f"{where}.mean", raw["mean"], unit)
        std = _difference(f"{where}.std", raw["std"], unit)
        if not std > 0:
            raise InputError(f"{where}.std", raw["std"], "must be > 0")
        if truncate is not None and not truncate[0] < mean < truncate[1]:
            raise InputError(f"{where}.truncate", raw["truncate"], "must hold the mean")
        return Distribution("normal", mean, std, truncate=truncate)
    if kind == "lognormal":
        median = _si(f"{where}.median", raw["median"], unit)
        sigma = raw["sigma"]
        if isinstance(sigma, bool) or not isinstance(sigma, (int, float)) or not sigma > 0:
            raise InputError(f"{where}.sigma", sigma, "is the standard deviation of ln x: a "
                             "plain number > 0")
        if not median > 0:
            raise InputError(f"{where}.median", raw["median"], "must be > 0")
        return Distribution("lognormal", median, float(sigma), truncate=truncate)
    low = _si(f"{where}.low", raw["low"], unit)
    mode = _si(f"{where}.mode", raw["mode"], unit)
    high = _si(f"{where}.high", raw["high"], unit)
    if not low <= mode <= high or not low < high:
        raise InputError(f"{where}.mode", raw["mode"], "must satisfy low <= mode <= high, low < high")
    return Distribution("triangular", low, high, c=mode, truncate=truncate)


def _sample(raw: object) -> SampleSpec:
    raw = _table(raw, "sample")
    method = _choice("sample.method", raw.get("method", "<missing>"), STUDY_SAMPLE_METHODS)
    n = _integer("sample.n", raw.get("n", "<missing>"), 1, MAX_STUDY_POINTS)
    seed = _integer("sample.seed", raw.get("seed", 0), 0, 2**32 - 1)
    levels = _integer("sample.levels", raw.get("levels", 4), 2, 64)
    second = raw.get("second_order", False)
    if not isinstance(second, bool):
        raise InputError("sample.second_order", second, "must be true or false")
    if method == "sobol" and n & (n - 1):
        raise InputError("sample.n", n, "the Saltelli design of method = \"sobol\" needs a power "
                         "of 2 (e.g. 64, 128, 256)")
    parameters = []
    for key, value in raw.items():
        if key in ("method", "n", "seed", "levels", "second_order"):
            continue
        where = f"sample.{_quoted(key)}"
        unit = key_unit(key, where)
        parameters.append(SampledParameter(key, _distribution(where, value, unit), unit))
    if not parameters:
        raise InputError("sample", "<no keys>", "samples no pump-file key; add e.g. "
                         '"casing.lateral_clearance" = { dist = "uniform", low = "8 um", '
                         'high = "14 um" }')
    if method in ("sobol", "morris") and len(parameters) < 2:
        raise InputError("sample.method", method, "sensitivity indices need at least 2 "
                         "sampled keys")
    return SampleSpec(method, n, seed, tuple(parameters), levels, second)


def _optimise(raw: object) -> OptimiseSpec:
    raw = _table(raw, "optimise")
    _unknown(raw, ("trials", "batch", "seed", "sampler", "objectives", "parameters", "over"),
             "optimise.")
    trials = _integer("optimise.trials", raw.get("trials", 64), 1, 100000)
    batch = _integer("optimise.batch", raw.get("batch", 8), 1, 1024)
    seed = _integer("optimise.seed", raw.get("seed", 0), 0, 2**32 - 1)
    sampler = _choice("optimise.sampler", raw.get("sampler", "auto"), _SAMPLERS)
    objectives_raw = raw.get("objectives", "<missing>")
    if not isinstance(objectives_raw, list) or not objectives_raw:
        raise InputError("optimise.objectives", objectives_raw, "must be a non-empty list of "
                         '{ output = "...", sense = "minimise" | "maximise", aggregate = '
                         '"mean" | "max" | "min" | "sum" }')
    objectives = []
    for i, item in enumerate(objectives_raw):
        where = f"optimise.objectives[{i}]"
        item = _table(item, where)
        _unknown(item, ("output", "sense", "aggregate"), f"{where}.")
        output = item.get("output", "<missing>")
        if not isinstance(output, str) or not output:
            raise InputError(f"{where}.output", output, "must name an output of the analysis")
        objectives.append(ObjectiveSpec(
            output, _choice(f"{where}.sense", item.get("sense", "<missing>"), _SENSES),
            _choice(f"{where}.aggregate", item.get("aggregate", "mean"), _AGGREGATES)))
    parameters = []
    for key, value in _table(raw.get("parameters", {}), "optimise.parameters").items():
        where = f"optimise.parameters.{_quoted(key)}"
        unit = key_unit(key, where)
        value = _table(value, where)
        _unknown(value, ("low", "high", "step"), f"{where}.")
        for name in ("low", "high"):
            if name not in value:
                raise InputError(f"{where}.{name}", "<missing>", "a design variable needs low "
                                 "and high")
        low, high = _si(f"{where}.low", value["low"], unit), _si(f"{where}.high", value["high"], unit)
        if not low < high:
            raise InputError(f"{where}.high", value["high"], "must be above low")
        step = None
        if "step" in value:
            step = _difference(f"{where}.step", value["step"], unit)
            if not 0 < step <= high - low:
                raise InputError(f"{where}.step", value["step"], "must be > 0 and at most "
                                 "high - low")
        parameters.append(ParameterBound(key, low, high, step, unit))
    if not parameters:
        raise InputError("optimise.parameters", "<none>", "needs at least one design variable "
                         '{ low = "...", high = "..." }')
    over = tuple(_axis("optimise.over", key, value)
                 for key, value in _table(raw.get("over", {}), "optimise.over").items())
    return OptimiseSpec(tuple(parameters), tuple(objectives), over, trials, batch, seed, sampler)


def _options(analysis: str, raw: object) -> tuple:
    raw = _table(raw, "options")
    allowed = OPTION_UNITS[analysis]
    _unknown(raw, tuple(allowed) or ("(none for this analysis)",), "options.")
    values = []
    for name, value in raw.items():
        unit = allowed[name]
        where = f"options.{name}"
        if unit is None:
            if not isinstance(value, str):
                raise InputError(where, value, "must be a string")
            values.append((name, value))
            continue
        if not isinstance(value, list) or not value:
            raise InputError(where, value, f"must be a non-empty list of values in "
                             f"{describe_unit(unit)}")
        values.append((name, tuple(_si(f"{where}[{i}]", v, unit) for i, v in enumerate(value))))
    return tuple(values)


def _fixed(raw: object) -> tuple:
    raw = _table(raw, "set")
    for key in raw:
        key_unit(key, f"set.{_quoted(key)}")
    return tuple(raw.items())


# ----------------------------------------------------------------------------- loading

def study_from_dict(raw: Mapping, path: str | Path) -> StudyInput:
    """Validate a study given as nested dicts (as read from TOML).

    Parameters
    ----------
    raw : Mapping
        The tables of the study file.
    path : str or Path
        The study file (relative paths inside it are resolved against its folder).

    Returns
    -------
    StudyInput
        The frozen study.

    Raises
    ------
    InputError
        For the first broken rule, naming its key.
    """
    path = Path(path).resolve()
    raw = _table(raw, "FILE")
    _unknown(raw, _TOP_KEYS, "")
    head = _table(raw.get("study", "<missing>"), "study")
    _unknown(head, _STUDY_KEYS, "study.")
    name = head.get("name", path.stem)
    if not isinstance(name, str) or not name.strip():
        raise InputError("study.name", name, "must be a non-empty string")
    pump = head.get("pump", "<missing>")
    if not isinstance(pump, str) or not pump:
        raise InputError("study.pump", pump, "must be the path of a pump file")
    pump_path = (path.parent / pump).resolve()
    if not pump_path.is_file():
        raise InputError("study.pump", pump, f"no such file ({pump_path})")
    analysis = _choice("study.analysis", head.get("analysis", "<missing>"), ANALYSES)
    outputs = head.get("outputs", [])
    if not isinstance(outputs, list) or not all(isinstance(o, str) and o for o in outputs):
        raise InputError("study.outputs", outputs, "must be a list of output names")
    if len(set(outputs)) != len(outputs):
        raise InputError("study.outputs", outputs, "names an output twice")
    store = head.get("store", f"{path.stem}.store")
    if not isinstance(store, str) or not store:
        raise InputError("study.store", store, "must be a folder path")
    grid = tuple(_axis("grid", key, value)
                 for key, value in _table(raw.get("grid", {}), "grid").items())
    sample = _sample(raw["sample"]) if "sample" in raw else None
    optimise = _optimise(raw["optimise"]) if "optimise" in raw else None
    keys = [a.key for a in grid] + [p.key for p in sample.parameters] if sample else \
        [a.key for a in grid]
    for key in keys:
        if keys.count(key) > 1:
            raise InputError(f"grid.{_quoted(key)}", key, "is both on the grid and sampled")
    study = StudyInput(name=name.strip(), path=path, pump_path=pump_path, analysis=analysis,
                       outputs=tuple(outputs), store=(path.parent / store).resolve(),
                       fixed=_fixed(raw.get("set", {})),
                       options=_options(analysis, raw.get("options", {})), grid=grid,
                       sample=sample, optimise=optimise, raw=raw)
    if point_count(study) > MAX_STUDY_POINTS:
        raise InputError("grid", f"{point_count(study)} points", f"at most {MAX_STUDY_POINTS} "
                         "points per study")
    return study


def sample_rows(sample: SampleSpec | None) -> int:
    """Return the rows of a ``[sample]`` design (1 without one).

    Parameters
    ----------
    sample : SampleSpec or None
        The design.

    Returns
    -------
    int
        ``n`` (random, lhs, sobol_sequence), ``n (d + 2)`` or ``n (2 d + 2)`` (sobol), or
        ``n (d + 1)`` (morris).
    """
    if sample is None:
        return 1
    d = len(sample.parameters)
    if sample.method == "sobol":
        return sample.n * ((2 * d + 2) if sample.second_order else (d + 2))
    if sample.method == "morris":
        return sample.n * (d + 1)
    return sample.n


def point_count(study: StudyInput) -> int:
    """Return the number of points ``study run`` expands to (sample rows x grid points).

    Parameters
    ----------
    study : StudyInput
        The study.

    Returns
    -------
    int
        The points.
    """
    count = sample_rows(study.sample)
    for axis in study.grid:
        count *= len(axis.values)
    return count


def load_study(path: str | Path) -> StudyInput:
    """Read and validate a TOML study file.

    Parameters
    ----------
    path : str or Path
        The study file.

    Returns
    -------
    StudyInput
        The frozen study, SI inside.

    Raises
    ------
    InputError
        Key ``"STUDY"`` when the file cannot be read or is not TOML; otherwise the key of the
        first broken rule.
    """
    path = Path(path)
    return study_from_dict(read_toml_file(path, "STUDY", "study file"), path)

