r"""Anderson acceleration of a fixed-point iteration :math:`x = G(x)` on vectors of any shape.

With the residual :math:`f_k = G(x_k) - x_k` and the last ``depth`` differences of iterates and
residuals, :math:`\Delta X = [x_{i+1} - x_i]`, :math:`\Delta F = [f_{i+1} - f_i]`, the next
iterate is (Walker & Ni, *SIAM J. Numer. Anal.* 49 (2011) 1715, the unconstrained
least-squares form of their Anderson mixing, with mixing :math:`\beta`)

.. math::
    \gamma = \arg\min_\gamma \|f_k - \Delta F\,\gamma\|_2, \qquad
    x_{k+1} = x_k + \beta f_k - (\Delta X + \beta\,\Delta F)\,\gamma

and, with one iterate only, plain relaxation :math:`x_{k+1} = x_k + \beta f_k`. For a linear
map :math:`G(x) = Ax + b` and unlimited depth it is essentially GMRES on
:math:`(I - A)x = b` (Walker & Ni, §2). Knows
nothing about pumps: the caller owns the history list.
"""

from __future__ import annotations

import numpy as np


def accelerate(x, gx, history: list, depth: int = 8, mixing: float = 0.3) -> np.ndarray:
    r"""Take one Anderson-accelerated step of the fixed point :math:`x = G(x)`.

    Implements the update of the module docstring (Walker & Ni 2011, unconstrained
    least-squares form); with one iterate in the history, plain relaxation.

    Parameters
    ----------
    x : ndarray
        The current iterate [caller's units], of any shape.
    gx : ndarray
        :math:`G(x)` [units of x], of the shape of ``x``.
    history : list
        Kept by the caller between steps (start with ``[]``); the last ``depth + 1`` iterates
        and residuals are kept in it.
    depth : int
        Number of differences of iterates and residuals used.
    mixing : float
        The relaxation :math:`\beta` [-] in (0, 1].

    Returns
    -------
    ndarray
        The next iterate [units of x], of the shape of ``x``.
    """
    f = (gx - x).ravel()
    history.append((x.ravel().copy(), f.copy()))
    del history[:-(depth + 1)]
    if len(history) < 2:
        return x + mixing * (gx - x)
    xs = np.array([h[0] for h in history])
    fs = np.array([h[1] for h in history])
    df = np.diff(fs, axis=0).T
    dx = np.diff(xs, axis=0).T
    gamma = np.linalg.lstsq(df, f, rcond=None)[0]
    step = x.ravel() + mixing * f - (dx + mixing * df) @ gamma
    return step.reshape(x.shape)
