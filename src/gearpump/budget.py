"""Wall-time budget of a run (the CLI's ``--max-time``), visible to every layer.

The budget is not threaded through the call signatures.

The edge opens a budget with :func:`time_budget`; long loops in the core call
:func:`check_time` once per unit of work (a cycle, a table frame, an operating point) and
get a :class:`~gearpump.errors.BudgetError` (field ``max_time``; the CLI shows its flag)
once the budget is spent. Without an open
budget :func:`check_time` costs one context-variable read and never raises.
"""

from __future__ import annotations

import contextlib
import contextvars
import time

from gearpump.errors import BudgetError

_deadline: contextvars.ContextVar[tuple[float, float] | None] = contextvars.ContextVar(
    "gearpump_deadline", default=None)


@contextlib.contextmanager
def time_budget(seconds: float | None):
    """Open a wall-time budget for the enclosed work (a context manager).

    Parameters
    ----------
    seconds : float or None
        Wall time [s] the enclosed work may take; None: unlimited.

    Yields
    ------
    None
        Control to the enclosed work, inside the budget.
    """
    if seconds is None:
        yield
        return
    token = _deadline.set((time.monotonic() + float(seconds), float(seconds)))
    try:
        yield
    finally:
        _deadline.reset(token)


def remaining_time() -> float | None:
    """Return the time left in the open budget.

    Returns
    -------
    float or None
        Seconds [s] left (negative once spent), or None when no budget is open.
    """
    state = _deadline.get()
    if state is None:
        return None
    return state[0] - time.monotonic()


def check_time(what: str) -> None:
    """Raise :class:`~gearpump.errors.BudgetError` if the open budget is spent.

    Parameters
    ----------
    what : str
        The work in progress, named in the refusal.

    Raises
    ------
    BudgetError
        Field ``max_time``, once the open budget is spent.
    """
    state = _deadline.get()
    if state is not None and time.monotonic() > state[0]:
        raise BudgetError("max_time", f"{state[1]:g} s",
                          f"the run was stopped during {what}; allow more time, or use a "
                          "coarser {angular_step}")
