"""Pump-file section ``[lp]``: settings of the Chapter 3 lumped-parameter fluid model.

Frozen SI values, like the rest of :mod:`gearpump.config.schema`. The defaults and their
sources are listed in docs/lp-model.md.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from gearpump.config.validators import _Count, _PlainNumber, _quantity, _Section, _within

#: every [lp] number is bounded: a run states its budget before it starts, and a value the
#: solver cannot honour (a tolerance below round-off) is refused here, not found out in a hang
_Volume = Annotated[float, _quantity("m^3"), _within(0.0, 1.0, high_inclusive=True)]
_Coefficient = Annotated[_PlainNumber, _within(0.0, 1.0, high_inclusive=True)]


class DischargeCoefficients(_Section):
    """Orifice discharge coefficients C_d per connection type (table ``[lp.discharge_coefficients]``).

    Attributes
    ----------
    port : float
        Tooth space to inlet/outlet port [-].
    groove : float
        Tooth space to a relief or lateral groove [-].
    mesh : float
        Between tooth spaces in the mesh (throats) [-].
    line : float
        Outlet chamber to the delivery line [-].
    load : float
        Load orifice at the end of the line [-].
    """

    port: _Coefficient = Field(0.7, description="Tooth space to inlet/outlet port [-].")
    groove: _Coefficient = Field(0.7, description="Tooth space to a relief or lateral groove [-].")
    mesh: _Coefficient = Field(0.6, description="Between tooth spaces in the mesh (throats) [-].")
    line: _Coefficient = Field(0.8, description="Outlet chamber to the delivery line [-].")
    load: _Coefficient = Field(0.65, description="Load orifice at the end of the line [-].")


class FlowMapsInput(_Section):
    """User flow maps of the gap laws (table ``[lp.flow_maps]``, docs/flow-laws.md).

    Attributes
    ----------
    tip : str, optional
        CSV flow map of the tip gap (relative to the pump file): factor or flow against
        clearance and pressure difference.
    lateral : str, optional
        CSV flow map of the lateral gap (factor or flow).
    mesh : str, optional
        CSV flow map of the mesh openings (factor or discharge_coefficient).
    extrapolate : bool
        Clamp to the map's edge values outside its range instead of refusing.
    """

    tip: str | None = Field(None, description="CSV flow map of the tip gap (relative to the "
                                              "pump file): factor or flow against clearance "
                                              "and pressure difference.")
    lateral: str | None = Field(None, description="CSV flow map of the lateral gap (factor or "
                                                  "flow).")
    mesh: str | None = Field(None, description="CSV flow map of the mesh openings (factor or "
                                               "discharge_coefficient).")
    extrapolate: bool = Field(False, description="Outside a map's clearance or pressure range: "
                                                 "clamp to its edge values (true) or refuse "
                                                 "(false, default).")


class BearingsInput(_Section):
    """Journal bearings of both gears (section ``[bearings]``).

    Each gear runs in two plain bushings, one on each side, of the same size.

    Attributes
    ----------
    diameter : float
        Journal diameter D [m]; > 0.
    length : float
        Length L of one bushing [m]; > 0.
    radial_clearance : float
        Radial clearance C of a bushing [m]; > 0.
    """

    diameter: Annotated[float, _quantity("m"), _within(0.0)] = Field(
        description="Journal diameter D [m]; > 0.")
    length: Annotated[float, _quantity("m"), _within(0.0)] = Field(
        description="Length L of one bushing [m]; > 0.")
    radial_clearance: Annotated[float, _quantity("m"), _within(0.0)] = Field(
        description="Radial clearance C of a bushing [m]; > 0.")


class LPInput(_Section):
    """Lumped-parameter fluid model (section ``[lp]``).

    Attributes
    ----------
    outlet_volume : float, optional
        Outlet chamber volume [m^3]; default 10 x the displacement per rev.
    delivery : {"orifice", "pressure"}
        End of the delivery line: "orifice" (a line volume and a load orifice sized for the outlet
        pressure) or "pressure" (the outlet pressure is imposed behind the line resistance).
    line_volume : float, optional
        Delivery-line volume [m^3] (orifice delivery); default 10 x the displacement per rev.
    line_diameter : float
        Diameter of the delivery-line connection [m] (its orifice area); (0, 1 m].
    load_orifice_area : float, optional
        Load orifice area [m^2]; default: adjusted so that the mean line pressure equals
        operating.outlet_pressure.
    discharge_coefficients : DischargeCoefficients
        C_d per connection type.
    transition_reynolds : float
        Laminar-turbulent transition Reynolds number of the orifices [-] (700 = C_d x the critical flow
        number 1000 of LMS Amesim); 1-1e5.
    axial_slices : int
        Axial slices of a helical pair, each with its own CVs [-]; 1-64 (spur pairs use one).
    periodic_tolerance : float
        Periodic steady state: largest change of any CV pressure over one mesh cycle, relative to the
        outlet-inlet pressure difference [-]; 1e-10 to 1e-2.
    max_cycles : int
        Most mesh cycles to reach the periodic state [-]; 2-100000.
    hydromechanical_efficiency : float
        Hydro-mechanical efficiency eta_HM for the mesh force (thesis Eqns 36-40) [-]; 1 neglects the drag
        torques (Eqn 40).
    micromotion_tolerance : float
        Coupled solution: RMS change of the gear-centre positions between two iterations [m]; 1e-10 to
        1e-4 m.
    micromotion_iterations : int
        Most LP / loads / bearings iterations of the coupled solution, per grid level [-].
    flow_maps : FlowMapsInput
        User flow maps of the tip, lateral and mesh gaps (none by default).
    newton_tolerance : float
        Newton iterations stop when no pressure changes by more [Pa]; 1e-6 to 100 Pa (below 1e-6 Pa a
        correction is round-off of a pressure of hundreds of bar, and the iterations could never stop).
    """

    outlet_volume: _Volume | None = Field(
        None, description="Outlet chamber volume [m^3]; default 10 x the displacement per rev.")
    delivery: Literal["orifice", "pressure"] = Field(
        "orifice", description='End of the delivery line: "orifice" (a line volume and a load '
                               'orifice sized for the outlet pressure) or "pressure" (the '
                               "outlet pressure is imposed behind the line resistance).")
    line_volume: _Volume | None = Field(
        None, description="Delivery-line volume [m^3] (orifice delivery); default 10 x the "
                          "displacement per rev.")
    line_diameter: Annotated[float, _quantity("m"), _within(0.0, 1.0, high_inclusive=True)] = Field(
        0.008, description="Diameter of the delivery-line connection [m] (its orifice area); "
                           "(0, 1 m].")
    load_orifice_area: Annotated[float, _quantity("m^2"),
                                _within(0.0, 1.0, high_inclusive=True)] | None = Field(
        None, description="Load orifice area [m^2]; default: adjusted so that the mean line "
                          "pressure equals operating.outlet_pressure.")
    discharge_coefficients: DischargeCoefficients = Field(
        default_factory=DischargeCoefficients, description="C_d per connection type.")
    transition_reynolds: Annotated[_PlainNumber, _within(1.0, 1e5, low_inclusive=True,
                                                         high_inclusive=True)] = Field(
        700.0, description="Laminar-turbulent transition Reynolds number of the wide orifices "
                           "(ports, line, load) [-], a solver regularisation: the mesh and "
                           "groove openings use the gap-orifice law (docs/flow-laws.md); "
                           "700 = C_d x the critical flow number 1000 of LMS Amesim; 1-1e5.")
    axial_slices: Annotated[_Count, _within(1, 64, low_inclusive=True, high_inclusive=True)] = Field(
        8, description="Axial slices of a helical pair, each with its own CVs [-]; 1-64 "
                       "(spur pairs use one).")
    periodic_tolerance: Annotated[_PlainNumber, _within(1e-10, 1e-2, low_inclusive=True,
                                                        high_inclusive=True)] = Field(
        1e-6, description="Periodic steady state: largest change of any CV pressure over one "
                          "mesh cycle, relative to the outlet-inlet pressure difference [-]; 1e-10 to 1e-2.")
    max_cycles: Annotated[_Count, _within(2, 100000, low_inclusive=True, high_inclusive=True)] = Field(
        2000, description="Most mesh cycles to reach the periodic state [-]; 2-100000.")
    hydromechanical_efficiency: Annotated[_PlainNumber, _within(0.0, 1.0, high_inclusive=True)] = Field(
        1.0, description="Hydro-mechanical efficiency eta_HM for the mesh force (thesis Eqns "
                         "36-40) [-]; 1 neglects the drag torques (Eqn 40).")
    micromotion_tolerance: Annotated[float, _quantity("m"),
                                    _within(1e-10, 1e-4, low_inclusive=True, high_inclusive=True,
                                            unit="m", display_unit="m")] = Field(
        2e-7, description="Coupled solution: RMS change of the gear-centre positions between "
                          "two iterations [m]; 1e-10 to 1e-4 m.")
    micromotion_iterations: Annotated[_Count, _within(1, 100, low_inclusive=True,
                                                      high_inclusive=True)] = Field(
        20, description="Most LP / loads / bearings iterations of the coupled solution, per "
                        "grid level [-].")
    newton_tolerance: Annotated[float, _quantity("Pa"),
                               _within(1e-6, 100.0, low_inclusive=True, high_inclusive=True,
                                       unit="Pa", display_unit="Pa")] = Field(
        1e-3, description="Newton iterations stop when no pressure changes by more [Pa]; "
                          "1e-6 to 100 Pa (below 1e-6 Pa a correction is round-off of a "
                          "pressure of hundreds of bar, and the iterations could never stop).")
    flow_maps: FlowMapsInput = Field(
        default_factory=FlowMapsInput, description="User flow maps of the tip, lateral and "
                                                   "mesh gaps (none by default).")


__all__ = ["BearingsInput", "DischargeCoefficients", "FlowMapsInput", "LPInput"]
