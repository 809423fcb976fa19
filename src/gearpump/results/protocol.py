"""The one protocol every analysis result follows.

=================  ==========================================================================
``summary()``      the dict ``gearpump COMMAND --json`` prints (less its ``"files"`` key)
``to_xarray()``    the result's data as an :class:`xarray.Dataset`, units in ``attrs``
``save(path)``     atomic; NetCDF (``.nc``) or JSON (``.json``) by the suffix
``Cls.load(path)`` the saved result again: ``Cls.load(p).summary() == r.summary()``
``plot(ax=None)``  a :class:`matplotlib.figure.Figure` (nothing written, no backend set)
=================  ==========================================================================

A saved file carries the summary (as JSON text in the attribute ``gearpump_summary``), so a
loaded result reports exactly the summary that was saved, even for results whose summary needs
objects that a file does not hold (the gear pair, the pump file). The NetCDF variables are those
of the command's ``--out`` file; the protocol only adds attributes.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from gearpump.errors import InputError

#: dataset attribute holding the summary and the result class of a saved file
SUMMARY_ATTR = "gearpump_summary"
CLASS_ATTR = "gearpump_result"


def plain(obj):
    """Return ``obj`` with numpy scalars and arrays turned into Python numbers and lists.

    Parameters
    ----------
    obj : object
        A dict, list, tuple, numpy array or scalar, or anything else (returned as it is).

    Returns
    -------
    object
        The JSON-ready copy (dict keys become strings).
    """
    if isinstance(obj, dict):
        return {str(k): plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.bool_):
        return bool(obj)
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    return obj


def same_summary(a: dict, b: dict, rel: float = 0.0) -> bool:
    """Tell whether two summaries are equal.

    NaN equals NaN and None (the CLI prints a missing quantity, NaN, as null); with
    ``rel`` > 0, numbers within that relative difference count as equal.

    Parameters
    ----------
    a, b : dict
        Summaries (:meth:`Result.summary`, or a ``--json`` document).
    rel : float
        Relative tolerance on numbers [-]; 0 asks for equality.

    Returns
    -------
    bool
        Whether the two have the same keys and equal values.
    """
    def same(x, y) -> bool:
        if x is None or y is None:       # the CLI prints a NaN as null
            return all(v is None or isinstance(v, float) and math.isnan(v) for v in (x, y))
        if isinstance(x, dict) and isinstance(y, dict):
            return x.keys() == y.keys() and all(same(x[k], y[k]) for k in x)
        if isinstance(x, list) and isinstance(y, list):
            return len(x) == len(y) and all(same(u, v) for u, v in zip(x, y))
        numbers = (int, float)
        if isinstance(x, numbers) and isinstance(y, numbers) and not isinstance(x, bool):
            if math.isnan(x) or math.isnan(y):
                return math.isnan(x) and math.isnan(y)
            return x == y or math.isclose(x, y, rel_tol=rel, abs_tol=0.0)
        return x == y
    return same(plain(a), plain(b))


class Result:
    """Base of every result.

    Subclasses implement ``_summary``, ``_dataset`` and ``_draw`` (one panel on a given axes)
    and may override ``_figure`` (the full figure). Every quantity is SI, its unit named in
    the summary's key (``_m``, ``_pa``, ``_m3_s``) and in each dataset variable's ``units``
    attribute.
    """

    _stored_summary: dict | None = None
    _stored_dataset: xr.Dataset | None = None

    # --- the protocol --------------------------------------------------------------------
    def summary(self) -> dict:
        """Return the dict that ``--json`` prints for this result (SI units in the key names).

        Returns
        -------
        dict
            JSON-ready summary; a loaded result returns the summary that was saved.
        """
        if self._stored_summary is not None:
            return copy.deepcopy(self._stored_summary)
        return self._summary()

    def to_dict(self) -> dict:
        """Alias of :meth:`summary` (the name of issues 2-5).

        Returns
        -------
        dict
            The summary.
        """
        return self.summary()

    def to_xarray(self) -> xr.Dataset:
        """Return the result's data as an xarray Dataset (units in each variable's ``attrs``).

        Returns
        -------
        xarray.Dataset
            The data, SI.
        """
        if self._stored_dataset is not None:
            return self._stored_dataset
        return self._dataset()

    def save(self, path) -> Path:
        """Write the result atomically: NetCDF for ``.nc``, JSON for ``.json``.

        Parameters
        ----------
        path : str or Path
            Target file; its suffix picks the format.

        Returns
        -------
        Path
            ``path``.
        """
        from gearpump.results.io import write_netcdf_atomic, write_text_atomic

        path = Path(path)
        summary = self.summary()
        ds = self.to_xarray().copy()
        if path.suffix.lower() == ".json":
            doc = {CLASS_ATTR: type(self).__name__, "summary": plain(summary),
                   "dataset": plain(ds.to_dict(data="list"))}
            return write_text_atomic(path, json.dumps(doc, indent=1) + "\n")
        ds.attrs[SUMMARY_ATTR] = json.dumps(plain(summary))
        ds.attrs[CLASS_ATTR] = type(self).__name__
        return write_netcdf_atomic(path, ds)

    @classmethod
    def load(cls, path):
        """Read a result written by :meth:`save` (or by the command's ``--out``).

        Parameters
        ----------
        path : str or Path
            A ``.nc`` or ``.json`` file.

        Returns
        -------
        Result
            An instance of the class it is called on, whose summary equals the saved one.

        Raises
        ------
        InputError
            If the file is not a saved gearpump result.
        """
        path = Path(path)
        if path.suffix.lower() == ".json":
            try:
                doc = json.loads(path.read_text(encoding="utf-8"))
                ds = xr.Dataset.from_dict(doc["dataset"])
                summary = doc["summary"]
            except (OSError, ValueError, KeyError, TypeError) as exc:
                raise InputError("FILE", str(path), f"is not a saved gearpump result ({exc})") from None
        else:
            try:
                with xr.open_dataset(path, engine="h5netcdf") as opened:
                    ds = opened.load()
            except (OSError, ValueError) as exc:
                raise InputError("FILE", str(path), f"is not a NetCDF result ({exc})") from None
            text = ds.attrs.pop(SUMMARY_ATTR, None)
            summary = json.loads(text) if text is not None else None
        ds.attrs.pop(CLASS_ATTR, None)
        obj = cls._from_dataset(ds, path)
        if summary is not None:
            object.__setattr__(obj, "_stored_summary", summary)
        return obj

    def plot(self, ax=None, **kw):
        """Draw the result as a matplotlib Figure.

        Without ``ax``, the full figure; with ``ax``, the main panel drawn on it (then
        ``ax.figure`` is returned). Nothing is written; ``fig.savefig`` saves.

        Parameters
        ----------
        ax : matplotlib.axes.Axes, optional
            Axes to draw the main panel on.
        **kw
            Options of the result's drawing.

        Returns
        -------
        matplotlib.figure.Figure
            The figure.
        """
        if ax is None:
            return self._figure(**kw)
        self._draw(ax, **kw)
        return ax.figure

    # --- hooks -----------------------------------------------------------------------------
    def _summary(self) -> dict:
        raise NotImplementedError

    def _dataset(self) -> xr.Dataset:
        raise NotImplementedError

    def _draw(self, ax, **kw) -> None:
        raise NotImplementedError

    def _figure(self, **kw):
        from gearpump.plotting import new_figure

        fig, ax = new_figure()
        self._draw(ax, **kw)
        fig.tight_layout()
        return fig

    @classmethod
    def _from_dataset(cls, ds: xr.Dataset, path):
        """Rebuild a result from a saved dataset.

        By default the result holds only its data and its saved summary (``_stored_summary``
        is set by :meth:`load`).
        """
        obj = cls.__new__(cls)
        object.__setattr__(obj, "_stored_dataset", ds)
        return obj


class DatasetResult(Result):
    """A result that is its dataset (``self.dataset``); the summary is computed from it.

    Parameters
    ----------
    dataset : xarray.Dataset
        The result's data (SI, units in ``attrs``).
    """

    def __init__(self, dataset: xr.Dataset):
        self.dataset = dataset

    def _dataset(self) -> xr.Dataset:
        return self.dataset

    @classmethod
    def _from_dataset(cls, ds: xr.Dataset, path):
        return cls(ds)

    def summary(self) -> dict:
        """Return the dict that ``--json`` prints for this result (SI units in the key names).

        Returns
        -------
        dict
            JSON-ready summary computed from the dataset, or the saved one of a loaded result.
        """
        if self._stored_summary is not None:
            return copy.deepcopy(self._stored_summary)
        return plain(self._summary())
