"""Display units of the report: pump-file inputs and summary numbers, from their SI values.

Inputs: the SI unit of each field is the one its schema converts to (the ``_quantity``
validator, read by :func:`gearpump.config.diagnostics._unit_in`); it is shown in the unit an
engineer writes (mm, um, deg, bar, rpm, mPa s, GPa, degC). Summary numbers: the unit is the SI
suffix of the key (``_pa``, ``_m3_s``, ``_hz``...), as the JSON output names them.
"""

from __future__ import annotations

import math

from gearpump.config.diagnostics import _field_at, _unit_in

#: SI unit -> (display unit, factor) for the inputs; lengths and pressures have exceptions below
_INPUT_UNITS = {
    "m": ("mm", 1e3), "rad": ("deg", 180.0 / math.pi), "Pa": ("bar", 1e-5),
    "rad/s": ("rpm", 30.0 / math.pi), "Pa*s": ("mPa s", 1e3), "m^3/rev": ("cm^3/rev", 1e6),
    "m^3": ("mm^3", 1e9), "m^2": ("mm^2", 1e6), "1/Pa": ("1/GPa", 1e9),
}
#: key words of a length shown in micrometres (films, clearances, roughness)
_MICRO = ("clearance", "backlash", "roughness", "gap", "film")

#: summary-key suffix -> (display unit, factor); longest suffix first
SUFFIX_UNITS = (
    ("_m3_per_rev", "cm^3/rev", 1e6), ("_m3_s", "L/min", 6e4), ("_pa_s", "mPa s", 1e3),
    ("_rad_s", "rad/s", 1.0), ("_m3", "mm^3", 1e9), ("_m2", "mm^2", 1e6), ("_pa", "bar", 1e-5),
    ("_nm", "N m", 1.0), ("_hz", "Hz", 1.0), ("_rpm", "rpm", 1.0), ("_deg", "deg", 1.0),
    ("_kw", "kW", 1.0), ("_w", "W", 1.0), ("_n", "N", 1.0), ("_m", "mm", 1e3),
    ("_s", "s", 1.0), ("_k", "K", 1.0), ("_j", "J", 1.0),
)


def input_unit(location: tuple, value, root) -> tuple[str, float] | None:
    """Return (display unit, factor from SI) of the pump-file field at ``location``, or None.

    Parameters
    ----------
    location : tuple of str
        The field's path below ``root`` (``("gears", "facewidth")``).
    value : float
        Its SI value (unused; the unit depends on the key only, so a table reads alike).
    root : type
        The root model (:class:`~gearpump.config.schema.PumpInput`).

    Returns
    -------
    tuple of (str, float) or None
        None for a dimensionless or non-numeric field.
    """
    field = _field_at(location, root)
    if field is None:
        return None
    unit = _unit_in([*field.metadata, field.annotation])
    if unit is None:
        return None
    name = str(location[-1])
    if unit == "m" and any(word in name for word in _MICRO):
        return "um", 1e6
    if unit == "Pa" and "modulus" in name:
        return "GPa", 1e-9
    if unit == "K":
        return "degC", None  # an offset, not a factor
    return _INPUT_UNITS.get(unit, (unit, 1.0))


def convert(value, factor):
    """Multiply a number or a list of numbers by ``factor`` (None: kelvin to degC)."""
    if isinstance(value, (list, tuple)):
        return [convert(v, factor) for v in value]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return value
    return value - 273.15 if factor is None else value * factor


def summary_unit(key: str) -> tuple[str, str, float]:
    """Return (label, display unit, factor) of a summary key from its SI suffix.

    ``peak_pressure_pa`` -> ("peak pressure", "bar", 1e-5); a key without a known suffix is
    dimensionless ("-", 1).
    """
    for suffix, unit, factor in SUFFIX_UNITS:
        if key.endswith(suffix) and len(key) > len(suffix):
            return key[: -len(suffix)].replace("_", " "), unit, factor
    return key.replace("_", " "), "-", 1.0


def format_number(value) -> str:
    """Six significant digits for floats, lists item by item, others as text."""
    if isinstance(value, (list, tuple)):
        return ", ".join(format_number(v) for v in value)
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return "nan" if not math.isfinite(value) else f"{value:.6g}"
    return str(value)


def summary_table(summary: dict, limit: int = 4) -> list[tuple[str, str, str]]:
    """The scalar numbers of a summary (and lists of at most ``limit``) with display units."""
    rows = []
    for key, value in summary.items():
        if isinstance(value, (list, tuple)):
            if not value or len(value) > limit or not all(
                    isinstance(v, (int, float)) and not isinstance(v, bool) for v in value):
                continue
        elif isinstance(value, bool) or not isinstance(value, (int, float, str)):
            continue
        if isinstance(value, str) and len(value) > 80:
            continue
        label, unit, factor = summary_unit(key)
        shown = value if isinstance(value, str) else convert(value, factor)
        rows.append((label, format_number(shown), unit if not isinstance(value, str) else ""))
    return rows


__all__ = ["SUFFIX_UNITS", "convert", "format_number", "input_unit", "summary_table", "summary_unit"]
