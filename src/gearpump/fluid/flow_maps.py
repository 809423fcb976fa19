r"""User flow maps: a correction factor on a built-in branch law against (h, |dp|).

docs/flow-laws.md, "User flow maps".

A map holds, on a rectilinear grid (clearances :math:`h_i` [m] x pressure differences
:math:`\Delta p_j` [Pa], both strictly increasing), a factor :math:`F_{ij} > 0`: the ratio of
the flow through a gap to the flow the built-in law gives there (the Poiseuille term of the
tip and lateral gaps, the discharge coefficient of the mesh openings). The layout follows the
thesis's CFD campaign (Table 4: 14 tip clearances, Table 5: 11 pressure differences).

The factor is evaluated inside the compiled kernels at the branch's own clearance and the
instantaneous :math:`|\Delta p|`, by bilinear interpolation (:func:`map_factor`), so that its
derivative with respect to :math:`\Delta p` enters the Newton Jacobian. Outside the grid the
value is clamped to the edge (its derivative across a clamped edge is 0); whether a solution
may go there is decided at the edge (``extrapolate``). SI throughout.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numba import njit

from gearpump.errors import ModelError


@dataclass(frozen=True)
class FlowMap:
    """One flow map of the core: a factor on a rectilinear grid (SI).

    Attributes
    ----------
    clearance : ndarray
        (nh,) clearances [m], strictly increasing, at least 2, >= 0.
    pressure_drop : ndarray
        (np,) pressure differences [Pa], strictly increasing, at least 2, >= 0.
    factor : ndarray
        (nh, np) factors [-], finite and > 0.
    """

    clearance: np.ndarray
    pressure_drop: np.ndarray
    factor: np.ndarray

    def __post_init__(self):
        """Check the grid and the factors (:class:`~gearpump.errors.ModelError`)."""
        h = np.asarray(self.clearance, dtype=float)
        p = np.asarray(self.pressure_drop, dtype=float)
        f = np.asarray(self.factor, dtype=float)
        for name, x in (("flow_map_clearance", h), ("flow_map_pressure_drop", p)):
            if x.ndim != 1 or x.size < 2 or not np.all(np.diff(x) > 0) or x[0] < 0:
                raise ModelError(name, str(x), "must be at least 2 values, >= 0, strictly "
                                 "increasing")
        if f.shape != (h.size, p.size) or not np.all(np.isfinite(f)) or not np.all(f > 0):
            raise ModelError("flow_map_factor", str(f.shape), f"must be ({h.size}, {p.size}) finite "
                             "values > 0")
        object.__setattr__(self, "clearance", h)
        object.__setattr__(self, "pressure_drop", p)
        object.__setattr__(self, "factor", f)


class MapTables(NamedTuple):
    """The maps packed for the integrator.

    Attributes
    ----------
    linear_map : ndarray
        (L,) map index of each gap column (-1: none; empty: no maps at all).
    linear_h : ndarray
        (n + 1, L) clearance of each gap column at each frame [m].
    orifice_map, orifice_h : ndarray
        The same for the orifice columns.
    clearance : ndarray
        (K, nh) grids [m].
    pressure : ndarray
        (K, np) grids [Pa].
    factor : ndarray
        (K, nh, np) factors [-].
    size : ndarray
        (K, 2) the used (nh, np) of each map (the grids are padded).
    """

    linear_map: np.ndarray
    linear_h: np.ndarray
    orifice_map: np.ndarray
    orifice_h: np.ndarray
    clearance: np.ndarray
    pressure: np.ndarray
    factor: np.ndarray
    size: np.ndarray


def pack_grids(maps) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pack the grids of :class:`MapTables`.

    Parameters
    ----------
    maps : iterable of FlowMap
        The maps, in index order.

    Returns
    -------
    tuple of ndarray
        (clearance, pressure, factor, size); one dummy map when ``maps`` is empty (the
        compiled code needs the types).
    """
    maps = list(maps)
    if not maps:
        return np.zeros((1, 2)), np.zeros((1, 2)), np.ones((1, 2, 2)), np.full((1, 2), 2)
    nh = max(m.clearance.size for m in maps)
    npp = max(m.pressure_drop.size for m in maps)
    hh = np.zeros((len(maps), nh))
    pp = np.zeros((len(maps), npp))
    ff = np.ones((len(maps), nh, npp))
    size = np.zeros((len(maps), 2), dtype=np.int64)
    for k, m in enumerate(maps):
        a, b = m.clearance.size, m.pressure_drop.size
        hh[k, :a], pp[k, :b], ff[k, :a, :b] = m.clearance, m.pressure_drop, m.factor
        size[k] = a, b
    return hh, pp, ff, size


