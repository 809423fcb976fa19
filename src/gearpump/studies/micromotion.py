r"""Gear micromotion coupled with the LP model (thesis §3.3 Eqns 33-34 and the missing §3.6).

The orchestration of the coupled loop.

Each gear is held by two bushings and loaded in its plane (4 DOF in all) by the pressure
force from the LP pressures (CM, :mod:`gearpump.loads.pressure_methods`), the mesh force
along the line of action from the moment balance of the driven gear (thesis Eqns 35-40,
:mod:`gearpump.loads.mesh_force`) and the film forces of its two bushings, each carrying
half. The gear inertia is neglected (Eqn 33) but not the squeeze film: the gear-centre
offsets over the mesh cycle are the periodic journal orbits under those loads
(:func:`gearpump.bearings.bushing.journal_orbits`). The casing bore is taken concentric with
the bushings, so the offset changes the tip gaps, :math:`h = c_r - \mathbf e_i\cdot
\hat{\mathbf r}` (:func:`gearpump.lp.network.tip_gaps`).

Coupled solution (designed here: §3.6 is not in the text): LP with centred gears -> loads ->
journal orbits -> tip gaps -> LP again, starting from the previous pressures, until the RMS
change of the gear-centre positions between two iterations (over frames and gears) is below
``lp.micromotion_tolerance`` (the reported residual). The iteration is Anderson-accelerated
(:mod:`gearpump.numerics.anderson`, depth 8, mixing 0.3); inside the loop the LP runs to 10
times its periodic tolerance, and the final state to the full one. A coupling that does not
converge in ``lp.micromotion_iterations`` is refused
(:class:`~gearpump.errors.ConvergenceError`). The result is a
:class:`~gearpump.results.micromotion.MicromotionSolution`.
"""

from __future__ import annotations

import math
import time

import numpy as np

from gearpump.bearings.bushing import journal_orbits
from gearpump.budget import check_time
from gearpump.config.schema import PumpInput
from gearpump.errors import ConvergenceError, InputError
from gearpump.loads.inputs import load_inputs
from gearpump.loads.mesh_force import bushing_loads
from gearpump.loads.pressure_methods import LOAD_METHODS
from gearpump.lp.network import tip_gaps
from gearpump.lp.solver import accept_efficiency
from gearpump.numerics.anderson import accelerate
from gearpump.results.micromotion import MicromotionResult, MicromotionSolution
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import derived_solution, lp_result, solve_lp, solver_settings

#: under-relaxation of the gear-centre positions between coupled iterations
RELAXATION = 0.3


def _positions(sol, pair, pump, speeds, viscosity):
    """Return the gear-centre offsets and bushing eccentricity ratios for an LP solution's loads.

    The periodic journal orbits under the pressure and mesh forces: offsets (n, 2, 2) [m] and
    eccentricity ratios (n, 2) [-].
    """
    loads = LOAD_METHODS["CM"](load_inputs(sol, pair, pump.lp.hydromechanical_efficiency))
    applied = bushing_loads(loads["force"], loads["mesh_force"])   # per bushing, two per gear
    frame_time = sol.tables.step / abs(speeds[0])
    return journal_orbits(applied, frame_time, speeds, pump.bearings, viscosity)


def _rms_change(new, old) -> float:
    """Return the RMS over the frames and gears of the change of the gear-centre position [m].

    Where the bushing load passes close to zero its direction, and so the position, swings
    with small load changes; the RMS keeps those few frames from stalling the iteration.
    """
    return float(np.sqrt(np.mean(np.sum((new - old) ** 2, axis=-1))))


def _min_tip_clearance(tables, radial_clearance, ecc) -> list[float]:
    """Return the smallest tip gap [m] of each gear over the sealed tips of the cycle.

    With the gear centres at the offsets ``ecc`` (n, 2, 2) [m]
    (:func:`gearpump.lp.network.tip_gaps`).
    """
    z1 = tables.teeth[0]
    out = []
    for g in (0, 1):
        cols = slice(0, z1) if g == 0 else slice(z1, z1 + tables.teeth[1])
        sealed = tables.tip_sealed[:, cols] > 0
        gaps = tip_gaps(radial_clearance[g], ecc[:, g, :][:, None, :], tables.tip_angle[:, cols], g)
        out.append(float(np.min(np.where(sealed, gaps, np.inf))))
    return out


def _to_grid(values, n_new):
    """Periodic linear interpolation of per-frame values (n, ...) onto n_new frames."""
    n = values.shape[0]
    x_old = np.arange(n + 1) / n
    x_new = np.arange(n_new) / n_new
    flat = values.reshape(n, -1)
    ext = np.vstack([flat, flat[:1]])
    out = np.stack([np.interp(x_new, x_old, ext[:, k]) for k in range(flat.shape[1])], axis=1)
    return out.reshape((n_new,) + values.shape[1:])


