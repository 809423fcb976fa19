"""Safe, atomic output files.

A result is first serialised to memory (NetCDF through h5netcdf into a buffer, figures
through ``savefig`` into a buffer), then written with plain Python I/O to a hidden temporary
``.NAME.XXXX.part`` in the target's folder, flushed to disk and renamed onto the target. So:

- no reader ever sees a half-written file, and a failed write leaves any previous file as it
  was;
- the native libraries (HDF5, the image encoders) never see the disk: a full disk is an
  ``OSError`` of Python's ``write``, not a crash inside HDF5;
- the temporary file is removed on every exit path that runs ``finally`` blocks (errors,
  Ctrl-C, SIGTERM through the CLI's handler); ones left by a killed run (``kill -9``) are
  removed by the next write to the same folder once they are older than
  :data:`gearpump.atomic_files.STALE_PART_AGE`.

Targets are checked by :func:`resolve_target`: only regular files are replaced. A directory,
a device (``/dev/null``), a FIFO or a socket is refused, and so is a read-only file (even for
root); a symbolic link is written through only when it points to a regular file: the link
stays a link and its target is replaced atomically in the target's own folder. A write that
fails raises :class:`OutputError`, the standing one-line refusal naming the option (``--out``,
``--plot``), the path and the operating-system reason.
"""

from __future__ import annotations

import io
import os
import stat
import tempfile
from pathlib import Path

from gearpump.atomic_files import remove_stale_parts, replace_file_bytes
from gearpump.errors import InputError

#: CLI option of each declared output path (absolute), for the refusal of a failed write
_declared_keys: dict[str, str] = {}


class OutputError(InputError):
    """An output file cannot be written (refused target, full disk, no permission).

    An :class:`gearpump.errors.InputError`: the CLI prints ``error: KEY = PATH: RULE`` and
    exits 2.
    """


def declare_output(key: str, path) -> None:
    """Remember that ``path`` belongs to the CLI option ``key``, so that a failed write names it.

    Files named after its stem beside it (``FILE_conditions.png`` beside ``FILE.png``) belong
    to the same option.

    Parameters
    ----------
    key : str
        CLI option the path belongs to (``--out``, ``--plot``), named in a refusal.
    path : str or Path
        The output path.
    """
    _declared_keys[os.path.abspath(path)] = key


def _key_for(path: Path) -> str:
    absolute = os.path.abspath(path)
    if absolute in _declared_keys:
        return _declared_keys[absolute]
    for declared, key in _declared_keys.items():     # FILE_conditions.png beside FILE.png
        d = Path(declared)
        if d.parent == Path(absolute).parent and Path(absolute).stem.startswith(d.stem):
            return key
    return "output file"


def _refuse(key: str, path, rule: str):
    raise OutputError(key, str(path), rule)


def _reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def resolve_target(key: str, path) -> Path:
    """Return the regular file that writing ``path`` replaces.

    That is ``path`` itself, or the file a symbolic link points to. Anything else is refused,
    and so is a target whose folder does not exist or cannot take a new file. Nothing is
    created or changed.

    Parameters
    ----------
    key : str
        CLI option the path belongs to (``--out``, ``--plot``), named in a refusal.
    path : str or Path
        The output path.

    Returns
    -------
    Path
        The file to replace (the link's target for a symbolic link).

    Raises
    ------
    OutputError
        If the target is refused or the write fails (one-line refusal with the OS reason).
    """
    p = Path(path)
    if not p.name or p.name in (".", ".."):
        _refuse(key, path, "needs a file name")
    try:
        st = os.lstat(p)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        _refuse(key, path, f"cannot be inspected: {_reason(exc)}")
    target = p
    if st is not None and stat.S_ISLNK(st.st_mode):
        target = Path(os.path.realpath(p))
        try:
            st = os.stat(target)
        except FileNotFoundError:
            _refuse(key, path, f"is a symbolic link to a missing file ({target}); only links "
                               "to regular files are written through")
        except OSError as exc:
            _refuse(key, path, f"is a symbolic link whose target cannot be inspected: "
                               f"{_reason(exc)}")
    if st is not None:
        if stat.S_ISDIR(st.st_mode):
            _refuse(key, path, "is a directory; give a file name")
        if not stat.S_ISREG(st.st_mode):
            _refuse(key, path, "is not a regular file (a device, FIFO or socket); only regular "
                               "files are replaced")
        if not st.st_mode & 0o222 or not os.access(target, os.W_OK):
            _refuse(key, path, "is read-only; make it writable or choose another name")
    parent = target.parent if str(target.parent) else Path(".")
    if not parent.is_dir():
        _refuse(key, path, f"the folder {parent} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        _refuse(key, path, f"the folder {parent} is not writable")
    return target


def probe_target(key: str, path) -> Path:
    """Resolve the target, then create and remove a temporary file in its folder.

    So a folder that takes no new file (``/proc``, a read-only file system, a full disk that
    cannot even allocate an inode) is refused before any computation.

    Parameters
    ----------
    key : str
        CLI option the path belongs to (``--out``, ``--plot``), named in a refusal.
    path : str or Path
        The output path.

    Returns
    -------
    Path
        The file to replace (:func:`resolve_target`).

    Raises
    ------
    OutputError
        If the target is refused or the write fails (one-line refusal with the OS reason).
    """
    target = resolve_target(key, path)
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + target.name + ".", suffix=".part",
                                   dir=target.parent)
        os.close(fd)
        os.unlink(tmp)
    except OSError as exc:
        _refuse(key, path, f"cannot be written: {_reason(exc)}")
    return target


