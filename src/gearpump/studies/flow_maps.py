"""The adapter of the user flow maps (``[lp.flow_maps]``, docs/flow-laws.md "User flow maps").

Turns the maps the edge has read (:func:`gearpump.config.flow_maps.read_flow_map`) into the
core's :class:`~gearpump.fluid.flow_maps.FlowMap` factors, and refuses, naming the pump-file
key, a network whose clearances (at build time) or a solution whose pressure differences
(at solve time) leave a map's range, unless ``lp.flow_maps.extrapolate`` (then the kernels
clamp to the edge values).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from gearpump.config.flow_maps import FlowMapTable, read_flow_map
from gearpump.errors import InputError
from gearpump.fluid.flow_laws import slot_conductance
from gearpump.fluid.flow_maps import FlowMap
from gearpump.lp.network import MAP_KINDS

#: a clearance or pressure difference this far (relative) outside a map's range is inside
#: (the round-off of a unit conversion) [-]
RANGE_SLACK = 1e-9


def map_key(kind: str) -> str:
    """The pump-file key of the map of gap ``kind``."""
    return f"lp.flow_maps.{kind}"


def _path(pump, name: str) -> Path:
    path = Path(name)
    if not path.is_absolute() and pump.source not in ("<dict>", ""):
        path = Path(pump.source).parent / path
    return path


@lru_cache(maxsize=32)
def _read(path: str, mtime_ns: int, kind: str) -> FlowMapTable:
    return read_flow_map(path, map_key(kind), kind)


def map_tables(pump) -> dict[str, FlowMapTable]:
    """The maps named by ``pump`` (kind -> table), each file read once while unchanged."""
    out = {}
    for kind in MAP_KINDS:
        name = getattr(pump.lp.flow_maps, kind)
        if name is None:
            continue
        path = _path(pump, name)
        try:
            mtime = path.stat().st_mtime_ns
        except OSError as exc:
            raise InputError(map_key(kind), name, f"cannot read the flow map {path}: "
                             f"{exc.strerror or exc}") from None
        out[kind] = _read(str(path), mtime, kind)
    return out


def map_factor_of(table: FlowMapTable, kind: str, cd_mesh: float) -> np.ndarray:
    """The factor grid (nh, np) of a map: the factor column itself; a flow column over the
    built-in Poiseuille flow per unit width :math:`h^3\\Delta p/(12\\mu L)` at the map's own
    length and viscosity (:func:`~gearpump.fluid.flow_laws.slot_conductance`); a mesh
    discharge coefficient over ``lp.discharge_coefficients.mesh``."""
    if table.quantity == "factor":
        return table.values
    if table.quantity == "discharge_coefficient":
        return table.values / cd_mesh
    if table.pressure_drop[0] <= 0.0:
        raise InputError(map_key(kind), "delta_p = 0", "a flow map needs delta_p > 0 on every "
                         "row (the factor is the flow over the Poiseuille flow there)")
    builtin = (slot_conductance(1.0, table.clearance[:, None], table.length, table.viscosity)
               * table.pressure_drop[None, :])
    return table.values / builtin


def network_flow_maps(pump) -> dict[str, FlowMap] | None:
    """The :class:`~gearpump.lp.network.NetworkInputs` ``flow_maps`` of ``pump`` (None:
    no map)."""
    tables = map_tables(pump)
    if not tables:
        return None
    cd = pump.lp.discharge_coefficients.mesh
    return {kind: FlowMap(t.clearance, t.pressure_drop, map_factor_of(t, kind, cd))
            for kind, t in tables.items()}


def _mapped_columns(net):
    """(kind, 'linear' | 'orifice', column, map index) of every mapped column."""
    maps = net.maps
    for tag, index in (("linear", maps.linear_map), ("orifice", maps.orifice_map)):
        for c in np.nonzero(index >= 0)[0]:
            yield net.map_kinds[index[c]], tag, int(c), int(index[c])


def _refuse(kind, what, value, low, high, unit, scale):
    raise InputError(map_key(kind), f"{value * scale:.6g} {unit}",
                     f"{what} outside the map's range [{low * scale:.6g}, {high * scale:.6g}] "
                     f"{unit}; set lp.flow_maps.extrapolate = true to clamp to its edge values")


def _outside(values, low, high):
    slack = RANGE_SLACK * max(abs(high), abs(low), 1e-300)
    bad = (values < low - slack) | (values > high + slack)
    return values[bad][0] if np.any(bad) else None


def check_map_clearances(net, pump) -> None:
    """Refuse a branch whose clearance leaves its map's range (load time: the clearances of
    every frame are known once the network is built)."""
    if pump.lp.flow_maps.extrapolate or not net.map_kinds:
        return
    n = net.volume.shape[0] - 1
    grids = net.maps.clearance
    for kind, tag, c, m in _mapped_columns(net):
        a = (net.linear_a if tag == "linear" else net.orifice_a)[:n, c]
        h = (net.maps.linear_h if tag == "linear" else net.maps.orifice_h)[:n, c][a >= 0]
        low, high = grids[m, 0], grids[m, net.maps.size[m, 0] - 1]
        bad = _outside(h, low, high)
        if bad is not None:
            _refuse(kind, "clearance", bad, low, high, "um", 1e6)


def check_map_pressures(sol, pump) -> None:
    """Refuse a solution whose pressure difference across a mapped branch leaves the map's
    range at some frame (solve time)."""
    net = sol.network
    if pump.lp.flow_maps.extrapolate or not net.map_kinds:
        return
    n = sol.pressures.shape[0]
    end = sol.inlet_pressure if net.line_node >= 0 else sol.outlet_pressure
    p_all = np.concatenate([sol.pressures, np.tile([sol.inlet_pressure, end], (n, 1))], axis=1)
    grids = net.maps.pressure
    rows = np.arange(n)
    for kind, tag, c, m in _mapped_columns(net):
        a = (net.linear_a if tag == "linear" else net.orifice_a)[:n, c]
        b = (net.linear_b if tag == "linear" else net.orifice_b)[:n, c]
        live = a >= 0
        dp = np.abs(p_all[rows[live], a[live]] - p_all[rows[live], b[live]])
        low, high = grids[m, 0], grids[m, net.maps.size[m, 1] - 1]
        bad = _outside(dp, low, high)
        if bad is not None:
            _refuse(kind, "pressure difference", bad, low, high, "bar", 1e-5)


__all__ = ["check_map_clearances", "check_map_pressures", "map_factor_of", "map_key",
           "map_tables", "network_flow_maps"]
