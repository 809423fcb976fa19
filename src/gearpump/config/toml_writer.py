"""Writing pump files: nested dicts to TOML text, SI floats to quantities with units.

This module owns the way out to TOML (the standard library reads TOML but does not write it):
:func:`dumps_toml` turns the nested dicts that ``tomllib`` gives into text that ``tomllib``
reads back to the same dicts, :func:`format_quantity` writes an SI float in a chosen unit with
the fewest digits that parse back to the same float, and :func:`pump_file_text` writes a pump
file with some keys changed (the best designs of an optimisation, the points of a study).

The TOML written follows TOML 1.0.0 (https://toml.io/en/v1.0.0): basic strings with the
escapes of its "String" section, floats as Python's shortest round-trip ``repr``, keys bare
when they only hold ``A-Za-z0-9_-`` and quoted otherwise, a table's key/value pairs before its
sub-tables, ``[a.b]`` headers for tables and ``[[a]]`` for arrays of tables.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Mapping
from decimal import Decimal

import numpy as np

from gearpump.config.units import UNIT_REGISTRY, parse_quantity
from gearpump.errors import InputError

__all__ = ["dumps_toml", "format_quantity", "pump_file_text"]

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
#: TOML's short escapes; every other control character is written as \uXXXX
_ESCAPES = {'"': '\\"', "\\": "\\\\", "\b": "\\b", "\t": "\\t", "\n": "\\n", "\f": "\\f",
            "\r": "\\r"}
_INT64 = (-(2 ** 63), 2 ** 63 - 1)
#: the SI units the pump-file schema converts to; a unit of the same dimension maps to it
_SI_UNITS = ("m", "m^2", "m^3", "m^3/rev", "rad", "rad/s", "Pa", "Pa*s", "K", "kg", "kg/m^3",
             "kg*m^2", "s", "N", "N/m", "N*m/rad", "m^3/s", "1/s")
#: most significant digits a float needs to round-trip (IEEE 754 binary64)
_MAX_DIGITS = 17


def _path(parent: str, key: str) -> str:
    return f"{parent}.{key}" if parent else key


def _key(key: object, path: str) -> str:
    """Write a TOML key: bare when it can be, else a basic string."""
    if not isinstance(key, str):
        raise InputError(path or "<root>", key, "a TOML key must be a string")
    return key if _BARE_KEY.fullmatch(key) else _string(key, path)


def _string(text: str, path: str) -> str:
    out = []
    for char in text:
        code = ord(char)
        if char in _ESCAPES:
            out.append(_ESCAPES[char])
        elif code < 0x20 or code == 0x7F:
            out.append(f"\\u{code:04X}")
        elif 0xD800 <= code <= 0xDFFF:
            raise InputError(path, text, "a string must not hold a lone surrogate (not UTF-8)")
        else:
            out.append(char)
    return '"' + "".join(out) + '"'


def _is_table_array(value: object) -> bool:
    return isinstance(value, (list, tuple)) and len(value) > 0 and all(
        isinstance(item, Mapping) for item in value)


def _inline(value: object, path: str) -> str:
    """Write a value as TOML on one line (scalars, arrays, inline tables)."""
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        number = int(value)
        if not _INT64[0] <= number <= _INT64[1]:
            raise InputError(path, number, "a TOML integer must fit in 64 bits")
        return str(number)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            raise InputError(path, number, "must be a finite number")
        return float.__repr__(number)
    if isinstance(value, str):
        return _string(value, path)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_inline(item, f"{path}[{i}]") for i, item in enumerate(value)) + "]"
    if isinstance(value, Mapping):
        pairs = [f"{_key(k, path)} = {_inline(v, _path(path, str(k)))}" for k, v in value.items()]
        return "{" + ", ".join(pairs) + "}"
    rule = "has no TOML form (None)" if value is None else (
        f"has no TOML form ({type(value).__name__}); write a string, number, boolean, list "
        "or table")
    raise InputError(path, value, rule)


def _table(lines: list[str], table: Mapping, header: list[str], path: str) -> None:
    """Append ``table``'s pairs, then its sub-tables and arrays of tables, to ``lines``."""
    later = []
    for key, value in table.items():
        here = _path(path, str(key))
        name = _key(key, path)
        if isinstance(value, Mapping) or _is_table_array(value):
            later.append((name, value, here))
        else:
            lines.append(f"{name} = {_inline(value, here)}")
    for name, value, here in later:
        if isinstance(value, Mapping):
            if lines:
                lines.append("")
            lines.append("[" + ".".join([*header, name]) + "]")
            _table(lines, value, [*header, name], here)
        else:
            for index, item in enumerate(value):
                if lines:
                    lines.append("")
                lines.append("[[" + ".".join([*header, name]) + "]]")
                _table(lines, item, [*header, name], f"{here}[{index}]")


