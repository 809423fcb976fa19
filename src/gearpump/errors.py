"""Error types shared by every layer.

An :class:`InputError` names the offending key, the value and the rule it breaks. The CLI
prints it as one line and exits with status 2; it never shows a traceback to the user.

:class:`ConvergenceError` and :class:`BudgetError` are refusals of the same form: a solver
that cannot meet its own check, or a run that would exceed its stated budget, names the
setting to change instead of delivering a result.
"""

from __future__ import annotations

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


class ConvergenceError(InputError):
    """A solver could not meet its own acceptance check.

    ``key`` names the setting whose change is most likely to help (for example
    ``"kinematics.angular_step"``), ``value`` its current value, ``rule`` what failed and
    what to try. Raised instead of returning a result that does not satisfy its checks.
    """


class BudgetError(InputError):
    """A run would exceed (or has exceeded) its work or time budget (``--max-time``)."""


class GeometryWarning(UserWarning):
    """A value that is legal but suspicious (e.g. a stated displacement that disagrees)."""
