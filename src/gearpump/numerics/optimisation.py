"""Deterministic batched optimisation: optuna's samplers behind an ask/tell loop, and Pareto fronts.

This module owns the search over a box of parameters for one or several objectives. It knows
no pump: a parameter is a name with bounds in SI, an objective a name with a sense, and the
evaluation a callback that takes a batch of points and returns their objective values.

The loop asks ``batch`` trials of an optuna study, hands their points to ``evaluate`` in one
call, tells optuna the values and repeats until ``n_trials``. The samplers are seeded and
nothing depends on the clock or on the order in which the callback finishes its points, so the
same arguments ask the same points in any process: a killed optimisation is resumed by
running it again from trial 0 against a store that answers the finished points at once.

Samplers (``sampler=``): the tree-structured Parzen estimator (``"tpe"``, Bergstra et al.
2011, the multivariate form of Falkner et al. 2018 for one objective and MOTPE, Ozaki et al.
2020, for several), NSGA-II (``"nsga2"``, Deb et al. 2002) and uniform random sampling
(``"random"``); ``"auto"`` takes TPE for one objective and NSGA-II for several. The Pareto
front is the set of non-dominated trials in the sense of Deb et al. (2002, sec. II).

References: J. Bergstra, R. Bardenet, Y. Bengio, B. Kegl, "Algorithms for hyper-parameter
optimization", NeurIPS 2011; K. Deb, A. Pratap, S. Agarwal, T. Meyarivan, "A fast and elitist
multiobjective genetic algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6(2), 2002; T. Akiba et
al., "Optuna: a next-generation hyperparameter optimization framework", KDD 2019.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np

from gearpump.errors import DomainError

__all__ = [
    "SAMPLERS",
    "SENSES",
    "Bound",
    "Objective",
    "OptimisationHistory",
    "optimise",
    "pareto_front",
]

#: the senses an objective may have
SENSES = ("minimise", "maximise")
#: the samplers :func:`optimise` knows
SAMPLERS = ("auto", "tpe", "nsga2", "random")
#: smallest NSGA-II population
MIN_POPULATION = 4


def _finite(value: object) -> bool:
    return isinstance(value, (int, float, np.integer, np.floating)) and not isinstance(
        value, bool) and math.isfinite(float(value))


@dataclass(frozen=True)
class Bound:
    """One parameter of the search and its interval.

    Parameters
    ----------
    name : str
        The parameter's name (a key of the points handed to ``evaluate``); not empty.
    low, high : float
        The interval ``low <= x <= high``, ``low < high`` [SI unit of the parameter].
    step : float or None
        When set, the parameter takes only the grid values ``low + k step`` that lie in the
        interval, ``0 < step <= high - low`` [SI unit of the parameter].

    Raises
    ------
    DomainError
        On field ``name``, ``low``, ``high`` or ``step`` when a rule above is broken.
    """

    name: str
    low: float
    high: float
    step: float | None = None

    def __post_init__(self):
        """Check the interval and the step."""
        if not isinstance(self.name, str) or not self.name:
            raise DomainError("name", self.name, "a parameter needs a non-empty name")
        for field in ("low", "high"):
            if not _finite(getattr(self, field)):
                raise DomainError(field, getattr(self, field),
                                  f"the bound of {self.name!r} must be a finite number")
        if not self.low < self.high:
            raise DomainError("high", self.high,
                              f"the interval of {self.name!r} needs {{low}} < {{high}} "
                              f"(low = {self.low!r})")
        if self.step is not None and (not _finite(self.step) or not
                                      0 < self.step <= self.high - self.low):
            raise DomainError("step", self.step,
                              f"the step of {self.name!r} must be > 0 and <= {{high}} - {{low}}")

    @property
    def grid_size(self) -> int | None:
        """Number of grid values ``low + k step`` inside the interval, or None without a step."""
        if self.step is None:
            return None
        span = (self.high - self.low) / self.step
        return int(math.floor(span + 1e-9 * max(1.0, span))) + 1

    def grid_value(self, index: int) -> float:
        """Return the grid value ``low + index step``, kept inside the interval.

        Parameters
        ----------
        index : int
            The grid index, ``0 <= index < grid_size``.

        Returns
        -------
        float
            The value [SI unit of the parameter].
        """
        return min(self.high, max(self.low, self.low + index * self.step))


@dataclass(frozen=True)
class Objective:
    """One objective of the search.

    Parameters
    ----------
    name : str
        Its name; not empty.
    sense : str
        ``"minimise"`` or ``"maximise"``.

    Raises
    ------
    DomainError
        On field ``name`` or ``sense``.
    """

    name: str
    sense: str

    def __post_init__(self):
        """Check the name and the sense."""
        if not isinstance(self.name, str) or not self.name:
            raise DomainError("name", self.name, "an objective needs a non-empty name")
        if self.sense not in SENSES:
            raise DomainError("sense", self.sense, "must be one of " + ", ".join(SENSES))


def _as_minimisation(values: np.ndarray, senses: Sequence[str]) -> np.ndarray:
    """Return the values with every maximised column negated (all columns then minimised)."""
    signs = np.array([-1.0 if sense == "maximise" else 1.0 for sense in senses])
    return values * signs


def _check_senses(senses: Sequence[str], n_objectives: int) -> list[str]:
    senses = list(senses)
    if len(senses) != n_objectives:
        raise DomainError("senses", senses, f"needs one sense per objective column ({n_objectives})")
    for sense in senses:
        if sense not in SENSES:
            raise DomainError("senses", sense, "each must be one of " + ", ".join(SENSES))
    return senses


def pareto_front(values: np.ndarray, senses: Sequence[str]) -> np.ndarray:
    """Mark the non-dominated rows of a table of objective values.

    Row ``i`` is dominated when another row ``j`` is at least as good in every objective and
    strictly better in one (Deb et al. 2002, sec. II); equal rows do not dominate each other,
    so ties are all on the front. A row with a NaN or an infinite value is never on the front
    and dominates nothing (a failed evaluation). With one objective the front is the set of
    rows that share the best value.

    Parameters
    ----------
    values : ndarray
        Objective values, shape ``(n_points, n_objectives)``, in the user's signs [units of
        each objective].
    senses : sequence of str
        ``"minimise"`` or ``"maximise"`` for each column.

    Returns
    -------
    ndarray
        Boolean mask [-], shape ``(n_points,)``: True on the front.

    Raises
    ------
    DomainError
        On field ``values`` for an array that is not 2-D, or ``senses`` for a wrong count or
        an unknown sense.
    """
    values = np.asarray(values, dtype=float)
    if values.ndim != 2:
        raise DomainError("values", values.shape, "must be a 2-D array (points, objectives)")
    senses = _check_senses(senses, values.shape[1])
    costs = _as_minimisation(values, senses)
    finite = np.all(np.isfinite(costs), axis=1)
    candidates = costs[finite]
    on_front = np.zeros(len(candidates), dtype=bool)
    for i, row in enumerate(candidates):
        no_worse = np.all(candidates <= row, axis=1)
        better = np.any(candidates < row, axis=1)
        on_front[i] = not np.any(no_worse & better)
    mask = np.zeros(len(values), dtype=bool)
    mask[np.flatnonzero(finite)] = on_front
    return mask


@dataclass(frozen=True, eq=False)
class OptimisationHistory:
    """Every trial of an optimisation, in the order they were asked.

    Parameters
    ----------
    names : tuple of str
        The parameter names (:attr:`Bound.name`), in the order of the bounds.
    objectives : tuple of Objective
        The objectives, in the order of the value columns.
    parameters : ndarray
        The points, shape ``(n_trials, n_params)`` [SI unit of each parameter].
    values : ndarray
        The objective values as ``evaluate`` returned them (user's signs), shape
        ``(n_trials, n_objectives)``; a row of NaN where the evaluation failed [units of each
        objective].
    front : ndarray
        Boolean [-], shape ``(n_trials,)``: the non-dominated finite trials (with one
        objective, those with the best value).
    """

    names: tuple[str, ...]
    objectives: tuple[Objective, ...]
    parameters: np.ndarray
    values: np.ndarray
    front: np.ndarray

    def point(self, index: int) -> dict[str, float]:
        """Return one trial's point.

        Parameters
        ----------
        index : int
            The trial index.

        Returns
        -------
        dict
            ``{name: value}`` [SI unit of each parameter].
        """
        return {name: float(v) for name, v in zip(self.names, self.parameters[index])}

    def best(self, weights: Sequence[float] | None = None) -> int:
        r"""Return the index of the one trial to recommend.

        One objective: the first trial with the best value. Several: the front member closest
        to the utopia point after the objectives are normalised on the front, each to
        ``[0, 1]`` with 0 its best value on the front (an objective that is constant on the
        front counts 0); the distance is :math:`\\sqrt{\\sum_k w_k d_k^2}`. Ties go to the
        earliest trial.

        Parameters
        ----------
        weights : sequence of float or None
            One weight per objective, each >= 0, not all 0 [-]; None weighs all alike. Not
            used with one objective.

        Returns
        -------
        int
            The trial index.

        Raises
        ------
        DomainError
            On field ``values`` when no trial succeeded, ``weights`` for a wrong count or a
            negative, non-finite or all-zero set.
        """
        members = np.flatnonzero(self.front)
        if len(members) == 0:
            raise DomainError("values", "all NaN", "no trial succeeded: there is no best trial")
        n_obj = len(self.objectives)
        if weights is None:
            w = np.ones(n_obj)
        else:
            w = np.asarray(weights, dtype=float)
            if w.shape != (n_obj,) or not np.all(np.isfinite(w)) or np.any(w < 0) or not w.any():
                raise DomainError("weights", list(np.ravel(weights)),
                                  f"needs {n_obj} finite weights >= 0, not all 0")
        if n_obj == 1:
            return int(members[0])
        costs = _as_minimisation(self.values[members], [o.sense for o in self.objectives])
        low, high = costs.min(axis=0), costs.max(axis=0)
        span = np.where(high > low, high - low, 1.0)
        distance = np.sqrt(np.sum(w * ((costs - low) / span) ** 2, axis=1))
        return int(members[int(np.argmin(distance))])


@contextmanager
def _silent_optuna(optuna):
    """Optuna's logger off for the duration (no line on stderr), restored afterwards."""
    previous = optuna.logging.get_verbosity()
    optuna.logging.set_verbosity(logging.CRITICAL + 1)
    try:
        yield
    finally:
        optuna.logging.set_verbosity(previous)


def _sampler(optuna, name: str, n_objectives: int, batch: int, seed: int):
    """Return the seeded optuna sampler for ``name`` (``"auto"`` by the objective count)."""
    if name == "auto":
        name = "tpe" if n_objectives == 1 else "nsga2"
    if name == "tpe":
        return optuna.samplers.TPESampler(seed=seed)
    if name == "nsga2":
        return optuna.samplers.NSGAIISampler(population_size=max(MIN_POPULATION, batch), seed=seed)
    return optuna.samplers.RandomSampler(seed=seed)


def _suggest(trial, bound: Bound) -> float:
    """Ask ``trial`` for the value of ``bound`` [SI unit of the parameter]."""
    if bound.step is None:
        return float(trial.suggest_float(bound.name, bound.low, bound.high))
    index = trial.suggest_int(bound.name, 0, bound.grid_size - 1)
    return bound.grid_value(index)


def _row(result: object, n_objectives: int, index: int) -> np.ndarray | None:
    """One returned entry as a finite row, or None for a failed evaluation."""
    if result is None:
        return None
    try:
        row = np.asarray(result, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise DomainError("evaluate", result, f"entry {index} must be {n_objectives} numbers "
                          "or None") from None
    if row.shape != (n_objectives,):
        raise DomainError("evaluate", result, f"entry {index} must hold {n_objectives} "
                          "objective values (or be None for a failed point)")
    return row if np.all(np.isfinite(row)) else None


def _check_arguments(bounds, objectives, evaluate, n_trials, batch, seed, sampler, progress):
    if len(bounds) == 0:
        raise DomainError("bounds", [], "needs at least one parameter")
    for bound in bounds:
        if not isinstance(bound, Bound):
            raise DomainError("bounds", bound, "each must be a Bound")
    names = [b.name for b in bounds]
    if len(set(names)) != len(names):
        raise DomainError("bounds", names, "parameter names must be unique")
    if len(objectives) == 0:
        raise DomainError("objectives", [], "needs at least one objective")
    for objective in objectives:
        if not isinstance(objective, Objective):
            raise DomainError("objectives", objective, "each must be an Objective")
    for field, value in (("n_trials", n_trials), ("batch", batch)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise DomainError(field, value, "must be a whole number >= 1")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or not 0 <= seed < 2**32:
        raise DomainError("seed", seed, "must be a whole number in [0, 2^32)")
    if sampler not in SAMPLERS:
        raise DomainError("sampler", sampler, "must be one of " + ", ".join(SAMPLERS))
    if not callable(evaluate):
        raise DomainError("evaluate", evaluate, "must be a callable: evaluate(points) -> values")
    if progress is not None and not callable(progress):
        raise DomainError("progress", progress, "must be None or a callable progress(done, total)")


def optimise(bounds: Sequence[Bound], objectives: Sequence[Objective],
             evaluate: Callable[[list[dict[str, float]]], list[Sequence[float] | None]],
             n_trials: int, batch: int = 8, seed: int = 0, sampler: str = "auto",
             progress: Callable[[int, int], None] | None = None) -> OptimisationHistory:
    """Search the box ``bounds`` for the optimum (or the Pareto front) of ``objectives``.

    Batches of ``batch`` trials are asked of a seeded optuna study (in memory), evaluated in
    one call of ``evaluate`` and told back, until ``n_trials`` trials (the last batch may be
    shorter). A maximised objective is told to optuna as ``"maximize"``; the history keeps
    the values as returned. A point whose entry is None, or holds a NaN or an infinity, is
    told as failed and kept as a row of NaN. The points depend only on the arguments and on
    the values returned: not on the clock, nor on how ``evaluate`` schedules its work.

    Parameters
    ----------
    bounds : sequence of Bound
        The parameters, with unique names.
    objectives : sequence of Objective
        One or more objectives.
    evaluate : callable
        ``evaluate(points) -> results``: ``points`` a list of ``{name: value}`` dicts [SI
        unit of each parameter]; ``results`` one entry per point, in the same order: a
        sequence of one value per objective, or None when the point failed.
    n_trials : int
        Number of trials in all, >= 1.
    batch : int
        Trials per call of ``evaluate``, >= 1; with NSGA-II also the population size
        (at least 4).
    seed : int
        Seed of the sampler, in ``[0, 2^32)``.
    sampler : str
        ``"auto"`` (TPE for one objective, NSGA-II for several), ``"tpe"``, ``"nsga2"`` or
        ``"random"``.
    progress : callable or None
        Called as ``progress(done, n_trials)`` after each batch.

    Returns
    -------
    OptimisationHistory
        Every trial in the order asked, with the front.

    Raises
    ------
    DomainError
        For a bad argument (on its own name) or an ``evaluate`` that returns the wrong number
        of entries or values (field ``evaluate``). Exceptions raised by ``evaluate`` pass
        through unchanged.
    """
    bounds, objectives = tuple(bounds), tuple(objectives)
    _check_arguments(bounds, objectives, evaluate, n_trials, batch, seed, sampler, progress)
    import optuna
    from optuna.trial import TrialState

    n_obj = len(objectives)
    directions = ["maximize" if o.sense == "maximise" else "minimize" for o in objectives]
    parameters = np.empty((n_trials, len(bounds)))
    values = np.full((n_trials, n_obj), np.nan)
    with _silent_optuna(optuna):
        study = optuna.create_study(directions=directions,
                                    sampler=_sampler(optuna, sampler, n_obj, batch, int(seed)))
        done = 0
        while done < n_trials:
            size = min(batch, n_trials - done)
            trials, points = [], []
            for k in range(size):
                trial = study.ask()
                point = {bound.name: _suggest(trial, bound) for bound in bounds}
                parameters[done + k] = [point[bound.name] for bound in bounds]
                trials.append(trial)
                points.append(point)
            results = list(evaluate([dict(p) for p in points]))
            if len(results) != size:
                raise DomainError("evaluate", len(results),
                                  f"must return one entry per point asked ({size})")
            for k, (trial, result) in enumerate(zip(trials, results)):
                row = _row(result, n_obj, k)
                if row is None:
                    study.tell(trial, state=TrialState.FAIL)
                else:
                    study.tell(trial, [float(v) for v in row])
                    values[done + k] = row
            done += size
            if progress is not None:
                progress(done, n_trials)
    front = pareto_front(values, [o.sense for o in objectives])
    for array in (parameters, values, front):
        array.flags.writeable = False
    return OptimisationHistory(tuple(b.name for b in bounds), objectives, parameters, values,
                               front)
