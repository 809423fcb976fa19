"""Error types shared by every layer.

An :class:`InputError` names the offending key, the value and the rule it breaks. The CLI
prints it as one line and exits with status 2; it never shows a traceback to the user.

:class:`ConvergenceError` and :class:`BudgetError` are refusals of the same form: a solver
that cannot meet its own check, or a run that would exceed its stated budget, names the
setting to change instead of delivering a result.

The physics core (numerics .. physics) knows no pump file and no CLI: it raises a
:class:`DomainError` (:class:`GeometryError`, :class:`KinematicsError`, :class:`ModelError`,
:class:`ConvergenceError`, :class:`BudgetError`) whose ``field`` is the name of its own
argument (``"backlash"``, ``"angular_step"``, ``"max_cycles"``), and whose rule may name other
arguments as ``{field}``. The edge (:func:`gearpump.studies.inputs.edge_keys`) gives the
same refusal the names the user wrote (``"gears.backlash"``, ``"--max-time"``) with
:meth:`DomainError.named`; without names a field shows as itself.
"""

from __future__ import annotations

import re

#: longest value shown in a one-line message; longer ones are abbreviated in the middle
MAX_SHOWN_VALUE = 120


def abbreviate(text: str, limit: int = MAX_SHOWN_VALUE) -> str:
    """``text`` cut to at most ``limit`` characters, keeping its start and end."""
    if len(text) <= limit:
        return text
    keep = (limit - 5) // 2
    return f"{text[:keep]} ... {text[-keep:]}"


class InputError(ValueError):
    """A user-supplied value breaks a rule.

    Parameters
    ----------
    key : str
        Dotted pump-file key, e.g. ``"gears.facewidth"`` (or a CLI option name).
    value : object
        The value as the user wrote it (or as derived, when the rule concerns a derived value).
    rule : str
        The rule that is broken, phrased so that the user knows what to change.
    """

    def __init__(self, key: str, value: object, rule: str):
        self.key = key
        self.value = value
        self.rule = rule
        super().__init__(self.one_line())

    def __reduce__(self):
        """Pickle the three parts: a refusal from a worker process reaches the parent intact."""
        return (type(self), (self.key, self.value, self.rule))

    def one_line(self) -> str:
        """Return the refusal the CLI prints: ``key = value: rule`` (long values abbreviated)."""
        value = self.value
        if isinstance(value, str):
            shown = f'"{abbreviate(value)}"'
        else:
            shown = abbreviate(repr(value))
        return abbreviate(f"{self.key} = {shown}: {self.rule}", 4 * MAX_SHOWN_VALUE)


#: a reference to a core argument inside a rule: ``{angular_step}``, ``{profile_shift[0]}``
_FIELD_REF = re.compile(r"\{([a-z_][a-z0-9_]*(?:\[\d+\])?)\}")


def field_name(field: str, names: dict[str, str]) -> str:
    """Return the name of ``field`` in ``names``, or ``field`` itself when it has none.

    ``"profile_shift[1]"`` is also found under ``"profile_shift"`` (the index kept).
    """
    if field in names:
        return names[field]
    base, bracket, index = field.partition("[")
    if bracket and base in names:
        return f"{names[base]}[{index}"
    return field


class DomainError(InputError):
    """A refusal of the physics core, naming its own argument, not a pump-file key.

    ``key`` and ``rule`` are the shown ones (fields replaced by their names), so a caught
    DomainError reads like any :class:`InputError`; ``field`` and ``template`` keep the
    neutral forms.

    Parameters
    ----------
    field : str
        The core argument at fault (``"backlash"``, ``"center_distance"``, ``"angular_step"``).
    value : object
        Its value, as shown to the user.
    rule : str
        The broken rule; ``{field}`` inside it names another argument (``"raise
        {max_cycles}"``) and is shown under the name the edge gives it.
    names : dict or None
        Field -> the name the user knows (pump-file key or CLI flag); set by :meth:`named`.
    """

    def __init__(self, field: str, value: object, rule: str, names: dict | None = None):
        self.field = field
        self.template = rule
        self.names = dict(names or {})
        shown = _FIELD_REF.sub(lambda m: field_name(m.group(1), self.names), rule)
        super().__init__(field_name(field, self.names), value, shown)

    def __reduce__(self):
        """Pickle the neutral parts and the names: a worker's refusal reaches the parent intact."""
        return (type(self), (self.field, self.value, self.template, self.names))

    def fields(self) -> set[str]:
        """Return the core arguments this refusal names: its field and its rule's refs."""
        return {self.field} | set(_FIELD_REF.findall(self.template))

    def named(self, names: dict[str, str]) -> DomainError:
        """Return the same refusal (same class) with its fields shown under ``names``.

        Names given earlier (by an inner edge) win.
        """
        found = {f: n for f in self.fields() for n in [field_name(f, names)] if n != f}
        merged = {**found, **self.names}
        if merged == self.names:
            return self
        return type(self)(self.field, self.value, self.template, merged)


class GeometryError(DomainError):
    """The gear pair cannot be built or cannot work (centre distance, backlash, undercut...)."""


class KinematicsError(DomainError):
    """The kinematics cannot be resolved as asked (an angular step too coarse for the pair)."""


class ModelError(DomainError):
    """A physics model refuses its inputs (missing shaft, port angles, a stiff point...)."""


class ConvergenceError(DomainError):
    """A solver could not meet its own acceptance check.

    ``field`` names the setting whose change is most likely to help (for example
    ``"angular_step"``; the edge shows ``"kinematics.angular_step"``), ``value`` its current
    value, ``rule`` what failed and what to try. Raised instead of returning a result that
    does not satisfy its checks. ``ConvergenceError(key, value, rule)`` with a pump-file key
    (the edge's own use) still works: a name that is no field shows as itself.
    """


class BudgetError(DomainError):
    """A run would exceed (or has exceeded) its work or time budget.

    Field ``max_time``; the CLI shows it as ``--max-time``.
    """


class GeometryWarning(UserWarning):
    """A value that is legal but suspicious (e.g. a stated displacement that disagrees)."""
