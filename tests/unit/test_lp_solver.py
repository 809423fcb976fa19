"""The periodic LP driver (lp/solver.py): every setting reaches the run, and the run keeps
its physics (periodic state, conservation, the asked delivery pressure) whichever route
(cold or grid-sequenced) reaches it.

Runs use the Table 6 example pump at 1 deg (2 deg for the coarse start), a second each.
"""

from __future__ import annotations

import ast
import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from gearpump.config import load_pump_file
from gearpump.errors import ConvergenceError, GeometryError, KinematicsError
from gearpump.lp import solver
from gearpump.lp.integrator import Branches, Fluid, StepControl, density, integrate_cycle
from gearpump.lp.postprocess import summarise
from gearpump.lp.solver import LPSolverSettings, newton_budget, solve_periodic
from gearpump.numerics.hydraulic_network import BlockLayout
from gearpump.studies.inputs import PUMP_KEYS
from gearpump.studies.lp import lp_budget, lp_problem, solver_settings

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "ch3_table6.toml"


def pump_at(step="1 deg", *overrides):
    return load_pump_file(EXAMPLE, [f'kinematics.angular_step="{step}"', *overrides])


def solve(settings, pump=None, sequencing=False):
    """``solve_periodic`` on the example pump; returns the solution and the steps built."""
    pump = pump_at() if pump is None else pump
    steps = []

    def build(step):
        steps.append(step)
        at = pump if step == pump.kinematics.angular_step else pump.model_copy(
            update={"kinematics": pump.kinematics.model_copy(update={"angular_step": step})})
        return lp_problem(at)

    return solve_periodic(build, settings, pump.gears.teeth[0], sequencing=sequencing), steps


_BASE: dict = {}


def base():
    """The default settings of the example pump and their solution (solved once)."""
    if not _BASE:
        settings = solver_settings(pump_at())
        _BASE["settings"] = settings
        _BASE["sol"] = solve(settings)[0]
    return _BASE["settings"], _BASE["sol"]


def test_the_adapter_passes_every_pump_setting_and_the_settings_are_frozen():
    pump = pump_at("0.8 deg", "lp.max_cycles=77", "lp.periodic_tolerance=3e-4",
                   'lp.newton_tolerance="0.7 Pa"')
    s = solver_settings(pump)
    assert isinstance(s, LPSolverSettings)
    assert s.angular_step == pytest.approx(math.radians(0.8), rel=1e-15)
    assert (s.max_cycles, s.periodic_tolerance, s.newton_tolerance) == (77, 3e-4, 0.7)
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.max_cycles = 3
    assert lp_budget(pump)["max_newton_iterations"] == newton_budget(
        s, lp_budget(pump)["table_frames"])


def test_the_solver_imports_no_configuration():
    """The driver is core: it reads LPSolverSettings, never a pump file object."""
    tree = ast.parse(Path(solver.__file__).read_text())
    names = {a.name for n in ast.walk(tree) if isinstance(n, ast.Import) for a in n.names}
    names |= {n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module}
    assert not [m for m in names if m.startswith(("gearpump.config", "gearpump.studies"))]


def test_a_tighter_periodic_tolerance_takes_more_cycles_to_the_same_state():
    """The cycle map is a contraction: the distance to the periodic state (the 1e-8 run)
    is of the order of the last cycle-to-cycle change, so within 10 x the tolerance."""
    settings, sol = base()
    loose, _ = solve(dataclasses.replace(settings, periodic_tolerance=1e-4))
    tight, _ = solve(dataclasses.replace(settings, periodic_tolerance=1e-8))
    assert loose.cycles < sol.cycles < tight.cycles
    for s, tol in ((loose, 1e-4), (sol, settings.periodic_tolerance), (tight, 1e-8)):
        assert s.converged and s.periodic_change < tol
    scale = max(sol.outlet_pressure - sol.inlet_pressure, 1e5)
    distance = [float(np.max(np.abs(s.pressures - tight.pressures))) / scale
                for s in (loose, sol)]
    assert distance[0] < 10 * 1e-4 and distance[1] < 10 * settings.periodic_tolerance
    eta = [summarise(s)["flow_ratio_geometric"] for s in (loose, sol, tight)]
    # the delivery is a cycle mean, not monotone in the tolerance (it oscillates into the
    # periodic state: with the drain paths the 1e-4 run happened to land closer), so each
    # run's efficiency is held to its own tolerance's scale
    assert abs(eta[1] - eta[2]) < 1e-5 and abs(eta[0] - eta[2]) < 1e-3


def test_grid_sequencing_builds_the_coarse_step_first_and_reaches_the_same_state():
    settings, sol = base()
    seq, steps = solve(dataclasses.replace(settings, coarse_step=math.radians(2.0)),
                       sequencing=True)
    assert steps == [math.radians(2.0), settings.angular_step]
    cold_steps = solve(settings, sequencing=True)[1]   # 1 deg is not below 0.75 x 1 deg
    assert cold_steps == [settings.angular_step]
    # two routes to one periodic state: eta_v agrees to the periodic tolerance's order
    assert summarise(seq)["flow_ratio_geometric"] == pytest.approx(
        summarise(sol)["flow_ratio_geometric"], abs=1e-5)
    assert seq.preprocessing_time > 0.0


