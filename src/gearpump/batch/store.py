"""The result store of a study: one record per point, keyed by a content hash (no pump physics).

A record is a JSON object ``{"key", "status", "error", "outputs", "wall_time_s", ...}`` whose
``key`` is the point's content hash (computed by the caller). The store is a folder:

- ``records/KK/KEY.json``: the journal. Each record is written atomically (a ``.part`` file
  beside it, flushed to disk, renamed), by the worker that computed it, the moment it is done.
  A process killed at any moment leaves every finished record whole and no half record.
- ``shards/shard-NNNNNN-XXXXXXXX.nc``: NetCDF shards. :meth:`PointStore.pack` moves journal
  records into one shard (a ``record`` dimension with the record's exact JSON text, its key and
  status), written atomically, and only then removes the journal files it holds. A kill between
  the two leaves a record twice with the same content; every reader keeps one.
- ``lock``: held (``flock``) by the run that writes, so two runs never share a store; the
  kernel drops it when the holder dies.

Why JSON records and NetCDF shards rather than one NetCDF file per point: writing a small
NetCDF file costs about 60 ms on the development machine and a JSON file under 1 ms; the
per-point budget of the runner is 20 ms. Floats keep their exact value (JSON writes ``repr``).
"""

from __future__ import annotations

import contextlib
import json
import math
import os
from collections.abc import Iterable, Iterator
from pathlib import Path

from gearpump.atomic_files import replace_file_bytes
from gearpump.errors import InputError

__all__ = ["PointStore", "StoreBusy", "clean_json", "write_record"]

#: records packed into one NetCDF shard at most
SHARD_SIZE = 512


class StoreBusy(InputError):
    """Another run holds the store's lock."""


