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
    """Remove the ``.NAME.*.part`` files a killed run left beside ``target``.

    Younger files than ``age`` may belong to a run in progress and are kept; a file that
    cannot be listed or removed is left alone.

    Parameters
    ----------
    target : Path
        The file whose leftover temporary files are removed.
    age : float
        Age [s] (modification time) beyond which a leftover is removed.
    """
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
    """Replace ``target`` atomically by ``data``.

    Writes to a temporary file beside ``target``, flushes it to disk and renames it onto
    ``target``; the temporary file never survives.

    Parameters
    ----------
    target : Path
        The file to write or replace.
    data : bytes
        Its new content.
    mode : int or None
        Permission bits of the new file; None: ``0o666`` less the process umask.

    Raises
    ------
    OSError
        The error of a failed step (create, write, flush, chmod or rename).
    """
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
