"""The Python API of studies at scale (issue 14): load, run, check, collect, optimise.

>>> import gearpump as gp
>>> study = gp.load_study("examples/studies/relief_bridge.toml")   # every point validated
>>> report = gp.run_study(study, workers=2)                        # only the missing points
>>> gp.study_status(study).to_dict()                               # done / failed / missing
>>> result = gp.collect_study(study)                               # one xarray Dataset
>>> best = gp.optimise_study(study, workers=2)                     # Pareto front, best trial

Each function takes a :class:`~gearpump.config.study.StudyInput` or the path of a study file.
The store (default ``<study stem>.store`` beside the study file, or ``store=``) keys every
point by its content hash, so a rerun computes only what is missing and a killed run resumes.
"""

from __future__ import annotations

import re
from pathlib import Path

from gearpump.errors import InputError

__all__ = ["collect_study", "load_study", "optimise_study", "run_study", "study_status"]

#: most worker processes one call may ask for
MAX_WORKERS = 1024

_ADDRESS = re.compile(r"^(tcp|tls|inproc|ucx)://[^\s/]+(:\d+)?/?$")


def load_study(path):
    """Read and validate a TOML study file (units on every value).

    Parameters
    ----------
    path : str or Path
        The study file.

    Returns
    -------
    StudyInput
        Frozen, SI inside.
    """
    from gearpump.config.study import StudyInput
    from gearpump.config.study import load_study as load

    return path if isinstance(path, StudyInput) else load(path)


def _checked(workers: int, scheduler: str | None) -> None:
    if isinstance(workers, bool) or not isinstance(workers, int) or \
            not 1 <= workers <= MAX_WORKERS:
        raise InputError("workers", workers, f"must be a whole number in [1, {MAX_WORKERS}]")
    if scheduler is not None and scheduler != "local" and not _ADDRESS.match(scheduler):
        raise InputError("scheduler", scheduler, 'must be "local" (a Dask LocalCluster) or a '
                         'scheduler address such as "tcp://10.0.0.5:8786"')


def run_study(study, workers: int = 1, scheduler: str | None = None, store=None,
              fresh: bool = False, retry_failed: bool = False, progress: bool = False):
    """Run every point of a study that its store lacks; failed points are recorded.

    Parameters
    ----------
    study : StudyInput or str or Path
        The study.
    workers : int
        Processes (1: in this process; the CLI uses every core).
    scheduler : str, optional
        ``"local"``: a Dask ``LocalCluster`` of ``workers`` processes; ``"tcp://host:port"``:
        an existing Dask scheduler (the store must be on a file system the workers share, or
        the parent writes the records); None: a local process pool.
    store : str or Path, optional
        The store's folder (default the study's ``store``).
    fresh : bool
        Forget every stored record first.
    retry_failed : bool
        Run the failed points again.
    progress : bool
        Show a progress bar (done, failed, remaining, ETA).

    Returns
    -------
    BatchReport
        ``total``, ``reused``, ``done``, ``failed``, ``wall_time_s``.
    """
    from gearpump.studies.study import run_study as run

    _checked(workers, scheduler)
    return run(load_study(study), workers=workers, scheduler=scheduler, store=store,
               fresh=fresh, retry_failed=retry_failed, progress=progress)


def study_status(study, store=None):
    """Count a study's done, failed and missing points.

    Parameters
    ----------
    study : StudyInput or str or Path
        The study.
    store : str or Path, optional
        The store's folder.

    Returns
    -------
    StudyStatus
        ``to_dict()`` is what ``gearpump study status --json`` prints.
    """
    from gearpump.studies.study import study_status as status

    return status(load_study(study), store=store)


def collect_study(study, store=None):
    """Gather a study's records into one Dataset, with its Monte Carlo or sensitivity analysis.

    Parameters
    ----------
    study : StudyInput or str or Path
        The study.
    store : str or Path, optional
        The store's folder.

    Returns
    -------
    StudyResult
        ``to_xarray()`` on (``sample``, grid keys...); ``summary()``; ``plot_files(folder)``.
    """
    from gearpump.studies.study import collect_study as collect

    return collect(load_study(study), store=store)


def optimise_study(study, workers: int = 1, scheduler: str | None = None, store=None,
                   progress: bool = False):
    """Solve a study's ``[optimise]`` problem (optuna TPE or NSGA-II), through its store.

    Parameters
    ----------
    study : StudyInput or str or Path
        The study, with an ``[optimise]`` table.
    workers : int
        Processes for each batch's points.
    scheduler : str, optional
        As for :func:`run_study`.
    store : str or Path, optional
        The store's folder.
    progress : bool
        Show a progress bar over the trials.

    Returns
    -------
    OptimisationResult
        Trials, objectives, the Pareto front and the best trial; ``plot()`` draws the front.
    """
    from gearpump.studies.study_optimise import optimise_study as optimise

    _checked(workers, scheduler)
    return optimise(load_study(study), workers=workers, scheduler=scheduler, store=store,
                    progress=progress)


def write_best_pumps(study, result, folder) -> list[Path]:
    """Write an optimisation's best design and its front as pump files (TOML with units).

    Parameters
    ----------
    study : StudyInput or str or Path
        The study.
    result : OptimisationResult
        Its optimisation.
    folder : str or Path
        Where ``best.toml`` and ``front-NN.toml`` go.

    Returns
    -------
    list of Path
        The files written.
    """
    from gearpump.studies.study_optimise import write_best_pumps as write

    return write(load_study(study), result, folder)
