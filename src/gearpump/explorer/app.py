"""The explorer's web server (``gearpump serve``): a Tornado application and its JSON API.

Why Tornado and a page of plain HTML and JavaScript, not Panel or Dash: Tornado is already
installed with Dask (no new dependency), starts in a fraction of a second, serves the page
and a small JSON API from one process, and leaves the figures to the package's own
matplotlib code, so the explorer shows exactly what the CLI and the report draw. The page
needs nothing from a network (no CDN): it works on an air-gapped workstation.

The API (every body and answer JSON, every value SI or a pump-file string):

====================================  ========================================================
``GET  /api/state``                   the designs' fields, the pump names, compare on/off
``POST /api/edit``                    ``{design, key, value}``: ``--set`` semantics, validated
``POST /api/preview``                 ``{design}``: derived values, gear pair, kinematics
``POST /api/compare``                 ``{on}``: a second design B, a copy of A
``POST /api/run``                     ``{design, analysis}``: a background job
``GET  /api/job/ID``                  its state, progress and, when done, its result
``POST /api/job/ID/cancel``           kill it
``GET  /download/pump/A``             the edited pump file (TOML with units)
``GET  /download/result/ID``          a job's result (NetCDF)
``GET  /download/report/A``           the design's HTML report
====================================  ========================================================

The server reads the pump file it is started with and nothing else; it writes no file (the
edited design, the results and the report leave as downloads; the LP model's geometry-table
cache, ``$GEARPUMP_CACHE``, is the one exception, as for every command). It binds to
127.0.0.1 unless told otherwise.
"""

from __future__ import annotations

import asyncio
import json
import math
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import tornado.web

from gearpump.errors import InputError
from gearpump.explorer.compute import ANALYSES, preview_payload
from gearpump.explorer.designs import Design
from gearpump.explorer.jobs import Jobs

__all__ = ["STATIC", "ExplorerState", "make_app"]

STATIC = Path(__file__).resolve().parent / "static"


class ExplorerState:
    """The server's state: the designs, the jobs and the preview cache.

    Parameters
    ----------
    design : Design
        The design read from the pump file (design A).
    """

    def __init__(self, design: Design):
        self.designs = {"A": design}
        self.jobs = Jobs()
        self.previews: dict[str, asyncio.Future] = {}
        self.executor = ThreadPoolExecutor(max_workers=1, thread_name_prefix="preview")

    def design(self, name: str) -> Design:
        if name not in self.designs:
            raise tornado.web.HTTPError(404, reason=f"no design {name!r}")
        return self.designs[name]

    def preview(self, name: str):
        """Return the future of a design's preview (computed once per content hash)."""
        from gearpump.studies.study_points import point_key

        pump = self.design(name).pump
        key = point_key(pump, "explorer:preview")
        if key not in self.previews:
            self.previews[key] = asyncio.wrap_future(self.executor.submit(preview_payload, pump))
            while len(self.previews) > 64:
                self.previews.pop(next(iter(self.previews)))
        return self.previews[key]

    def snapshot(self) -> dict:
        return {"designs": {n: {"rows": d.rows(), "name": d.pump.pump.name,
                                "source": Path(d.source).name}
                            for n, d in self.designs.items()},
                "compare": "B" in self.designs, "analyses": list(ANALYSES)}


def _finite(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_finite(v) for v in value]
    return value


class _Handler(tornado.web.RequestHandler):
    @property
    def state(self) -> ExplorerState:
        return self.application.settings["explorer"]

    def body(self) -> dict:
        try:
            data = json.loads(self.request.body or b"{}")
        except ValueError:
            raise tornado.web.HTTPError(400, reason="the body is not JSON") from None
        if not isinstance(data, dict):
            raise tornado.web.HTTPError(400, reason="the body is not a JSON object")
        return data

    def answer(self, data: dict) -> None:
        self.set_header("Content-Type", "application/json")
        self.set_header("Cache-Control", "no-store")
        self.write(json.dumps(_finite(data), allow_nan=False))


class Index(_Handler):
    def get(self):
        self.set_header("Content-Type", "text/html; charset=utf-8")
        self.write((STATIC / "index.html").read_bytes())


class State(_Handler):
    def get(self):
        self.answer(self.state.snapshot())


class Edit(_Handler):
    def post(self):
        data = self.body()
        design = self.state.design(str(data.get("design", "A")))
        result = design.edit(str(data.get("key", "")), str(data.get("value", "")))
        self.answer({"ok": result.ok, "key": result.key, "error": result.error,
                     "error_key": result.error_key, "rows": design.rows(),
                     "name": design.pump.pump.name})


