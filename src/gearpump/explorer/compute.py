"""What the explorer computes for a design: the quick preview and the analyses run on demand.

Every function takes a validated pump and returns a *payload*: plain data the page shows
(``summary`` rows of name / value / unit, ``figures`` as base64 PNG, and the result as NetCDF
bytes for the download). The analyses are the package's own (the facade's ``gp.run_*``), so
the explorer shows what the CLI computes, with the same figures.
"""

from __future__ import annotations

import base64
import io
import math
import tempfile
import time
from pathlib import Path

import numpy as np

from gearpump.config.schema import PumpInput
from gearpump.report.units import summary_unit

__all__ = ["ANALYSES", "PREVIEW_STEP", "analysis_payload", "preview_payload", "summary_rows"]

#: analyses run on demand (the preview runs on every valid edit)
ANALYSES = ("modal", "dynamics", "lp", "loads")

#: coarsest driving-gear step of the preview [rad]: the pump's own step when it is coarser
#: (the displacement at 2 deg is within 3e-4 of the one at 0.1 deg for the Table 6 pump)
PREVIEW_STEP = math.radians(2.0)

#: speeds of the quick dynamics sweep, as fractions of the pump's speed [-]
SWEEP_FRACTIONS = (0.25, 0.5, 0.75, 1.0, 1.25, 1.5)



def _png(fig, dpi: int = 80) -> str:
    buffer = io.BytesIO()
    # the figures lay themselves out; zlib level 1: a third of the encoding time, files ~20 %
    # larger, which a local page does not feel
    fig.savefig(buffer, format="png", dpi=dpi, pil_kwargs={"compress_level": 1})
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def summary_rows(summary: dict, limit: int = 40) -> list[dict]:
    """Return the scalar numbers of a summary as display rows, SI converted by their suffix.

    Parameters
    ----------
    summary : dict
        A result's ``summary()``.
    limit : int
        Most rows.

    Returns
    -------
    list of dict
        ``{"name", "value", "unit", "si"}``: the display value and unit, and the SI value.
    """
    rows = []
    for name, value in summary.items():
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            continue
        if not math.isfinite(float(value)):
            continue
        _, unit, scale = summary_unit(name)          # the report's display units
        rows.append({"name": name, "value": f"{float(value) * scale:.6g}", "unit": unit,
                     "si": float(value)})
        if len(rows) >= limit:
            break
    return rows


def _netcdf(result) -> bytes:
    with tempfile.TemporaryDirectory(prefix="gearpump-explorer-") as folder:
        path = Path(folder) / "result.nc"
        result.save(path)
        return path.read_bytes()


#: the gear-pair drawings already rendered, by :func:`_pair_key`
_PAIR_PNGS: dict[str, str] = {}


def _pair_key(pump: PumpInput) -> str:
    """What the transverse drawing of the pair depends on: the gears but their facewidth
    (the section is the same for any facewidth), and the bore clearance drawn round them."""
    import hashlib
    import json

    gears = pump.gears.model_dump(mode="json", exclude={"facewidth"})
    return hashlib.sha256(json.dumps([gears, list(pump.casing.radial_clearance)],
                                     sort_keys=True).encode()).hexdigest()


def preview_payload(pump: PumpInput) -> dict:
    """Return the preview of a design: derived values, the gear pair and its kinematics.

    Computed at the pump's angular step or :data:`PREVIEW_STEP`, whichever is coarser, so
    that it follows an edit within about a second.

    Parameters
    ----------
    pump : PumpInput
        The validated design.

    Returns
    -------
    dict
        ``displacement_cm3_per_rev``, ``summary`` rows, ``warnings``, ``figures`` and the
        preview's ``wall_time_s``.
    """
    import gearpump as gp

    start = time.perf_counter()
    step = max(pump.kinematics.angular_step, PREVIEW_STEP)
    coarse = pump.replace({"kinematics.angular_step": step}) \
        if step != pump.kinematics.angular_step else pump
    check = gp.check_pump(coarse).to_dict()
    geometry = gp.run_geometry(coarse)
    drawing = _pair_key(pump)
    if drawing not in _PAIR_PNGS:
        _PAIR_PNGS[drawing] = _png(geometry.plot())
        while len(_PAIR_PNGS) > 32:
            _PAIR_PNGS.pop(next(iter(_PAIR_PNGS)))
    figures = [{"id": "pair", "title": "gear pair", "png": _PAIR_PNGS[drawing]},
               {"id": "kinematics", "title": "tooth-space volumes and kinematic flow",
                "png": _png(geometry.kinematics.plot())}]
    summary = geometry.summary()
    displacement = summary.get("displacement_m3_per_rev",
                               check.get("displacement_m3_per_rev", float("nan")))
    return {"displacement_cm3_per_rev": float(displacement) * 1e6,
            "summary": summary_rows(summary), "warnings": list(check.get("warnings", [])),
            "figures": figures, "step_deg": math.degrees(step),
            "wall_time_s": time.perf_counter() - start}


def analysis_payload(analysis: str, pump: PumpInput, report=lambda fraction, text: None) -> dict:
    """Run one on-demand analysis and return what the page shows of it.

    Parameters
    ----------
    analysis : str
        One of :data:`ANALYSES`.
    pump : PumpInput
        The validated design.
    report : callable
        ``report(fraction, text)``: progress in [0, 1] and what is being done.

    Returns
    -------
    dict
        ``analysis``, ``summary`` rows, ``figures`` (base64 PNG), ``netcdf`` (bytes) and
        ``wall_time_s``.
    """
    import gearpump as gp

    start = time.perf_counter()
    figures = []
    if analysis == "modal":
        report(0.1, "modes and the Campbell diagram")
        result = gp.run_modal(pump)
        figures = [{"id": "modes", "title": "mode shapes", "png": _png(result.plot_modes())},
                   {"id": "campbell", "title": "Campbell diagram",
                    "png": _png(result.plot_campbell())}]
    elif analysis == "dynamics":
        speed_rpm = pump.operating.speed * 30.0 / math.pi
        speeds = np.array([f * speed_rpm for f in SWEEP_FRACTIONS])
        report(0.05, f"forced response at {len(speeds)} speeds")
        result = gp.run_dynamics(pump, speeds_rpm=speeds)
        figures = [{"id": f"sweep{i}", "title": title, "png": _png(fig)}
                   for i, (fig, title) in enumerate(zip(result.figures(),
                                                        ("mesh-force RMS", "bearing-force RMS")))]
    elif analysis in ("lp", "loads"):
        report(0.05, "LP model: geometry tables and the periodic solution")
        lp = gp.run_lp(pump)
        result = lp
        figures = [{"id": "pressures", "title": "tooth-space pressures and delivery ripple",
                    "png": _png(lp.plot())}]
        if lp.budget():
            figures.append({"id": "budget", "title": "loss budget",
                            "png": _png(lp.budget_figure())})
        if analysis == "loads":
            report(0.8, "pressure loads (CM)")
            result = gp.run_loads(lp, method="CM")
            figures = [{"id": "loads", "title": "pressure force and torque (CM)",
                        "png": _png(result.plot())}] + figures[:1]
    else:
        raise ValueError(f"unknown analysis {analysis!r}")
    report(0.95, "figures and the NetCDF file")
    return {"analysis": analysis, "summary": summary_rows(result.summary()),
            "figures": figures, "netcdf": _netcdf(result),
            "wall_time_s": time.perf_counter() - start}
