"""Studies at scale: run a study's points through the store, report, collect and analyse them.

- :func:`run_study`: expand and validate every point, then run the ones the store lacks on a
  local pool or a Dask cluster (:func:`gearpump.batch.runner.run_batch`); a failed point is
  recorded with its error and the study goes on.
- :func:`study_status`: done / failed / missing.
- :func:`collect_study`: one :class:`xarray.Dataset` on the study's dimensions (``sample``
  and each grid key), with the Monte Carlo quantiles, or the Sobol' or Morris indices of a
  sensitivity design (:mod:`gearpump.numerics.sensitivity`), as a
  :class:`~gearpump.results.study.StudyResult`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from gearpump.batch.runner import BatchReport, run_batch
from gearpump.batch.store import PointStore
from gearpump.config.study import StudyInput
from gearpump.errors import InputError
from gearpump.studies.study_points import StudyPoint, evaluate_point, expand_points

__all__ = ["StudyStatus", "collect_study", "run_study", "study_status", "study_store"]


@dataclass(frozen=True)
class StudyStatus:
    """Done, failed and missing points of a study in its store.

    Attributes
    ----------
    total, done, failed, missing : int
        Point counts.
    store : str
        The store's folder.
    errors : tuple of (str, str)
        ``(point label, error)`` of the failed points (first 20).
    """

    total: int
    done: int
    failed: int
    missing: int
    store: str
    errors: tuple = ()

    def to_dict(self) -> dict:
        """Return the dict ``study status --json`` prints."""
        return {"points": self.total, "done": self.done, "failed": self.failed,
                "missing": self.missing, "store": self.store,
                "errors": [{"point": p, "error": e} for p, e in self.errors]}


def study_store(study: StudyInput, store: str | Path | None = None) -> PointStore:
    """Open the study's store (``--store`` wins over ``study.store``).

    Parameters
    ----------
    study : StudyInput
        The study.
    store : str or Path, optional
        Another folder.

    Returns
    -------
    PointStore
        The store.
    """
    root = Path(store).expanduser().resolve() if store is not None else study.store
    if root.exists() and not root.is_dir():
        raise InputError("store", str(root), "is a file, not a folder")
    try:
        return PointStore(root)
    except OSError as exc:
        raise InputError("store", str(root), f"cannot be created: {exc.strerror}") from None


def _coordinates(study: StudyInput, point: StudyPoint) -> dict:
    coords = {"index": [int(i) for i in point.index]}
    for key, value in point.updates:
        coords[key] = value if isinstance(value, (str, int, float)) else str(value)
    return coords


def tasks_of(study: StudyInput, points: list[StudyPoint]) -> list[tuple[str, tuple]]:
    """Return the runner's ``(key, payload)`` tasks of ``points`` (one per distinct key).

    Parameters
    ----------
    study : StudyInput
        The study.
    points : list of StudyPoint
        Its points.

    Returns
    -------
    list of (str, tuple)
        Payloads of :func:`~gearpump.studies.study_points.evaluate_point`.
    """
    seen, tasks = set(), []
    options = tuple(sorted(study.options_dict.items()))
    for point in points:
        if point.key in seen:
            continue
        seen.add(point.key)
        tasks.append((point.key, (study.analysis, options, point.pump,
                                  _coordinates(study, point))))
    return tasks


def run_study(study: StudyInput, workers: int = 1, scheduler: str | None = None,
              store: str | Path | None = None, fresh: bool = False, retry_failed: bool = False,
              progress: bool = False, points: list[StudyPoint] | None = None) -> BatchReport:
    """Run the points of a study that its store lacks (issue 14 item 2).

    Parameters
    ----------
    study : StudyInput
        The study.
    workers : int
        Processes (1: in this process).
    scheduler : str, optional
        ``"local"`` (a Dask ``LocalCluster``) or ``"tcp://host:port"``; None: a local pool.
    store : str or Path, optional
        The store's folder (default the study's).
    fresh : bool
        Forget every record first.
    retry_failed : bool
        Run the failed points again.
    progress : bool
        Show a progress bar.
    points : list of StudyPoint, optional
        The expanded points (default: :func:`expand_points`).

    Returns
    -------
    BatchReport
        What ran.
    """
    points = expand_points(study) if points is None else points
    target = study_store(study, store)
    tasks = tasks_of(study, points)
    with target.locked():
        if fresh:
            target.clear()
        elif retry_failed:
            held = target.records([k for k, _ in tasks])
            target.remove([k for k, r in held.items() if r.get("status") != "done"])
        return run_batch(evaluate_point, tasks, target, workers=workers, scheduler=scheduler,
                         progress=progress, desc=study.name)


def study_status(study: StudyInput, store: str | Path | None = None,
                 points: list[StudyPoint] | None = None) -> StudyStatus:
    """Count the done, failed and missing points of a study.

    Parameters
    ----------
    study : StudyInput
        The study.
    store : str or Path, optional
        The store's folder (default the study's).
    points : list of StudyPoint, optional
        The expanded points.

    Returns
    -------
    StudyStatus
        The counts.
    """
    points = expand_points(study) if points is None else points
    target = study_store(study, store)
    records = target.records({p.key for p in points})
    done = failed = 0
    errors = []
    for point in points:
        record = records.get(point.key)
        if record is None:
            continue
        if record.get("status") == "done":
            done += 1
        else:
            failed += 1
            if len(errors) < 20:
                errors.append((point.label, str(record.get("error", ""))))
    return StudyStatus(len(points), done, failed, len(points) - done - failed,
                       str(target.root), tuple(errors))


def collect_study(study: StudyInput, store: str | Path | None = None,
                  points: list[StudyPoint] | None = None):
    """Gather a study's records into one Dataset and analyse it (issue 14 items 3-4).

    Parameters
    ----------
    study : StudyInput
        The study.
    store : str or Path, optional
        The store's folder (default the study's).
    points : list of StudyPoint, optional
        The expanded points.

    Returns
    -------
    StudyResult
        The Dataset on (``sample``, grid keys...), with ``status``, ``error`` and every output,
        plus quantiles (Monte Carlo) or sensitivity indices (``sobol``, ``morris``).
    """
    from gearpump.results.study import StudyResult
    from gearpump.studies.study_data import analyse, build_dataset

    points = expand_points(study) if points is None else points
    target = study_store(study, store)
    records = target.records({p.key for p in points})
    data = build_dataset(study, points, records)
    return StudyResult(analyse(study, data))

