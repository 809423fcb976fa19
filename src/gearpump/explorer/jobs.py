"""Background jobs of the explorer: one process per analysis, cancellable, cached by content.

A job runs :func:`gearpump.explorer.compute.analysis_payload` in its own process (started by
``spawn``, so that the server's threads are never forked), which sends its progress and its
result back over a pipe. The server never waits for it: the page polls :meth:`Jobs.state`.
Cancelling kills the process. A finished payload is kept under the point's content hash
(:func:`gearpump.studies.study_points.point_key`, the key of the study store), so asking
again for the same design and analysis answers at once.
"""

from __future__ import annotations

import itertools
import multiprocessing
import threading
import time
from dataclasses import dataclass, field

from gearpump.config.schema import PumpInput

__all__ = ["Job", "Jobs"]

#: payloads kept in memory at most (oldest dropped first)
CACHE_SIZE = 64


def _job_main(connection, analysis: str, pump: PumpInput) -> None:
    """Entry point of a job's process: run, report progress, send the payload or the error."""
    from gearpump.explorer.compute import analysis_payload

    def report(fraction, text):
        connection.send(("progress", float(fraction), str(text)))

    try:
        connection.send(("done", analysis_payload(analysis, pump, report)))
    except Exception as exc:  # the page shows it; the server goes on
        message = exc.one_line() if hasattr(exc, "one_line") else f"{type(exc).__name__}: {exc}"
        connection.send(("failed", message))
    finally:
        connection.close()


@dataclass
class Job:
    """One analysis of one design.

    Attributes
    ----------
    id : str
        Its identifier.
    design : str
        ``"A"`` or ``"B"``.
    analysis : str
        The analysis.
    key : str
        The content hash of (pump, analysis).
    state : str
        ``running``, ``done``, ``failed`` or ``cancelled``.
    progress : float
        Fraction done [-].
    message : str
        What is being done, or the error.
    started : float
        ``time.monotonic()`` at the start [s].
    payload : dict or None
        The result, when done.
    cached : bool
        Answered from the cache.
    """

    id: str
    design: str
    analysis: str
    key: str
    state: str = "running"
    progress: float = 0.0
    message: str = "starting"
    started: float = field(default_factory=time.monotonic)
    payload: dict | None = None
    cached: bool = False
    process: object = None
    connection: object = None


class Jobs:
    """The running and finished jobs of one explorer server."""

    def __init__(self):
        self._jobs: dict[str, Job] = {}
        self._cache: dict[str, dict] = {}
        self._ids = itertools.count(1)
        self._lock = threading.Lock()
        self._context = multiprocessing.get_context("spawn")

    def start(self, design: str, analysis: str, pump: PumpInput) -> Job:
        """Start (or answer from the cache) one analysis of a design.

        Parameters
        ----------
        design : str
            ``"A"`` or ``"B"``.
        analysis : str
            One of :data:`gearpump.explorer.compute.ANALYSES`.
        pump : PumpInput
            The validated design.

        Returns
        -------
        Job
            The job (already ``done`` when cached).
        """
        from gearpump.studies.study_points import point_key

        key = point_key(pump, f"explorer:{analysis}")
        with self._lock:
            job = Job(f"job{next(self._ids)}", design, analysis, key)
            self._jobs[job.id] = job
            if key in self._cache:
                job.state, job.progress, job.message = "done", 1.0, "from the cache"
                job.payload, job.cached = self._cache[key], True
                return job
            parent, child = self._context.Pipe(duplex=False)
            process = self._context.Process(target=_job_main, args=(child, analysis, pump),
                                            daemon=True, name=f"gearpump-explorer-{job.id}")
            process.start()
            child.close()
            job.process, job.connection = process, parent
            return job

    def _drain(self, job: Job) -> None:
        if job.state != "running":
            return
        try:
            while job.connection.poll():
                kind, *rest = job.connection.recv()
                if kind == "progress":
                    job.progress, job.message = rest
                elif kind == "done":
                    job.state, job.progress, job.message = "done", 1.0, "done"
                    job.payload = rest[0]
                    self._remember(job.key, job.payload)
                else:
                    job.state, job.message = "failed", rest[0]
        except (EOFError, OSError):
            if job.state == "running":
                job.state, job.message = "failed", "the analysis process ended without a result"
        if job.state != "running":
            job.process.join(timeout=1)
            job.connection.close()
        elif not job.process.is_alive() and not job.connection.poll():
            job.state, job.message = "failed", "the analysis process died (out of memory?)"

    def _remember(self, key: str, payload: dict) -> None:
        self._cache[key] = payload
        while len(self._cache) > CACHE_SIZE:
            self._cache.pop(next(iter(self._cache)))

    def get(self, job_id: str) -> Job | None:
        """Return a job with its latest progress, or None.

        Parameters
        ----------
        job_id : str
            Its identifier.

        Returns
        -------
        Job or None
            The job.
        """
        with self._lock:
            job = self._jobs.get(job_id)
            if job is not None:
                self._drain(job)
            return job

    def cancel(self, job_id: str) -> Job | None:
        """Cancel a running job (its process is killed).

        Parameters
        ----------
        job_id : str
            Its identifier.

        Returns
        -------
        Job or None
            The job.
        """
        with self._lock:
            job = self._jobs.get(job_id)
            if job is not None and job.state == "running":
                job.process.kill()
                job.process.join(timeout=5)
                job.connection.close()
                job.state, job.message = "cancelled", "cancelled"
            return job

    def shutdown(self) -> None:
        """Kill every running job (the server stops)."""
        with self._lock:
            for job in self._jobs.values():
                if job.state == "running" and job.process is not None:
                    job.process.kill()
