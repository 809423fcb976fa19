"""Batched optimisation (gearpump.numerics.optimisation).

The Pareto front is held against a brute-force pairwise dominance check written here from the
definition; the optimiser against functions whose optimum is known in closed form (Branin's
minimum 0.397887, a shifted sphere, ZDT1's front f2 = 1 - sqrt(f1)) and against random
sampling with the same budget; determinism against a second run in fresh processes with other
hash seeds and against a run interrupted part-way.
"""

import hashlib
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gearpump.errors import DomainError
from gearpump.numerics.optimisation import (
    Bound,
    Objective,
    OptimisationHistory,
    optimise,
    pareto_front,
)

SRC = Path(__file__).resolve().parents[2] / "src"
BRANIN_MINIMUM = 0.397887357729738  # Dixon and Szego (1978); at (-pi, 12.275), (pi, 2.275), ...
MIN, MAX = Objective("f", "minimise"), Objective("f", "maximise")


def branin(x, y):
    """Branin-Hoo function, the usual constants (Dixon and Szego 1978)."""
    b, c, t = 5.1 / (4 * math.pi ** 2), 5 / math.pi, 1 / (8 * math.pi)
    return (y - b * x * x + c * x - 6) ** 2 + 10 * (1 - t) * math.cos(x) + 10


def zdt1(x1, x2):
    """ZDT1 with two variables (Zitzler, Deb and Thiele 2000): front at x2 = 0."""
    g = 1 + 9 * x2
    return [x1, g * (1 - math.sqrt(x1 / g))]


def batchwise(function):
    """An ``evaluate`` callback that applies ``function(**point)`` to each point."""
    return lambda points: [function(**p) for p in points]


# ---------------------------------------------------------------- Pareto front

def dominated_brute_force(values, senses):
    """Row i is off the front if some finite j is no worse everywhere, better somewhere."""
    n, m = len(values), len(senses)
    finite = [all(math.isfinite(v) for v in row) for row in values]

    def no_worse(a, b, sense):
        return a <= b if sense == "minimise" else a >= b

    def better(a, b, sense):
        return a < b if sense == "minimise" else a > b

    on = []
    for i in range(n):
        if not finite[i]:
            on.append(False)
            continue
        beaten = False
        for j in range(n):
            if j == i or not finite[j]:
                continue
            if all(no_worse(values[j][k], values[i][k], senses[k]) for k in range(m)) and any(
                    better(values[j][k], values[i][k], senses[k]) for k in range(m)):
                beaten = True
                break
        on.append(not beaten)
    return np.array(on)


