"""Forced response of the 6-DOF model at one or many operating points (periodic steady state)."""

from __future__ import annotations

import numpy as np
from tqdm import tqdm

from gearpump.budget import check_time
from gearpump.dynamics.model import SAMPLES_PER_PERIOD, DynamicModel, OperatingSetup, postprocess
from gearpump.errors import ConvergenceError
from gearpump.numerics.clearance_rk4 import simulate_many


def simulate_setups(model: DynamicModel, setups: list[OperatingSetup], progress: bool = False,
                    chunk: int = 16):
    """Integrate every setup to its periodic steady state (numba threads over the points).

    Parameters
    ----------
    model : DynamicModel
        The model (its parameters and steady-state settings).
    setups : list of OperatingSetup
        The operating points.
    progress : bool
        Show a progress bar.
    chunk : int
        Points integrated together.

    Returns
    -------
    list of dict
        Per point, the metrics of :func:`gearpump.dynamics.model.postprocess` with
        ``periods`` (simulated mesh periods), ``converged`` and ``state`` (q [m, rad],
        v [m/s, rad/s]) added.

    Raises
    ------
    ConvergenceError
        Field ``steps_per_mesh_period``: the integration diverged.
    """
    p = model.params
    tol = model.inputs.steady_state_tolerance
    max_periods = model.inputs.max_mesh_periods
    w = p.mesh_vector
    out = []
    # points with similar step counts together keep both threads busy
    order = np.argsort([-s.steps * 1.0 for s in setups], kind="stable")
    results = [None] * len(setups)
    bar = tqdm(total=len(setups), disable=not progress, desc="dynamics", unit="point", leave=False)
    for start in range(0, len(setups), chunk):
        check_time(f"the dynamics sweep (point {start + 1} of {len(setups)})")
        idx = order[start:start + chunk]
        batch = [setups[i] for i in idx]
        q, v, fm, d, periods, conv = simulate_many(
            np.array([s.minv for s in batch]), np.array([s.c_bear for s in batch]),
            np.array([s.k_bear for s in batch]), w, p.mesh_stiffness, p.mesh_damping,
            p.half_backlash, np.array([s.table for s in batch]),
            np.array([s.period for s in batch]), np.array([s.steps for s in batch], dtype=np.int64),
            SAMPLES_PER_PERIOD, np.array([s.q0 for s in batch]), np.array([s.v0 for s in batch]),
            max_periods, tol)
        for j, i in enumerate(idx):
            if not (np.all(np.isfinite(q[j])) and np.all(np.isfinite(fm[j]))):
                s = setups[i]
                raise ConvergenceError(
                    "steps_per_mesh_period", f"{s.steps} steps per mesh period",
                    f"the integration diverged (non-finite state) at "
                    f"{s.speed * 60 / (2 * np.pi):.6g} rpm, {s.outlet_pressure / 1e5:.6g} bar; "
                    "check the bearing and damping patterns, or refine the step")
            r = postprocess(setups[i], p, q[j], v[j], fm[j], d[j])
            r["periods"] = int(periods[j])
            r["converged"] = bool(conv[j])
            r["state"] = (q[j], v[j])
            results[i] = r
        bar.update(len(batch))
    bar.close()
    out.extend(results)
    return out