def no_maps() -> MapTables:
    """Return the tables of a network without maps (every kernel takes the built-in law)."""
    hh, pp, ff, size = pack_grids(())
    return MapTables(np.zeros(0, dtype=np.int64), np.zeros((0, 0)), np.zeros(0, dtype=np.int64),
                     np.zeros((0, 0)), hh, pp, ff, size)


@njit(cache=True)
def _cell(grid, n, x):
    """Locate ``x`` in the first ``n`` points of ``grid``: (i, t, inside).

    grid[i] <= x <= grid[i+1], t = (x - grid[i])/(grid[i+1] - grid[i]) in [0, 1], x clamped
    to [grid[0], grid[n-1]]; ``inside``: grid[0] <= x < grid[n-1] (the value moves with x
    there, from the right).
    """
    if x <= grid[0]:
        return 0, 0.0, x == grid[0]
    if x >= grid[n - 1]:
        return n - 2, 1.0, False
    lo = 0
    hi = n - 1
    while hi - lo > 1:       # bisection: grid[lo] <= x < grid[hi]
        mid = (lo + hi) // 2
        if grid[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo, (x - grid[lo]) / (grid[lo + 1] - grid[lo]), True


@njit(cache=True)
def map_factor(clearance, pressure, factor, size, m, h, dp_abs):
    """Interpolate map ``m`` bilinearly at clearance ``h`` [m] and ``dp_abs`` = abs(dp) [Pa].

    The point is clamped to the grid. Returns (F, dF/d abs(dp)) [-, 1/Pa], the slope 0 where
    abs(dp) is clamped.
    """
    nh = size[m, 0]
    npp = size[m, 1]
    i, u, _ = _cell(clearance[m], nh, h)
    j, t, inside = _cell(pressure[m], npp, dp_abs)
    f00 = factor[m, i, j]
    f01 = factor[m, i, j + 1]
    f10 = factor[m, i + 1, j]
    f11 = factor[m, i + 1, j + 1]
    low = f00 + t * (f01 - f00)
    high = f10 + t * (f11 - f10)
    value = low + u * (high - low)
    slope = 0.0
    if inside:
        slope = ((1.0 - u) * (f01 - f00) + u * (f11 - f10)) / (pressure[m, j + 1] - pressure[m, j])
    return value, slope


@njit(cache=True)
def _map_factors(clearance, pressure, factor, size, m, h, dp_abs, out):
    for k in range(h.shape[0]):
        out[k] = map_factor(clearance, pressure, factor, size, m, h[k], dp_abs[k])[0]


def map_factors(flow_map: FlowMap, clearance, pressure_drop) -> np.ndarray:
    """Evaluate :func:`map_factor` of one :class:`FlowMap` over arrays (broadcast).

    Parameters
    ----------
    flow_map : FlowMap
        The map.
    clearance, pressure_drop : array_like
        Clearances [m] and pressure differences [Pa] (their absolute value is used).

    Returns
    -------
    ndarray
        The factors [-].
    """
    hh, pp, ff, size = pack_grids((flow_map,))
    shape = np.broadcast_shapes(np.shape(clearance), np.shape(pressure_drop))
    h = np.ascontiguousarray(np.broadcast_to(np.asarray(clearance, float), shape)).ravel()
    p = np.ascontiguousarray(np.broadcast_to(np.abs(np.asarray(pressure_drop, float)),
                                             shape)).ravel()
    out = np.empty(h.size)
    _map_factors(hh, pp, ff, size, 0, h, p, out)
    return out.reshape(shape)


__all__ = ["FlowMap", "MapTables", "map_factor", "map_factors", "no_maps", "pack_grids"]
