"""The adapter between the pump file and the physics core.

The core (geometry, kinematics, physics) takes SI values and frozen dataclasses and knows no
pump file: it refuses with a :class:`~gearpump.errors.DomainError` naming its own argument
(``backlash``, ``angular_step``, ``max_cycles``). This module is the one place that

- turns a validated :class:`~gearpump.config.schema.PumpInput` into the core's inputs:
  :func:`gear_pair_arguments` (the keyword arguments of
  :func:`~gearpump.geometry.gear_pair.build_gear_pair`), :func:`dynamics_inputs` (the frozen
  :class:`~gearpump.dynamics.model.DynamicsInputs`), :func:`table_inputs` (the
  :class:`~gearpump.lp.cache.TableInputs` of the LP geometry tables), :func:`trapped_law`;
- names the core's fields as the user knows them (:data:`PUMP_KEYS`: field -> pump-file key)
  and applies the names with :func:`edge_keys`, so that a refusal reads
  ``gears.backlash = -1 um: must be >= 0`` as it always did.
"""

from __future__ import annotations

import contextlib
from typing import TYPE_CHECKING

from gearpump.config.schema import GearsInput, PumpInput
from gearpump.errors import DomainError, InputError

if TYPE_CHECKING:   # imported where used: a geometry run needs neither dynamics nor LP tables
    from gearpump.dynamics.model import DynamicModel, DynamicsInputs
    from gearpump.geometry.gear_pair import GearPair
    from gearpump.loads.analytical import TrappedPressureLaw
    from gearpump.lp.cache import TableInputs

#: the arguments of build_gear_pair, each a key of [gears] of the same name
GEAR_FIELDS = ("teeth", "normal_module", "normal_pressure_angle", "facewidth", "helix_angle",
               "profile_shift", "addendum_coefficient", "dedendum_coefficient",
               "root_fillet_coefficient", "tip_diameter", "center_distance", "backlash")

#: fields of DynamicsInputs read from [dynamics] under the same name
_DYNAMICS_SECTION_FIELDS = (
    "mesh_stiffness", "mesh_damping_ratio", "bearing_stiffness_ratio",
    "bearing_stiffness_pattern", "bearing_damping_pattern", "bearing_load_angle",
    "shaft_torsional_stiffness", "shaft_diameter", "shaft_length", "shear_modulus",
    "shaft_damping_ratio", "masses", "inertias", "density", "pressurizing_zone_angle",
    "steps_per_mesh_period", "steady_state_tolerance", "max_mesh_periods")

#: core field -> pump-file key: every field a core refusal names (as its field or inside
#: its rule). tests/unit/test_inputs_adapter.py checks that each key is in the schema.
PUMP_KEYS: dict[str, str] = {
    **{f: f"gears.{f}" for f in GEAR_FIELDS},
    "pair": "gears",
    "angular_step": "kinematics.angular_step",
    "flank_points": "kinematics.flank_points",
    "axial_slices": "kinematics.axial_slices",
    "speed": "operating.speed",
    "outlet_pressure": "operating.outlet_pressure",
    "inlet_pressure": "operating.inlet_pressure",
    "outlet_port_angle": "casing.outlet_port_angle",
    "inlet_port_angle": "casing.inlet_port_angle",
    **{f: f"dynamics.{f}" for f in _DYNAMICS_SECTION_FIELDS},
    "dynamic_model": "dynamics",
    "max_cycles": "lp.max_cycles",
    "periodic_tolerance": "lp.periodic_tolerance",
    "newton_tolerance": "lp.newton_tolerance",
    "load_orifice_area": "lp.load_orifice_area",
    "bearing_radial_clearance": "bearings.radial_clearance",
    **{f: "lp.flow_maps" for f in ("flow_maps", "flow_map_clearance", "flow_map_pressure_drop",
                                   "flow_map_factor")},
}

#: names the CLI adds: the run budget is its --max-time
CLI_FLAGS: dict[str, str] = {"max_time": "--max-time"}


@contextlib.contextmanager
def edge_keys(names: dict[str, str] = PUMP_KEYS):
    """Re-raise the core's refusals with their fields shown as pump-file keys (also a decorator).

    A :class:`~gearpump.errors.DomainError` of the enclosed core calls is raised again with
    its fields shown under ``names``, of the same class (a ConvergenceError stays one, and an
    InputError). Names given by an inner ``edge_keys`` win, so a study can say
    ``speed -> "--speeds"`` while the CLI around it says ``max_time -> "--max-time"``.

    Parameters
    ----------
    names : dict of str to str
        Core field -> the name the user knows (default :data:`PUMP_KEYS`).

    Yields
    ------
    None
        Control to the enclosed core calls.
    """
    try:
        yield
    except DomainError as exc:
        named = exc.named(names)
        if named is exc:
            raise
        raise named.with_traceback(exc.__traceback__) from None


