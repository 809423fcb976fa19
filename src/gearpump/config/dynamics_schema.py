"""Pump-file section ``[dynamics]``: parameters of the Chapter 2 nonlinear dynamic model.

Frozen SI values, like the rest of :mod:`gearpump.config.schema`. Defaults that the thesis
does not give are documented in docs/dynamics.md (they are assumptions, flagged as such).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import BeforeValidator, Field, model_validator

from gearpump.config.validators import (
    RuleViolation,
    _Count,
    _pair,
    _PlainNumber,
    _quantity,
    _Section,
    _within,
)

_DEG = 3.141592653589793 / 180.0
#: largest |entry| of a bearing stiffness or damping pattern (ratios to k_xx) [-]
MAX_PATTERN_ENTRY = 100.0
#: fixed RK4 steps per mesh period above which a point is refused (dynamics.model)
MAX_STEPS_PER_MESH_PERIOD = 400_000


def _matrix_shape(value: object):
    if (not isinstance(value, (list, tuple)) or len(value) != 2
            or any(not isinstance(r, (list, tuple)) or len(r) != 2 for r in value)):
        raise RuleViolation("must be a 2 x 2 matrix [[a, b], [c, d]] of plain numbers")
    for row in value:
        for v in row:
            if isinstance(v, (str, bool)) or not isinstance(v, (int, float)):
                raise RuleViolation("matrix entries are dimensionless plain numbers")
            if not (math.isfinite(v) and abs(v) <= MAX_PATTERN_ENTRY):
                raise RuleViolation(f"matrix entries must be finite, within +-{MAX_PATTERN_ENTRY:g} "
                                    f"(they are ratios to k_xx); got {v!r}")
    return tuple(tuple(float(v) for v in row) for row in value)


_Mass = Annotated[float, _quantity("kg"), _within(1e-4, 1e4, low_inclusive=True, high_inclusive=True,
                                                  unit="kg", display_unit="kg")]
_Inertia = Annotated[float, _quantity("kg*m^2"),
                     _within(1e-10, 1e3, low_inclusive=True, high_inclusive=True, unit="kg*m^2",
                             display_unit="kg*m^2")]
_Matrix = Annotated[tuple[tuple[float, float], tuple[float, float]], BeforeValidator(_matrix_shape)]


def _angle_or_auto(value: object):
    from gearpump.config.units import parse_quantity
    from gearpump.errors import InputError

    if value == "auto":
        return value
    if isinstance(value, str) or not isinstance(value, (list, tuple)) or len(value) != 2:
        raise RuleViolation('must be "auto" or a pair of angles such as ["30 deg", "150 deg"]')
    try:
        return tuple(parse_quantity("dynamics.bearing_load_angle", v, "rad") for v in value)
    except InputError as error:
        raise RuleViolation(error.rule) from None


class TrappedCaseInput(_Section):
    """Peak trapped overpressure law (table ``[dynamics.trap_cases.NAME]``, thesis Fig. 12).

    Attributes
    ----------
    kind : {"constant", "linear", "constant_then_linear"}
        Shape of P_trap,max - P_out against speed.
    overpressure : float
        Constant part of the peak overpressure [Pa].
    slope : float
        Rise of the peak overpressure with speed [Pa s/rad], e.g. "1 bar/krpm".
    knee_speed : float
        Speed where a constant_then_linear law starts rising [rad/s].
    """

    kind: Literal["constant", "linear", "constant_then_linear"] = Field(
        description="Shape of P_trap,max - P_out against speed.")
    overpressure: Annotated[float, _quantity("Pa"), _within(0.0, low_inclusive=True)] = Field(
        0.0, description="Constant part of the peak overpressure [Pa].")
    slope: Annotated[float, _quantity("Pa*s/rad"), _within(0.0, low_inclusive=True)] = Field(
        0.0, description='Rise of the peak overpressure with speed [Pa s/rad], e.g. "1 bar/krpm".')
    knee_speed: Annotated[float, _quantity("rad/s"), _within(0.0, low_inclusive=True)] = Field(
        0.0, description="Speed where a constant_then_linear law starts rising [rad/s].")


def _default_trap_cases():
    # Illustrative W / M / T laws (wide, medium, thin relief grooves): thesis Fig. 12 is not
    # in the text, so its values are unknown. krpm = 1000 rpm = 104.72 rad/s.
    krpm = 2 * 3.141592653589793 * 1000 / 60
    return {
        "W": TrappedCaseInput(kind="linear", slope=6e5 / krpm),
        "M": TrappedCaseInput(kind="linear", slope=3e5 / krpm),
        "T": TrappedCaseInput(kind="constant_then_linear", overpressure=2e5, slope=3e5 / krpm,
                              knee_speed=2500 * 2 * 3.141592653589793 / 60),
    }


def _with_default_cases(value: object):
    if not isinstance(value, dict):
        raise RuleViolation("must be a table of named trap cases, e.g. [dynamics.trap_cases.X]")
    return {**_default_trap_cases(), **value}


class DynamicsInput(_Section):
    """Chapter 2 dynamic model (section ``[dynamics]``).

    Attributes
    ----------
    mesh_stiffness : float, optional
        Mean mesh stiffness k_m [N/m]; in [0.1, 1e5] N/um; default c_gamma_alpha * b with c_gamma_alpha =
        20 N/(mm um) (ISO 6336-1 mean value for steel).
    mesh_damping_ratio : float
        Mesh damping ratio zeta_m [-]: c_m = 2 zeta_m sqrt(k_m m_e).
    bearing_stiffness_ratio : float
        k_xx / k_m [-]; in (0, 100] (thesis §2.4.1 uses 0.1).
    bearing_stiffness_pattern : tuple of tuple of tuple of float
        K_b / k_xx in the frame whose x axis is the static load direction, per gear (thesis Eqns 20-21).
    bearing_damping_pattern : tuple of tuple of tuple of float
        C_b * omega / k_xx in the load frame, per gear (thesis Eqns 23-24).
    bearing_load_angle : object
        "auto" (static load direction) or [a1, a2] [rad] from the x axis.
    shaft_torsional_stiffness : float, optional
        Input-shaft torsional stiffness k_s [N m/rad]; in [1, 1e9].
    shaft_diameter : float, optional
        Input-shaft diameter [m]; in [1, 1000] mm (k_s = G pi d^4 / (32 L)).
    shaft_length : float
        Input-shaft length L [m]; in [1 mm, 10 m] (thesis Table 1: 50 mm).
    shear_modulus : float
        Shear modulus of the shaft G [Pa]; in [1, 1000] GPa (steel 79.3).
    shaft_damping_ratio : float
        Damping ratio of the shaft on gear 1 [-].
    masses : tuple of float, optional
        Gear masses [kg]; each in [1e-4, 1e4]; default from the geometry and density.
    inertias : tuple of float, optional
        Polar moments of inertia [kg m^2]; each in [1e-10, 1e3]; default from the geometry.
    density : float
        Gear material density [kg/m^3]; in [1000, 25000] (steel 7850, aluminium 2700, sintered iron
        6800-7400), for default masses and inertias.
    pressurizing_zone_angle : float, optional
        Pressurizing zone [rad]; default twice the angular pitch (thesis §2.4.2).
    drag_a1 : float
        Drag law c = a1 (omega / 1 rad/s)^(-a2) + a3 [N s/m] (Eqn 18).
    drag_a2 : float
        Exponent a2 of the drag law [-].
    drag_a3 : float
        Constant a3 of the drag law [N s/m].
    trapped_pressure : str
        "none" (P_trap = P_out) or the name of a trap case (W, M, T, ...).
    trap_cases : dict of str to TrappedCaseInput
        Named peak-overpressure laws; tables given here add to (or replace by name) the built-in W, M and
        T.
    steps_per_mesh_period : int, optional
        Fixed integration steps per mesh period; in [16, 400000]; default from the highest mode.
    steady_state_tolerance : float
        Periodic steady state: max change of the mesh force over a period, relative to its range [-].
    max_mesh_periods : int
        Cap on the simulated mesh periods per operating point [-]; in [4, 1e6].
    """

    mesh_stiffness: Annotated[float, _quantity("N/m"),
                              _within(1e5, 1e11, low_inclusive=True, high_inclusive=True,
                                      unit="N/m", display_unit="N/um")] | None = Field(
        None, description="Mean mesh stiffness k_m [N/m]; in [0.1, 1e5] N/um; default "
                          "c_gamma_alpha * b with c_gamma_alpha = 20 N/(mm um) (ISO 6336-1 mean "
                          "value for steel).")
    mesh_damping_ratio: Annotated[_PlainNumber, _within(0.0, 1.0, low_inclusive=True)] = Field(
        0.05, description="Mesh damping ratio zeta_m [-]: c_m = 2 zeta_m sqrt(k_m m_e).")
    bearing_stiffness_ratio: Annotated[_PlainNumber, _within(0.0, 100.0, high_inclusive=True)] = Field(
        0.1, description="k_xx / k_m [-]; in (0, 100] (thesis §2.4.1 uses 0.1).")
    bearing_stiffness_pattern: tuple[_Matrix, _Matrix] = Field(
        (((1.0, 0.5), (0.1, 0.1)), ((1.0, -0.5), (-0.1, 0.1))),
        description="K_b / k_xx in the frame whose x axis is the static load direction, per gear "
                    "(thesis Eqns 20-21).")
    bearing_damping_pattern: tuple[_Matrix, _Matrix] = Field(
        (((1.0, 0.2), (0.2, 0.08)), ((1.0, -0.2), (-0.2, 0.08))),
        description="C_b * omega / k_xx in the load frame, per gear (thesis Eqns 23-24).")
    bearing_load_angle: Annotated[object, BeforeValidator(_angle_or_auto)] = Field(
        "auto", description='"auto" (static load direction) or [a1, a2] [rad] from the x axis.')
    shaft_torsional_stiffness: Annotated[float, _quantity("N*m/rad"),
                                         _within(1.0, 1e9, low_inclusive=True, high_inclusive=True,
                                                 unit="N*m/rad", display_unit="N*m/rad")
                                         ] | None = Field(
        None, description="Input-shaft torsional stiffness k_s [N m/rad]; in [1, 1e9].")
    shaft_diameter: Annotated[float, _quantity("m"),
                              _within(1e-3, 1.0, low_inclusive=True, high_inclusive=True, unit="m",
                                      display_unit="mm")] | None = Field(
        None, description="Input-shaft diameter [m]; in [1, 1000] mm (k_s = G pi d^4 / (32 L)).")
    shaft_length: Annotated[float, _quantity("m"),
                            _within(1e-3, 10.0, low_inclusive=True, high_inclusive=True, unit="m",
                                    display_unit="mm")] = Field(
        0.05, description="Input-shaft length L [m]; in [1 mm, 10 m] (thesis Table 1: 50 mm).")
    shear_modulus: Annotated[float, _quantity("Pa"),
                             _within(1e9, 1e12, low_inclusive=True, high_inclusive=True, unit="Pa",
                                     display_unit="GPa")] = Field(
        79.3e9, description="Shear modulus of the shaft G [Pa]; in [1, 1000] GPa (steel 79.3).")
    shaft_damping_ratio: Annotated[_PlainNumber, _within(0.0, 1.0, low_inclusive=True)] = Field(
        0.02, description="Damping ratio of the shaft on gear 1 [-].")
    masses: Annotated[tuple[_Mass, _Mass], _pair(False)] | None = Field(
        None, description="Gear masses [kg]; each in [1e-4, 1e4]; default from the geometry and "
                          "density.")
    inertias: Annotated[tuple[_Inertia, _Inertia], _pair(False)] | None = Field(
        None, description="Polar moments of inertia [kg m^2]; each in [1e-10, 1e3]; default from "
                          "the geometry.")
    density: Annotated[float, _quantity("kg/m^3"),
                       _within(1000.0, 25000.0, low_inclusive=True, high_inclusive=True,
                               unit="kg/m^3", display_unit="kg/m^3")] = Field(
        7850.0, description="Gear material density [kg/m^3]; in [1000, 25000] (steel 7850, "
                            "aluminium 2700, sintered iron 6800-7400), for default masses and "
                            "inertias.")
    pressurizing_zone_angle: Annotated[float, _quantity("rad"),
                                       _within(0.0, 180 * _DEG)] | None = Field(
        None, description="Pressurizing zone [rad]; default twice the angular pitch (thesis §2.4.2).")
    drag_a1: Annotated[float, _quantity("N*s/m"),
                       _within(0.0, 1e9, low_inclusive=True, high_inclusive=True)] = Field(
        0.0, description="Drag law c = a1 (omega / 1 rad/s)^(-a2) + a3 [N s/m] (Eqn 18).")
    drag_a2: Annotated[_PlainNumber, _within(0.0, 5.0, low_inclusive=True, high_inclusive=True)] = Field(
        0.0, description="Exponent a2 of the drag law [-].")
    drag_a3: Annotated[float, _quantity("N*s/m"),
                       _within(0.0, 1e9, low_inclusive=True, high_inclusive=True)] = Field(
        0.0, description="Constant a3 of the drag law [N s/m].")
    trapped_pressure: str = Field(
        "none", description='"none" (P_trap = P_out) or the name of a trap case (W, M, T, ...).')
    trap_cases: Annotated[dict[str, TrappedCaseInput], BeforeValidator(_with_default_cases)] = Field(
        default_factory=_default_trap_cases,
        description="Named peak-overpressure laws; tables given here add to (or replace by name) "
                    "the built-in W, M and T.")
    steps_per_mesh_period: Annotated[_Count, _within(16, MAX_STEPS_PER_MESH_PERIOD, low_inclusive=True,
                                                     high_inclusive=True)] | None = Field(
        None, description="Fixed integration steps per mesh period; in [16, 400000]; default from "
                          "the highest mode.")
    steady_state_tolerance: Annotated[_PlainNumber, _within(1e-12, 0.1, low_inclusive=True)] = Field(
        1e-6, description="Periodic steady state: max change of the mesh force over a period, "
                          "relative to its range [-].")
    max_mesh_periods: Annotated[_Count, _within(4, 1_000_000, low_inclusive=True,
                                                high_inclusive=True)] = Field(
        6000, description="Cap on the simulated mesh periods per operating point [-]; in [4, 1e6].")

    @model_validator(mode="after")
    def _check(self):
        for name in ("bearing_stiffness_pattern", "bearing_damping_pattern"):
            for g, mat in enumerate(getattr(self, name)):
                if mat[0][0] <= 0 or mat[1][1] <= 0:
                    raise RuleViolation("the diagonal entries must be > 0 (a bearing without "
                                        "direct stiffness or damping is unstable)", name, g)
        if "none" in self.trap_cases:
            raise RuleViolation('"none" is reserved for no overpressure; name the case otherwise',
                                "trap_cases", "none")
        if self.trapped_pressure != "none" and self.trapped_pressure not in self.trap_cases:
            raise RuleViolation(
                f"unknown trap case; use none or one of {', '.join(sorted(self.trap_cases))}",
                "trapped_pressure")
        return self


__all__ = ["DynamicsInput", "TrappedCaseInput"]
