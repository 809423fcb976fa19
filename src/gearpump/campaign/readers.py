"""Streamed readers of measured signals: WAV, CSV, HDF5, TDMS and UFF (issue 13 items 1-2).

:func:`open_signal` opens one run file and returns a :class:`SignalFile`, a context manager
whose :meth:`~SignalFile.blocks` yields the asked columns in blocks of ``block_size`` samples,
as float64 in FILE units (the manifest's ``scale`` is applied by the caller). A file is never
loaded whole, with one exception: a UFF file is read one channel (data set 58) at a time,
since pyuff reads a data set whole (and scans the whole file once when it opens it), so the
asked columns of a UFF file are in memory together while they are streamed.

What each format gives:

* ``.wav`` (soundfile): channels in file order; PCM reads as value / full scale (a 16-bit
  sample ``k`` reads ``k / 32768``), float WAV raw; the rate from the header.
* ``.csv``: one column per channel, a non-numeric first row is a header; separator ``,``,
  ``;`` or tab (from the first row); the rate from the manifest (required).
* ``.h5``/``.hdf5`` (h5py): the single 2-D dataset of the file ``(n_samples, n_channels)``,
  else the 1-D datasets of the root group in name order; the rate from an attribute
  ``sample_rate`` [Hz] on the dataset(s) or the file, else the manifest.
* ``.tdms`` (npTDMS, streaming): the channels of all groups in file order; the rate from the
  channel property ``wf_increment`` [s] (= 1 / rate).
* ``.uff``/``.unv`` (pyuff): the data sets of type 58 in file order; the rate from the
  abscissa increment. The format writes that increment with 6 to 7 significant digits, so a
  UFF rate is checked against the manifest's to 1e-5 and the manifest's is used when given.

Every failure (unreadable or empty file, a non-finite sample met while streaming, channels of
unequal length, a column out of range, no rate anywhere, an unknown suffix, a file rate that
disagrees with the manifest's by more than 1e-9 relative; a file rate that agrees gives way
to the manifest's, so that every format gives the same rate) is one
:class:`gearpump.errors.InputError` on the caller's key (``runs[3].file``), the file's path as
value and the rule.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

import numpy as np

from gearpump.errors import InputError

__all__ = ["RATE_TOLERANCE", "SUFFIXES", "SignalFile", "check_columns", "open_signal"]

#: the signal file types read, by suffix (lower case)
SUFFIXES = (".wav", ".csv", ".h5", ".hdf5", ".tdms", ".uff", ".unv")
#: largest relative difference allowed between a file's sample rate and the manifest's [-]
RATE_TOLERANCE = 1e-9
#: the same for UFF, whose abscissa increment is written with 6 significant digits [-]
UFF_RATE_TOLERANCE = 1e-5


class SignalFile:
    """An open run file: its rate, its size and a block reader. A context manager.

    Attributes
    ----------
    path : Path
        The file.
    key : str
        The manifest key named in a refusal (``runs[3].file``).
    sample_rate : float
        Sample rate [Hz] (from the file, else the manifest's).
    n_samples : int
        Samples per channel [-].
    n_columns : int
        Channels in the file [-].
    """

    format = "signal"

    def __init__(self, path: Path, key: str):
        self.path = Path(path)
        self.key = key
        self.sample_rate = math.nan
        self.n_samples = 0
        self.n_columns = 0

    # -- refusals and checks shared by every format
    def refuse(self, rule: str) -> InputError:
        """Return the refusal of this file: ``key = "path": rule``.

        Parameters
        ----------
        rule : str
            What is wrong with the file.

        Returns
        -------
        InputError
            The one-line refusal (the caller raises it).
        """
        return InputError(self.key, str(self.path), rule)

    def _set_rate(self, file_rate: float | None, manifest_rate: float | None,
                  tolerance: float = RATE_TOLERANCE, prefer_manifest: bool = False) -> None:
        if file_rate is not None and not (math.isfinite(file_rate) and file_rate > 0):
            raise self.refuse(f"holds an invalid sample rate {file_rate!r}")
        if file_rate is None:
            if manifest_rate is None:
                raise self.refuse("carries no sample rate; give the run's sample_rate")
            self.sample_rate = float(manifest_rate)
            return
        if manifest_rate is not None and abs(file_rate - manifest_rate) > tolerance * manifest_rate:
            raise self.refuse(f"its sample rate {file_rate:.10g} Hz disagrees with the run's "
                              f"sample_rate {manifest_rate:.10g} Hz")
        # agreeing rates: the manifest's, as written (TDMS and UFF store 1/rate, whose inverse
        # is off in the last digits: the same run must give the same rate in every format)
        self.sample_rate = float(manifest_rate if manifest_rate else file_rate)

    def _check_size(self) -> None:
        if self.n_columns < 1 or self.n_samples < 1:
            raise self.refuse("holds no samples")

    def _check_block_columns(self, columns: Sequence[int]) -> list[int]:
        columns = [int(c) for c in columns]
        if not columns:
            raise ValueError("columns: ask for at least one column")
        for column in columns:
            if not 0 <= column < self.n_columns:
                raise self.refuse(f"has no column {column}: it holds {self.n_columns} "
                                  f"(0 to {self.n_columns - 1})")
        return columns

    # -- streaming
    def blocks(self, columns: Sequence[int], block_size: int) -> Iterator[np.ndarray]:
        """Yield the asked columns in consecutive blocks of samples.

        Parameters
        ----------
        columns : sequence of int
            File columns [-], in the order wanted (repeats allowed).
        block_size : int
            Samples per block [-], >= 1; the last block may be shorter.

        Returns
        -------
        iterator of numpy.ndarray
            ``(m, len(columns))`` float64 [file units]; ``m = block_size`` except for the
            last block. The columns are checked now; a non-finite sample is refused when
            its block is read.
        """
        columns = self._check_block_columns(columns)
        if isinstance(block_size, bool) or int(block_size) != block_size or block_size < 1:
            raise ValueError(f"block_size: expected a whole number >= 1; got {block_size!r}")
        return self._checked_blocks(columns, int(block_size))

    def _checked_blocks(self, columns: list[int], block_size: int) -> Iterator[np.ndarray]:
        start = 0
        for block in self._raw_blocks(columns, block_size):
            count = block.shape[0]
            if start + count > self.n_samples or (count != block_size
                                                  and start + count != self.n_samples):
                raise self.refuse(f"gave {count} samples at sample {start}; the file "
                                  f"announces {self.n_samples}")
            bad = ~np.isfinite(block)
            if bad.any():
                row, col = np.argwhere(bad)[0]
                raise self.refuse(f"sample {start + row} of column {columns[col]} is "
                                  f"{block[row, col]!r}, not a finite number")
            start += count
            yield block
        if start != self.n_samples:
            raise self.refuse(f"ends after {start} samples; it announces {self.n_samples}")

    def _raw_blocks(self, columns: list[int], block_size: int) -> Iterator[np.ndarray]:
        """Blocks by random access: ``_read(start, count, columns)`` per block."""
        for start in range(0, self.n_samples, block_size):
            count = min(block_size, self.n_samples - start)
            try:
                block = self._read(start, count, columns)
            except InputError:
                raise
            except Exception as error:  # each library raises its own types for a bad file
                raise self.refuse(f"cannot be read as {self.format} at sample {start}: "
                                  f"{error}") from None
            yield np.asarray(block, dtype=np.float64).reshape(-1, len(columns))

    def _read(self, start: int, count: int, columns: list[int]) -> np.ndarray:
        raise NotImplementedError

    def close(self) -> None:
        """Close the file (idempotent)."""

    def __enter__(self) -> SignalFile:
        """Return the open file (a context manager)."""
        return self

    def __exit__(self, *exc) -> None:
        """Close the file on leaving the ``with`` block."""
        self.close()


#: bytes per sample of the usual WAV subtypes (for the truncation check)
_WAV_SAMPLE_BYTES = {"PCM_U8": 1, "PCM_16": 2, "PCM_24": 3, "PCM_32": 4, "FLOAT": 4,
                     "DOUBLE": 8}


def _riff_data_bytes(path: Path) -> int | None:
    """Return the size the ``data`` chunk of a RIFF WAV file announces [bytes] (None: not found).

    libsndfile reads a cut file as a shorter one; the announced size tells the cut.
    """
    with open(path, "rb") as handle:
        if handle.read(4) != b"RIFF" or len(handle.read(4)) != 4 or handle.read(4) != b"WAVE":
            return None
        while len(head := handle.read(8)) == 8:
            size = int.from_bytes(head[4:], "little")
            if head[:4] == b"data":
                return None if size == 0xFFFFFFFF else size
            handle.seek(size + (size & 1), 1)
    return None


class _WavFile(SignalFile):
    format = "WAV"

    def __init__(self, path, sample_rate, key):
        import soundfile

        super().__init__(path, key)
        self._file = soundfile.SoundFile(str(path))
        self.n_samples = int(self._file.frames)
        self.n_columns = int(self._file.channels)
        self._check_size()
        declared = _riff_data_bytes(self.path)
        frame_bytes = self.n_columns * _WAV_SAMPLE_BYTES.get(self._file.subtype, 0)
        if declared is not None and frame_bytes and declared // frame_bytes > self.n_samples:
            raise self.refuse(f"is truncated: its header announces {declared // frame_bytes} "
                              f"samples, it holds {self.n_samples}")
        self._set_rate(float(self._file.samplerate), sample_rate)

    def _read(self, start, count, columns):
        self._file.seek(start)
        data = self._file.read(count, dtype="float64", always_2d=True)
        if data.shape[0] != count:
            raise self.refuse(f"ends after {start + data.shape[0]} samples; its header "
                              f"announces {self.n_samples} (truncated?)")
        return data[:, columns]

    def close(self):
        self._file.close()


def _csv_layout(path: Path) -> tuple[str, bool, int, int]:
    """Separator, header present, fields per row, data rows (newlines counted in bytes)."""
    with open(path, "rb") as handle:
        first = handle.readline()
        handle.seek(0)
        newlines, tail = 0, b""
        while chunk := handle.read(1 << 22):
            newlines += chunk.count(b"\n")
            tail = (tail + chunk)[-4096:]
    content = tail.rstrip(b"\r\n \t")
    if not first.strip() or not content:
        return ",", False, 0, 0
    # rows = the newlines before the trailing blank lines, plus the last (non-blank) row
    lines = newlines - (tail.count(b"\n") - content.count(b"\n")) + 1
    text = first.decode("utf-8", errors="replace").strip()
    separator = next((s for s in (",", ";", "\t") if s in text), ",")
    fields = [f.strip() for f in text.split(separator)]
    try:
        [float(f) for f in fields]
        header = False
    except ValueError:
        header = True
    return separator, header, len(fields), lines - int(header)


class _CsvFile(SignalFile):
    format = "CSV"

    def __init__(self, path, sample_rate, key):
        super().__init__(path, key)
        self._separator, self._header, self.n_columns, self.n_samples = _csv_layout(self.path)
        self._check_size()
        self._set_rate(None, sample_rate)

    def _raw_blocks(self, columns, block_size):
        import pandas

        wanted = sorted(set(columns))
        order = [wanted.index(c) for c in columns]
        reader = pandas.read_csv(
            self.path, sep=self._separator, header=None, skiprows=int(self._header),
            usecols=wanted, dtype=np.float64, chunksize=block_size, nrows=self.n_samples,
            skip_blank_lines=False,
            na_filter=True, engine="c")
        row = 0
        try:
            with reader:
                for chunk in reader:
                    data = chunk.to_numpy(dtype=np.float64)[:, order]
                    row += data.shape[0]
                    yield data
        except InputError:
            raise
        except Exception as error:  # pandas' parser errors and float conversions
            first_line = row + 1 + int(self._header)
            raise self.refuse(f"is not a table of numbers (after line {first_line}): "
                              f"{str(error).splitlines()[0] if str(error) else error!r}") from None


class _Hdf5File(SignalFile):
    format = "HDF5"

    def __init__(self, path, sample_rate, key):
        import h5py

        super().__init__(path, key)
        self._file = h5py.File(self.path, "r")
        matrices = []
        self._file.visititems(lambda name, item: matrices.append(item)
                              if isinstance(item, h5py.Dataset) and item.ndim == 2 else None)
        if len(matrices) > 1:
            names = ", ".join(m.name for m in matrices)
            raise self.refuse(f"holds several 2-D datasets ({names}); keep one")
        if matrices:
            self._columns = None
            self._matrix = matrices[0]
            datasets = [self._matrix]
            self.n_samples, self.n_columns = (int(s) for s in self._matrix.shape)
        else:
            datasets = [self._file[n] for n in sorted(self._file)
                        if isinstance(self._file[n], h5py.Dataset) and self._file[n].ndim == 1]
            if not datasets:
                raise self.refuse("holds no 2-D dataset and no 1-D dataset in its root group")
            lengths = {d.name: int(d.shape[0]) for d in datasets}
            if len(set(lengths.values())) > 1:
                raise self.refuse(f"its channels differ in length: {lengths}")
            self._columns = datasets
            self.n_samples, self.n_columns = int(datasets[0].shape[0]), len(datasets)
        for dataset in datasets:
            if dataset.dtype.kind not in "fiu":
                raise self.refuse(f"dataset {dataset.name} holds {dataset.dtype}, not numbers")
        self._check_size()
        rates = {float(d.attrs["sample_rate"]) for d in datasets if "sample_rate" in d.attrs}
        if len(rates) > 1:
            raise self.refuse(f"its datasets state different sample_rate attributes {rates}")
        if not rates and "sample_rate" in self._file.attrs:
            rates = {float(self._file.attrs["sample_rate"])}
        self._set_rate(rates.pop() if rates else None, sample_rate)

    def _read(self, start, count, columns):
        stop = start + count
        if self._columns is not None:
            return np.stack([self._columns[c][start:stop] for c in columns], axis=1)
        wanted = sorted(set(columns))
        if wanted[-1] - wanted[0] + 1 == len(wanted):   # a contiguous slice reads fastest
            data = self._matrix[start:stop, wanted[0]:wanted[-1] + 1]
        else:
            data = self._matrix[start:stop, wanted]
        return data[:, [wanted.index(c) for c in columns]]

    def close(self):
        self._file.close()


class _TdmsFile(SignalFile):
    format = "TDMS"

    def __init__(self, path, sample_rate, key):
        from nptdms import TdmsFile

        super().__init__(path, key)
        # our own handle: npTDMS leaves its own open when it refuses a file
        self._handle = open(self.path, "rb")
        try:
            self._file = TdmsFile.open(self._handle)
        except BaseException:
            self._handle.close()
            raise
        self._channels = [c for g in self._file.groups() for c in g.channels()]
        self.n_columns = len(self._channels)
        if not self._channels:
            raise self.refuse("holds no channel")
        lengths = {c.path: len(c) for c in self._channels}
        if len(set(lengths.values())) > 1:
            raise self.refuse(f"its channels differ in length: {lengths}")
        self.n_samples = len(self._channels[0])
        self._check_size()
        increments = {float(c.properties["wf_increment"]) for c in self._channels
                      if "wf_increment" in c.properties}
        if len(increments) > 1:
            raise self.refuse(f"its channels state different wf_increment {increments}")
        increment = increments.pop() if increments else None
        if increment is not None and not increment > 0:
            raise self.refuse(f"holds an invalid wf_increment {increment!r}")
        self._set_rate(None if increment is None else 1.0 / increment, sample_rate)

    def _read(self, start, count, columns):
        out = np.empty((count, len(columns)))
        for j, column in enumerate(columns):
            channel = self._channels[column]
            if np.dtype(channel.dtype).kind not in "fiu":
                raise self.refuse(f"channel {channel.path} holds {channel.dtype}, not numbers")
            out[:, j] = channel.read_data(offset=start, length=count)
        return out

    def close(self):
        self._file.close()
        self._handle.close()


class _UffFile(SignalFile):
    format = "UFF"

    def __init__(self, path, sample_rate, key):
        import pyuff

        super().__init__(path, key)
        self._uff = pyuff.UFF(str(self.path))
        types = list(self._uff.get_set_types())
        self._sets = [i for i, t in enumerate(types) if int(t) == 58]
        if not self._sets:
            raise self.refuse("holds no data set of type 58 (function at a node)")
        increments, lengths = set(), {}
        for index in self._sets:
            head = self._uff.read_sets(index, header_only=True)
            if int(head["ord_data_type"]) not in (2, 4):
                raise self.refuse(f"data set {index} holds complex values")
            if int(head["abscissa_spacing"]) != 1:
                raise self.refuse(f"data set {index} is unevenly sampled")
            increments.add(float(head["abscissa_inc"]))
            lengths[index] = int(head["num_pts"])
        if len(set(lengths.values())) > 1:
            raise self.refuse(f"its channels differ in length: {lengths}")
        if len(increments) > 1:
            raise self.refuse(f"its channels state different abscissa increments {increments}")
        self.n_columns, self.n_samples = len(self._sets), lengths[self._sets[0]]
        self._check_size()
        increment = increments.pop()
        if not increment > 0:
            raise self.refuse(f"holds an invalid abscissa increment {increment!r}")
        self._set_rate(1.0 / increment, sample_rate, UFF_RATE_TOLERANCE, prefer_manifest=True)

    def _raw_blocks(self, columns, block_size):
        loaded = {}
        for column in dict.fromkeys(columns):         # one data set at a time, once each
            try:
                data = np.asarray(self._uff.read_sets(self._sets[column])["data"], np.float64)
            except Exception as error:  # pyuff raises bare Exceptions
                raise self.refuse(f"cannot be read as UFF: {error}") from None
            if data.shape != (self.n_samples,):
                raise self.refuse(f"data set {self._sets[column]} holds {data.size} values; "
                                  f"its header announces {self.n_samples}")
            loaded[column] = data
        for start in range(0, self.n_samples, block_size):
            stop = min(start + block_size, self.n_samples)
            yield np.stack([loaded[c][start:stop] for c in columns], axis=1)


_READERS = {".wav": _WavFile, ".csv": _CsvFile, ".h5": _Hdf5File, ".hdf5": _Hdf5File,
            ".tdms": _TdmsFile, ".uff": _UffFile, ".unv": _UffFile}


def open_signal(path: Path, sample_rate: float | None, key: str) -> SignalFile:
    """Open one run file for streaming.

    Parameters
    ----------
    path : Path
        The signal file; its suffix picks the reader (:data:`SUFFIXES`).
    sample_rate : float or None
        The manifest's sample rate [Hz]; required where the file carries none (CSV).
    key : str
        The manifest key named in a refusal (``runs[3].file``).

    Returns
    -------
    SignalFile
        The open file (a context manager; close it).

    Raises
    ------
    InputError
        On ``key``, for an unknown suffix, a missing, unreadable or empty file, unequal
        channel lengths, a missing or disagreeing sample rate.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in _READERS:
        raise InputError(key, str(path), f"unknown signal file type '{path.suffix}'; expected "
                         f"one of {', '.join(SUFFIXES)}")
    if not path.is_file():
        raise InputError(key, str(path), "no such file")
    reader = _READERS[suffix]
    opened = None
    try:
        opened = object.__new__(reader)
        reader.__init__(opened, path, sample_rate, key)
        return opened
    except Exception as error:  # each library raises its own types for a bad file
        if opened is not None and hasattr(opened, "_file"):
            try:
                opened.close()
            except Exception:  # closing a half-open file: the first error is the one to show
                pass
        if isinstance(error, InputError):
            raise
        text = str(error).splitlines()[0] if str(error) else type(error).__name__
        raise InputError(key, str(path), f"cannot be read as {reader.format}: {text}") from None


def check_columns(sig: SignalFile, columns: dict[str, int],
                  key_of: Callable[[str], str]) -> None:
    """Refuse a channel whose column the file does not have.

    Parameters
    ----------
    sig : SignalFile
        The open file.
    columns : dict of str to int
        Channel name -> file column [-].
    key_of : callable
        Channel name -> the key named in the refusal (``channels.acc.column``).

    Raises
    ------
    InputError
        On ``key_of(name)`` for the first column out of range.
    """
    for name, column in columns.items():
        if not 0 <= column < sig.n_columns:
            raise InputError(key_of(name), column,
                             f"{sig.path.name} holds {sig.n_columns} columns (0 to "
                             f"{sig.n_columns - 1})")
