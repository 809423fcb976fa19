"""Writers of signal files and campaign manifests (used by ``gearpump cavitation synth``).

:func:`write_signal` writes ``(n, channels)`` float32 samples in the format of the path's
suffix so that every reader of :mod:`gearpump.campaign.readers` returns exactly the same
float32 values (as float64) and the same sample rate:

* ``.wav``: float WAV (subtype ``FLOAT``), the rate in the header (a whole number of Hz);
* ``.csv``: a header row ``ch0,ch1,...``, the values as ``%.17g`` of their float64 value
  (``%.9g`` would round-trip float32, not the float64 the reader returns);
* ``.h5``/``.hdf5``: one 2-D float32 dataset ``signals`` with the attribute ``sample_rate``;
* ``.tdms``: one group ``signals``, one channel per column, property ``wf_increment`` = 1/rate;
* ``.uff``/``.unv``: one binary data set 58 (58b) per column, single precision, written here
  (pyuff writes 58b one value at a time, in double); its abscissa increment holds 7
  significant digits (the format's field is 13 characters wide), so a reader that takes the
  rate from the file alone gets it to about 5e-7 relative (the campaign's manifest states it).

Every file is written beside its target as ``NAME.part`` and renamed onto it (atomic):
a reader sees the old file or the new one, never a part.
:func:`write_manifest` writes a campaign manifest (TOML) the same way.
"""

# The UFF records are Fortran fixed-width layouts (I6, I10, E13.5 ...); printf formats mirror them.
# ruff: noqa: UP031

from __future__ import annotations

import json
import math
import os
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np

__all__ = ["write_manifest", "write_signal"]


def _atomic(path: Path, write) -> Path:
    """Call ``write(part)`` on ``path.part`` in the same folder, then rename it onto ``path``."""
    path = Path(path)
    part = path.with_suffix(path.suffix + ".part")
    try:
        write(part)
        os.replace(part, path)
    except BaseException:
        part.unlink(missing_ok=True)
        raise
    return path


def _wav(part: Path, data: np.ndarray, rate: float) -> None:
    import soundfile

    if rate != round(rate):
        raise ValueError(f"sample_rate: a WAV file holds a whole number of Hz; got {rate!r}")
    soundfile.write(str(part), data, int(round(rate)), subtype="FLOAT", format="WAV")


def _csv(part: Path, data: np.ndarray, rate: float) -> None:
    header = ",".join(f"ch{i}" for i in range(data.shape[1]))
    np.savetxt(part, data.astype(np.float64), fmt="%.17g", delimiter=",", header=header,
               comments="")


def _hdf5(part: Path, data: np.ndarray, rate: float) -> None:
    import h5py

    with h5py.File(part, "w") as handle:
        dataset = handle.create_dataset("signals", data=data, dtype=np.float32)
        dataset.attrs["sample_rate"] = float(rate)


def _tdms(part: Path, data: np.ndarray, rate: float) -> None:
    from nptdms import ChannelObject, TdmsWriter

    with TdmsWriter(str(part)) as writer:
        writer.write_segment([
            ChannelObject("signals", f"ch{i}", np.ascontiguousarray(data[:, i]),
                          properties={"wf_increment": 1.0 / rate, "wf_start_offset": 0.0})
            for i in range(data.shape[1])])


def _uff_58b(column: int, values: np.ndarray, rate: float) -> bytes:
    """One data set 58 in binary (58b), real single precision, even abscissa.

    Header records as in the UFF data-set 58 description (SDRC I-DEAS; the same layout as
    pyuff's writer): record 1 tags binary with byte order, floating-point format 2 (IEEE
    754), 11 ASCII lines and the byte count; records 6-11 as ASCII; then the raw values.
    """
    order = 1 if sys.byteorder == "little" else 2
    raw = np.ascontiguousarray(values, dtype="<f4" if order == 1 else ">f4").tobytes()
    lines = [
        "%6i" % -1,
        "%6ib%6i%6i%12i%12i%6i%6i%12i%12i" % (58, order, 2, 11, len(raw), 0, 0, 0, 0),
        "%-80s" % f"gearpump channel {column}",
        "%-80s" % "NONE",
        "%-80s" % "NONE",
        "%-80s" % "NONE",
        "%-80s" % "NONE",
        # function type 1 (time response), response node = column + 1, direction 0
        "%5i%10i%5i%10i %10s%10i%4i %10s%10i%4i" % (1, column + 1, 0, 0, "NONE", column + 1,
                                                    0, "NONE", 0, 0),
        # real single precision, even spacing, x_min 0, x_inc = 1/rate (7 digits)
        "%10i%10i%10i%13.5e%13.6e%13.5e" % (2, values.size, 1, 0.0, 1.0 / rate, 0.0),
        "%10i%5i%5i%5i %-20s %-20s" % (17, 0, 0, 0, "Time", "s"),
        "%10i%5i%5i%5i %-20s %-20s" % (0, 0, 0, 0, "Signal", "file unit"),
        "%10i%5i%5i%5i %-20s %-20s" % (0, 0, 0, 0, "NONE", "NONE"),
        "%10i%5i%5i%5i %-20s %-20s" % (0, 0, 0, 0, "NONE", "NONE"),
    ]
    return ("\n".join(lines) + "\n").encode("ascii") + raw + b"%6i\n" % -1