@pytest.mark.parametrize("seed", range(12))
def test_front_equals_the_pairwise_definition(seed):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(1, 60)), int(rng.integers(1, 4))
    values = rng.normal(size=(n, m))
    if seed % 3 == 0:                       # ties: values on a coarse grid, duplicated rows
        values = np.round(values * 2) / 2
        values[n // 2:] = values[: n - n // 2]
    if seed % 2 == 1:                       # failed rows
        values[rng.random(n) < 0.2, int(rng.integers(m))] = np.nan
    senses = [("minimise", "maximise")[int(k)] for k in rng.integers(0, 2, size=m)]
    expected = dominated_brute_force(values.tolist(), senses)
    np.testing.assert_array_equal(pareto_front(values, senses), expected)


def test_front_small_cases_by_hand():
    values = np.array([[1.0, 5.0], [2.0, 2.0], [3.0, 3.0], [5.0, 1.0], [2.0, 2.0], [np.nan, 0.0]])
    assert pareto_front(values, ["minimise", "minimise"]).tolist() == [
        True, True, False, True, True, False]
    # maximise the second: (1, 5) beats every row with f1 >= 1
    assert pareto_front(values, ["minimise", "maximise"]).tolist() == [
        True, False, False, False, False, False]
    # one objective: every row that shares the best value; a NaN never dominates
    single = np.array([[3.0], [1.0], [np.nan], [1.0], [-np.inf]])
    assert pareto_front(single, ["minimise"]).tolist() == [False, True, False, True, False]
    assert pareto_front(single, ["maximise"]).tolist() == [True, False, False, False, False]
    assert pareto_front(np.empty((0, 2)), ["minimise", "minimise"]).tolist() == []


@pytest.mark.parametrize("values, senses, field", [
    (np.ones(3), ["minimise"], "values"),
    (np.ones((3, 2)), ["minimise"], "senses"),
    (np.ones((3, 1)), ["min"], "senses"),
])
def test_front_refuses_bad_shapes_and_senses(values, senses, field):
    with pytest.raises(DomainError) as error:
        pareto_front(values, senses)
    assert error.value.field == field


# ---------------------------------------------------------------- best()

def _history(values, senses):
    values = np.asarray(values, dtype=float)
    objectives = tuple(Objective(f"o{k}", s) for k, s in enumerate(senses))
    return OptimisationHistory(("x",), objectives, np.arange(len(values), dtype=float)[:, None],
                               values, pareto_front(values, senses))


def test_best_with_one_objective_is_the_optimum_in_either_sense():
    values = [[3.0], [np.nan], [-2.0], [7.0], [-2.0]]
    assert _history(values, ["minimise"]).best() == 2
    assert _history(values, ["maximise"]).best() == 3


def test_best_is_the_front_member_nearest_the_utopia_point():
    # front (minimise both): (0, 10), (1, 4), (4, 1), (10, 0); normalised on [0, 10]:
    # distances sqrt(0 + 1), sqrt(0.01 + 0.16), sqrt(0.16 + 0.01), 1: the tie goes to trial 1
    values = [[0.0, 10.0], [1.0, 4.0], [4.0, 1.0], [10.0, 0.0], [5.0, 5.0], [np.nan, np.nan]]
    history = _history(values, ["minimise", "minimise"])
    assert history.front.tolist() == [True, True, True, True, False, False]
    assert history.best() == 1
    assert history.best(weights=[1.0, 4.0]) == 2          # the second objective counts more
    assert history.best(weights=[0.0, 1.0]) == 3
    # maximising the second objective is the same problem with its sign flipped
    flipped = _history([[a, -b] for a, b in values], ["minimise", "maximise"])
    assert flipped.best(weights=[1.0, 4.0]) == 2
    # and the units of an objective do not matter (normalised on the front)
    scaled = _history([[a, 1000.0 * b] for a, b in values], ["minimise", "minimise"])
    assert scaled.best() == 1 and scaled.best(weights=[1.0, 4.0]) == 2


def test_best_refuses_when_nothing_succeeded_and_bad_weights():
    with pytest.raises(DomainError, match="no trial succeeded"):
        _history([[np.nan, np.nan]], ["minimise", "minimise"]).best()
    for weights in ([1.0], [-1.0, 1.0], [0.0, 0.0], [np.nan, 1.0]):
        with pytest.raises(DomainError) as error:
            _history([[1.0, 2.0]], ["minimise", "minimise"]).best(weights)
        assert error.value.field == "weights"


# ---------------------------------------------------------------- optimise

@pytest.mark.parametrize("seed", [0, 1, 2])
def test_tpe_finds_the_branin_minimum(seed):
    bounds = [Bound("x", -5.0, 10.0), Bound("y", 0.0, 15.0)]
    tpe = optimise(bounds, [MIN], batchwise(lambda x, y: [branin(x, y)]), 96, seed=seed)
    rand = optimise(bounds, [MIN], batchwise(lambda x, y: [branin(x, y)]), 96, seed=seed,
                    sampler="random")
    error = tpe.values[tpe.best(), 0] - BRANIN_MINIMUM
    assert 0 <= error < 0.12
    assert error < rand.values[rand.best(), 0] - BRANIN_MINIMUM
    assert np.all(tpe.values[:, 0] >= BRANIN_MINIMUM - 1e-12)


def test_a_maximised_objective_is_maximised_and_keeps_its_sign():
    centre = (1.3, -0.7)
    bounds = [Bound("x", -5.0, 5.0), Bound("y", -5.0, 5.0)]

    def neg_sphere(x, y):
        return [-((x - centre[0]) ** 2 + (y - centre[1]) ** 2)]

    history = optimise(bounds, [MAX], batchwise(neg_sphere), 64, seed=0)
    best = history.best()
    assert math.dist(history.parameters[best], centre) < 0.4
    assert np.all(history.values <= 0)                     # the user's sign, not optuna's
    assert history.values[best, 0] == history.values.max()
    x, y = history.parameters[best]
    assert history.point(best) == {"x": x, "y": y}


def _zdt1_front_quality(sampler, seed, n_trials=320):
    """Inverted generational distance (mean distance from 201 points of the true front to
    the nearest front member found) and the median height of the found front above it."""
    bounds = [Bound("x1", 0.0, 1.0), Bound("x2", 0.0, 1.0)]
    objectives = [Objective("f1", "minimise"), Objective("f2", "minimise")]
    history = optimise(bounds, objectives, batchwise(lambda x1, x2: zdt1(x1, x2)), n_trials,
                       batch=16, seed=seed, sampler=sampler)
    found = history.values[history.front]
    f1 = np.linspace(0.0, 1.0, 201)
    true = np.column_stack([f1, 1 - np.sqrt(f1)])
    igd = np.mean(np.min(np.linalg.norm(true[:, None, :] - found[None], axis=2), axis=1))
    gap = found[:, 1] - (1 - np.sqrt(found[:, 0]))
    assert np.all(gap >= -1e-12)                   # nothing beyond the true front
    return igd, np.median(gap)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_nsga2_approaches_the_zdt1_front(seed):
    igd, gap = _zdt1_front_quality("auto", seed)
    igd_random, _ = _zdt1_front_quality("random", seed)
    assert igd < 0.08 and gap < 0.1
    assert igd < igd_random


def test_multi_objective_tpe_approaches_the_zdt1_front():
    igd, gap = _zdt1_front_quality("tpe", 0)
    assert igd < 0.035 and gap < 0.01


def test_a_discrete_step_gives_grid_values_inside_the_bounds():
    bounds = [Bound("w", 2.5e-3, 3.1e-3, step=0.2e-3), Bound("n", 10.0, 20.0, step=3.0),
              Bound("c", 0.0, 1.0)]
    for sampler in ("tpe", "nsga2", "random"):
        n_obj = 1 if sampler == "tpe" else 2
        history = optimise(bounds, [Objective(f"o{k}", "minimise") for k in range(n_obj)],
                           batchwise(lambda w, n, c, m=n_obj: [abs(w - 2.9e-3) + abs(n - 16) + c] * m),
                           40, seed=3, sampler=sampler)
        w, n, c = history.parameters.T
        k = (w - 2.5e-3) / 0.2e-3
        np.testing.assert_allclose(k, np.round(k), atol=1e-9)
        assert np.all((w >= 2.5e-3) & (w <= 3.1e-3))
        assert set(n) <= {10.0, 13.0, 16.0, 19.0}
        assert np.all((c >= 0) & (c <= 1))
        assert len(set(np.round(k))) > 1


def test_failed_points_are_nan_and_never_on_the_front(capfd):
    def evaluate(points):
        out = []
        for p in points:
            if p["x"] > 0.6:
                out.append(None)
            elif p["x"] < 0.1:
                out.append([math.nan, 1.0])                # a NaN counts as a failure too
            else:
                out.append([p["x"], 1 - p["x"]])
        return out

    bounds = [Bound("x", 0.0, 1.0)]
    objectives = [Objective("a", "minimise"), Objective("b", "minimise")]
    history = optimise(bounds, objectives, evaluate, 40, batch=8, seed=1)
    x = history.parameters[:, 0]
    failed = (x > 0.6) | (x < 0.1)
    assert failed.any() and (~failed).any()
    assert np.all(np.isnan(history.values[failed]))
    np.testing.assert_array_equal(history.values[~failed, 0], x[~failed])
    assert not history.front[failed].any()
    assert history.front[~failed].all()                 # a - b trade-off: every success is on it
    assert capfd.readouterr().err == ""                  # optuna says nothing


def test_progress_is_called_after_each_batch():
    calls, sizes = [], []

    def evaluate(points):
        sizes.append(len(points))
        return [[p["x"] ** 2] for p in points]

    optimise([Bound("x", -1.0, 1.0)], [MIN], evaluate, 21, batch=8,
             progress=lambda done, total: calls.append((done, total)))
    assert calls == [(8, 21), (16, 21), (21, 21)]
    assert sizes == [8, 8, 5]


def _run(sampler, n_obj, evaluate=None, n_trials=24):
    bounds = [Bound("x", -2.0, 2.0), Bound("y", 0.0, 1.0, step=0.125)]
    objectives = [Objective("f", "minimise"), Objective("g", "maximise")][:n_obj]
    evaluate = evaluate or batchwise(lambda x, y: [(x - 0.3) ** 2 + y, x * y][:n_obj])
    return optimise(bounds, objectives, evaluate, n_trials, batch=6, seed=7, sampler=sampler)


@pytest.mark.parametrize("sampler, n_obj", [("auto", 1), ("auto", 2), ("tpe", 2), ("random", 1)])
def test_the_same_arguments_give_identical_histories(sampler, n_obj):
    first, second = _run(sampler, n_obj), _run(sampler, n_obj)
    assert first.parameters.tobytes() == second.parameters.tobytes()
    assert first.values.tobytes() == second.values.tobytes()
    np.testing.assert_array_equal(first.front, second.front)

    # whatever the callback does inside (its own order of work, its pauses): same points
    def shuffled(points):
        order = np.random.default_rng().permutation(len(points))
        results = [None] * len(points)
        for i in order:
            x, y = points[i]["x"], points[i]["y"]
            results[i] = [(x - 0.3) ** 2 + y, x * y][:n_obj]
        return results

    third = _run(sampler, n_obj, shuffled)
    assert first.parameters.tobytes() == third.parameters.tobytes()


@pytest.mark.parametrize("n_obj", [1, 2])
def test_a_rerun_after_an_interruption_asks_the_same_first_batches(n_obj):
    asked, reference = [], _run("auto", n_obj)

    def interrupted(points):
        asked.append([(p["x"], p["y"]) for p in points])
        if len(asked) == 3:
            raise KeyboardInterrupt
        return [[(p["x"] - 0.3) ** 2 + p["y"], p["x"] * p["y"]][:n_obj] for p in points]

    with pytest.raises(KeyboardInterrupt):
        _run("auto", n_obj, interrupted)
    assert np.array(asked).reshape(18, 2).tolist() == reference.parameters[:18].tolist()


_CHILD = """
import hashlib, json, math
from gearpump.numerics.optimisation import Bound, Objective, optimise
out = {}
for n_obj in (1, 2):
    h = optimise([Bound("x", -2.0, 2.0), Bound("y", 0.0, 1.0, step=0.125)],
                 [Objective("f", "minimise"), Objective("g", "maximise")][:n_obj],
                 lambda ps: [[(p["x"] - 0.3) ** 2 + p["y"], p["x"] * p["y"]][:n_obj] for p in ps],
                 24, batch=6, seed=7)
    out[n_obj] = hashlib.sha256(h.parameters.tobytes() + h.values.tobytes()).hexdigest()
print(json.dumps(out))
"""


def test_fresh_processes_with_other_hash_seeds_ask_the_same_points():
    here = {str(n): hashlib.sha256(_run("auto", n).parameters.tobytes()
                                   + _run("auto", n).values.tobytes()).hexdigest() for n in (1, 2)}
    for hash_seed in ("0", "4242"):
        env = {**os.environ, "PYTHONHASHSEED": hash_seed, "PYTHONPATH": str(SRC)}
        done = subprocess.run([sys.executable, "-c", _CHILD], env=env, capture_output=True,
                              text=True, check=True, timeout=120)
        assert done.stderr == ""
        assert json.loads(done.stdout) == here


@pytest.mark.parametrize("make, field", [
    (lambda: Bound("", 0.0, 1.0), "name"),
    (lambda: Bound("x", 1.0, 1.0), "high"),
    (lambda: Bound("x", 0.0, math.inf), "high"),
    (lambda: Bound("x", 0.0, 1.0, step=0.0), "step"),
    (lambda: Bound("x", 0.0, 1.0, step=2.0), "step"),
    (lambda: Objective("f", "minimize"), "sense"),
    (lambda: optimise([Bound("x", 0, 1), Bound("x", 0, 2)], [MIN], None, 4), "bounds"),
    (lambda: optimise([Bound("x", 0, 1)], [], None, 4), "objectives"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], None, 0), "n_trials"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], None, 4, batch=0), "batch"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], None, 4, sampler="cmaes"), "sampler"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], None, 4), "evaluate"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], lambda ps: ps, 4, progress=3), "progress"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], lambda ps: [], 4), "evaluate"),
    (lambda: optimise([Bound("x", 0, 1)], [MIN], lambda ps: [[1.0, 2.0]] * len(ps), 4),
     "evaluate"),
])
def test_bad_arguments_are_refused_on_their_own_name(make, field):
    with pytest.raises(DomainError) as error:
        make()
    assert error.value.field == field
