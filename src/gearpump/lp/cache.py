"""On-disk cache of the LP geometry tables, one file per geometry.

The tables depend only on the gear pair, the port angles, the relief-groove outlines and the
kinematic settings, not on the operating point: a map of operating points, or a study of
clearances, computes them once. Files live in ``$GEARPUMP_CACHE`` (default
``~/.cache/gearpump``) under ``lp-tables/``.

An entry is keyed by two content hashes, nothing bumped by hand:

- the *inputs* (:func:`tables_key`): every argument of
  :func:`gearpump.lp.tables.build_cycle_tables` that changes the tables (all fields of the
  gear pair, the port angles, the groove outline coordinates, the angular step, the flank
  points); it names the file, ``KEY.npz``;
- the *builders* (:func:`builders_hash`): the package version and the source text of every
  gearpump module that :mod:`gearpump.lp.tables` imports, directly or not, function-level
  imports included (:func:`builder_modules`): an edit to the code that builds the tables
  changes it, and the entry it finds under its name is then stale.

Format (:data:`CACHE_FORMAT`): an uncompressed NumPy ``.npz`` without pickles holding one
array per :class:`~gearpump.lp.tables.CycleTables` field plus four strings: ``_format``,
``_key`` (the input hash the entry was built for), ``_builders`` (the builder hash it was
built with) and ``_checksum`` (SHA-256 of every field's name, dtype, shape and bytes). An
entry is used only if it reads, its format, key and builders are the expected ones, its
checksum holds and its arrays have the shapes of its own frame and tooth counts. Anything
else (a truncated, empty or damaged file, another geometry's tables copied under this name,
an entry built by other code, edited values) is reported in one line on stderr, rebuilt and
replaced: a stale entry is overwritten in place, never used and never left to pile up.

Entries are written atomically (:func:`gearpump.atomic_files.replace_file_bytes`): two processes
building the same entry at once both succeed, and the last rename wins with identical content.
A cache folder that cannot be used (not enterable, not writable, a file in its place, a full
disk) costs one warning line per run, and the tables are computed without it.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.metadata
import io
import json
import os
import sys
import tempfile
from dataclasses import fields
from functools import lru_cache
from pathlib import Path
from typing import NamedTuple

import numpy as np

from gearpump.atomic_files import remove_stale_parts, replace_file_bytes
from gearpump.lp.tables import CycleTables, build_cycle_tables

#: the format tag stored in every entry (``_format``); an entry of another format is rebuilt
CACHE_FORMAT = "gearpump-lp-tables-2"

#: the module whose (transitive) imports build the tables
BUILDER_ROOT = "gearpump.lp.tables"

_PACKAGE_DIR = Path(__file__).resolve().parents[1]

#: set in the environment once the unusable-cache warning is shown, so that worker processes
#: started afterwards do not repeat it
_WARNED_ENV = "_GEARPUMP_CACHE_WARNED"


class CacheEntryError(Exception):
    """A cache entry that must not be used; the message says why."""


def _module_path(name: str) -> Path | None:
    """Source file of the gearpump module ``name`` (None if it is not a module file)."""
    parts = name.split(".")[1:]
    base = _PACKAGE_DIR.joinpath(*parts)
    for path in (base.with_suffix(".py"), base / "__init__.py"):
        if path.is_file():
            return path
    return None


def _source_of(name: str) -> bytes:
    """Return the source text of a builder module (the input of the builder hash).

    Empty where an installation ships no source (the package version still counts).
    """
    path = _module_path(name)
    return b"" if path is None else path.read_bytes()


def _imported_modules(name: str) -> set[str]:
    """Return the gearpump modules that module ``name`` imports anywhere in its text."""
    found = set()
    for node in ast.walk(ast.parse(_source_of(name))):
        if isinstance(node, ast.Import):
            candidates = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            candidates = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        else:
            continue
        for candidate in candidates:
            parts = candidate.split(".")
            # a package's import also loads its __init__: count every prefix
            for k in range(2, len(parts) + 1):
                prefix = ".".join(parts[:k])
                if parts[0] == "gearpump" and _module_path(prefix) is not None:
                    found.add(prefix)
    return found


#: packages that cannot change a table's numbers (result containers and figures, reached
#: only through the kinematics' result objects): not followed by :func:`builder_modules`
NOT_BUILDERS = ("gearpump.results", "gearpump.plotting")


@lru_cache(maxsize=1)
def builder_modules() -> tuple[str, ...]:
    """List every gearpump module that :data:`BUILDER_ROOT` imports, directly or not.

    Imports anywhere in a module's text count (function-level ones included), and a
    package's import counts its ``__init__``; the result and plotting packages
    (:data:`NOT_BUILDERS`) are not followed. Read from the source with :mod:`ast`, nothing
    is imported; cached for the process.

    Returns
    -------
    tuple of str
        The dotted module names, sorted, :data:`BUILDER_ROOT` included.
    """
    seen, todo = set(), [BUILDER_ROOT]
    while todo:
        name = todo.pop()
        if name in seen or name.startswith(NOT_BUILDERS):
            continue
        seen.add(name)
        todo.extend(_imported_modules(name) - seen)
    return tuple(sorted(seen))


def _package_version() -> str:
    try:
        return importlib.metadata.version("gearpump")
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def builders_hash() -> str:
    """Hash the package version and the source of every module that builds the tables.

    SHA-256 over ``"gearpump VERSION"`` and, per module of :func:`builder_modules`, its name
    and the SHA-256 of its source: an edit to any of them (a docstring included) changes it.

    Returns
    -------
    str
        The first 20 hexadecimal digits of the hash.
    """
    digest = hashlib.sha256(f"gearpump {_package_version()}\n".encode())
    for name in builder_modules():
        digest.update(f"{name}\n".encode())
        digest.update(hashlib.sha256(_source_of(name)).digest())
    return digest.hexdigest()[:20]


def _canonical(value):
    """Return a JSON-able, exact form of a table input (floats by repr, outlines as coordinates)."""
    if hasattr(value, "exterior"):                      # a shapely Polygon
        return [list(map(float, xy)) for xy in value.exterior.coords]
    if isinstance(value, dict):
        return {str(k): _canonical(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_canonical(v) for v in value]
    if isinstance(value, np.ndarray):
        return _canonical(value.tolist())
    if isinstance(value, (bool, int, float, str)) or value is None:
        return value
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"no canonical form for {type(value).__name__}")


def tables_key(pair, outlet_angle: float, inlet_angle: float, grooves, angular_step: float,
               flank_points: int) -> str:
    """Hash every input of :func:`~gearpump.lp.tables.build_cycle_tables` that changes the tables.

    SHA-256 of a JSON text with sorted keys in which floats are written exactly (by
    ``repr``) and polygons as their coordinates.

    Parameters
    ----------
    pair : GearPair
        The gear pair; every dataclass field counts.
    outlet_angle : float
        Outlet port angle [rad] from the line of centres.
    inlet_angle : float
        Inlet port angle [rad] from the line of centres.
    grooves : tuple or None
        The (outlet, inlet) relief-groove outlines (shapely Polygons, coordinates [m]), or
        None.
    angular_step : float
        The angular step asked for [rad].
    flank_points : int
        Points per involute flank [-].

    Returns
    -------
    str
        The first 20 hexadecimal digits of the hash: the entry's file name ``KEY.npz``.

    Raises
    ------
    TypeError
        An input with no canonical form (not a number, string, array, dict, sequence or
        polygon).
    """
    payload = {"pair": {f.name: _canonical(getattr(pair, f.name)) for f in fields(pair)},
               "outlet": outlet_angle, "inlet": inlet_angle, "grooves": _canonical(grooves),
               "step": angular_step, "flank_points": flank_points}
    text = json.dumps(payload, sort_keys=True, allow_nan=True)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def cache_dir() -> Path:
    """Return the folder of the table entries.

    Returns
    -------
    Path
        ``$GEARPUMP_CACHE/lp-tables`` (default ``~/.cache/gearpump/lp-tables``); not created
        here.
    """
    root = os.environ.get("GEARPUMP_CACHE") or os.path.join(os.path.expanduser("~"), ".cache",
                                                            "gearpump")
    return Path(root) / "lp-tables"


def _warn(message: str) -> None:
    print(f"gearpump: warning: {message}", file=sys.stderr)


def _warn_unusable(folder: Path, exc: OSError) -> None:
    if os.environ.get(_WARNED_ENV):
        return
    os.environ[_WARNED_ENV] = "1"
    _warn(f"the LP table cache {folder} cannot be used ({exc.strerror or type(exc).__name__}); "
          "computing without it")


def check_cache_usable() -> bool:
    """Tell whether the cache folder exists or can be made, and takes a new file.

    Makes the folder and writes and removes a probe file in it. When that fails, one warning
    line goes to stderr, once per run (the workers started afterwards do not repeat it).

    Returns
    -------
    bool
        True when the cache can be used.
    """
    folder = cache_dir()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(dir=folder, prefix=".probe.", suffix=".part")
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        _warn_unusable(folder, exc)
        return False
    return True


def _checksum(arrays: dict) -> str:
    digest = hashlib.sha256()
    for name in sorted(arrays):
        value = np.ascontiguousarray(arrays[name])
        digest.update(f"{name}|{value.dtype.str}|{value.shape}|".encode())
        digest.update(value.tobytes())
    return digest.hexdigest()


def _entry_bytes(tables: CycleTables, key: str, builders: str | None = None) -> bytes:
    """Return the file of an entry for inputs ``key`` built by ``builders`` (default: this code)."""
    arrays = {f.name: np.asarray(getattr(tables, f.name)) for f in fields(tables)}
    buffer = io.BytesIO()
    np.savez(buffer, _format=np.array(CACHE_FORMAT), _key=np.array(key),
             _builders=np.array(builders or builders_hash()),
             _checksum=np.array(_checksum(arrays)), **arrays)
    return buffer.getvalue()


def _tables_from(arrays: dict) -> CycleTables:
    values = {}
    for name, v in arrays.items():
        if name == "step":
            v = float(v)
        elif name == "in_window":
            v = v.astype(bool)
        elif name == "n_steps":
            v = int(v)
        elif name == "teeth":
            v = (int(v[0]), int(v[1]))
        elif name in ("full_area", "tip_land", "mid_thickness"):
            v = (float(v[0]), float(v[1]))
        values[name] = v
    return CycleTables(**values)


def _check_shapes(t: CycleTables) -> None:
    n, big_z = t.n_steps, sum(t.teeth)
    for f in fields(t):
        v = getattr(t, f.name)
        if isinstance(v, np.ndarray) and v.shape[:1] != (n,):
            raise CacheEntryError(f"has {f.name} of shape {v.shape} for {n} frames")
        if f.name in ("area", "port_outlet", "jump", "in_window") and v.shape[1] != big_z:
            raise CacheEntryError(f"has {f.name} for {v.shape[1]} spaces, not {big_z}")
    if not (np.all(np.isfinite(t.area)) and np.all(t.area > 0)):
        raise CacheEntryError("has areas that are not finite and positive")


def _load(path: Path, key: str) -> CycleTables:
    """Read the tables of the entry at ``path`` for inputs ``key``, built by this code.

    Raises :class:`CacheEntryError` if it must not be used.
    """
    builders = builders_hash()
    names = [f.name for f in fields(CycleTables)]
    try:
        # read whole into memory: np.load leaves the file open when a damaged zip fails
        with np.load(io.BytesIO(path.read_bytes()), allow_pickle=False) as data:
            present = set(data.files)
            if "_checksum" not in present:
                raise CacheEntryError("has no checksum (an older or foreign file)")
            if str(data["_format"]) != CACHE_FORMAT:
                raise CacheEntryError(f"has format {str(data['_format'])!r}")
            if str(data["_key"]) != key:
                raise CacheEntryError(f"was built for other inputs (key {str(data['_key'])})")
            built = str(data["_builders"]) if "_builders" in present else "unknown"
            if built != builders:
                raise CacheEntryError(f"is stale: built by other code (builders {built}, now "
                                      f"{builders})")
            missing = [n for n in names if n not in present]
            if missing:
                raise CacheEntryError(f"lacks {', '.join(missing)}")
            arrays = {n: data[n] for n in names}
            stored = str(data["_checksum"])
    except CacheEntryError:
        raise
    except Exception as exc:      # truncated, empty, not a zip, a damaged member, ...
        raise CacheEntryError(f"cannot be read ({type(exc).__name__})") from None
    if _checksum(arrays) != stored:
        raise CacheEntryError("fails its checksum (damaged or edited)")
    try:
        tables = _tables_from(arrays)
    except (TypeError, ValueError, IndexError) as exc:
        raise CacheEntryError(f"has malformed fields ({type(exc).__name__})") from None
    _check_shapes(tables)
    return tables


def _save(path: Path, tables: CycleTables, key: str) -> None:
    remove_stale_parts(path)
    replace_file_bytes(path, _entry_bytes(tables, key))


class TableInputs(NamedTuple):
    """SI inputs of the table builder besides the pair and the grooves.

    Built from a pump file by :func:`gearpump.studies.inputs.table_inputs`.

    Attributes
    ----------
    outlet_port_angle : float
        Angle of the outlet port's edge from the line of centres [rad].
    inlet_port_angle : float
        Angle of the inlet port's edge from the line of centres [rad].
    angular_step : float
        The angular step asked for [rad] (the tables use a whole number of frames per cycle).
    flank_points : int
        Points per involute flank [-].
    """

    outlet_port_angle: float
    inlet_port_angle: float
    angular_step: float
    flank_points: int


def cached_cycle_tables(pair, inputs: TableInputs, grooves, use_cache: bool = True,
                        progress: bool = False, workers: int = 1) -> CycleTables:
    """Return the LP geometry tables of ``pair``, from the cache when a valid entry is there.

    An entry is looked up by :func:`tables_key`; a missing, stale or damaged one (one line on
    stderr) is rebuilt by :func:`~gearpump.lp.tables.build_cycle_tables` and written
    atomically. An unusable cache folder costs one warning line and the tables are built
    without it.

    Parameters
    ----------
    pair : GearPair
        The gear pair.
    inputs : TableInputs
        Port angles [rad], angular step [rad] and flank points [-].
    grooves : tuple or None
        The (outlet, inlet) relief-groove outlines (shapely Polygons, coordinates [m]), or
        None.
    use_cache : bool
        False: always build, neither read nor write the cache.
    progress : bool
        Show a progress bar while building.
    workers : int
        Processes for a build (1: in this process, no pool).

    Returns
    -------
    CycleTables
        The tables over one mesh cycle.

    Raises
    ------
    KinematicsError
        From the build: field ``angular_step``, a step too coarse to resolve the double
        contact.
    BudgetError
        From the build: field ``max_time``, once the run's time budget is spent.
    """
    outlet, inlet, step, points = inputs

    def build():
        return build_cycle_tables(pair, outlet, inlet, grooves, step, flank_points=points,
                                  progress=progress, workers=workers)

    if not use_cache or not check_cache_usable():
        return build()
    key = tables_key(pair, outlet, inlet, grooves, step, points)
    path = cache_dir() / f"{key}.npz"
    if os.path.lexists(path):
        try:
            return _load(path, key)
        except CacheEntryError as exc:
            _warn(f"LP table cache entry {path} {exc}; rebuilt")
    tables = build()
    try:
        _save(path, tables, key)
    except OSError as exc:
        _warn_unusable(path.parent, exc)
    return tables
