"""Gear micromotion coupled with the LP model (thesis §3.3 Eqns 33-34 and the missing §3.6).

Each gear is held by two bushings and loaded in its plane (4 DOF in all) by

- :math:`\\mathbf F_{p,i}`: the pressure force from the LP pressures (CM, :mod:`gearpump.lp.loads`);
- :math:`\\mathbf F_{m,i}`: the mesh force along the line of action. Its size follows from the
  moment balance of the driven gear, :math:`T_{p,2} + T_{d,2} + (\\mathbf r_c - \\mathbf O_2)
  \\times F_m\\hat{\\mathbf u} = 0` (thesis Eqns 35-40); gear 1 gets the reaction;
- :math:`\\mathbf F_{b,i}`: the film forces of the two bushings, each carrying half, from the
  fast corrected model with its squeeze terms (:mod:`gearpump.bearings.mobility`).

The gear inertia is neglected (thesis Eqn 33), but not the squeeze film: the loads vary at
the mesh frequency :math:`z\\omega`, faster than a journal settles (a time of order
:math:`1/\\omega`), so a static balance per frame is not the motion. At every instant
:math:`\\mathbf F_{p,i} + \\mathbf F_{m,i} + \\mathbf F_{b,i}(\\mathbf e_i, \\dot{\\mathbf e}_i) =
\\mathbf 0` gives the journal velocity (Booker's mobility idea), and the gear-centre offsets
over the mesh cycle are the periodic solution of that first-order equation
(:func:`journal_orbits`). The casing bore is taken concentric with the bushings, so the offset
changes the tip gaps, :math:`h = c_r - \\mathbf e_i\\cdot\\hat{\\mathbf r}`
(:func:`gearpump.lp.network.tip_gaps`).

Coupled solution (designed here: §3.6 is not in the text): LP with centred gears -> loads ->
journal orbits -> tip gaps -> LP again, starting from the previous pressures, until the RMS
change of the gear-centre positions between two iterations (over frames and gears) is below
``lp.micromotion_tolerance`` (the reported residual). The iteration is Anderson-accelerated
(depth 8, mixing 0.3); inside the loop the LP runs to 10 times its periodic tolerance, and
the final state to the full one. A coupling that does not converge in
``lp.micromotion_iterations`` is refused (:class:`~gearpump.errors.ConvergenceError`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np

from gearpump.bearings.analytic import corrected_force
from gearpump.bearings.mobility import journal_velocity
from gearpump.budget import check_time
from gearpump.config.schema import PumpInput
from gearpump.errors import ConvergenceError, InputError
from gearpump.lp.loads import gear_loads
from gearpump.lp.network import tip_gaps
from gearpump.numerics.periodic_orbit import periodic_orbit
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import lp_result, solve_lp

#: under-relaxation of the gear-centre positions between coupled iterations
RELAXATION = 0.3


def bushing_positions(load, speed, sense, diameter, length, clearance, viscosity):
    """Journal-centre offsets [m] (n, 2) and eccentricity ratios for the load (n, 2) [N] on one
    bushing; ``sense`` +1 counter-clockwise rotation, -1 clockwise."""
    w = np.hypot(load[:, 0], load[:, 1])
    r = 0.5 * diameter
    target = w / (viscosity * abs(speed) * r ** 3 * length / clearance ** 2)
    lo = np.full_like(w, 1e-6)
    hi = np.full_like(w, 0.98)
    ld = length / diameter
    for _ in range(60):        # vectorised bisection on |F(eps)| = target (monotone)
        mid = 0.5 * (lo + hi)
        fr, ft = corrected_force(mid, ld)
        big = np.hypot(fr, ft) > target
        hi = np.where(big, mid, hi)
        lo = np.where(big, lo, mid)
    eps = 0.5 * (lo + hi)
    fr, ft = corrected_force(eps, ld)
    attitude = np.arctan2(ft, -fr)
    beta = np.arctan2(load[:, 1], load[:, 0])
    ang = beta + sense * attitude
    e = eps * clearance
    return np.stack([e * np.cos(ang), e * np.sin(ang)], axis=1), eps


def accelerate(x, gx, history, depth: int = 8, mixing: float = RELAXATION):
    """One Anderson-accelerated step of the fixed point x = G(x) (Walker & Ni 2011): the next
    iterate mixes the last ``depth`` iterates to make their residuals G(x) - x smallest."""
    f = (gx - x).ravel()
    history.append((x.ravel().copy(), f.copy()))
    del history[:-(depth + 1)]
    if len(history) < 2:
        return x + mixing * (gx - x)
    xs = np.array([h[0] for h in history])
    fs = np.array([h[1] for h in history])
    df = np.diff(fs, axis=0).T
    dx = np.diff(xs, axis=0).T
    gamma = np.linalg.lstsq(df, f, rcond=None)[0]
    step = x.ravel() + mixing * f - (dx + mixing * df) @ gamma
    return step.reshape(x.shape)


@dataclass(frozen=True)
class MicromotionSolution:
    result: object                 # LPResult of the coupled solution
    centred: object                # LPResult with centred gears
    eccentricity: np.ndarray       # (n, 2, 2) gear-centre offsets [m]
    eccentricity_ratio: np.ndarray  # (n, 2)
    min_tip_clearance: np.ndarray  # (2,)
    iterations: int
    residual: float
    converged: bool
    centred_start: tuple = (None, None)   # frame-0 pressures and load of the centred run


def journal_orbits(applied, frame_time, speeds, bearings, viscosity, tol_fraction=1e-4):
    """Periodic gear-centre offsets [m] (n, 2, 2) over the mesh cycle under the per-bushing
    loads ``applied`` [N] (n, 2, 2) at the frames, ``frame_time`` [s] apart, gear speeds
    ``speeds`` [rad/s] (gear 1 counter-clockwise, gear 2 clockwise).

    Every journal moves so that its film, squeeze terms included, balances the load at every
    instant (:func:`gearpump.bearings.mobility.journal_velocity`; the gear inertia is
    neglected). The load is linear between frames; the orbit is the periodic solution
    (Newton shooting from the static equilibrium under the mean load), to ``tol_fraction``
    of the clearance."""
    n = applied.shape[0]
    c = bearings.radial_clearance
    sense = np.array([1.0, -1.0])
    speed = np.abs(np.asarray(speeds, dtype=float))
    ext = np.concatenate([applied, applied[:1]], axis=0)

    def rhs(s, x):                       # x (b, 2 gears, 2) -> dx per frame
        k = int(s) % n
        frac = s - int(s)
        load = (1.0 - frac) * ext[k] + frac * ext[k + 1]
        b = x.shape[0]
        vel = journal_velocity(x.reshape(-1, 2), np.broadcast_to(load, x.shape).reshape(-1, 2),
                               np.tile(speed, b), np.tile(sense, b), bearings.diameter,
                               bearings.length, c, viscosity)
        return frame_time * vel.reshape(x.shape)

    start = np.stack([bushing_positions(applied.mean(axis=0)[g][None], speed[g], sense[g],
                                        bearings.diameter, bearings.length, c, viscosity)[0][0]
                      for g in (0, 1)])
    orbit = periodic_orbit(rhs, start, n, perturbation=1e-3 * c, tol=tol_fraction * c)
    ratio = np.hypot(orbit.states[..., 0], orbit.states[..., 1]) / c
    if not orbit.converged or np.any(ratio >= 0.979):
        raise InputError("bearings.radial_clearance", f"{c * 1e6:.4g} um",
                         "the bushings cannot carry the load: the journal would touch "
                         "(eccentricity ratio above 0.98 over the mesh cycle); enlarge them or "
                         "lower the pressure")
    return orbit.states, ratio


def _positions(sol, pair, pump, speeds, viscosity):
    """Gear-centre offsets (n, 2, 2) and bushing eccentricity ratios (n, 2) for the loads of
    an LP solution: the periodic journal orbits under the pressure and mesh forces."""
    loads = gear_loads(sol, pair, "CM", pump.lp.hydromechanical_efficiency)
    applied = 0.5 * (loads["force"] + loads["mesh_force"])     # per bushing, two per gear
    frame_time = sol.tables.step / abs(speeds[0])
    return journal_orbits(applied, frame_time, speeds, pump.bearings, viscosity)


def _rms_change(new, old) -> float:
    """RMS over the frames and gears of the change of the gear-centre position [m]. (Where the
    bushing load passes close to zero its direction, and so the position, swings with small
    load changes; the RMS keeps those few frames from stalling the iteration.)"""
    return float(np.sqrt(np.mean(np.sum((new - old) ** 2, axis=-1))))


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
    """The coupled solution. With a step finer than 0.75 deg the coupling iterates on a 1 deg
    grid first (cheap), then on the fine grid from the interpolated positions. ``workers``:
    processes that build the geometry tables when they are not cached (1: none)."""
    from gearpump.fluid.properties import oil_state
    from gearpump.results.micromotion import MicromotionResult

    if pump.bearings is None:
        raise InputError("bearings", "<missing>", "the micromotion needs a [bearings] section "
                         "(diameter, length, radial_clearance)")
    t0 = time.perf_counter()
    pair = gear_pair_from_input(pump.gears)
    brg = pump.bearings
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
        ecc = accelerate(ecc, new, history)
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
    result = lp_result(sol, pump, cls=MicromotionResult)
    tables = sol.tables
    min_gap = []
    for g in (0, 1):
        z1 = tables.teeth[0]
        cols = slice(0, z1) if g == 0 else slice(z1, z1 + tables.teeth[1])
        sealed = tables.tip_sealed[:, cols] > 0
        gaps = tip_gaps(pump.casing.radial_clearance[g], ecc[:, g, :][:, None, :],
                        tables.tip_angle[:, cols], g)
        min_gap.append(float(np.min(np.where(sealed, gaps, np.inf))))
    ds = result.dataset
    ds.attrs["micromotion"] = 1
    ds.attrs["micromotion_iterations"] = it
    ds.attrs["micromotion_residual_m"] = residual
    ds.attrs["micromotion_converged"] = int(converged)
    ds.attrs["volumetric_efficiency_centred"] = centred.dataset.attrs["volumetric_efficiency"]
    ds["gear_centre_offset"] = (("theta", "gear", "xy"), ecc,
                                {"units": "m", "long_name": "gear-centre offset from the bore "
                                                            "centre, pump frame"})
    ds["bearing_eccentricity_ratio"] = (("theta", "gear"), ratio, {"units": "1"})
    ds.attrs["min_tip_clearance_m"] = min_gap
    ds.attrs["eccentricity_ratio"] = ratio.max(axis=0).tolist()
    ds.attrs["min_film_thickness_m"] = (brg.radial_clearance * (1 - ratio.max(axis=0))).tolist()
    ds.attrs["wall_time_s"] = time.perf_counter() - t0
    return MicromotionSolution(result=result, centred=centred, eccentricity=ecc,
                             eccentricity_ratio=ratio, min_tip_clearance=np.array(min_gap),
                             iterations=it, residual=residual, converged=converged,
                             centred_start=centred_start)