def clean_json(value):
    """Return ``value`` with every non-finite float replaced by None (JSON has no NaN).

    Parameters
    ----------
    value : object
        Nested dicts, lists, floats, ints, strings, bools.

    Returns
    -------
    object
        The same structure, NaN and inf as None, tuples as lists.
    """
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {str(k): clean_json(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [clean_json(v) for v in value]
    if hasattr(value, "item") and not isinstance(value, (str, bytes)):   # numpy scalars
        return clean_json(value.item())
    return value


def _record_path(root: Path, key: str) -> Path:
    return root / "records" / key[:2] / f"{key}.json"


def write_record(root: str | Path, record: dict) -> Path:
    """Write one record into the journal of the store at ``root``, atomically.

    Safe from any process (a worker writes its own records); the file name is the key, so two
    writers of the same point write the same bytes.

    Parameters
    ----------
    root : str or Path
        The store's folder.
    record : dict
        The record; ``record["key"]`` names its file.

    Returns
    -------
    Path
        The record's file.
    """
    path = _record_path(Path(root), record["key"])
    path.parent.mkdir(parents=True, exist_ok=True)
    text = json.dumps(clean_json(record), sort_keys=True, allow_nan=False)
    replace_file_bytes(path, text.encode())
    return path


def _shard_pairs(shard: Path) -> list[tuple[str, str]]:
    """Return the (key, record JSON) pairs of one NetCDF shard."""
    import xarray as xr

    with xr.open_dataset(shard, engine="h5netcdf") as data:
        return [(str(k), str(t)) for k, t in zip(data["key"].values, data["record"].values)]


class PointStore:
    """A study's result store (see the module docstring for its layout).

    Parameters
    ----------
    root : str or Path
        The store's folder (created when missing).
    """

    def __init__(self, root: str | Path):
        self.root = Path(root)
        for sub in ("records", "shards"):
            (self.root / sub).mkdir(parents=True, exist_ok=True)
        self._shard_records: dict[str, str] | None = None

    # ------------------------------------------------------------------ locking
    @contextlib.contextmanager
    def locked(self) -> Iterator[None]:
        """Hold the store's exclusive lock for a run that writes it.

        Yields
        ------
        None
            While the lock is held.

        Raises
        ------
        StoreBusy
            When another live process holds it.
        """
        import fcntl

        handle = open(self.root / "lock", "a+")
        try:
            try:
                fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                raise StoreBusy("store", str(self.root), "is in use by another study run; "
                                "wait for it or give another store") from None
            handle.seek(0)
            handle.truncate()
            handle.write(f"{os.getpid()}\n")
            handle.flush()
            self._remove_parts()
            yield
        finally:
            handle.close()

    def _remove_parts(self) -> None:
        """Remove the ``.part`` files a killed run left (only the lock holder writes)."""
        for part in [*(self.root / "records").glob("*/.*.part"),
                     *(self.root / "shards").glob(".*.part")]:
            part.unlink(missing_ok=True)

    # ------------------------------------------------------------------ reading
    def _journal_files(self) -> list[Path]:
        return sorted((self.root / "records").glob("*/*.json"))

    def _shard_files(self) -> list[Path]:
        return sorted((self.root / "shards").glob("shard-*.nc"))

    def _load_shards(self) -> dict[str, str]:
        if self._shard_records is None:
            found: dict[str, str] = {}
            for shard in self._shard_files():
                found.update(_shard_pairs(shard))
            self._shard_records = found
        return self._shard_records

    def keys(self) -> set[str]:
        """Return the keys of every record in the store.

        Returns
        -------
        set of str
            The keys (journal and shards).
        """
        return {p.stem for p in self._journal_files()} | set(self._load_shards())

    def has(self, key: str) -> bool:
        """Tell whether the store holds a record of ``key``.

        Parameters
        ----------
        key : str
            A point's key.

        Returns
        -------
        bool
            True when it is in the journal or in a shard.
        """
        return _record_path(self.root, key).is_file() or key in self._load_shards()

    def read(self, key: str) -> dict | None:
        """Return the record of ``key``, or None.

        Parameters
        ----------
        key : str
            A point's key.

        Returns
        -------
        dict or None
            The record.
        """
        path = _record_path(self.root, key)
        try:
            return json.loads(path.read_text())
        except FileNotFoundError:
            text = self._load_shards().get(key)
            return None if text is None else json.loads(text)

    def records(self, keys: Iterable[str] | None = None) -> dict[str, dict]:
        """Return the records of ``keys`` (default: all) that the store holds.

        Parameters
        ----------
        keys : iterable of str, optional
            The keys wanted.

        Returns
        -------
        dict of str to dict
            Key -> record; keys without a record are left out.
        """
        wanted = None if keys is None else set(keys)
        found = {k: json.loads(t) for k, t in self._load_shards().items()
                 if wanted is None or k in wanted}
        for path in self._journal_files():
            if wanted is None or path.stem in wanted:
                found[path.stem] = json.loads(path.read_text())
        return found

    # ------------------------------------------------------------------ writing
    def write(self, record: dict) -> Path:
        """Write one record (see :func:`write_record`).

        Parameters
        ----------
        record : dict
            The record, with its ``key``.

        Returns
        -------
        Path
            Its journal file.
        """
        return write_record(self.root, record)

    def remove(self, keys: Iterable[str]) -> int:
        """Forget the records of ``keys`` (journal files removed; shards rewritten without them).

        Parameters
        ----------
        keys : iterable of str
            The keys to forget.

        Returns
        -------
        int
            Records removed.
        """
        keys = set(keys)
        removed = 0
        for path in self._journal_files():
            if path.stem in keys:
                path.unlink(missing_ok=True)
                removed += 1
        for shard in self._shard_files():
            pairs = _shard_pairs(shard)
            kept = [(k, t) for k, t in pairs if k not in keys]
            if len(kept) != len(pairs):
                removed += len(pairs) - len(kept)
                if kept:
                    self._write_shard(shard, kept)
                else:
                    shard.unlink()
        self._shard_records = None
        return removed

    def clear(self) -> None:
        """Remove every record (``--fresh``)."""
        for path in self._journal_files():
            path.unlink(missing_ok=True)
        for shard in self._shard_files():
            shard.unlink(missing_ok=True)
        self._shard_records = None

    def _write_shard(self, path: Path, pairs: list[tuple[str, str]]) -> None:
        import numpy as np
        import xarray as xr

        status = [json.loads(t).get("status", "") for _, t in pairs]
        data = xr.Dataset(
            {"key": ("record", np.array([k for k, _ in pairs], dtype=object)),
             "status": ("record", np.array(status, dtype=object)),
             "record": ("record", np.array([t for _, t in pairs], dtype=object))},
            attrs={"content": "gearpump study records: 'record' holds each point's exact JSON "
                              "record, 'key' its content hash"})
        replace_file_bytes(path, bytes(data.to_netcdf(engine="h5netcdf")))

    def pack(self, min_records: int = 1) -> int:
        """Move journal records into NetCDF shards of at most :data:`SHARD_SIZE` records.

        Parameters
        ----------
        min_records : int
            Pack only when the journal holds at least this many records.

        Returns
        -------
        int
            Records packed.
        """
        files = self._journal_files()
        if len(files) < max(min_records, 1):
            return 0
        packed = 0
        start = 1 + max((int(s.name.split("-")[1]) for s in self._shard_files()), default=-1)
        for offset in range(0, len(files), SHARD_SIZE):
            chunk = files[offset:offset + SHARD_SIZE]
            pairs = [(p.stem, p.read_text()) for p in chunk]
            name = f"shard-{start + offset // SHARD_SIZE:06d}-{pairs[0][0][:8]}.nc"
            self._write_shard(self.root / "shards" / name, pairs)
            for p in chunk:
                p.unlink(missing_ok=True)
            packed += len(chunk)
        self._shard_records = None
        return packed
