"""Atomic replacement of a file by bytes, with plain Python I/O (no pump physics here).

:func:`replace_file_bytes` writes to a hidden ``.NAME.XXXX.part`` beside the target, flushes it
to disk and renames it onto the target, so a reader sees the old file or the new one, never a
part; the temporary file is removed on every exit path that runs ``finally`` blocks.
:func:`remove_stale_parts` removes the ones a killed process (``kill -9``) left behind.
Used by the result files (:mod:`gearpump.results.io`) and the LP table cache.
"""

from __future__ import annotations

import os
import tempfile
import time
from pathlib import Path

#: age [s] after which a leftover ``.NAME.*.part`` file beside a target is removed
STALE_PART_AGE = 3600.0


def remove_stale_parts(target: Path, age: float = STALE_PART_AGE) -> None:
    """Remove ``.NAME.*.part`` files beside ``target`` older than ``age`` seconds (left by a
    run that was killed); younger ones may belong to a run in progress."""
    now = time.time()
    try:
        leftovers = list(target.parent.glob("." + target.name + ".*.part"))
    except OSError:
        return
    for leftover in leftovers:
        try:
            if now - leftover.lstat().st_mtime > age:
                leftover.unlink()
        except OSError:
            pass


def _default_mode() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


def replace_file_bytes(target: Path, data: bytes, mode: int | None = None) -> None:
    """Write ``data`` to a temporary file beside ``target``, flush it to disk and rename it onto
    ``target``. Raises the ``OSError`` of a failed step; the temporary file never survives."""
    fd, tmp = tempfile.mkstemp(prefix="." + target.name + ".", suffix=".part", dir=target.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            view = memoryview(data)
            while view:
                view = view[handle.write(view):]
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, _default_mode() if mode is None else mode)
        os.replace(tmp, target)
    finally:
        if os.path.lexists(tmp):
            os.unlink(tmp)