def dumps_toml(data: Mapping) -> str:
    """Write nested dicts as TOML text that ``tomllib.loads`` reads back to the same dicts.

    Parameters
    ----------
    data : Mapping
        Tables of strings, integers (64-bit), finite floats, booleans, lists and tables;
        a non-empty list of tables is written as an array of tables (``[[a]]``). A tuple is
        written as an array (it reads back as a list); numpy scalars as their Python values.

    Returns
    -------
    str
        The TOML document, ending in a newline.

    Raises
    ------
    InputError
        On the dotted key (``casing.radial_clearance[1]``) of a None, a NaN or infinite
        float, an integer outside 64 bits, a non-string key, a lone surrogate or a value of
        another type.
    """
    if not isinstance(data, Mapping):
        raise InputError("<root>", data, "a TOML document must be a table")
    lines: list[str] = []
    _table(lines, data, [], "")
    return "\n".join(lines) + "\n" if lines else ""


def _si_unit(unit: str) -> str:
    """Return the schema's SI unit of ``unit``'s dimension (else pint's base units)."""
    try:
        dimensionality = UNIT_REGISTRY.parse_units(unit).dimensionality
    except Exception:  # pint raises several unrelated types for a malformed unit text
        raise InputError("unit", unit, "unknown unit") from None
    for candidate in _SI_UNITS:
        if UNIT_REGISTRY.parse_units(candidate).dimensionality == dimensionality:
            return candidate
    return str(UNIT_REGISTRY.Quantity(1.0, unit).to_base_units().units)


def _positional(scientific: str) -> str:
    """Rewrite a number in scientific form positionally where ``repr`` would."""
    number = Decimal(scientific)
    exponent = number.adjusted()
    if -4 <= exponent < 16:
        text = format(number, "f")
        return text.rstrip("0").rstrip(".") if "." in text else text
    mantissa = format(number.scaleb(-exponent), "f")
    mantissa = mantissa.rstrip("0").rstrip(".") if "." in mantissa else mantissa
    return f"{mantissa}e{exponent:+03d}"


def _rounded(magnitude: float, digits: int) -> str:
    """Write ``magnitude`` rounded to ``digits`` significant digits."""
    return _positional(f"{magnitude:.{digits - 1}e}")


def format_quantity(value_si: float, unit: str, si_unit: str | None = None) -> str:
    """Write an SI value as a pump-file quantity in ``unit`` with the fewest digits.

    The magnitude in ``unit`` is written with 1 to 17 significant digits, the fewest whose
    string :func:`~gearpump.config.units.parse_quantity` reads back to exactly ``value_si``
    (``(2.7e-3, "mm")`` gives ``"2.7 mm"``); when the unit conversion is inexact and no
    such string exists, the neighbouring floats of the magnitude are tried and the string
    that reads back nearest to ``value_si`` is kept: one ulp off at most over the ranges of
    pump quantities (tests/unit/test_toml_writer.py). An offset unit loses digits where the
    offset cancels the value (``degC`` near 0 K), and so more than one ulp there.

    Parameters
    ----------
    value_si : float
        The value [``si_unit``].
    unit : str
        The unit to write it in (pint syntax): ``"mm"``, ``"um"``, ``"bar"``, ``"rpm"``,
        ``"degC"``, ``"mPa*s"``, ``"cm^3/rev"``.
    si_unit : str or None
        The unit of ``value_si``; by default the pump-file schema's SI unit of the same
        dimension (``"m"``, ``"Pa"``, ``"rad/s"``, ``"K"``, ``"Pa*s"``, ``"m^3/rev"``, ...).

    Returns
    -------
    str
        ``"<number> <unit>"``.

    Raises
    ------
    InputError
        On key ``"unit"`` for an unknown unit or one of another dimension than ``si_unit``,
        ``"value"`` for a value that is not a finite number.
    """
    if isinstance(value_si, bool) or not isinstance(value_si, (int, float, np.integer,
                                                                np.floating)):
        raise InputError("value", value_si, "must be a number")
    value_si = float(value_si)
    if not math.isfinite(value_si):
        raise InputError("value", value_si, "must be a finite number")
    target = _si_unit(unit) if si_unit is None else si_unit
    try:
        magnitude = float(UNIT_REGISTRY.Quantity(value_si, target).to(unit).magnitude)
    except Exception:  # pint: unknown unit or dimensionality mismatch
        raise InputError("unit", unit, f"cannot express a value in {target} in this unit") from None
    if not math.isfinite(magnitude):
        raise InputError("value", value_si, f"is not a finite number in {unit}")

    def back(text: str) -> float:
        return parse_quantity("value", f"{text} {unit}", target)

    best, best_error = None, math.inf
    texts = [_rounded(magnitude, digits) for digits in range(1, _MAX_DIGITS + 1)]
    up = down = magnitude
    for _ in range(4):                    # the neighbouring floats, nearest first
        up, down = float(np.nextafter(up, math.inf)), float(np.nextafter(down, -math.inf))
        texts += [_positional(repr(down)), _positional(repr(up))]
    for text in texts:
        error = abs(back(text) - value_si)
        if error == 0:
            return f"{text} {unit}"
        if error < best_error:
            best, best_error = text, error
    return f"{best} {unit}"