class Preview(_Handler):
    async def post(self):
        name = str(self.body().get("design", "A"))
        self.state.design(name)
        start = time.perf_counter()
        try:
            payload = await asyncio.shield(self.state.preview(name))
        except InputError as exc:
            self.answer({"ok": False, "error": exc.one_line()})
            return
        self.answer({"ok": True, **payload, "server_time_s": time.perf_counter() - start})


class Compare(_Handler):
    def post(self):
        on = bool(self.body().get("on", True))
        if on and "B" not in self.state.designs:
            self.state.designs["B"] = self.state.designs["A"].copy()
        elif not on:
            self.state.designs.pop("B", None)
        self.answer(self.state.snapshot())


def _job_view(job) -> dict:
    view = {"id": job.id, "design": job.design, "analysis": job.analysis, "state": job.state,
            "progress": job.progress, "message": job.message, "cached": job.cached,
            "elapsed_s": time.monotonic() - job.started}
    if job.payload is not None:
        view["result"] = {k: v for k, v in job.payload.items() if k != "netcdf"}
    return view


class Run(_Handler):
    def post(self):
        data = self.body()
        analysis = str(data.get("analysis", ""))
        if analysis not in ANALYSES:
            raise tornado.web.HTTPError(400, reason=f"unknown analysis {analysis!r}")
        design = self.state.design(str(data.get("design", "A")))
        self.answer(_job_view(self.state.jobs.start(str(data.get("design", "A")), analysis,
                                                    design.pump)))


class JobState(_Handler):
    def get(self, job_id):
        job = self.state.jobs.get(job_id)
        if job is None:
            raise tornado.web.HTTPError(404, reason=f"no job {job_id}")
        self.answer(_job_view(job))


class Cancel(_Handler):
    def post(self, job_id):
        job = self.state.jobs.cancel(job_id)
        if job is None:
            raise tornado.web.HTTPError(404, reason=f"no job {job_id}")
        self.answer(_job_view(job))


def _attachment(handler, data: bytes, name: str, kind: str) -> None:
    handler.set_header("Content-Type", kind)
    handler.set_header("Content-Disposition", f'attachment; filename="{name}"')
    handler.write(data)


class DownloadPump(_Handler):
    def get(self, name):
        design = self.state.design(name)
        stem = Path(design.source).stem
        _attachment(self, design.toml().encode(), f"{stem}-{name}.toml", "application/toml")


class DownloadResult(_Handler):
    def get(self, job_id):
        job = self.state.jobs.get(job_id)
        if job is None or job.payload is None:
            raise tornado.web.HTTPError(404, reason=f"job {job_id} has no result")
        _attachment(self, job.payload["netcdf"], f"{job.analysis}-{job.design}.nc",
                    "application/x-netcdf")


class DownloadReport(_Handler):
    async def get(self, name):
        design = self.state.design(name)
        loop = asyncio.get_running_loop()

        def build() -> bytes:
            import gearpump as gp

            return gp.build_report(design.pump).html().encode("utf-8")

        try:
            data = await loop.run_in_executor(self.state.executor, build)
        except AttributeError:
            raise tornado.web.HTTPError(501, reason="this version has no HTML report") from None
        stem = Path(design.source).stem
        _attachment(self, data, f"{stem}-{name}-report.html", "text/html; charset=utf-8")


def make_app(design: Design) -> tornado.web.Application:
    """Return the explorer's Tornado application for one design.

    Parameters
    ----------
    design : Design
        The design read from the pump file.

    Returns
    -------
    tornado.web.Application
        The application (call ``listen`` on it).
    """
    state = ExplorerState(design)
    return tornado.web.Application([
        (r"/", Index),
        (r"/static/(.*)", tornado.web.StaticFileHandler, {"path": str(STATIC)}),
        (r"/api/state", State),
        (r"/api/edit", Edit),
        (r"/api/preview", Preview),
        (r"/api/compare", Compare),
        (r"/api/run", Run),
        (r"/api/job/(job\d+)", JobState),
        (r"/api/job/(job\d+)/cancel", Cancel),
        (r"/download/pump/([AB])", DownloadPump),
        (r"/download/result/(job\d+)", DownloadResult),
        (r"/download/report/([AB])", DownloadReport),
    ], explorer=state, compress_response=True)
