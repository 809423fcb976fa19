"""Unit parsing at the edge: the only place in gearpump where physical units exist.

This module owns the single :data:`UNIT_REGISTRY` (pint) and turns strings such as
``"40 mm"``, ``"3020 rpm"`` or ``"50 degC"`` into plain SI floats. Everything below
``gearpump.config`` works in SI on plain floats.

Two deliberate departures from pint's defaults:

* **Angle is a dimension.** ``radian`` is a base unit of dimension ``[angle]`` here, so
  ``"50 Hz"`` is *not* accepted as an angular speed (write ``"3000 rpm"`` or ``"50 rev/s"``),
  ``"6 cm^3"`` is not accepted as a displacement per revolution, and a plain ratio such as
  ``"1 mm/m"`` is not accepted as an angle.
* ``rev`` is an alias of ``revolution`` (``"6 cm^3/rev"``); ``um``, ``µm`` (micro sign) and
  ``μm`` (Greek mu) all mean micrometre.

Numbers and units are parsed separately, so offset temperature units (``"50 degC"``) work.
A bare number for a dimensional key is always an error: the pump file states its units.
"""

from __future__ import annotations

import importlib.resources
import math
import re
from functools import lru_cache

import pint

from gearpump.errors import InputError

__all__ = [
    "UNIT_REGISTRY",
    "describe_unit",
    "pair_items",
    "parse_quantity",
    "parse_quantity_pair",
    "to_display",
]


def _build_registry() -> pint.UnitRegistry:
    """Pint's default definitions, with ``[angle]`` as a base dimension and ``rev`` added."""
    package = importlib.resources.files("pint")
    definitions = (package / "default_en.txt").read_text(encoding="utf-8")
    constants = (package / "constants_en.txt").read_text(encoding="utf-8")
    dimensionless_radian = "radian = [] = rad"
    import_constants = "@import constants_en.txt"
    if dimensionless_radian not in definitions or import_constants not in definitions:
        raise RuntimeError("unexpected pint default_en.txt: cannot make [angle] a dimension")
    definitions = definitions.replace(dimensionless_radian, "radian = [angle] = rad")
    definitions = definitions.replace(import_constants, constants)
    registry = pint.UnitRegistry(filename=None, cache_folder=None)
    registry.load_definitions(definitions.splitlines())
    registry.define("@alias turn = rev")
    return registry


UNIT_REGISTRY: pint.UnitRegistry = _build_registry()
"""The one unit registry of gearpump (angle is a dimension; nothing is downloaded)."""

# What each expected unit means to a user, with an example of a valid value.
_EXPECTED: dict[str, tuple[str, str]] = {
    "m": ("a length", "40 mm"),
    "rad": ("an angle", "25 deg"),
    "Pa": ("a pressure", "28 bar"),
    "rad/s": ("an angular speed", "3000 rpm"),
    "K": ("a temperature", "50 degC"),
    "kg/m^3": ("a density", "870 kg/m^3"),
    "Pa*s": ("a dynamic viscosity", "0.032 Pa*s"),
    "m^3/rev": ("a volume per revolution", "6 cm^3/rev"),
}

# Names of dimensions a user might give by mistake, keyed by a unit of that dimension.
_DIMENSION_NAMES: dict[str, str] = {
    "": "a plain number (dimensionless)",
    "m": "a length",
    "rad": "an angle",
    "Pa": "a pressure",
    "rad/s": "an angular speed",
    "K": "a temperature",
    "kg/m^3": "a density",
    "Pa*s": "a dynamic viscosity",
    "m^3/rad": "a volume per revolution",
    "m^3": "a volume",
    "m^2": "an area",
    "m^2/s": "a kinematic viscosity",
    "1/s": "a frequency",
    "s": "a time",
    "kg": "a mass",
    "m/s": "a speed",
    "N": "a force",
    "m^3/s": "a volume flow",
}

# Hints for the usual mix-ups, keyed by (a unit of the given dimension, expected unit).
_HINTS: dict[tuple[str, str], str] = {
    ("m^3", "m^3/rev"): 'write the volume per revolution, e.g. "6 cm^3/rev"',
    ("1/s", "rad/s"): 'write turns per time as "rpm" or "rev/s"',
    ("", "rad/s"): 'write turns per time as "rpm" or "rev/s"',
    ("m^2/s", "Pa*s"): "give the dynamic viscosity (density x kinematic)",
}

_NUMBER_AND_UNIT = re.compile(
    r"\s*(?P<number>[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?)\s*(?P<unit>.*?)\s*"
)


@lru_cache(maxsize=64)
def _target_unit(expected_unit: str) -> pint.Unit:
    return UNIT_REGISTRY.parse_units(expected_unit)


def _dimension_text(dimensionality) -> str:
    text = str(dimensionality)
    return "dimensionless" if text in ("", "dimensionless") else text


@lru_cache(maxsize=1)
def _by_dimensionality() -> dict[object, str]:
    """Return the representative unit of each named dimension, keyed by pint dimensionality."""
    return {UNIT_REGISTRY.parse_units(unit).dimensionality: unit for unit in _DIMENSION_NAMES}


def describe_unit(expected_unit: str) -> str:
    """Say in words what a value in ``expected_unit`` is, with an example.

    Parameters
    ----------
    expected_unit : str
        SI unit of the key (pint syntax), e.g. ``"m"``.

    Returns
    -------
    str
        For example ``'a length, e.g. "40 mm"'`` for ``"m"``.
    """
    if expected_unit in _EXPECTED:
        what, example = _EXPECTED[expected_unit]
        return f'{what}, e.g. "{example}"'
    dimensionality = _target_unit(expected_unit).dimensionality
    representative = _by_dimensionality().get(dimensionality)
    if representative is None:
        what = f"a quantity of dimension {_dimension_text(dimensionality)}"
    else:
        what = _DIMENSION_NAMES[representative]
    return f'{what}, e.g. "1 {expected_unit}"'


