"""Run the missing points of a batch on a local process pool or a Dask cluster (no physics).

:func:`run_batch` takes ``(key, payload)`` tasks and a function that turns a payload into a
record (a dict, see :mod:`gearpump.batch.store`); the function must catch its own failures and
return them as records of ``status = "failed"``. Every task whose key the store already holds is
skipped; the others run on

- a local process pool (:mod:`gearpump.parallel`'s workers: they die with the parent, even
  after ``kill -9``), or
- ``dask.distributed``: a ``LocalCluster`` (``scheduler="local"``) or an existing scheduler
  (``"tcp://host:port"``), one thread per worker.

The worker writes its record into the store the moment it is done (so a run killed at any
moment loses only the points in flight, and never writes one twice); the parent writes it
again only when the worker could not (a remote worker without the store's file system). The
same function on the same payloads gives the same records on either back end.

With ``GEARPUMP_STUDY_TRACE=FILE`` in the environment each worker appends the key of every
record it wrote to FILE (a diagnostic: the kill-and-resume test counts the executions).
"""

from __future__ import annotations

import logging
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from gearpump.batch.store import SHARD_SIZE, PointStore, write_record
from gearpump.errors import InputError

__all__ = ["BatchReport", "run_batch"]

#: seconds between budget checks while the parent waits for a result
POLL = 0.25


@dataclass(frozen=True)
class BatchReport:
    """What one :func:`run_batch` call did.

    Attributes
    ----------
    total : int
        Tasks given.
    reused : int
        Tasks whose record the store held already (not run).
    done : int
        Tasks run that succeeded.
    failed : int
        Tasks run that failed (recorded with their error).
    wall_time_s : float
        Wall time of the call [s].
    backend : str
        ``"serial"``, ``"processes"`` or ``"dask"``.
    """

    total: int
    reused: int
    done: int
    failed: int
    wall_time_s: float
    backend: str

    @property
    def executed(self) -> int:
        """Tasks run by this call."""
        return self.done + self.failed


def execute(func: Callable, root: str, key: str, payload) -> dict:
    """Compute one task's record, write it into the store and return it (runs in a worker).

    Parameters
    ----------
    func : callable
        ``func(key, payload) -> dict`` (a module-level function).
    root : str
        The store's folder.
    key : str
        The task's key.
    payload : object
        The task.

    Returns
    -------
    dict
        The record, with ``key`` set.
    """
    record = dict(func(key, payload))
    record["key"] = key
    try:
        write_record(root, record)
    except OSError:
        record["_unwritten"] = True          # the parent writes it (remote worker)
    trace = os.environ.get("GEARPUMP_STUDY_TRACE")
    if trace:
        with open(trace, "a") as handle:
            handle.write(f"{key}\n")
    return record


class _Progress:
    def __init__(self, total: int, reused: int, enabled: bool, desc: str):
        from tqdm import tqdm

        self.done = self.failed = 0
        self.bar = tqdm(total=total, initial=0, disable=not enabled, desc=desc, unit="point",
                        leave=False, dynamic_ncols=True)
        self.reused = reused

    def update(self, record: dict) -> None:
        if record.get("status") == "done":
            self.done += 1
        else:
            self.failed += 1
        remaining = self.bar.total - self.done - self.failed
        self.bar.set_postfix_str(f"done {self.done}, failed {self.failed}, remaining "
                                 f"{remaining}, reused {self.reused}", refresh=False)
        self.bar.update()

    def close(self) -> None:
        self.bar.close()


def _finish(store: PointStore, record: dict, progress: _Progress, budget_desc: str) -> None:
    if record.pop("_unwritten", False) or not store.has(record["key"]):
        store.write(record)
    progress.update(record)
    if (progress.done + progress.failed) % SHARD_SIZE == 0:
        store.pack(SHARD_SIZE)


def _run_serial(func, tasks, store, progress, desc):
    from gearpump.budget import check_time

    for key, payload in tasks:
        check_time(desc)
        _finish(store, execute(func, str(store.root), key, payload), progress, desc)


