"""Design optimisation of a study (``gearpump study optimise``, issue 14 item 4).

Each trial of :func:`gearpump.numerics.optimisation.optimise` is one design: the study's pump
with ``[set]`` and the trial's ``[optimise.parameters]``, run at every operating point of
``[optimise.over]``. Every such point goes through the study's store under its content hash,
so a rerun (after a kill, or with more trials) recomputes nothing: the seeded sampler asks the
same trials again and the store answers them at once. A trial's objective is its output
aggregated over the operating points (mean, max, min or sum); a trial with a failed point is
told to the sampler as failed and is never on the front.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import xarray as xr

from gearpump.config.study import StudyInput
from gearpump.errors import InputError
from gearpump.studies.study import study_store, tasks_of
from gearpump.studies.study_points import StudyPoint, apply_updates, base_pump, point_key

__all__ = ["optimise_study", "write_best_pumps"]

_AGGREGATE = {"mean": np.mean, "max": np.max, "min": np.min, "sum": np.sum}


def _over_cells(study: StudyInput) -> list[tuple]:
    axes = study.optimise.over
    sizes = [len(a.values) for a in axes]
    cells = list(np.ndindex(*sizes)) if sizes else [()]
    return [tuple((axis.key, axis.values[i]) for axis, i in zip(axes, cell)) for cell in cells]


def _typed(bound, value):
    """Return a whole-number design variable (a tooth count on a step of 1) as an int."""
    value = float(value)
    if (not bound.unit and bound.step is not None and float(bound.step).is_integer()
            and float(bound.low).is_integer() and value.is_integer()):
        return int(value)
    return value


def _trial_points(study: StudyInput, pump, trial: int, params: dict) -> list[StudyPoint]:
    steps = {p.key: p for p in study.optimise.parameters}
    design = tuple((key, _typed(steps[key], value)) for key, value in params.items())
    points = []
    for j, cell in enumerate(_over_cells(study)):
        updates = design + cell
        try:
            resolved = apply_updates(pump, updates)
        except InputError as exc:
            raise InputError(f"{exc.key} (trial {trial})", exc.value, exc.rule) from None
        points.append(StudyPoint((trial, j), updates, resolved,
                                 point_key(resolved, study.analysis, study.options_dict)))
    return points


def optimise_study(study: StudyInput, workers: int = 1, scheduler: str | None = None,
                   store: str | Path | None = None, progress: bool = False):
    """Run a study's ``[optimise]`` problem through its store.

    Parameters
    ----------
    study : StudyInput
        The study (with an ``[optimise]`` table).
    workers : int
        Processes for each batch of trials' points.
    scheduler : str, optional
        ``"local"`` or ``"tcp://host:port"`` (Dask); None: a local pool.
    store : str or Path, optional
        The store's folder (default the study's).
    progress : bool
        Show a progress bar over the trials.

    Returns
    -------
    OptimisationResult
        The trials, the front and the best trial.
    """
    from tqdm import tqdm

    from gearpump.batch.runner import run_batch
    from gearpump.numerics.optimisation import Bound, Objective, optimise
    from gearpump.results.study import OptimisationResult
    from gearpump.studies.study_points import evaluate_point

    spec = study.optimise
    if spec is None:
        raise InputError("optimise", "<missing>", "the study has no [optimise] table")
    pump = base_pump(study)
    target = study_store(study, store)
    bounds = [Bound(p.key, p.low, p.high, p.step) for p in spec.parameters]
    objectives = [Objective(o.output, o.sense) for o in spec.objectives]
    counts = {"run": 0, "reused": 0, "trials": 0}
    bar = tqdm(total=spec.trials, disable=not progress, desc=study.name, unit="trial",
               leave=False)

    def evaluate(batch: list[dict]) -> list:
        points = []
        for params in batch:
            points.append(_trial_points(study, pump, counts["trials"], params))
            counts["trials"] += 1
        flat = [p for group in points for p in group]
        report = run_batch(evaluate_point, tasks_of(study, flat), target, workers=workers,
                           scheduler=scheduler, progress=False, desc=study.name)
        counts["run"] += report.executed
        counts["reused"] += report.reused
        records = target.records({p.key for p in flat})
        values = []
        for group in points:
            got = [records.get(p.key) for p in group]
            if any(r is None or r.get("status") != "done" for r in got):
                values.append(None)
                continue
            row = []
            for objective in spec.objectives:
                samples = [r["outputs"].get(objective.output) for r in got]
                if any(not isinstance(s, (int, float)) or isinstance(s, bool) for s in samples):
                    names = sorted(k for k, v in got[0]["outputs"].items()
                                   if isinstance(v, (int, float)))
                    raise InputError("optimise.objectives", objective.output,
                                     "is not a numeric output of the analysis; it gives "
                                     + ", ".join(names[:40]))
                row.append(float(_AGGREGATE[objective.aggregate](samples)))
            values.append(row)
        bar.update(len(batch))
        return values

    from gearpump.studies.inputs import edge_keys
    from gearpump.studies.study_points import STUDY_KEYS

    with target.locked(), edge_keys(STUDY_KEYS):
        try:
            history = optimise(bounds, objectives, evaluate, n_trials=spec.trials,
                               batch=spec.batch, seed=spec.seed, sampler=spec.sampler)
        finally:
            bar.close()
    best = history.best() if np.any(history.front) else -1
    data = xr.Dataset(attrs={
        "study": study.name, "objectives": json.dumps([
            {"output": o.output, "sense": o.sense, "aggregate": o.aggregate}
            for o in spec.objectives]),
        "parameters": json.dumps([p.key for p in spec.parameters]),
        "best_trial": int(best), "points_run": counts["run"], "points_reused": counts["reused"],
        "over": json.dumps({a.key: list(a.si_values) for a in spec.over})})
    for j, p in enumerate(spec.parameters):
        data[p.key] = ("trial", history.parameters[:, j], {"units": p.unit or "1"})
    from gearpump.studies.study_data import output_unit

    for k, o in enumerate(spec.objectives):
        data[f"objective_{o.output}"] = ("trial", history.values[:, k],
                                         {"units": output_unit(o.output),
                                          "long_name": f"{o.aggregate} of {o.output} over the "
                                                       "operating points"})
    data["on_front"] = ("trial", history.front.astype(np.int8))
    data["failed"] = ("trial", (~np.all(np.isfinite(history.values), axis=1)).astype(np.int8))
    data = data.assign_coords(trial=np.arange(history.parameters.shape[0]))
    return OptimisationResult(data)


def write_best_pumps(study: StudyInput, result, folder: str | Path) -> list[Path]:
    """Write the best trial and the front's designs as pump files (TOML with units).

    Parameters
    ----------
    study : StudyInput
        The study.
    result : OptimisationResult
        Its optimisation.
    folder : str or Path
        Where to write ``best.toml`` and ``front-NN.toml``.

    Returns
    -------
    list of Path
        The files written (atomically).
    """
    import tomllib

    from gearpump.config.toml_writer import format_quantity, pump_file_text
    from gearpump.results.io import write_text_atomic

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    raw = tomllib.loads(study.pump_path.read_text(encoding="utf-8-sig"))
    ds = result.dataset
    written = []
    front = [int(i) for i in np.flatnonzero(ds["on_front"].values)]
    picks = ([("best", result.best)] if result.best >= 0 else []) + \
        [(f"front-{n:02d}", i) for n, i in enumerate(front)]
    for stem, trial in picks:
        updates = {k: v for k, v in study.fixed}
        for p in study.optimise.parameters:
            value = float(ds[p.key].values[trial])
            updates[p.key] = format_quantity(value, p.unit) if p.unit else value
        objectives = ", ".join(f"{o['output']} ({o['aggregate']}) = "
                               f"{float(ds['objective_' + o['output']].values[trial]):.6g}"
                               for o in result.objectives)
        header = (f"gearpump study optimise: {study.name}, trial {trial} ({stem})\n"
                  f"from {study.pump_path.name}; {objectives}")
        text = pump_file_text(raw, updates, header=header)
        written.append(write_text_atomic(folder / f"{stem}.toml", text))
    return written