def _uff(part: Path, data: np.ndarray, rate: float) -> None:
    with open(part, "wb") as handle:
        for column in range(data.shape[1]):
            handle.write(_uff_58b(column, data[:, column], rate))


_WRITERS = {".wav": _wav, ".csv": _csv, ".h5": _hdf5, ".hdf5": _hdf5, ".tdms": _tdms,
            ".uff": _uff, ".unv": _uff}


def write_signal(path: Path, data: np.ndarray, sample_rate: float) -> Path:
    """Write samples to a signal file of the path's suffix, atomically.

    Parameters
    ----------
    path : Path
        The target; its suffix picks the format (``.wav .csv .h5 .hdf5 .tdms .uff .unv``).
    data : numpy.ndarray
        ``(n, channels)`` samples [file units]; written as float32 (a float64 array is
        rounded to float32 first).
    sample_rate : float
        Sample rate [Hz], > 0 (a whole number for WAV).

    Returns
    -------
    Path
        ``path``.

    Raises
    ------
    ValueError
        For an unknown suffix, a non-2-D or empty array, non-finite samples or a bad rate.
    """
    path = Path(path)
    writer = _WRITERS.get(path.suffix.lower())
    if writer is None:
        raise ValueError(f"path: unknown signal file type '{path.suffix}'; expected one of "
                         f"{', '.join(_WRITERS)}")
    data = np.asarray(data)
    if data.ndim != 2 or data.shape[0] < 2 or data.shape[1] < 1:
        raise ValueError(f"data: expected (n >= 2, channels >= 1) samples; got {data.shape}")
    data = np.ascontiguousarray(data, dtype=np.float32)
    if not np.isfinite(data).all():
        raise ValueError("data: holds non-finite samples")
    if not (math.isfinite(sample_rate) and sample_rate > 0):
        raise ValueError(f"sample_rate: expected a finite rate > 0 [Hz]; got {sample_rate!r}")
    return _atomic(path, lambda part: writer(part, data, float(sample_rate)))


def _toml_value(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, (str, Path)):
        return json.dumps(str(value) if isinstance(value, str) else value.as_posix(),
                          ensure_ascii=False)
    raise ValueError(f"cannot write {value!r} ({type(value).__name__}) to a manifest")


def write_manifest(path: Path, name: str, pump: str | Path,
                   channels: Sequence[Mapping], runs: Sequence[Mapping]) -> Path:
    """Write a campaign manifest (TOML, issue 13 item 1), atomically.

    Parameters
    ----------
    path : Path
        The manifest file.
    name : str
        ``campaign.name``.
    pump : str or Path
        ``campaign.pump``, as it should be written (relative to the manifest's folder, or
        absolute).
    channels : sequence of mappings
        One per channel: ``name`` and the channel's keys (``kind``, ``column``, ``scale``
        with its unit, e.g. ``"1 m/s^2"``).
    runs : sequence of mappings
        One per run: ``file`` and the run's keys, values with their units (``"1500 rpm"``).

    Returns
    -------
    Path
        ``path``.
    """
    lines = ["[campaign]", f"name = {_toml_value(name)}", f"pump = {_toml_value(pump)}", ""]
    for channel in channels:
        channel = dict(channel)
        lines.append(f"[channels.{channel.pop('name')}]")
        lines += [f"{key} = {_toml_value(value)}" for key, value in channel.items()]
        lines.append("")
    for run in runs:
        lines.append("[[runs]]")
        lines += [f"{key} = {_toml_value(value)}" for key, value in run.items()
                  if value is not None]
        lines.append("")
    text = "\n".join(lines)
    return _atomic(Path(path), lambda part: part.write_text(text, encoding="utf-8"))
