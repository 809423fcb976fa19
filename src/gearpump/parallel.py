"""Process pools whose workers never outlive the run (no pump physics here).

:func:`map_in_processes` maps a function over jobs on a pool of processes and guarantees:

- the pool is shut down on every exit path: on an error, Ctrl-C, SIGTERM (through the CLI's
  handler) or a ``--max-time`` refusal the queued jobs are cancelled and the running workers
  are killed at once, instead of finishing their work;
- a worker dies with its parent, even after ``kill -9`` of the parent: on Linux it asks the
  kernel for SIGKILL when the parent dies (``PR_SET_PDEATHSIG``), and on every platform a
  watchdog thread ends it within :data:`WATCHDOG_PERIOD` once it has been re-parented;
- workers ignore Ctrl-C (the parent handles it and stops them) and take SIGTERM's default
  action;
- a process that is itself a worker runs its jobs in turn (:func:`in_worker`): the cores are
  taken already, so pools never nest.

Who starts a pool: only a caller that passes ``workers > 1``. Core and study functions take
``workers=1`` by default; the CLI passes :func:`all_cores`.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import sys
import threading
import time
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures import TimeoutError as FutureTimeout

#: period [s] of the watchdog that ends an orphaned worker
WATCHDOG_PERIOD = 0.5

#: period [s] at which the parent checks the ``--max-time`` budget while it waits for a job
BUDGET_POLL = 0.25

_PR_SET_PDEATHSIG = 1


def all_cores() -> int:
    """Return the worker count the CLI gives the analyses: every core.

    Library functions take ``workers=1`` by default and start no pool unless their caller asks.

    Returns
    -------
    int
        The number of CPU cores (1 when unknown).
    """
    return os.cpu_count() or 1


def in_worker() -> bool:
    """Tell whether this process is a worker process of a pool.

    Returns
    -------
    bool
        True inside a worker process.
    """
    return multiprocessing.parent_process() is not None


def _die_with_parent_kernel() -> None:
    """Linux: SIGKILL this process when the thread that started it exits."""
    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        libc.prctl(_PR_SET_PDEATHSIG, int(signal.SIGKILL), 0, 0, 0)
    except (OSError, AttributeError):
        pass                      # the watchdog below still holds


def _watch_parent(first_parent: int) -> None:
    while True:
        if os.getppid() != first_parent:
            os._exit(1)
        time.sleep(WATCHDOG_PERIOD)


def _start_worker(creator: int, start_method: str) -> None:
    """Pool initializer: die with the parent, leave Ctrl-C to it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
    if hasattr(signal, "SIGHUP"):
        signal.signal(signal.SIGHUP, signal.SIG_DFL)
    _die_with_parent_kernel()
    parent = os.getppid()
    # started by fork or spawn, the parent is the creator; if it is not, it has died already
    # (a forkserver's workers are its children instead, and it ends with the creator)
    if start_method != "forkserver" and parent != creator:
        os._exit(1)
    threading.Thread(target=_watch_parent, args=(parent,), daemon=True,
                     name="gearpump-parent-watchdog").start()


def _kill_workers(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued jobs and kill the running workers now.

    ``shutdown`` alone waits for them, and so would the interpreter at exit.
    """
    kill = getattr(pool, "kill_workers", None)          # Python >= 3.14
    if kill is not None:
        kill()
        pool.shutdown(wait=False, cancel_futures=True)
        return
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)      # forgets the processes: listed above
    for process in processes:
        if process.is_alive():
            process.kill()
    for process in processes:
        process.join(timeout=5)


def map_in_processes(func, jobs, workers: int, progress: bool = False, desc: str = "",
                     unit: str = "job") -> list:
    """Return ``[func(job) for job in jobs]``, computed on ``workers`` processes, in order.

    An exception in a job is raised here and stops the other workers; so does a spent
    ``--max-time`` budget (checked every :data:`BUDGET_POLL` seconds while a job runs).

    Parameters
    ----------
    func : callable
        A module-level function of one job (it is pickled to the workers).
    jobs : iterable
        The jobs.
    workers : int
        Number of worker processes.
    progress : bool
        Show a progress bar.
    desc : str
        Label of the progress bar, and of the work in a budget refusal.
    unit : str
        Unit the progress bar counts.

    Returns
    -------
    list
        The results, in the order of ``jobs``.
    """
    from tqdm import tqdm

    from gearpump.budget import check_time

    jobs = list(jobs)
    context = multiprocessing.get_context()
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                               initializer=_start_worker,
                               initargs=(os.getpid(), context.get_start_method()))
    try:
        futures = [pool.submit(func, job) for job in jobs]
        results = []
        with tqdm(total=len(jobs), disable=not progress, desc=desc, unit=unit,
                  leave=False) as bar:
            for future in futures:
                while True:
                    try:
                        results.append(future.result(timeout=BUDGET_POLL))
                        break
                    except FutureTimeout:
                        check_time(desc or "a parallel map")
                bar.update()
    except BaseException:
        _kill_workers(pool)
        raise
    pool.shutdown(wait=True)
    return results
