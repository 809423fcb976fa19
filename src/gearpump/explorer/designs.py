"""The designs the explorer edits: a pump file's tables, changed one key at a time.

A :class:`Design` holds the raw tables of a pump file (strings with units, as written) and the
validated :class:`~gearpump.config.schema.PumpInput` they give. :meth:`Design.edit` sets one
dotted key with exactly the semantics of ``--set KEY=VALUE`` (the text is a TOML literal, or
else a plain string) and validates the result with the pump file's rules: a valid edit
replaces the design, an invalid one leaves it as it was and returns the standing one-line
refusal. Nothing here touches a file: the server reads the pump file once, and an edited
design leaves only as a download (:meth:`Design.toml`).
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from gearpump.config.loader import apply_overrides, pump_from_dict, read_toml_file
from gearpump.config.schema import PumpInput
from gearpump.errors import InputError

__all__ = ["Design", "EditResult", "field_rows"]


def _shown(value) -> str:
    """A raw value as the text its input field shows (TOML for lists and numbers)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, list):
        return "[" + ", ".join(f'"{v}"' if isinstance(v, str) else _shown(v) for v in value) + "]"
    return repr(value)


def field_rows(raw: Mapping, prefix: str = "") -> list[dict]:
    """Return the editable leaves of a pump file's tables, in file order.

    Parameters
    ----------
    raw : Mapping
        The tables as read by ``tomllib``.
    prefix : str
        Dotted prefix (used in recursion).

    Returns
    -------
    list of dict
        ``{"key": "gears.facewidth", "section": "gears", "text": "7.4973 mm"}`` per leaf; an
        array of tables (``lateral_grooves``) is one field holding its TOML text.
    """
    rows = []
    for name, value in raw.items():
        key = f"{prefix}{name}"
        if isinstance(value, Mapping):
            rows.extend(field_rows(value, f"{key}."))
        elif isinstance(value, list) and value and isinstance(value[0], Mapping):
            continue                            # arrays of tables: edited in the file only
        else:
            rows.append({"key": key, "section": key.split(".")[0], "text": _shown(value)})
    return rows


@dataclass
class EditResult:
    """The outcome of one edit.

    Attributes
    ----------
    ok : bool
        Whether the design took the value.
    key : str
        The key edited.
    error : str
        The one-line refusal (empty when ``ok``).
    error_key : str
        The key the refusal names (it may differ from ``key``: a rule across keys).
    """

    ok: bool
    key: str
    error: str = ""
    error_key: str = ""


class Design:
    """One design: raw pump-file tables and their validated pump.

    Parameters
    ----------
    raw : Mapping
        The pump file's tables.
    source : str
        Where they came from (a path, or a name), for messages and ``pump.name``.
    """

    def __init__(self, raw: Mapping, source: str):
        self.source = source
        self.raw = copy.deepcopy(dict(raw))
        self.pump: PumpInput = pump_from_dict(self.raw, source=source)
        self.invalid: dict[str, str] = {}        # key -> the refused text shown in its field

    @classmethod
    def from_file(cls, path: str | Path) -> Design:
        """Read a pump file (the standing refusals when it is not one).

        Parameters
        ----------
        path : str or Path
            The pump file.

        Returns
        -------
        Design
            Its design.
        """
        path = Path(path)
        return cls(read_toml_file(path, "FILE", "pump file"), str(path))

    def copy(self) -> Design:
        """Return an independent copy (for the second design of a comparison)."""
        twin = Design(self.raw, self.source)
        return twin

    def edit(self, key: str, text: str) -> EditResult:
        """Set one dotted key from its field's text, as ``--set KEY=TEXT`` does.

        Parameters
        ----------
        key : str
            Dotted pump-file key.
        text : str
            The field's text: a TOML literal (``[17, 17]``, ``0.1``) or a string with a unit
            (``7.5 mm``).

        Returns
        -------
        EditResult
            ``ok`` and, when refused, the one-line refusal; a refused edit changes nothing.
        """
        key, text = str(key).strip(), str(text).strip()
        try:
            raw = apply_overrides(self.raw, [f"{key}={text}"])
            pump = pump_from_dict(raw, source=self.source)
        except InputError as exc:
            self.invalid[key] = text
            return EditResult(False, key, exc.one_line(), exc.key)
        self.raw, self.pump = raw, pump
        self.invalid.pop(key, None)
        return EditResult(True, key)

    def rows(self) -> list[dict]:
        """Return the design's fields, each with its text (a refused text where there is one).

        Returns
        -------
        list of dict
            ``{"key", "section", "text", "invalid"}``.
        """
        rows = field_rows(self.raw)
        for row in rows:
            row["invalid"] = row["key"] in self.invalid
            row["text"] = self.invalid.get(row["key"], row["text"])
        return rows

    def toml(self) -> str:
        """Return the design as a pump file (TOML with units) that loads back to this pump.

        Returns
        -------
        str
            The text.
        """
        from gearpump.config.toml_writer import dumps_toml

        text = "# gearpump explorer: an edited copy of " + Path(self.source).name + "\n"
        text += dumps_toml(self.raw)
        tomllib.loads(text)                      # the writer's own promise, checked here
        return text