# ----------------------------------------------------------------------------- geometry

def gear_pair_arguments(gears: GearsInput) -> dict:
    """Return the keyword arguments of :func:`~gearpump.geometry.gear_pair.build_gear_pair`.

    Parameters
    ----------
    gears : GearsInput
        A validated ``[gears]`` section.

    Returns
    -------
    dict
        The arguments of :data:`GEAR_FIELDS`, in SI units.
    """
    return {name: getattr(gears, name) for name in GEAR_FIELDS}


@edge_keys(PUMP_KEYS)
def gear_pair(gears: GearsInput) -> GearPair:
    """Return the :class:`GearPair` of a validated ``[gears]`` section; refusals name ``gears.*``.

    Parameters
    ----------
    gears : GearsInput
        A validated ``[gears]`` section.

    Returns
    -------
    GearPair
        The derived, checked geometry.
    """
    from gearpump.geometry.gear_pair import build_gear_pair

    return build_gear_pair(**gear_pair_arguments(gears))


# ----------------------------------------------------------------------------- LP tables

def table_inputs(pump: PumpInput) -> TableInputs:
    """Return the LP table builder's inputs besides the pair and the grooves.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    Returns
    -------
    TableInputs
        Port angles [rad], angular step [rad] and flank points.
    """
    from gearpump.lp.cache import TableInputs

    return TableInputs(outlet_port_angle=pump.casing.outlet_port_angle,
                       inlet_port_angle=pump.casing.inlet_port_angle,
                       angular_step=pump.kinematics.angular_step,
                       flank_points=pump.kinematics.flank_points)


# ----------------------------------------------------------------------------- dynamics

def dynamics_inputs(pump: PumpInput) -> DynamicsInputs:
    """Return the dynamic model's SI inputs.

    From ``[dynamics]``, the outlet port angle, the axial slices of a helical pair and the
    inlet pressure.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    Returns
    -------
    DynamicsInputs
        The frozen inputs of the dynamic model.
    """
    d = pump.dynamics
    values = {name: getattr(d, name) for name in _DYNAMICS_SECTION_FIELDS}
    from gearpump.dynamics.model import DynamicsInputs

    return DynamicsInputs(**values, drag=(d.drag_a1, d.drag_a2, d.drag_a3),
                          outlet_port_angle=pump.casing.outlet_port_angle,
                          axial_slices=pump.kinematics.axial_slices,
                          inlet_pressure=pump.operating.inlet_pressure)


@edge_keys(PUMP_KEYS)
def dynamic_model(pump: PumpInput, n_table: int = 1024) -> DynamicModel:
    """Return the 6-DOF model of ``pump`` (thesis Eqns 1-8), from its pair and dynamics inputs.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    n_table : int
        Frames of the unit load tables over the mesh cycle.

    Returns
    -------
    DynamicModel
        The model; refusals name pump-file keys.
    """
    from gearpump.dynamics.model import DynamicModel

    return DynamicModel(dynamics_inputs(pump), gear_pair(pump.gears), n_table=n_table)


def trapped_law(pump: PumpInput, case: str | None = None,
                case_key: str = "trap") -> TrappedPressureLaw:
    """Return the peak-overpressure law named by ``case`` (thesis Fig. 12).

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside).

    case : str or None
        ``"none"`` or a key of ``[dynamics.trap_cases]``; None: the pump file's
        ``dynamics.trapped_pressure``.
    case_key : str
        Where ``case`` came from (the edge passes its own name), for the refusal of an unknown
        case.

    Returns
    -------
    TrappedPressureLaw
        The law.

    Raises
    ------
    InputError
        Field ``case_key``: an unknown case.
    """
    from gearpump.loads.analytical import TrappedPressureLaw

    if case is None:
        case, case_key = pump.dynamics.trapped_pressure, "dynamics.trapped_pressure"
    if case == "none":
        return TrappedPressureLaw()
    if case not in pump.dynamics.trap_cases:
        raise InputError(case_key, case, "must be none or one of "
                         + ", ".join(sorted(pump.dynamics.trap_cases)))
    c = pump.dynamics.trap_cases[case]
    return TrappedPressureLaw(kind=c.kind, overpressure=c.overpressure, slope=c.slope,
                              knee_speed=c.knee_speed)


__all__ = ["CLI_FLAGS", "GEAR_FIELDS", "PUMP_KEYS", "dynamic_model", "dynamics_inputs",
           "edge_keys", "gear_pair", "gear_pair_arguments", "table_inputs", "trapped_law"]
