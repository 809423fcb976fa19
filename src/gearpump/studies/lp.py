"""One operating point of the lumped-parameter fluid model (thesis Chapter 3, §3.2).

Chains config -> geometry -> LP tables (cached per geometry) -> network -> periodic solve ->
:class:`~gearpump.results.lp.LPResult`.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
from shapely.geometry import Polygon

from gearpump.budget import check_time
from gearpump.config.grooves import rectangular_relief_groove_polygons
from gearpump.config.schema import PumpInput
from gearpump.errors import ConvergenceError, InputError
from gearpump.fluid.properties import OilState, oil_state
from gearpump.kinematics.analysis import with_minimum_backlash
from gearpump.kinematics.closed_form import displacement_closed_form
from gearpump.kinematics.mesh_frame import build_templates
from gearpump.kinematics.sweep import slice_shifts
from gearpump.lp.cache import cached_cycle_tables
from gearpump.lp.network import LPNetwork, NetworkInputs, build_network
from gearpump.lp.tables import CycleTables, cycle_frames, relabel_next_cycle
from gearpump.numerics.hydraulic_network import integrate_cycle
from gearpump.studies.geometry import gear_pair_from_input

#: default outlet-chamber and line volumes, in displacements per revolution [-]
DEFAULT_VOLUME_RATIO = 10.0

#: thin-film validity of the gap laws: a clearance at most this fraction of the length of
#: the land it crosses (tip land for the radial gap, mid-height tooth thickness laterally) [-]
MAX_GAP_RATIO = 0.2

#: the promise of an LP result: mass balance error over the last cycle at most this [-]
MASS_BALANCE_PROMISE = 1e-6

#: the mean delivery-line pressure must match operating.outlet_pressure within this
#: fraction of the outlet-inlet difference when the load orifice is sized for it [-]
PRESSURE_MATCH = 0.01

#: an eta_v above SUSPICIOUS_ETA with more than SUSPICIOUS_ETA_ABOVE [Pa] across the pump is
#: not a result (REAL-PUMPS: drag flow adds a percent or two, at low pressure only)
SUSPICIOUS_ETA, SUSPICIOUS_ETA_ABOVE = 1.05, 5e5

#: the same with the load orifice fixed by the caller (a coupled micromotion iteration) [-]
PRESSURE_MATCH_GIVEN_LOAD = 0.1

#: below this eta_v a missed delivery pressure is the leakage taking the whole flow [-]
NO_DELIVERY = 0.01

#: Newton iterations per attempt on the first two cycles and later, and attempts per step
NEWTON_START, NEWTON_LATER, NEWTON_ATTEMPTS = 200, 60, 2


@dataclass(frozen=True)
class LPSolution:
    """Raw periodic solution over one mesh cycle, with what is needed to post-process it."""

    network: LPNetwork
    tables: CycleTables
    oil: OilState
    pressures: np.ndarray        # (n, N) at each frame of the cycle
    boundary_flow: np.ndarray    # (n, 2) net mass inflow into inlet / delivery end [kg/s]
    masses: tuple[np.ndarray, np.ndarray]
    cycles: int
    converged: bool
    periodic_change: float       # last cycle-to-cycle change, relative to the pressure span
    newton_failures: int
    max_newton: int
    newton_iterations: int
    mass_balance_error: float
    load_k: float
    orifice_k: np.ndarray        # (n + 1, M) orifice coefficients used (load sized)
    speed: float
    displacement: float
    inlet_pressure: float
    outlet_pressure: float
    wall_time: float
    preprocessing_time: float
    slice_shifts: tuple = (0,)


def relief_groove_polygons(pump: PumpInput, pair) -> tuple[Polygon, Polygon] | None:
    """(outlet, inlet) groove outlines in the pump frame, or None without relief grooves."""
    grooves = pump.casing.relief_grooves
    if grooves is None:
        return None
    if grooves.kind == "polygon":
        return Polygon(grooves.outlet_polygon), Polygon(grooves.inlet_polygon)
    tpl = build_templates(with_minimum_backlash(pair), flank_points=20)
    a = pair.center_distance
    extent_x = (a - pair.tip_radius[1], pair.tip_radius[0])
    inlet, outlet = rectangular_relief_groove_polygons(
        grooves.bridge_width, grooves.offset, extent_x, tpl.cusp_y)
    return Polygon(outlet), Polygon(inlet)


def _relabel_states(values: np.ndarray, net: LPNetwork) -> np.ndarray:
    out = values.copy()
    zc = net.cvs_per_slice
    for sl in range(net.n_slices):
        block = slice(sl * zc, (sl + 1) * zc)
        out[block] = relabel_next_cycle(values[block], net.z1)
    return out


def _initial_pressures(net: LPNetwork, tables: CycleTables, pump: PumpInput) -> np.ndarray:
    """A ramp from inlet to outlet pressure along the sealed arc, by space position."""
    p_in, p_out = pump.operating.inlet_pressure, pump.operating.outlet_pressure
    start = pump.casing.inlet_port_angle
    stop = 2 * math.pi - pump.casing.outlet_port_angle
    phi = np.mod(tables.space_angle[0], 2 * math.pi)
    frac = np.clip((phi - start) / max(stop - start, 1e-9), 0.0, 1.0)
    p_cv = p_in + frac * (p_out - p_in)
    p = np.empty(net.n_states + 2)
    for sl in range(net.n_slices):
        p[sl * net.cvs_per_slice:(sl + 1) * net.cvs_per_slice] = p_cv
    p[net.outlet_node] = p_out
    if net.line_node >= 0:
        p[net.line_node] = p_out
    p[net.inlet_node] = p_in
    p[net.end_node] = p_in if net.line_node >= 0 else p_out
    return p


#: grid sequencing: a fine run starts from the periodic state on this coarser step [rad]
COARSE_STEP = math.radians(1.0)


def _gap_lengths(pair) -> tuple[tuple[float, float], tuple[float, float]]:
    """(tip land arc length, mid-height tooth thickness) of each gear [m]."""
    lands, mids = [], []
    for g in (0, 1):
        ra, rf = pair.tip_radius[g], pair.root_radius[g]
        lands.append(2 * ra * float(pair.half_thickness_angle(g, ra)))
        r_mid = 0.5 * (ra + rf)
        r_eval = max(r_mid, pair.base_radius[g] * 1.0000001)
        mids.append(2 * r_mid * float(pair.half_thickness_angle(g, r_eval)))
    return (lands[0], lands[1]), (mids[0], mids[1])


def check_lp_inputs(pump: PumpInput, pair) -> None:
    """Refuse inputs outside the LP model's validity (:class:`InputError`, key named).

    The tip and lateral gaps are Couette-Poiseuille films (thesis Eqn 30): valid while the
    clearance is small against the land it crosses (:data:`MAX_GAP_RATIO`), and positive
    (checked here too: callers such as ``validate`` build pumps from CSV rows). Beyond that the
    'gap' is an open channel and the laws give nonsense (a 10 m lateral clearance gave a
    negative volumetric efficiency, a 1e30 um radial one a division by zero).
    """
    lands, mids = _gap_lengths(pair)
    for g in (0, 1):
        h = pump.casing.radial_clearance[g]
        limit = MAX_GAP_RATIO * lands[g]
        if not 0.0 < h <= limit:
            raise InputError("casing.radial_clearance", f"{h * 1e6:.6g} um",
                             f"must lie in (0, {limit * 1e6:.4g}] um for gear {g + 1} (0.2 x its tip "
                             f"land of {lands[g] * 1e3:.4g} mm: the LP tip-gap law is a thin "
                             "film)")
    h = pump.casing.lateral_clearance
    limit = MAX_GAP_RATIO * min(mids)
    if not 0.0 < h <= limit:
        raise InputError("casing.lateral_clearance", f"{h * 1e6:.6g} um",
                         f"must lie in (0, {limit * 1e6:.4g}] um (0.2 x the mid-height tooth "
                         f"thickness of {min(mids) * 1e3:.4g} mm: the LP lateral-gap law is a "
                         "thin film)")


def lp_budget(pump: PumpInput, frames: int | None = None) -> dict:
    """The most work an LP run of ``pump`` may do, known before it starts.

    ``frames``: table frames per mesh cycle (default: from the angular step). A run that
    reaches ``max_cycles`` without the periodic state is refused, so every run ends within
    this budget (and within ``--max-time``, checked once per cycle and per table chunk).
    """
    if frames is None:
        frames = cycle_frames(pump.gears.teeth[0], pump.kinematics.angular_step)
    cycles = pump.lp.max_cycles
    newton = NEWTON_ATTEMPTS * (2 * NEWTON_START + (cycles - 2) * NEWTON_LATER) * frames
    return {"table_frames": int(frames), "max_cycles": int(cycles),
            "max_newton_iterations": int(newton)}


def solve_lp(pump: PumpInput, progress: bool = False, tables: CycleTables | None = None,
             use_cache: bool = True, initial: np.ndarray | None = None,
             sequencing: bool = True, initial_load: float | None = None,
             eccentricity: np.ndarray | None = None, workers: int = 1) -> LPSolution:
    """Run the LP model of ``pump`` at its operating point to the periodic steady state.

    ``workers``: processes that build the geometry tables when they are not cached (1: none).

    With ``sequencing`` (and an angular step finer than :data:`COARSE_STEP`) the periodic
    state is first found on the coarse step and its frame-0 pressures start the fine run:
    the slow transients (chambers, load) then die out on cheap cycles.
    """
    t_start = time.perf_counter()
    first = None
    if (sequencing and initial is None and tables is None
            and pump.kinematics.angular_step < 0.75 * COARSE_STEP
            and cycle_frames(pump.gears.teeth[0], COARSE_STEP)
            < cycle_frames(pump.gears.teeth[0], pump.kinematics.angular_step)):
        coarse = pump.model_copy(update={"kinematics": pump.kinematics.model_copy(
            update={"angular_step": COARSE_STEP})})
        try:
            first = solve_lp(coarse, progress=progress, use_cache=use_cache, sequencing=False,
                             workers=workers)
        except InputError as exc:  # the coarse step cannot resolve this mesh: start cold
            if exc.key != "kinematics.angular_step":
                raise
    if first is not None:
        initial = first.pressures[0].copy()
        initial_load = first.load_k
        lp_pre = first.preprocessing_time
        keep_sizing = True      # the fine grid leaks differently: size on from the coarse load
    else:
        lp_pre = 0.0
        keep_sizing = initial_load is None
        initial_load = math.nan if initial_load is None else initial_load
    pair = gear_pair_from_input(pump.gears)
    check_lp_inputs(pump, pair)
    op = pump.operating
    lp = pump.lp
    grooves = relief_groove_polygons(pump, pair)
    t_tables0 = time.perf_counter()
    if tables is None:
        tables = cached_cycle_tables(pair, pump, grooves, use_cache=use_cache, progress=progress,
                                     workers=workers)
    t_tables = time.perf_counter() - t_tables0 + lp_pre
    oil = oil_state(pump.oil, op.temperature, op.inlet_pressure)
    disp = displacement_closed_form(pair)
    omega = op.speed
    q_th = disp * omega / (2 * math.pi)
    dp_nominal = op.outlet_pressure - op.inlet_pressure
    orifice_mode = lp.delivery == "orifice" and dp_nominal > 1e3
    v_out = lp.outlet_volume if lp.outlet_volume is not None else DEFAULT_VOLUME_RATIO * disp
    v_line = None
    if orifice_mode:
        v_line = lp.line_volume if lp.line_volume is not None else DEFAULT_VOLUME_RATIO * disp
    cd = lp.discharge_coefficients
    load_area = lp.load_orifice_area
    adjust_load = orifice_mode and load_area is None
    sized_here = adjust_load and keep_sizing
    if load_area is None:
        load_area = q_th / (cd.load * math.sqrt(2 * max(dp_nominal, 1e3) / oil.density))
    shifts = (0,) if pair.helix_angle == 0.0 else tuple(
        int(s) for s in slice_shifts(pair, lp.axial_slices, tables.step))
    plates = 0 if pump.casing.relief_grooves is None else pump.casing.relief_grooves.sides
    inputs = NetworkInputs(
        speed=omega, radial_clearance=pump.casing.radial_clearance,
        lateral_clearance=pump.casing.lateral_clearance, relief_plates=plates,
        lateral_grooves=pump.casing.lateral_grooves, slice_shifts=shifts,
        outlet_volume=v_out, line_volume=v_line, line_area=math.pi * lp.line_diameter ** 2 / 4,
        load_area=load_area, cd_port=cd.port, cd_groove=cd.groove, cd_mesh=cd.mesh,
        cd_line=cd.line, cd_load=cd.load, transition_reynolds=lp.transition_reynolds,
        density=oil.density, viscosity=oil.viscosity, eccentricity=eccentricity)
    net = build_network(pair, tables, inputs)
    n = tables.n_steps
    n_states = net.n_states
    p = _initial_pressures(net, tables, pump)
    if initial is not None and initial.shape[0] == n_states:
        p[:n_states] = initial
    p_boundary = p[n_states:].copy()
    law = oil.law
    from gearpump.numerics.hydraulic_network import density as rho_of

    m1 = np.array([rho_of(p[q], law)[0] * net.volume[0, q] for q in range(n_states)])
    m2 = m1.copy()
    ok = net.orifice_k.copy()
    if adjust_load and math.isfinite(initial_load):
        ok[:, net.load_column] = initial_load   # sized on the coarse grid or by the caller
        adjust_load = keep_sizing
    p_prev = None
    p_record = np.zeros((n, n_states))
    flow_record = np.zeros((n, 2))
    change = math.inf
    failures = 0
    worst = 0
    iterations = 0
    converged = False
    step = tables.step
    cycles = 0
    mass_start = (0.0, 0.0)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=lp.max_cycles, desc="LP cycles", unit="cycle", leave=False)
    scale = max(dp_nominal, 1e5)
    for cycles in range(1, lp.max_cycles + 1):
        check_time(f"LP cycle {cycles} of at most {lp.max_cycles}")
        mass_start = (float(m1.sum()), float(m2.sum()))
        w, f, its = integrate_cycle(p, m1, m2, cycles > 1, net.volume, net.jump, law, oil.density,
                               net.orifice_a, net.orifice_b, ok, net.orifice_dpt, net.linear_a,
                               net.linear_b, net.linear_g, net.linear_q0, oil.pressure_viscosity,
                               oil.reference_pressure, p_boundary, net.node_block, net.node_local,
                               net.block_nodes, net.block_size, net.block_band, net.border_nodes, step, omega,
                               lp.newton_tolerance,
                               NEWTON_START if cycles <= 2 else NEWTON_LATER, 0.2 * scale,
                               p_record, flow_record)
        worst = max(worst, int(w))
        iterations += int(its)
        failures = int(f)   # of this cycle: a later cycle may recover from the start-up
        if not np.all(np.isfinite(p)):
            break
        if p_prev is not None:
            change = float(np.max(np.abs(p_record - p_prev))) / scale
        if adjust_load:
            # size the load orifice for the delivered flow of this cycle at the nominal drop
            mean_line = float(np.mean(p_record[:, net.line_node]))
            mdot = float(np.mean(flow_record[:, 1]))
            rho_line = rho_of(mean_line, law)[0]
            dpt = net.orifice_dpt[0, net.load_column]
            k_new = (mdot / rho_line) * (dp_nominal ** 2 + dpt ** 2) ** 0.25 / dp_nominal
            if k_new > 0.0:   # under-relaxed: the load and the line volumes form a loop
                ok[:, net.load_column] = 0.5 * (ok[0, net.load_column] + k_new)
        if bar is not None:
            bar.update(1)
            bar.set_postfix(change=f"{change:.1e}")
        if change < lp.periodic_tolerance and not failures:
            converged = True
            break
        p_prev = p_record.copy()
        p[:n_states] = _relabel_states(p[:n_states], net)
        m1 = _relabel_states(m1, net)
        m2 = _relabel_states(m2, net)
    if bar is not None:
        bar.close()
    if failures or not np.all(np.isfinite(p_record)):
        raise ConvergenceError(
            "kinematics.angular_step", f"{math.degrees(pump.kinematics.angular_step):.6g} deg",
            f"the LP Newton iterations failed at {failures} of the {n} steps of cycle {cycles}"
            " (or gave non-finite pressures); use a finer angular step, or check the "
            "clearances, the oil and the port angles")
    # mass balance over the last cycle: boundary outflow + storage change = 0
    # (BDF2-consistent storage change: 3/2 dM(last) - 1/2 dM(one step earlier))
    storage = 1.5 * (float(m1.sum()) - mass_start[0]) - 0.5 * (float(m2.sum()) - mass_start[1])
    out_mass = flow_record.sum(axis=0) * step / omega
    throughput = float(out_mass[1])
    balance = abs(float(out_mass.sum()) + storage) / max(abs(throughput), 1e-30)
    sol = LPSolution(network=net, tables=tables, oil=oil, pressures=p_record.copy(),
                      boundary_flow=flow_record.copy(), masses=(m1, m2), cycles=cycles,
                      converged=converged, periodic_change=change, newton_failures=failures,
                      max_newton=worst, newton_iterations=iterations, mass_balance_error=balance,
                      load_k=float(ok[0, net.load_column]) if net.load_column >= 0 else math.nan,
                      orifice_k=ok, slice_shifts=shifts,
                      speed=omega, displacement=disp, inlet_pressure=op.inlet_pressure,
                      outlet_pressure=op.outlet_pressure,
                      wall_time=time.perf_counter() - t_start, preprocessing_time=t_tables)
    accept_solution(sol, pump, pressure_match=(
        (PRESSURE_MATCH if sized_here else PRESSURE_MATCH_GIVEN_LOAD)
        if orifice_mode and lp.load_orifice_area is None else None))
    return sol


def accept_solution(sol: LPSolution, pump: PumpInput, pressure_match: float | None) -> None:
    """The promise of an LP result, or a :class:`ConvergenceError` naming what to change.

    A solution is accepted only if it reached the periodic state, its mass balance error
    over the last cycle is at most :data:`MASS_BALANCE_PROMISE`, every number is finite, every
    pressure is a positive absolute pressure, the pump delivers (0 < eta_v) and, with a load
    orifice sized for ``operating.outlet_pressure``, the mean line pressure is that pressure
    within ``pressure_match`` times the outlet-inlet difference (None: not checked). A pump
    whose leakage at the asked pressure exceeds its displacement flow cannot reach it: the
    sizing closes the load orifice, the delivery tends to zero and the relative mass balance
    error grows without bound (the campaign's 'converged' results with
    eta_v 1e-14 and 19 bar for 214 bar asked).
    """
    from gearpump.lp.postprocess import summarise

    op, lp = pump.operating, pump.lp
    dp_nominal = op.outlet_pressure - op.inlet_pressure
    bar = 1e-5
    if not sol.converged:
        raise ConvergenceError(
            "lp.max_cycles", lp.max_cycles,
            f"the periodic state was not reached: the last cycle changed the pressures by "
            f"{sol.periodic_change:.3g} (relative) > lp.periodic_tolerance = "
            f"{lp.periodic_tolerance:.3g}; raise lp.max_cycles or lp.periodic_tolerance")
    s = summarise(sol)
    eta = s["volumetric_efficiency"]
    line = s["mean_outlet_pressure_pa"]
    scalars = [eta, line, s["peak_pressure_pa"], s["min_pressure_pa"],
               s["outlet_pressure_ripple_pa"], sol.mass_balance_error]
    if not all(math.isfinite(v) for v in scalars):
        raise ConvergenceError(
            "kinematics.angular_step", f"{math.degrees(pump.kinematics.angular_step):.6g} deg",
            "the LP model gave non-finite numbers; use a finer angular step")
    if pressure_match is not None and abs(line - op.outlet_pressure) > pressure_match * dp_nominal:
        if eta < NO_DELIVERY:
            raise ConvergenceError(
                "operating.outlet_pressure", f"{op.outlet_pressure * bar:.6g} bar",
                f"the pump cannot reach it: the delivery line settles at {line * bar:.4g} bar "
                f"with eta_v = {eta:.3g}, the leakage taking the whole displacement flow; lower "
                "the pressure or the clearances, or raise the speed")
        raise ConvergenceError(
            "lp.max_cycles", lp.max_cycles,
            f"the load orifice sizing did not settle: the delivery line is at {line * bar:.4g}"
            f" bar, not the asked {op.outlet_pressure * bar:.6g} bar; raise lp.max_cycles or "
            "give lp.load_orifice_area")
    if not eta > 0.0:
        raise ConvergenceError(
            "operating.outlet_pressure", f"{op.outlet_pressure * bar:.6g} bar",
            f"the pump does not deliver (eta_v = {eta:.3g}): the leakage at this pressure "
            "exceeds the displacement flow; lower the pressure or the clearances, or raise "
            "the speed")
    if dp_nominal > SUSPICIOUS_ETA_ABOVE and eta > SUSPICIOUS_ETA:
        raise ConvergenceError(
            "kinematics.angular_step", f"{math.degrees(pump.kinematics.angular_step):.6g} deg",
            f"eta_v = {eta:.4g} at {dp_nominal * bar:.3g} bar above the inlet: the shear drag "
            "of thin gaps adds a few percent at most; use a finer angular step")
    if sol.mass_balance_error > MASS_BALANCE_PROMISE:
        raise ConvergenceError(
            "lp.newton_tolerance", f"{lp.newton_tolerance:.3g} Pa",
            f"the mass balance error over the last cycle is {sol.mass_balance_error:.3g} > "
            f"{MASS_BALANCE_PROMISE:g}; lower lp.newton_tolerance or use a finer "
            "kinematics.angular_step")
    if not s["min_pressure_pa"] > 0.0:
        raise ConvergenceError(
            "operating.speed", f"{op.speed * 30 / math.pi:.6g} rpm",
            f"a tooth space needs a negative absolute pressure ({s['min_pressure_pa'] * bar:.3g}"
            " bar): the inlet cannot fill the spaces at this speed; lower the speed or raise "
            "operating.inlet_pressure")


def run_lp(pump: PumpInput, progress: bool = False, use_cache: bool = True, workers: int = 1):
    """The LP model at the pump file's operating point, as an
    :class:`~gearpump.results.lp.LPResult`. Refuses to return a result that is not finite."""
    from gearpump.results.lp import LPResult

    t0 = time.perf_counter()
    sol = solve_lp(pump, progress=progress, use_cache=use_cache, workers=workers)
    result = LPResult.from_solution(sol, pump)
    result.dataset.attrs["wall_time_s"] = time.perf_counter() - t0
    for name, value in lp_budget(pump, sol.tables.n_steps).items():
        result.dataset.attrs[f"budget_{name}"] = value
    values = [v for v in result.to_dict().values() if isinstance(v, float)]
    if not all(math.isfinite(v) for v in values):
        raise ConvergenceError(
            "kinematics.angular_step", f"{math.degrees(pump.kinematics.angular_step):.6g} deg",
            "the LP model gave a non-finite result; use a finer angular step")
    return result