def test_a_coarse_step_that_cannot_resolve_the_mesh_starts_the_fine_run_cold():
    """Sequencing falls back to a cold start only on a refusal of the angular step (a
    KinematicsError whose field is angular_step, or that error as the edge names it); any
    other refusal of the coarse build is the user's."""
    settings, sol = base()
    settings = dataclasses.replace(settings, coarse_step=math.radians(2.0))
    pump, steps = pump_at(), []

    def build(refusal):
        def make(step):
            steps.append(step)
            if step != settings.angular_step:
                raise refusal
            return lp_problem(pump)
        return make

    coarse = KinematicsError("angular_step", "2 deg", "too coarse for this pair")
    for refusal in (coarse, coarse.named(PUMP_KEYS)):
        steps.clear()
        cold = solve_periodic(build(refusal), settings, pump.gears.teeth[0], sequencing=True)
        assert steps == [math.radians(2.0), settings.angular_step]
        assert cold.cycles == sol.cycles and np.array_equal(cold.pressures, sol.pressures)
    other = GeometryError("backlash", "1 um", "impossible")
    with pytest.raises(GeometryError):
        solve_periodic(build(other), settings, pump.gears.teeth[0], sequencing=True)


def test_the_cycle_limit_and_the_newton_limits_come_from_the_settings():
    settings, _ = base()
    with pytest.raises(ConvergenceError) as err:
        solve(dataclasses.replace(settings, max_cycles=5))
    # the core names its settings' fields; the edge's names make them pump-file keys
    assert err.value.field == "max_cycles" and "periodic state" in err.value.rule
    assert "raise max_cycles or periodic_tolerance" in err.value.rule
    assert "raise lp.max_cycles or lp.periodic_tolerance" in err.value.named(PUMP_KEYS).rule
    # three Newton iterations per step cannot converge this pump: the steps fail
    with pytest.raises(ConvergenceError) as err:
        solve(dataclasses.replace(settings, max_cycles=5, newton_start=3, newton_later=3))
    assert err.value.field == "angular_step" and "Newton" in err.value.rule


def test_the_newton_tolerance_controls_the_mass_balance():
    """Conservation is as good as the Newton solve: the residual tolerance sets it."""
    settings, sol = base()
    coarse, _ = solve(dataclasses.replace(settings, newton_tolerance=100.0))
    assert sol.mass_balance_error < 1e-3 * coarse.mass_balance_error
    assert coarse.mass_balance_error <= settings.mass_balance_promise
    assert coarse.newton_iterations < sol.newton_iterations
    assert sol.newton_iterations <= newton_budget(settings, sol.tables.n_steps)


def test_a_tighter_damping_takes_more_newton_iterations_per_step():
    settings, sol = base()
    damped, _ = solve(dataclasses.replace(settings, damping_fraction=1e-4))
    assert damped.max_newton > sol.max_newton
    assert summarise(damped)["flow_ratio_geometric"] == pytest.approx(
        summarise(sol)["flow_ratio_geometric"], abs=1e-9)


def test_the_sized_load_orifice_delivers_the_asked_pressure():
    settings, sol = base()

    def miss(s):
        dp = s.outlet_pressure - s.inlet_pressure
        return abs(summarise(s)["mean_outlet_pressure_pa"] - s.outlet_pressure) / dp

    assert miss(sol) < 1e-4
    # without the relaxed update the first guess (eta_v = 1) stays: eta_v^2 below the asked
    frozen, _ = solve(dataclasses.replace(settings, load_relaxation=0.0))
    assert miss(frozen) > 1e-3


def test_the_acceptance_bounds_come_from_the_settings():
    settings, sol = base()
    with pytest.raises(ConvergenceError) as err:
        solve(dataclasses.replace(settings, pressure_match=1e-9))
    assert err.value.field == "max_cycles" and "did not settle" in err.value.rule
    with pytest.raises(ConvergenceError) as err:
        solver.accept_solution(sol, dataclasses.replace(
            settings, mass_balance_promise=0.5 * sol.mass_balance_error), None)
    assert err.value.field == "newton_tolerance"
    assert err.value.named(PUMP_KEYS).one_line().startswith("lp.newton_tolerance = ")
    assert err.value.named(PUMP_KEYS).rule.endswith("use a finer kinematics.angular_step")
    solver.accept_solution(sol, settings, None)


@pytest.mark.parametrize("attempts", [1, 2, 3])
def test_integrate_cycle_spends_exactly_its_newton_limits(attempts):
    """One volume behind a laminar branch, a tolerance no step can meet: every step fails
    after attempts x max_newton iterations, and the pressures stay finite."""
    n, p0, p_b = 8, 1.0e5, 1.0e5 + 100.0
    law = np.array([0.0, 860.0, p0, 1.6e9, 0.0, 500.0, 500.0])
    empty_i = np.full((n + 1, 1), -1, dtype=np.int64)
    empty_f = np.zeros((n + 1, 1))
    branches = Branches(np.full((n + 1, 1), 1e-6), np.zeros((n, 1)), empty_i, empty_i, empty_f,
                        empty_f, np.zeros((n + 1, 1), dtype=np.int64),
                        np.ones((n + 1, 1), dtype=np.int64), np.full((n + 1, 1), 1e-13),
                        np.zeros((n + 1, 1)), empty_f)
    layout = BlockLayout(np.array([0]), np.array([0]), np.array([[0]]), np.array([1]),
                         np.array([0]), np.zeros(0, dtype=np.int64))
    p = np.array([p0, p_b])
    m1 = np.array([density(p0, law)[0] * 1e-6])
    m2 = m1.copy()
    rec, flows = np.zeros((n, 1)), np.zeros((n, 1))
    worst, failures, total = integrate_cycle(
        p, m1, m2, False, np.array([p_b]), branches, layout, Fluid(law, 860.0, 0.0, p0),
        StepControl(1.0 / n, 100.0, 0.0, 4, attempts, 1e5), rec, flows)
    assert (worst, failures, total) == (0, n, n * attempts * 4)
    assert np.all(np.isfinite(rec)) and p0 <= p[0] <= p_b
