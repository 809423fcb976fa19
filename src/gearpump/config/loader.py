"""Reading pump files: TOML in, one validated :class:`PumpInput` out.

This module owns the way in from the outside world: reading the TOML file, applying
``--set dotted.key=value`` overrides, and turning any validation failure into exactly one
:class:`gearpump.errors.InputError` that names the dotted key, the value as written and
the rule.
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path

from pydantic import ValidationError

from gearpump.config.diagnostics import MISSING, first_input_error
from gearpump.config.schema import PumpInput
from gearpump.errors import InputError

__all__ = ["MISSING", "apply_overrides", "load_pump_file", "pump_from_dict", "read_toml_file",
           "replace_si"]



_SET_SYNTAX = 'expected dotted.key=value, e.g. gears.facewidth="30 mm"'

#: deepest nesting of tables and arrays a pump file may use (the schema needs 5)
MAX_NESTING = 16


def _nesting_depth(node: object, limit: int) -> int:
    """Depth of nested tables/arrays, counted up to ``limit + 1`` (no deep recursion)."""
    depth, level = 0, [node]
    while level and depth <= limit:
        children = []
        for item in level:
            if isinstance(item, Mapping):
                children.extend(item.values())
            elif isinstance(item, (list, tuple)):
                children.extend(item)
        if not children:
            break
        depth += 1
        level = children
    return depth


def _parse_toml(text: str, key: str, shown: str) -> dict:
    """Parse TOML text with ``tomllib.loads``, its failures turned into one InputError.

    Syntax errors and nesting past the recursion limit become one :class:`InputError` on
    ``key``.
    """
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        raise InputError(key, shown, f"is not valid TOML: {error}") from None
    except RecursionError:
        raise InputError(key, shown, f"nests arrays or tables deeper than {MAX_NESTING} "
                         "levels") from None
    if _nesting_depth(data, MAX_NESTING) > MAX_NESTING:
        raise InputError(key, shown, f"nests arrays or tables deeper than {MAX_NESTING} levels")
    return data


def load_pump_file(path: str | Path, overrides: Iterable[str] = ()) -> PumpInput:
    """Read a TOML pump file, apply ``--set`` overrides and validate it.

    Parameters
    ----------
    path : str or Path
        The pump file.
    overrides : iterable of str
        ``dotted.key=value`` strings, applied in order (see :func:`apply_overrides`).

    Returns
    -------
    PumpInput
        The validated, frozen pump, SI inside.

    Raises
    ------
    InputError
        Key ``"FILE"`` when the file cannot be read or is not valid TOML; key ``"--set"``
        for a malformed override; otherwise the dotted key of the first broken rule.
    """
    path = Path(path)
    raw = read_toml_file(path, "FILE", "pump file")
    return pump_from_dict(apply_overrides(raw, overrides), source=str(path))


def read_toml_file(path: Path, key: str, what: str) -> dict:
    """Read a UTF-8 TOML file; every failure is one InputError on ``key``.

    Parameters
    ----------
    path : Path
        The file.
    key : str
        The name the refusal shows (``"FILE"``, ``"STUDY"``).
    what : str
        What the file should be, for the refusal of a directory (``"pump file"``).

    Returns
    -------
    dict
        The parsed tables.

    Raises
    ------
    InputError
        A missing file, a directory, text that is not UTF-8, a read error or bad TOML.
    """
    try:
        text = path.read_bytes().decode("utf-8-sig")
    except FileNotFoundError:
        raise InputError(key, str(path), "no such file") from None
    except IsADirectoryError:
        raise InputError(key, str(path), f"is a directory, not a {what}") from None
    except UnicodeDecodeError:
        raise InputError(key, str(path), "is not UTF-8 text") from None
    except OSError as error:
        raise InputError(key, str(path), f"cannot be read: {error.strerror}") from None
    return _parse_toml(text, key, str(path))


def pump_from_dict(raw: Mapping, source: str = "<dict>") -> PumpInput:
    """Validate a pump description given as nested dicts (as read from TOML).

    ``pump.name`` defaults to the stem of ``source`` when ``source`` is a path. Values with
    units must be strings such as ``"40 mm"``; a bare number for a dimensional key is an
    error.

    Parameters
    ----------
    raw : Mapping
        Sections as nested dicts.
    source : str
        Where it came from (a pump-file path, or ``"<dict>"``).

    Returns
    -------
    PumpInput
        The validated, frozen pump, SI inside.

    Raises
    ------
    InputError
        For the first broken rule, naming its dotted key (e.g. ``gears.profile_shift[1]``).
    """
    if not isinstance(raw, Mapping):
        raise InputError("FILE", source, "a pump description must be a table of sections")
    data = dict(raw)
    pump = data.get("pump", {})
    if source != "<dict>" and isinstance(pump, Mapping) and "name" not in pump:
        data["pump"] = {**pump, "name": Path(source).stem}
    try:
        return PumpInput.model_validate(data, context={"from_file": True, "source": source})
    except ValidationError as error:
        raise first_input_error(error, data, PumpInput) from None


def replace_si(pump: PumpInput, updates: Mapping[str, object]) -> PumpInput:
    """Return a copy of ``pump`` with dotted keys set to SI values, validated like a pump file.

    ``pump.model_copy(update=...)`` would validate nothing.

    Parameters
    ----------
    pump : PumpInput
        The pump.
    updates : Mapping
        ``{"dotted.key": value}``; a number is taken in the key's SI unit, a string with a unit
        goes through the unit parser.

    Returns
    -------
    PumpInput
        The validated copy.

    Raises
    ------
    InputError
        On the dotted key of the first broken rule.
    """
    return pump.replace(updates)


def apply_overrides(raw: Mapping, overrides: Iterable[str]) -> dict:
    """Return a copy of ``raw`` with each ``dotted.key=value`` override set.

    The value is read as a TOML literal (``[12, 12]``, ``"30 mm"``, ``0.5``, ``true``); when it
    is not one, it is taken as a plain string, so ``gears.facewidth=30mm`` works too.
    Missing intermediate tables are created.

    Parameters
    ----------
    raw : Mapping
        Sections as nested dicts (not changed).
    overrides : iterable of str
        ``dotted.key=value`` strings, applied in order.

    Returns
    -------
    dict
        The updated deep copy.

    Raises
    ------
    InputError
        Key ``"--set"`` for an override without ``=``, with an empty key part or value, or
        one that goes through a key that is not a table.
    """
    result = copy.deepcopy(dict(raw))
    for override in overrides:
        dotted, sep, text = str(override).partition("=")
        parts = [part.strip() for part in dotted.split(".")]
        if not sep or not all(parts):
            raise InputError("--set", override, _SET_SYNTAX)
        if not text.strip():
            raise InputError("--set", override, "no value after '='; " + _SET_SYNTAX)
        table = result
        for depth, part in enumerate(parts[:-1]):
            node = table.setdefault(part, {})
            if not isinstance(node, dict):
                prefix = ".".join(parts[: depth + 1])
                rule = f"'{prefix}' is not a table, so '{dotted.strip()}' cannot be set"
                raise InputError("--set", override, rule)
            table = node
        table[parts[-1]] = _override_value(text, override)
    return result


def _override_value(text: str, override: str = "") -> object:
    """Return a TOML literal if ``text`` is one, else the stripped text as a string."""
    try:
        parsed = tomllib.loads(f"value = {text}")
    except tomllib.TOMLDecodeError:
        return text.strip()
    except RecursionError:
        raise InputError("--set", override or text,
                         f"nests arrays deeper than {MAX_NESTING} levels") from None
    if _nesting_depth(parsed, MAX_NESTING) > MAX_NESTING:
        raise InputError("--set", override or text, f"nests arrays deeper than {MAX_NESTING} levels")
    if set(parsed) != {"value"}:
        return text.strip()
    return parsed["value"]


