"""Turning pydantic validation errors into one :class:`~gearpump.errors.InputError`.

The edge's diagnostics, kept apart from the schema so that the schema (whose ``replace``
validates) and the loader can both use them without importing each other. Every function
takes the root model (:class:`~gearpump.config.schema.PumpInput`) as an argument.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

from pydantic import BaseModel, ValidationError

from gearpump.config.units import describe_unit
from gearpump.config.validators import RuleViolation
from gearpump.errors import InputError

__all__ = ["MISSING", "field_hint", "first_input_error"]


class _Missing:
    """The value shown for a key that is missing."""

    def __repr__(self) -> str:
        return "<missing>"


MISSING = _Missing()
"""Stand-in value of an :class:`InputError` about a missing key (shows as ``<missing>``)."""


def _field_at(location: tuple[str | int, ...], root: type[BaseModel]) -> Any:
    """Return the pydantic FieldInfo at a location below ``root``, or None."""
    model: type[BaseModel] | None = root
    field = None
    for segment in location:
        if isinstance(segment, int):
            continue
        if model is None or segment not in model.model_fields:
            return None
        field = model.model_fields[segment]
        model = _model_in(field.annotation)
    return field


def _model_in(annotation: Any) -> type[BaseModel] | None:
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for argument in getattr(annotation, "__args__", ()):
        found = _model_in(argument)
        if found is not None:
            return found
    return None


def _unit_in(metadata: Any) -> str | None:
    """Return the unit of the first :func:`_quantity` validator in (nested) Annotated metadata."""
    for item in metadata:
        unit = getattr(getattr(item, "func", None), "unit", None)
        if unit is not None:
            return unit
        for nested in (getattr(item, "__metadata__", ()), getattr(item, "__args__", ())):
            unit = _unit_in(nested)
            if unit is not None:
                return unit
    return None


def field_hint(location: tuple[str | int, ...], root: type[BaseModel]) -> str:
    """Describe the field at ``location`` below the model ``root``.

    For example ``'Face width b [m]; > 0; write a length, e.g. "40 mm"'``.

    Parameters
    ----------
    location : tuple of str or int
        Path of the field (pydantic error location).
    root : type of BaseModel
        The model the location starts from.

    Returns
    -------
    str
        The field's description with its unit and how to write it; empty when the location
        is not a field.
    """
    field = _field_at(location, root)
    if field is None:
        return ""
    hint = (field.description or "").rstrip(".")
    unit = _unit_in([*field.metadata, field.annotation])
    if unit is not None:
        hint += f"; write {describe_unit(unit)}"
    return hint


# ----------------------------------------------------------------------------- errors


def _dotted(location: Iterable[str | int]) -> str:
    key = ""
    for segment in location:
        if isinstance(segment, int):
            key += f"[{segment}]"
        else:
            key += f".{segment}" if key else str(segment)
    return key


def _lookup(raw: object, location: Iterable[str | int]) -> object:
    """Return the value as written at ``location``, or :data:`MISSING`.

    A scalar where a list item is looked up stands for every item (a per-gear value written
    once, e.g. ``radial_clearance = "20 um"``).
    """
    node = raw
    for segment in location:
        if isinstance(segment, int):
            if not isinstance(node, (list, tuple)):
                return node
            if segment >= len(node):
                return MISSING
            node = node[segment]
        elif isinstance(node, Mapping) and segment in node:
            node = node[segment]
        else:
            return MISSING
    return node


_TYPE_RULES = {
    "model_type": "must be a table (a [section] or an inline table {...})",
    "model_attributes_type": "must be a table (a [section] or an inline table {...})",
    "dict_type": "must be a table (a [section] or an inline table {...})",
    "tuple_type": "must be a list [...]",
    "list_type": "must be a list [...]",
    "string_type": 'must be a text string in quotes, e.g. "my pump"',
}


def first_input_error(error: ValidationError, raw: Mapping, root: type[BaseModel]) -> InputError:
    """Turn the first pydantic error of validating ``raw`` as ``root`` into one InputError.

    Parameters
    ----------
    error : pydantic.ValidationError
        The validation error.
    raw : Mapping
        The data that was validated (to show the value as written).
    root : type of BaseModel
        The model it was validated as.

    Returns
    -------
    InputError
        The one-line refusal ``error: KEY = VALUE: RULE`` on the dotted key.
    """
    detail = error.errors(include_url=False)[0]
    location = tuple(detail["loc"])
    kind = detail["type"]
    cause = (detail.get("ctx") or {}).get("error")
    if isinstance(cause, RuleViolation):
        location += cause.path
        rule = cause.rule
    elif kind == "missing":
        hint = field_hint(location, root)
        rule = "required key is missing" + (f": {hint}" if hint else "")
    elif kind == "extra_forbidden":
        rule = "unknown key"
    elif kind == "literal_error":
        rule = f"must be {detail['ctx']['expected']}"
    elif kind in _TYPE_RULES:
        rule = _TYPE_RULES[kind]
    else:
        rule = detail["msg"].replace("Input should be", "must be").replace("Value error, ", "")
    value = _lookup(raw, location)
    if value is MISSING and kind != "missing" and not isinstance(cause, RuleViolation):
        value = detail.get("input", MISSING)
    return InputError(_dotted(location) or "FILE", value, rule)
