r"""User flow maps at the edge: the CSV files of ``[lp.flow_maps]``, read and checked once.

A map is a CSV table (headers with units, :mod:`gearpump.config.tables`) in long form, one
row per grid point, in the layout of the thesis's CFD campaign (Table 4: tip clearances,
Table 5: pressure differences):

``clearance [um]``, ``delta_p [bar]`` and one quantity column:

- ``factor [-]``: the correction factor on the built-in law (tip, lateral, mesh);
- ``flow [m^3/s/m]``: the pressure-driven flow per unit gap width (tip, lateral), with the
  map's own geometry in two constant columns ``length [mm]`` (the land the flow crosses) and
  ``viscosity [mPa*s]`` (the oil of the campaign): the factor is the flow over the built-in
  law's :math:`h^3\Delta p/(12\\mu L)` (divided in :mod:`gearpump.studies.lp`);
- ``discharge_coefficient [-]`` (mesh): the C_d of the mesh openings; the factor is it over
  ``lp.discharge_coefficients.mesh``.

Every (clearance, delta_p) pair of the grid must appear exactly once (any row order); the
values are finite and > 0. docs/flow-laws.md, "User flow maps".
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from gearpump.config.tables import read_table
from gearpump.errors import InputError

#: the quantity columns a map may hold, their SI units and the kinds that accept them
QUANTITIES = {"factor": ("1", ("tip", "lateral", "mesh")),
              "flow": ("m^2/s", ("tip", "lateral")),
              "discharge_coefficient": ("1", ("mesh",))}


@dataclass(frozen=True)
class FlowMapTable:
    """A map as read from its CSV file (SI).

    Attributes
    ----------
    clearance : ndarray
        (nh,) clearances [m], increasing.
    pressure_drop : ndarray
        (np,) pressure differences [Pa], increasing.
    values : ndarray
        (nh, np) values of ``quantity`` (SI).
    quantity : str
        One of :data:`QUANTITIES`.
    length, viscosity : float or None
        A flow map's own land length [m] and oil viscosity [Pa s] (else None).
    """

    clearance: np.ndarray
    pressure_drop: np.ndarray
    values: np.ndarray
    quantity: str
    length: float | None = None
    viscosity: float | None = None

    def interpolator(self):
        """Return scipy's linear ``RegularGridInterpolator`` of the values.

        It refuses points off the grid; the reference of the compiled interpolation.
        """
        from scipy.interpolate import RegularGridInterpolator

        return RegularGridInterpolator((self.clearance, self.pressure_drop), self.values)


def read_flow_map(path, key: str, kind: str) -> FlowMapTable:
    """Read and check a flow map.

    Parameters
    ----------
    path : str or Path
        The CSV file.
    key : str
        Its pump-file key (``lp.flow_maps.tip``), named in every refusal.
    kind : str
        The gap: "tip", "lateral" or "mesh".

    Returns
    -------
    FlowMapTable
        The grid and its values.

    Raises
    ------
    InputError
        For an unreadable file, a missing column or unit, a grid that is not regular, or a
        value that is not finite and > 0.
    """
    path = Path(path)
    present = _columns(path, key)
    quantities = [q for q in QUANTITIES if q in present]
    if len(quantities) != 1:
        raise InputError(key, path.name, "a flow map needs exactly one of the columns "
                         f"{', '.join(QUANTITIES)} (found {', '.join(quantities) or 'none'})")
    quantity = quantities[0]
    unit, kinds = QUANTITIES[quantity]
    if kind not in kinds:
        raise InputError(key, path.name, f"column '{quantity}' is not for the {kind} gap "
                         f"(it is for {', '.join(kinds)})")
    extra = {"length": "m", "viscosity": "Pa*s"} if quantity == "flow" else {}
    try:
        cols = read_table(path, {"clearance": "m", "delta_p": "Pa", quantity: unit, **extra})
    except InputError as exc:
        raise InputError(key, f"{exc.key} = {exc.value}" if exc.value != "" else exc.key,
                         exc.rule) from None
    h, p, v = cols["clearance"], cols["delta_p"], cols[quantity]
    hs, ps = np.unique(h), np.unique(p)
    if hs.size < 2 or ps.size < 2:
        raise InputError(key, path.name, "a map needs at least 2 clearances and 2 pressure "
                         "differences")
    if hs[0] <= 0.0 or ps[0] < 0.0:
        raise InputError(key, path.name, "clearances must be > 0 and pressure differences >= 0")
    grid = np.full((hs.size, ps.size), np.nan)
    i, j = np.searchsorted(hs, h), np.searchsorted(ps, p)
    seen = np.zeros(grid.shape, dtype=int)
    np.add.at(seen, (i, j), 1)
    if np.any(seen != 1):
        a, b = np.argwhere(seen != 1)[0]
        raise InputError(key, path.name, f"the rows must form a regular grid, each (clearance, "
                         f"delta_p) pair once: {hs.size} clearances x {ps.size} pressure "
                         f"differences, but ({hs[a] * 1e6:.6g} um, {ps[b]:.6g} Pa) appears "
                         f"{seen[a, b]} times")
    grid[i, j] = v
    if not np.all(grid > 0.0):
        a, b = np.argwhere(~(grid > 0.0))[0]
        raise InputError(key, f"{quantity} = {grid[a, b]:.6g}", f"must be > 0 (at "
                         f"{hs[a] * 1e6:.6g} um, {ps[b]:.6g} Pa)")
    length = viscosity = None
    for name in extra:
        values = cols[name]
        if not (np.all(values == values[0]) and values[0] > 0.0):
            raise InputError(key, f"{name} column", "must hold one value > 0 on every row "
                             "(the map's own geometry and oil)")
    if extra:
        length, viscosity = float(cols["length"][0]), float(cols["viscosity"][0])
    table = FlowMapTable(hs, ps, grid, quantity, length, viscosity)
    try:
        table.interpolator()
    except ValueError as exc:          # the grid scipy will not take
        raise InputError(key, path.name, f"not a regular grid: {exc}") from None
    return table


def _columns(path: Path, key: str) -> set[str]:
    """Return the column names of the table's header (for the choice of quantity)."""
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(key, str(path), f"cannot read the flow map: "
                         f"{getattr(exc, 'strerror', None) or exc}") from None
    for line in text.splitlines():
        if line.strip() and not line.lstrip().startswith("#"):
            return {cell.split("[")[0].strip() for cell in line.split(",")}
    raise InputError(key, str(path), "the flow map is empty")


__all__ = ["QUANTITIES", "FlowMapTable", "read_flow_map"]