_INDEXED = re.compile(r"(?P<key>[^\[\]]+)\[(?P<index>\d+)\]")


def _set(result: dict, dotted: str, value: object) -> None:
    """Set ``dotted`` (``a.b.c`` or ``a.b.c[i]``) in ``result``, making missing tables."""
    parts = [part.strip() for part in dotted.split(".")]
    if not all(parts):
        raise InputError(dotted, value, "expected a dotted key such as casing.lateral_clearance")
    table = result
    for depth, part in enumerate(parts[:-1]):
        node = table.setdefault(part, {})
        if not isinstance(node, dict):
            prefix = ".".join(parts[: depth + 1])
            raise InputError(dotted, value, f"'{prefix}' is not a table, so this key cannot be set")
        table = node
    last = parts[-1]
    indexed = _INDEXED.fullmatch(last)
    if indexed is None:
        if "[" in last or "]" in last:
            raise InputError(dotted, value, "an item is written key[index], e.g. "
                             "casing.radial_clearance[1]")
        table[last] = value
        return
    name, index = indexed["key"], int(indexed["index"])
    if name not in table:
        raise InputError(dotted, value, f"'{name}' is not in the pump file, so one of its items "
                         "cannot be set")
    current = table[name]
    if isinstance(current, dict):
        raise InputError(dotted, value, f"'{name}' is a table, not a per-gear value")
    items = list(current) if isinstance(current, (list, tuple)) else [current, current]
    if index >= len(items):
        raise InputError(dotted, value, f"'{name}' has {len(items)} items: the index must be "
                         f"below {len(items)}")
    items[index] = value
    table[name] = items


def _comment(header: str) -> list[str]:
    lines = []
    for line in header.splitlines():
        clean = "".join(" " if (ord(c) < 0x20 and c != "\t") or ord(c) == 0x7F else c
                        for c in line)
        lines.append(f"# {clean}".rstrip())
    return lines


def pump_file_text(raw: Mapping, updates: Mapping[str, object], header: str = "") -> str:
    """Return a pump file's TOML with some keys changed, under a comment header.

    Parameters
    ----------
    raw : Mapping
        The pump file as ``tomllib`` reads it (not changed).
    updates : Mapping
        ``{"dotted.key": value}``: the value as a pump file writes it (``"2.9 mm"``, ``0.2``,
        ``["20 um", "22 um"]``). ``"casing.radial_clearance[1]"`` sets one item of a
        per-gear value (a single value is made a pair first). Missing tables are created.
    header : str
        Text of the comment block at the top; each of its lines becomes ``# line``.

    Returns
    -------
    str
        The TOML text; :func:`gearpump.config.load_pump_file` reads it once written to a file.

    Raises
    ------
    InputError
        On the dotted key of an update that goes through a value that is not a table, an item
        of a missing key or past the end of a list, or of a value with no TOML form.
    """
    result = copy.deepcopy(dict(raw))
    for dotted, value in updates.items():
        _set(result, str(dotted), value)
    comment = _comment(header)
    body = dumps_toml(result)
    return "\n".join(comment) + ("\n\n" if comment else "") + body
