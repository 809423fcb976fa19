"""Matplotlib figures (PNG/SVG/PDF) built as :class:`matplotlib.figure.Figure` objects.

No pyplot and no backend is touched: a ``Figure`` renders itself with its own canvas, so
importing gearpump never changes ``matplotlib.get_backend()`` (a notebook keeps its inline
figures), and the figures returned by ``result.plot()`` display in Jupyter as they are.
"""

from pathlib import Path


def new_figure(nrows: int = 1, ncols: int = 1, figsize=(8, 5), **subplot_kw):
    """Create a ``Figure`` and its axes (``Figure.subplots``; no pyplot, no backend).

    Parameters
    ----------
    nrows, ncols : int
        Grid of axes [-].
    figsize : tuple of float
        Figure size (width, height) [in].
    **subplot_kw
        Passed to ``Figure.subplots``.

    Returns
    -------
    fig : matplotlib.figure.Figure
        The new figure.
    axes : Axes or array of Axes
        Its axes.
    """
    from matplotlib.figure import Figure

    fig = Figure(figsize=figsize)
    return fig, fig.subplots(nrows, ncols, **subplot_kw)


def figure_for(ax, figsize=(8, 5)):
    """Return the figure and axes to draw one panel on: ``ax``'s own, or a fresh figure.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Axes to draw on; a new figure when None.
    figsize : tuple of float
        Size of a new figure (width, height) [in].

    Returns
    -------
    fig : matplotlib.figure.Figure
        ``ax.figure`` or the new figure.
    ax : matplotlib.axes.Axes
        The axes to draw on.
    """
    if ax is None:
        return new_figure(figsize=figsize)
    return ax.figure, ax


def save_figure(fig, path, dpi: int = 150) -> Path:
    """Write ``fig`` atomically to ``path``, in the format of its suffix.

    The figure is rendered in memory first (see :mod:`gearpump.results.io`).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    path : str or Path
        Target file; the suffix (``.png``, ``.svg``, ``.pdf``) picks the format.
    dpi : int
        Resolution of raster formats [1/in].

    Returns
    -------
    Path
        The written file.
    """
    from gearpump.results.io import write_atomic

    path = Path(path)
    write_atomic(path, lambda buffer: fig.savefig(buffer, dpi=dpi,
                                                  format=path.suffix.lstrip(".")))
    return path
