"""On-disk cache of the LP geometry tables, one file per geometry.

The tables depend only on the gear pair, the port angles, the relief grooves and the
kinematic settings, not on the operating point: a map of operating points, or a study of
clearances, computes them once. Files live in ``$GEARPUMP_CACHE`` (default
``~/.cache/gearpump``) under ``lp-tables/``, named by a hash of every input
(:func:`gearpump.lp.tables.tables_key`); they are written atomically. A file that cannot be
read is recomputed; a cache folder that cannot be written is skipped silently.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import fields
from pathlib import Path

import numpy as np

from gearpump.lp.tables import CycleTables, build_cycle_tables, tables_key


def cache_dir() -> Path:
    root = os.environ.get("GEARPUMP_CACHE") or os.path.join(os.path.expanduser("~"), ".cache",
                                                            "gearpump")
    return Path(root) / "lp-tables"


def _save(path: Path, tables: CycleTables) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    arrays = {f.name: np.asarray(getattr(tables, f.name)) for f in fields(tables)}
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".npz.tmp")
    try:
        with os.fdopen(fd, "wb") as handle:
            np.savez(handle, **arrays)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _load(path: Path) -> CycleTables:
    with np.load(path) as data:
        values = {}
        for f in fields(CycleTables):
            v = data[f.name]
            if f.name in ("step",):
                v = float(v)
            elif f.name == "in_window":
                v = v.astype(bool)
            elif f.name == "n_steps":
                v = int(v)
            elif f.name in ("teeth",):
                v = (int(v[0]), int(v[1]))
            elif f.name in ("full_area", "tip_land", "mid_thickness"):
                v = (float(v[0]), float(v[1]))
            values[f.name] = v
    return CycleTables(**values)


def cached_cycle_tables(pair, pump, grooves, use_cache: bool = True,
                        progress: bool = False) -> CycleTables:
    """The tables of ``pump``'s geometry, from the cache when present."""
    step = pump.kinematics.angular_step
    points = pump.kinematics.flank_points
    casing = pump.casing

    def build():
        return build_cycle_tables(pair, casing.outlet_port_angle, casing.inlet_port_angle,
                                  grooves, step, flank_points=points, progress=progress)

    if not use_cache:
        return build()
    path = cache_dir() / f"{tables_key(pair, casing, step, points)}.npz"
    if path.exists():
        try:
            return _load(path)
        except (OSError, KeyError, ValueError):
            pass
    tables = build()
    try:
        _save(path, tables)
    except OSError:
        pass
    return tables
