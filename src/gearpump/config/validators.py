"""Shared validators of the pump-file schema.

Rule errors, unit-aware fields, ranges, the section base class.

:mod:`gearpump.config.schema` and its sub-schemas (:mod:`gearpump.config.dynamics_schema`,
:mod:`gearpump.config.lp_schema`) all import from here, so no schema module needs another
half-built one (the old ``schema`` <-> sub-schema import cycle). The old names stay importable
from :mod:`gearpump.config.schema`.
"""

import difflib
import math
from typing import Annotated, Any, ClassVar

from pydantic import AfterValidator, BaseModel, BeforeValidator, ConfigDict, ValidationInfo, model_validator

from gearpump.config.units import pair_items, parse_quantity, to_display
from gearpump.errors import InputError


class RuleViolation(ValueError):
    """A rule broken inside a validator.

    ``path`` holds key segments (str for keys, int for list items) to append to the location
    pydantic reports, for rules checked at model level that concern one field.

    Parameters
    ----------
    rule : str
        What the value must be (the RULE of ``error: KEY = VALUE: RULE``).
    *path : str or int
        Key segments below the reported location.
    """

    def __init__(self, rule: str, *path: str | int):
        super().__init__(rule)
        self.rule = rule
        self.path = path


# ----------------------------------------------------------------------------- validators


def _from_file(info: ValidationInfo) -> bool:
    return bool(info.context) and bool(info.context.get("from_file"))


def _is_plain_number(value: object) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _quantity(unit: str) -> BeforeValidator:
    """Convert a value with a unit to an SI float in ``unit`` (plain numbers only from Python)."""

    def convert(value: object, info: ValidationInfo) -> float:
        if _is_plain_number(value) and not _from_file(info):
            if not math.isfinite(value):
                raise RuleViolation("must be a finite number")
            return float(value)
        try:
            return parse_quantity(info.field_name or "value", value, unit)
        except InputError as error:
            raise RuleViolation(error.rule) from None

    convert.unit = unit  # read by field_hint
    return BeforeValidator(convert)


def _plain_number(value: object) -> float:
    """Validate a dimensionless number: int or float, never a string."""
    if isinstance(value, str):
        raise RuleViolation(
            "is dimensionless: write a plain number such as 0.25, without a unit or quotes"
        )
    if not _is_plain_number(value):
        raise RuleViolation(f"must be a plain number such as 0.25; got {type(value).__name__}")
    if not math.isfinite(value):
        raise RuleViolation("must be a finite number")
    return float(value)


def _whole_number(value: object) -> int:
    """Validate a count: an int, never a float, bool or string."""
    if isinstance(value, str):
        raise RuleViolation(
            "is a count: write a plain whole number such as 14, without a unit or quotes"
        )
    if isinstance(value, bool) or not isinstance(value, int):
        raise RuleViolation(f"must be a whole number such as 14; got {type(value).__name__}")
    return value


def _pair(allow_scalar: bool) -> BeforeValidator:
    """Shape a per-gear value into a 2-tuple (driving, driven)."""

    def shape(value: object) -> tuple[object, object]:
        try:
            return pair_items("value", value, allow_scalar)
        except InputError as error:
            raise RuleViolation(error.rule) from None

    return BeforeValidator(shape)


def _within(
    low: float | None = None,
    high: float | None = None,
    *,
    low_inclusive: bool = False,
    high_inclusive: bool = False,
    unit: str | None = None,
    display_unit: str | None = None,
) -> AfterValidator:
    """Range rule; bounds and values are shown in ``display_unit`` when given."""

    def shown(value: float) -> str:
        if unit and display_unit:
            return f"{to_display(value, unit, display_unit):.6g} {display_unit}"
        return f"{value:.6g}"

    if low is not None and high is not None:
        rule = (f"must lie in {'[' if low_inclusive else '('}{shown(low)}, "
                f"{shown(high)}{']' if high_inclusive else ')'}")
    elif low is not None:
        rule = f"must be {'>=' if low_inclusive else '>'} {shown(low)}"
    else:
        rule = f"must be {'<=' if high_inclusive else '<'} {shown(high)}"

    def check(value: float) -> float:
        above = low is None or (value >= low if low_inclusive else value > low)
        below = high is None or (value <= high if high_inclusive else value < high)
        if not (above and below):
            got = f"; got {shown(value)}" if display_unit else ""
            raise RuleViolation(rule + got)
        return value

    return AfterValidator(check)


def _one_of(*allowed: int) -> AfterValidator:
    def check(value: int) -> int:
        if value not in allowed:
            raise RuleViolation("must be one of " + ", ".join(str(a) for a in allowed))
        return value

    return AfterValidator(check)


def _non_empty(value: str) -> str:
    if not value.strip():
        raise RuleViolation("must not be empty")
    return value


#: a dimensionless plain number; a count
_PlainNumber = Annotated[float, BeforeValidator(_plain_number)]
_Count = Annotated[int, BeforeValidator(_whole_number)]


# ----------------------------------------------------------------------------- base class


class _Section(BaseModel):
    """A pump-file section: frozen, no unknown keys (with a suggestion for typos)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    _internal_fields: ClassVar[frozenset[str]] = frozenset()
    """Fields that are set by the loader, never written in a pump file."""

    @model_validator(mode="before")
    @classmethod
    def _check_raw(cls, data: Any, info: ValidationInfo) -> Any:
        if isinstance(data, dict):
            allowed = set(cls.model_fields)
            if _from_file(info):
                allowed -= cls._internal_fields
            for key in data:
                if key not in allowed:
                    close = difflib.get_close_matches(str(key), sorted(allowed), n=1, cutoff=0.6)
                    if close:
                        rule = f"unknown key; did you mean '{close[0]}'?"
                    else:
                        rule = "unknown key; valid keys here: " + ", ".join(sorted(allowed))
                    raise RuleViolation(rule, str(key))
            data = cls._prepare(data, info)
        return data

    @classmethod
    def _prepare(cls, data: dict, info: ValidationInfo) -> dict:
        """Do section-specific work on the raw table (a hook, after the unknown-key check)."""
        return data