def write_bytes_atomic(target, data: bytes, key: str | None = None) -> Path:
    """Replace the file at ``target`` by ``data`` atomically (see the module docstring).

    Parameters
    ----------
    target : str or Path
        The output path.
    data : bytes
        The file's new content.
    key : str, optional
        CLI option named in a refusal; by default the one declared for the path
        (:func:`declare_output`), else ``"output file"``.

    Returns
    -------
    Path
        ``target`` as given.

    Raises
    ------
    OutputError
        If the target is refused or the write fails (one-line refusal with the OS reason).
    """
    path = Path(target)
    key = key or _key_for(path)
    real = resolve_target(key, path)
    remove_stale_parts(real)
    try:
        mode = stat.S_IMODE(os.stat(real).st_mode) if real.exists() else None
        replace_file_bytes(real, data, mode)
    except OSError as exc:
        _refuse(key, path, f"cannot be written: {_reason(exc)}; any previous file is unchanged")
    return path


def write_atomic(target, writer, key: str | None = None) -> Path:
    """Call ``writer(buffer)`` with an in-memory binary file, then write its bytes atomically.

    Nothing touches the disk if ``writer`` fails.

    Parameters
    ----------
    target : str or Path
        The output path.
    writer : callable
        ``writer(buffer)`` writes the content to a binary file object.
    key : str, optional
        CLI option named in a refusal; by default the one declared for the path
        (:func:`declare_output`), else ``"output file"``.

    Returns
    -------
    Path
        ``target`` as given.

    Raises
    ------
    OutputError
        If the target is refused or the write fails (one-line refusal with the OS reason).
    """
    buffer = io.BytesIO()
    writer(buffer)
    return write_bytes_atomic(target, buffer.getbuffer(), key)


def write_text_atomic(target, text: str, key: str | None = None) -> Path:
    """Write ``text`` as UTF-8 atomically (:func:`write_bytes_atomic`).

    Parameters
    ----------
    target : str or Path
        The output path.
    text : str
        The file's new content.
    key : str, optional
        CLI option named in a refusal; by default the one declared for the path
        (:func:`declare_output`), else ``"output file"``.

    Returns
    -------
    Path
        ``target`` as given.

    Raises
    ------
    OutputError
        If the target is refused or the write fails (one-line refusal with the OS reason).
    """
    return write_bytes_atomic(target, text.encode("utf-8"), key)


def write_netcdf_atomic(target, dataset, key: str | None = None) -> Path:
    """Write an xarray Dataset as NetCDF-4 (h5netcdf), serialised in memory, atomically.

    Parameters
    ----------
    target : str or Path
        The output path.
    dataset : xarray.Dataset
        The data.
    key : str, optional
        CLI option named in a refusal; by default the one declared for the path
        (:func:`declare_output`), else ``"output file"``.

    Returns
    -------
    Path
        ``target`` as given.

    Raises
    ------
    OutputError
        If the target is refused or the write fails (one-line refusal with the OS reason).
    """
    return write_atomic(target, lambda buffer: dataset.to_netcdf(buffer, engine="h5netcdf"), key)
