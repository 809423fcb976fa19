"""Shaft torque and efficiencies of LP results, and efficiency maps over speed x pressure.

The adapter between the pump file and :mod:`gearpump.loads.torque`: it builds the frozen
:class:`~gearpump.loads.torque.TorqueInputs`, adds ``shaft_torque_nm``,
``hydromechanical_efficiency`` (ISO 4409), ``overall_efficiency`` and ``torque_budget_nm``
to an :class:`~gearpump.results.lp.LPResult`, and runs the LP model over a grid of operating
points (:func:`run_map`, the points spread over processes by :mod:`gearpump.parallel`).
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np

from gearpump.budget import check_time
from gearpump.config.schema import PumpInput
from gearpump.errors import InputError
from gearpump.loads.torque import BUDGET_KEYS, TorqueInputs, hydromechanical_efficiency, torque_budget
from gearpump.studies.geometry import gear_pair_from_input

#: the keys an LP summary gains (issue 11 item 5; extend, never rename)
EFFICIENCY_KEYS = ("shaft_torque_nm", "hydromechanical_efficiency", "overall_efficiency",
                   "torque_budget_nm")


def drag_coefficients(pump: PumpInput) -> tuple[float, float, float] | None:
    """(a1, a2, a3) of the saved fit-drag result named by ``losses.drag_fit``, or None.

    A relative path is taken from the pump file's folder."""
    name = pump.losses.drag_fit
    if name is None:
        return None
    path = Path(name)
    if not path.is_absolute() and pump.source not in ("<dict>", ""):
        path = Path(pump.source).parent / path
    from gearpump.results.drag import DragFitResult

    try:
        s = DragFitResult.load(path).summary()
        return float(s["drag_a1_n_s_per_m"]), float(s["drag_a2"]), float(s["drag_a3_n_s_per_m"])
    except (InputError, KeyError, TypeError, ValueError) as exc:
        detail = exc.rule if isinstance(exc, InputError) else f"has no drag coefficient {exc}"
        raise InputError("losses.drag_fit", name, f"must name a saved `fit-drag` result "
                         f"(.json or .nc): {path} {detail}") from None


def torque_inputs(pump: PumpInput, sol, pair) -> TorqueInputs:
    """The viscous-torque inputs of ``pump`` at the LP solution's oil state (SI).

    The faces are wetted from the tip circle down to the shaft: ``gears.shaft_diameter``
    where the pump file has it, else the bearing journal diameter, else the root circle
    (the toothed rim only)."""
    shaft = getattr(pump.gears, "shaft_diameter", None)
    if shaft is None and pump.bearings is not None:
        shaft = pump.bearings.diameter
    inner = tuple(0.5 * shaft if shaft is not None else pair.root_radius[g] for g in (0, 1))
    brg = pump.bearings
    return TorqueInputs(
        viscosity=sol.oil.viscosity, radial_clearance=tuple(pump.casing.radial_clearance),
        lateral_clearance=pump.casing.lateral_clearance, face_inner_radius=inner,
        bearing=None if brg is None else (brg.diameter, brg.length, brg.radial_clearance),
        mesh_friction_coefficient=pump.losses.mesh_friction_coefficient,
        drag=drag_coefficients(pump))


def efficiency(lp) -> dict:
    """The shaft torque, its budget and the efficiencies of an LP result fresh from
    :func:`gearpump.run_lp` (it keeps its solution); the summary keys are read by name, so
    the volumetric efficiency and the displacement are those the LP summary reports (the
    derived displacement of ISO 8426 where the summary has it)."""
    sol, pump = lp.solution, lp.pump
    pair = gear_pair_from_input(pump.gears)
    out = torque_budget(sol, pair, torque_inputs(pump, sol, pair))
    a = lp.dataset.attrs
    disp = a.get("derived_displacement_m3_per_rev", a["displacement_m3_per_rev"])
    dp = a["outlet_pressure_pa"] - a["inlet_pressure_pa"]
    eta_hm = hydromechanical_efficiency(disp, dp, out["shaft_torque"])
    return {"shaft_torque_nm": out["shaft_torque"], "hydromechanical_efficiency": eta_hm,
            "overall_efficiency": a["volumetric_efficiency"] * eta_hm,
            "torque_budget_nm": out["budget"],
            "bearing_eccentricity_ratio": list(out["bearing_eccentricity"]),
            "bearing_film_at_limit": out["bearing_at_limit"],
            "mesh_loss_factor": out["mesh_loss_factor"]}


def add_efficiency(lp):
    """Store :func:`efficiency` in the result's attributes (its summary then reports it);
    returns ``lp``."""
    values = efficiency(lp)
    attrs = lp.dataset.attrs
    for key in ("shaft_torque_nm", "hydromechanical_efficiency", "overall_efficiency",
                "mesh_loss_factor"):
        attrs[key] = float(values[key])
    for key in BUDGET_KEYS:
        attrs[f"torque_{key}_nm"] = float(values["torque_budget_nm"][key])
    attrs["bearing_eccentricity_ratio"] = [float(v) for v in values["bearing_eccentricity_ratio"]]
    attrs["bearing_film_at_limit"] = int(values["bearing_film_at_limit"])
    return lp