def _run_processes(func, tasks, store, workers, progress, desc):
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    from gearpump.budget import check_time
    from gearpump.parallel import _kill_workers, _start_worker

    context = multiprocessing.get_context()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                               initializer=_start_worker,
                               initargs=(os.getpid(), context.get_start_method()))
    try:
        pending = {pool.submit(execute, func, str(store.root), key, payload)
                   for key, payload in tasks}
        while pending:
            finished, pending = wait(pending, timeout=POLL, return_when=FIRST_COMPLETED)
            for future in finished:
                _finish(store, future.result(), progress, desc)
            check_time(desc)
    except BaseException:
        _kill_workers(pool)
        raise
    pool.shutdown(wait=True)


def _dask_client(scheduler: str, workers: int):
    from distributed import Client, LocalCluster

    if scheduler == "local":
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.CRITICAL)
        return Client(cluster), cluster
    try:
        return Client(scheduler, timeout="20s"), None
    except (OSError, TimeoutError, ValueError) as error:
        raise InputError("scheduler", scheduler, f"no Dask scheduler answers there ({error})"
                         ) from None


def _run_dask(func, tasks, store, scheduler, workers, progress, desc):
    from distributed import as_completed

    from gearpump.budget import check_time

    client, cluster = _dask_client(scheduler, workers)
    futures = []
    try:
        futures = [client.submit(execute, func, str(store.root), key, payload, pure=False,
                                 key=f"gearpump-point-{key}") for key, payload in tasks]
        queue = as_completed(futures)
        remaining = len(futures)
        while remaining:
            batch = queue.next_batch(block=False)
            if not batch:
                check_time(desc)
                time.sleep(min(POLL, 0.01))
                continue
            for future in batch:
                _finish(store, future.result(), progress, desc)
                remaining -= 1
    except BaseException:
        client.cancel(futures, force=True)
        raise
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


def run_batch(func: Callable, tasks: Sequence[tuple[str, object]], store: PointStore,
              workers: int = 1, scheduler: str | None = None, progress: bool = False,
              desc: str = "points") -> BatchReport:
    """Run the tasks that the store lacks; each record is stored as soon as it is done.

    Parameters
    ----------
    func : callable
        ``func(key, payload) -> dict``, module-level (it is pickled to the workers); it
        returns ``{"status": "done" | "failed", ...}`` and raises nothing for a failed point.
    tasks : sequence of (str, object)
        ``(key, payload)`` pairs; keys are unique.
    store : PointStore
        The store (its lock is held by the caller for the whole run).
    workers : int
        Processes (1 and no scheduler: in this process).
    scheduler : str, optional
        ``"local"`` (a Dask ``LocalCluster`` of ``workers`` processes) or a Dask scheduler
        address ``"tcp://host:port"``; None: the local process pool.
    progress : bool
        Show a progress bar (done, failed, remaining, ETA).
    desc : str
        The bar's label, and the work named by a ``--max-time`` refusal.

    Returns
    -------
    BatchReport
        Counts and wall time.
    """
    start = time.perf_counter()
    held = store.keys()
    todo = [(key, payload) for key, payload in tasks if key not in held]
    reused = len(tasks) - len(todo)
    bar = _Progress(len(todo), reused, progress, desc)
    if scheduler is not None:
        backend = "dask"
    else:
        backend = "serial" if workers <= 1 or len(todo) <= 1 else "processes"
    try:
        if not todo:
            pass
        elif backend == "serial":
            _run_serial(func, todo, store, bar, desc)
        elif backend == "processes":
            _run_processes(func, todo, store, min(workers, len(todo)), bar, desc)
        else:
            _run_dask(func, todo, store, scheduler, max(workers, 1), bar, desc)
    finally:
        bar.close()
        store.pack()
    return BatchReport(total=len(tasks), reused=reused, done=bar.done, failed=bar.failed,
                       wall_time_s=time.perf_counter() - start, backend=backend)

