"""Measured-data tables (CSV) at the edge: every column header carries its unit in brackets.

For example ``speed [rpm]``, ``delta_p [bar]``, ``flow [L/min]``, ``torque [N*m]``. Values are
converted once to SI with pint; lines starting with ``#`` are comments.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import numpy as np

from gearpump.config.units import parse_quantity
from gearpump.errors import InputError

#: most data rows a table may hold (each row is a simulation) [-]
MAX_ROWS = 10000

_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_]*)\s*(?:\[(.*)\])?\s*$")


def read_table(path, columns: dict[str, str], optional: dict[str, str] | None = None) -> dict:
    """Read a CSV table whose header gives each column's unit (``speed [rpm]``).

    Dimensionless columns use unit ``"1"`` and may be written ``name [-]`` or without
    brackets. Values are converted to the requested SI units with pint.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    columns : dict of str to str
        Required column names and their SI units.
    optional : dict of str to str, optional
        Optional column names and their SI units.

    Returns
    -------
    dict of str to ndarray
        Column name -> values in SI units.

    Raises
    ------
    InputError
        For an unreadable file, a missing column, a wrong unit or a bad value.
    """
    optional = optional or {}
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except UnicodeDecodeError:
        raise InputError(str(path), "", "is not a UTF-8 text (CSV) file") from None
    except OSError as exc:
        raise InputError(str(path), "", f"cannot read the table: {exc.strerror or exc}") from None
    numbered = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
                 if line.strip() and not line.lstrip().startswith("#")]
    rows = list(csv.reader(line for _, line in numbered))
    line_of = [n for n, _ in numbered]
    if not rows:
        raise InputError(str(path), "", "the table is empty")
    if len(rows) == 1:
        raise InputError(str(path), "", "the table has a header but no data rows")
    if len(rows) - 1 > MAX_ROWS:
        raise InputError(str(path), f"{len(rows) - 1} rows", f"at most {MAX_ROWS} data rows")
    header = []
    for cell in rows[0]:
        m = _HEADER.match(cell)
        if not m:
            raise InputError(f"{path.name}: header", cell, 'must look like "name [unit]"')
        header.append((m.group(1), (m.group(2) or "").strip()))
    names = [h[0] for h in header]
    out = {}
    for name, unit in {**columns, **optional}.items():
        if name not in names:
            if name in columns:
                raise InputError(f"{path.name}: columns", ", ".join(names),
                                 f"missing column '{name}' (needs {', '.join(columns)})")
            continue
        j = names.index(name)
        written = header[j][1]
        values = []
        for row, i in zip(rows[1:], line_of[1:]):
            if j >= len(row) or not row[j].strip():
                raise InputError(f"{path.name}: line {i}, {name}", "", "value missing")
            raw = row[j].strip()
            if unit == "1":
                if written not in ("", "-", "1"):
                    raise InputError(f"{path.name}: {name}", written, "is dimensionless: write [-]")
                try:
                    v = float(raw)
                except ValueError:
                    raise InputError(f"{path.name}: line {i}, {name}", raw, "not a number") from None
            else:
                if not written:
                    raise InputError(f"{path.name}: {name}", name,
                                     f"the header needs a unit, e.g. '{name} [{unit}]'")
                v = parse_quantity(f"{path.name}: line {i}, {name}", f"{raw} {written}", unit)
            if not math.isfinite(v):
                raise InputError(f"{path.name}: line {i}, {name}", raw, "must be finite")
            values.append(v)
        out[name] = np.array(values)
    return out


def read_text_column(path, name: str, allowed: tuple[str, ...]) -> list[str] | None:
    """Read a text column (no unit) of a CSV table.

    Parameters
    ----------
    path : str or Path
        The CSV table.
    name : str
        The column's name.
    allowed : tuple of str
        The values a cell may take (case-insensitive).

    Returns
    -------
    list of str or None
        The column's values, lower-case, or None when the table has no such column.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8-sig")
    numbered = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
                if line.strip() and not line.lstrip().startswith("#")]
    rows = list(csv.reader(line for _, line in numbered))
    names = [(_HEADER.match(c).group(1) if _HEADER.match(c) else c.strip()) for c in rows[0]]
    if name not in names:
        return None
    j = names.index(name)
    values = []
    for row, (i, _) in zip(rows[1:], numbered[1:]):
        raw = row[j].strip().lower() if j < len(row) else ""
        if raw not in allowed:
            raise InputError(f"{path.name}: line {i}, {name}", raw or "<missing>",
                             f"must be one of {', '.join(allowed)}")
        values.append(raw)
    return values