# ----------------------------------------------------------------------------- maps

def map_pumps(pump: PumpInput, speeds_rpm, outlet_pressures, viscosities=None) -> list:
    """One validated pump per grid point, speed-major (speed, pressure[, viscosity])."""
    rpm = 2 * math.pi / 60
    visc = [None] if viscosities is None else list(viscosities)
    if viscosities is not None and pump.oil.model != "constant":
        raise InputError("viscosities", f"{len(visc)} values", f"need a constant-property oil "
                         f"(oil.model = \"constant\"); this pump's oil is {pump.oil.model!r}: "
                         "vary operating.temperature instead")
    pumps = []
    for n in speeds_rpm:
        for p in outlet_pressures:
            for mu in visc:
                update = {"operating.speed": float(n) * rpm, "operating.outlet_pressure": float(p)}
                if mu is not None:
                    update["oil.viscosity"] = float(mu)
                pumps.append(pump.replace(update))
    return pumps


def _point(pump: PumpInput, workers: int, initial=None):
    """(values of one map point, its frame-0 state pressures [Pa])."""
    from gearpump.studies.lp import run_lp

    lp = run_lp(pump, workers=workers, initial=initial)
    values = efficiency(lp)
    s = lp.summary()
    return {"volumetric_efficiency": s["volumetric_efficiency"],
            "hydromechanical_efficiency": values["hydromechanical_efficiency"],
            "overall_efficiency": values["overall_efficiency"],
            "shaft_torque_nm": values["shaft_torque_nm"],
            "mean_outlet_flow_m3_s": s["mean_outlet_flow_m3_s"],
            **{f"torque_{k}_nm": values["torque_budget_nm"][k] for k in BUDGET_KEYS}}, \
        lp.solution.pressures[0].copy()


def _map_chain(job) -> list:
    """The points of one chain in turn, each started from the periodic state of the one
    before (same pressure and viscosity, the next speed): fewer cycles than a cold start."""
    pumps, workers = job
    out, state = [], None
    for pump in pumps:
        check_time("the efficiency map")
        values, state = _point(pump, workers, state)
        out.append(values)
    return out


def run_map(pump: PumpInput, speeds_rpm, outlet_pressures, viscosities=None, workers: int = 1,
            progress: bool = False):
    """The LP model, shaft torque and efficiencies over speeds [rpm] x absolute outlet
    pressures [Pa] (x constant viscosities [Pa s]), as an
    :class:`~gearpump.results.efficiency_map.EfficiencyMapResult`.

    The geometry tables do not depend on the operating point: they are built (or read) first
    on ``workers`` processes. The points are then run in chains along the speeds (one chain
    per pressure and viscosity, each point started from the one before), the chains spread
    over ``workers`` processes."""
    from tqdm import tqdm

    from gearpump.lp.cache import check_cache_usable
    from gearpump.parallel import map_in_processes
    from gearpump.results.efficiency_map import EfficiencyMapResult

    t0 = time.perf_counter()
    pumps = map_pumps(pump, speeds_rpm, outlet_pressures, viscosities)
    ns = len(speeds_rpm)
    per_speed = len(pumps) // ns
    chains = [[pumps[i * per_speed + j] for i in range(ns)] for j in range(per_speed)]
    check_time("the geometry tables of the map")
    _prepare_tables(pump, workers)
    if int(workers) <= 1 or len(chains) <= 1:
        done = [_map_chain((c, 1)) for c in tqdm(chains, disable=not progress, desc="map",
                                                 unit="chain", leave=False)]
    else:
        check_cache_usable()
        done = map_in_processes(_map_chain, [(c, 1) for c in chains],
                                min(int(workers), len(chains)), progress=progress, desc="map",
                                unit="chain")
    points = [done[j][i] for i in range(ns) for j in range(per_speed)]      # speed-major
    return EfficiencyMapResult.build(pump, np.asarray(speeds_rpm, dtype=float),
                                     np.asarray(outlet_pressures, dtype=float),
                                     None if viscosities is None else np.asarray(viscosities, float),
                                     points, time.perf_counter() - t0)


def _prepare_tables(pump: PumpInput, workers: int) -> None:
    """Build (or read) the LP geometry tables of ``pump`` once, and those of the coarse grid
    the LP run starts on, so that the map's processes all read them from the cache."""
    from gearpump.lp.cache import cached_cycle_tables
    from gearpump.lp.solver import COARSE_STEP
    from gearpump.studies.inputs import table_inputs
    from gearpump.studies.lp import relief_groove_polygons

    pair = gear_pair_from_input(pump.gears)
    grooves = relief_groove_polygons(pump, pair)
    steps = {pump.kinematics.angular_step}
    if pump.kinematics.angular_step < 0.75 * COARSE_STEP:
        steps.add(COARSE_STEP)
    for step in sorted(steps):
        p = pump.model_copy(update={"kinematics": pump.kinematics.model_copy(
            update={"angular_step": step})})
        cached_cycle_tables(pair, table_inputs(p), grooves, use_cache=True,
                            workers=max(1, int(workers)))