def run_micromotion(pump: PumpInput, progress: bool = False,
                    use_cache: bool = True, workers: int = 1) -> MicromotionSolution:
    """Return the coupled LP / micromotion solution (thesis §3.3 Eqns 33-34; §3.6 missing).

    With a step finer than 0.75 deg the coupling iterates on a 1 deg grid first (cheap), then
    on the fine grid from the interpolated positions.

    Parameters
    ----------
    pump : PumpInput
        A validated pump file (SI inside), with a ``[bearings]`` section.
    progress : bool
        Show a progress bar.
    use_cache : bool
        Read and write the LP geometry tables in the cache.
    workers : int
        Processes that build the geometry tables when they are not cached (1: none).

    Returns
    -------
    MicromotionSolution
        The result, the centred solution, the gear-centre offsets [m], eccentricity ratios
        [-], minimum tip clearances [m], iterations and residual [m].

    Raises
    ------
    InputError
        Field ``bearings``: no ``[bearings]`` section.
    ConvergenceError
        Field ``lp.micromotion_iterations``: the coupling did not converge.
    """
    from gearpump.fluid.properties import oil_state

    if pump.bearings is None:
        raise InputError("bearings", "<missing>", "the micromotion needs a [bearings] section "
                         "(diameter, length, radial_clearance)")
    t0 = time.perf_counter()
    pair = gear_pair_from_input(pump.gears)
    oil = oil_state(pump.oil, pump.operating.temperature, pump.operating.inlet_pressure)
    omega = pump.operating.speed
    speeds = (omega, omega * pair.teeth[0] / pair.teeth[1])
    residual = math.inf
    converged = False
    it = 0
    start = None
    if pump.kinematics.angular_step < math.radians(0.75):
        coarse_pump = pump.model_copy(update={"kinematics": pump.kinematics.model_copy(
            update={"angular_step": math.radians(1.0)})})
        coarse = run_micromotion(coarse_pump, use_cache=use_cache, workers=workers)
        # the centred fine run starts from the coarse centred state (no second coarse run)
        sol = solve_lp(pump, progress=progress, initial=coarse.centred_start[0],
                       initial_load=coarse.centred_start[1], use_cache=use_cache,
                       workers=workers)
        ecc = _to_grid(coarse.eccentricity, sol.tables.n_steps)
        it = coarse.iterations
        start = ecc
    else:
        sol = solve_lp(pump, progress=progress, use_cache=use_cache, workers=workers)
        ecc = np.zeros((sol.tables.n_steps, 2, 2))
    centred = lp_result(sol, pump)
    centred_start = (sol.pressures[0].copy(), sol.load_k)
    history: list = []
    # the coupled loop runs the LP to 10x its periodic tolerance; the final state to the full one
    loose = pump.model_copy(update={"lp": pump.lp.model_copy(
        update={"periodic_tolerance": min(1e-2, 10 * pump.lp.periodic_tolerance)})})
    for _ in range(pump.lp.micromotion_iterations):
        if start is not None or it > 0:
            sol = solve_lp(loose, initial=sol.pressures[0].copy(), initial_load=sol.load_k,
                           eccentricity=ecc, tables=sol.tables)
            start = None
        it += 1
        new, ratio = _positions(sol, pair, pump, speeds, oil.viscosity)
        residual = _rms_change(new, ecc)
        if residual < pump.lp.micromotion_tolerance:
            converged = True
            break
        ecc = accelerate(ecc, new, history, mixing=RELAXATION)
        check_time("the micromotion coupling")
    if not converged:
        lp = pump.lp
        raise ConvergenceError(
            "lp.micromotion_iterations", lp.micromotion_iterations,
            f"the coupled LP / bearings solution did not converge (RMS change of the gear "
            f"centres {residual * 1e6:.3g} um after {it} iterations, tolerance "
            f"{lp.micromotion_tolerance * 1e6:.3g} um); raise lp.micromotion_iterations or "
            f"lp.micromotion_tolerance, or refine kinematics.angular_step")
    sol = solve_lp(pump, initial=sol.pressures[0].copy(), initial_load=sol.load_k,
                   eccentricity=ecc, tables=sol.tables)
    min_gap = _min_tip_clearance(sol.tables, pump.casing.radial_clearance, ecc)
    zero, t_zero = derived_solution(pump, sol.tables)     # centred gears, as in docs/efficiency
    result = MicromotionResult.from_coupled(
        sol, pump, zero=zero, centred=centred, offset=ecc, eccentricity_ratio=ratio,
        min_tip_clearance=min_gap, iterations=it, residual=residual, converged=converged,
        wall_time=time.perf_counter() - t0)
    result.dataset.attrs["derived_solve_time_s"] = t_zero
    accept_efficiency(result.dataset.attrs["volumetric_efficiency"],
                      sol.outlet_pressure - sol.inlet_pressure, solver_settings(pump))
    return MicromotionSolution(result=result, centred=centred, eccentricity=ecc,
                               eccentricity_ratio=ratio, min_tip_clearance=np.array(min_gap),
                               iterations=it, residual=residual, converged=converged,
                               centred_start=centred_start)