def _describe_given(dimensionality, expected_unit: str) -> str:
    dimension = _dimension_text(dimensionality)
    representative = _by_dimensionality().get(dimensionality)
    if representative is None:
        text = f"a quantity of dimension {dimension}"
    elif representative == "":
        text = _DIMENSION_NAMES[representative]
    else:
        text = f"{_DIMENSION_NAMES[representative]} ({dimension})"
    hint = _HINTS.get((representative, expected_unit))
    return f"{text}; {hint}" if hint else text


def _normalise(text: str) -> str:
    # pint knows both micro signs, but normalising keeps unit names ASCII in messages.
    return text.replace("\u00b5", "u").replace("\u03bc", "u").strip()


def parse_quantity(key: str, raw: object, expected_unit: str) -> float:
    """Parse a value written with a unit and return its magnitude in ``expected_unit``.

    Parameters
    ----------
    key : str
        Dotted pump-file key, used in the error message.
    raw : object
        The value as written; must be a string ``"<number> <unit>"`` such as ``"40 mm"``.
    expected_unit : str
        The unit of the returned magnitude, e.g. ``"m"``, ``"rad"``, ``"Pa"``, ``"rad/s"``,
        ``"K"``, ``"kg/m^3"``, ``"Pa*s"``, ``"m^3/rev"``.

    Returns
    -------
    float
        The magnitude in ``expected_unit`` [``expected_unit``], finite.

    Raises
    ------
    InputError
        For a bare number, a non-string, an unknown unit, a wrong dimension or a value
        that is not finite.
    """
    expected = describe_unit(expected_unit)
    if isinstance(raw, bool) or not isinstance(raw, str):
        if isinstance(raw, (int, float)) and not isinstance(raw, bool):
            rule = f"a bare number has no unit; expected {expected}"
        else:
            rule = f"expected {expected} (a string with a unit); got {type(raw).__name__}"
        raise InputError(key, raw, rule)

    match = _NUMBER_AND_UNIT.fullmatch(_normalise(raw))
    if match is None:
        raise InputError(key, raw, f"expected a number followed by a unit: {expected}")
    unit_text = match["unit"]
    if not unit_text:
        raise InputError(key, raw, f"a bare number has no unit; expected {expected}")
    try:
        unit = UNIT_REGISTRY.parse_units(unit_text)
    except Exception:  # pint raises several unrelated types for a malformed unit text
        raise InputError(
            key, raw, f"unknown unit '{unit_text}'; expected {expected}"
        ) from None

    target = _target_unit(expected_unit)
    quantity = UNIT_REGISTRY.Quantity(float(match["number"]), unit)
    if quantity.dimensionality != target.dimensionality:
        given = _describe_given(quantity.dimensionality, expected_unit)
        raise InputError(key, raw, f"expected {expected}; got {given}")
    magnitude = float(quantity.to(target).magnitude)
    if not math.isfinite(magnitude):
        raise InputError(key, raw, "must be a finite number")
    return magnitude


def pair_items(key: str, raw: object, allow_scalar: bool = False) -> tuple[object, object]:
    """Split a per-gear value into (driving, driven) raw items without converting them.

    A list or tuple must have exactly two items. A scalar is duplicated when
    ``allow_scalar``; otherwise it is an error.

    Parameters
    ----------
    key : str
        Dotted key, named in a refusal.
    raw : object
        The value as written.
    allow_scalar : bool
        Accept one value for both gears.

    Returns
    -------
    tuple
        ``(driving, driven)`` raw items.

    Raises
    ------
    InputError
        For a list of another length, or a scalar when not ``allow_scalar``.
    """
    if isinstance(raw, (list, tuple)):
        if len(raw) != 2:
            raise InputError(
                key, raw, f"needs exactly 2 values, one per gear [driving, driven]; got {len(raw)}"
            )
        return raw[0], raw[1]
    if allow_scalar:
        return raw, raw
    raise InputError(key, raw, "needs 2 values, one per gear: [driving, driven]")


def parse_quantity_pair(
    key: str, raw: object, unit: str, allow_scalar: bool = False
) -> tuple[float, float]:
    """Parse a per-gear pair such as ``["20 um", "25 um"]`` into two floats in ``unit``.

    Items are reported as ``key[0]`` (driving gear) and ``key[1]`` (driven gear). A scalar
    such as ``"20 um"`` is accepted for both gears only when ``allow_scalar``.

    Parameters
    ----------
    key : str
        Dotted key, named in a refusal.
    raw : object
        The value as written.
    unit : str
        SI unit to convert to (pint syntax).
    allow_scalar : bool
        Accept one value for both gears.

    Returns
    -------
    tuple of float
        ``(driving, driven)`` [``unit``].

    Raises
    ------
    InputError
        For a bad item (no unit, wrong dimension, not finite) or a wrong count.
    """
    first, second = pair_items(key, raw, allow_scalar)
    if isinstance(raw, (list, tuple)):
        return (parse_quantity(f"{key}[0]", first, unit), parse_quantity(f"{key}[1]", second, unit))
    value = parse_quantity(key, first, unit)
    return value, value


def to_display(value: float, unit: str, display_unit: str) -> float:
    """Convert an SI ``value`` in ``unit`` to ``display_unit`` for messages (e.g. rad -> deg).

    Parameters
    ----------
    value : float
        The value [``unit``].
    unit, display_unit : str
        Units (pint syntax).

    Returns
    -------
    float
        The value [``display_unit``].
    """
    return float(UNIT_REGISTRY.Quantity(value, unit).to(display_unit).magnitude)
