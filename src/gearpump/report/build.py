"""Running the analyses of a report and gathering its figures and tables (issue 15 item 1).

Everything here is above the results layer: the analyses run through the same study-layer
functions the Python API wraps (:mod:`gearpump.studies`), so a report shows the numbers that
``gearpump lp --json`` and friends print. A failing analysis becomes an error box in its
section; the report is still built.
"""

from __future__ import annotations

import datetime
import io
import math
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from gearpump._version import __version__
from gearpump.errors import BudgetError, InputError
from gearpump.report.units import convert, format_number, input_unit, summary_table, summary_unit

#: every analysis a report can show, in the order of its sections
ANALYSES = ("geometry", "modal", "dynamics", "lp", "loads", "map")
#: the analyses of a report when none are named (``modal`` added when the pump has [dynamics])
DEFAULT_ANALYSES = ("geometry", "lp", "loads")
#: speeds [rpm] of the report's dynamics sweep and Campbell diagram
REPORT_SPEEDS_RPM = tuple(np.linspace(500.0, 6000.0, 12))
#: speed factors and gauge-pressure factors of the report's efficiency map (x the pump's own)
MAP_SPEED_FACTORS = (0.5, 1.0, 1.5)
MAP_PRESSURE_FACTORS = (0.5, 1.0, 1.5)

#: the thesis equations and literature each model rests on (docs/<topic>.md, "Sources")
CITATIONS = {
    "geometry": [
        "Battarra, thesis ch. 3 §3.2: gear-pair geometry, path of contact (docs/geometry.md)",
        "ISO 21771:2007, cylindrical involute gears and gear pairs: concepts and geometry",
        "Litvin & Fuentes 2004, Gear Geometry and Applied Theory, ch. 10 (root fillet envelope)",
        "Ivantysyn & Ivantysynova 2001, Hydrostatic Pumps and Motors, §4.2 (closed-form flow, "
        "docs/kinematics.md §4); thesis Figs 25-26 (flank distance)",
    ],
    "modal": [
        "Battarra, thesis ch. 2 §2.4: 6-DOF linearised model, mesh and bearing stiffness "
        "(docs/dynamics.md §1, §4)",
        "Friswell et al. 2010, Dynamics of Rotating Machines, §5.5.2 (bearing K and C, "
        "docs/bearings.md)",
    ],
    "dynamics": [
        "Battarra, thesis ch. 2 §2.3-2.4.2: analytical pressure loads and the nonlinear "
        "forced response, thesis Table 2 (docs/dynamics.md)",
        "Ocvirk 1952; Hamrock 2004, Fundamentals of Fluid Film Lubrication, ch. 10 "
        "(short journal bearings, docs/bearings.md)",
    ],
    "lp": [
        "Battarra, thesis ch. 3 §3.2-3.7: control volumes, connections, orifice laws and the "
        "periodic solution of the LP model (docs/lp-model.md)",
        "Vacca et al. 2010 (minimum-distance mesh convention, thesis §3.2); Merritt 1967, "
        "Hydraulic Control Systems (sharp-edged orifices, C_d 0.6-0.7)",
        "ISO 4409:2019 and ISO 8426:2008: volumetric, hydro-mechanical and overall "
        "efficiency, derived displacement (docs/efficiency.md, docs/torque.md)",
        "Raimondi & Boyd 1958; Hamrock 2004 §10.4: bushing friction torque (docs/torque.md)",
    ],
    "loads": [
        "Battarra, thesis ch. 3 §3.4: pressure-load methods CM, PM1 (its ref. [17]) and PM2; "
        "normalisation, thesis Eqns 68-69 (docs/loads.md)",
        "Helical thrust and tilting torque derived in docs/loads.md §3 (thesis §3.5 is "
        "missing from the text)",
    ],
    "map": [
        "ISO 4409:2019: steady-state performance of positive-displacement pumps "
        "(docs/efficiency.md)",
        "Frosina et al. 2017: measured eta_hm of a 44 cm^3/rev pump at the same grid "
        "(docs/torque.md, REAL-PUMPS.md)",
    ],
}

TITLES = {"geometry": "Geometry and kinematics", "modal": "Modes and Campbell diagram",
          "dynamics": "Dynamics sweep (Chapter 2)", "lp": "LP fluid model",
          "loads": "Pressure loads (CM)", "map": "Efficiency map", "study": "Study"}


@dataclass
class Section:
    """One section of the report: its figures (PNG bytes), tables, sources, error or notes."""

    id: str
    title: str
    figures: list[tuple[str, bytes]] = field(default_factory=list)
    tables: list[tuple[str, list[tuple[str, str, str]]]] = field(default_factory=list)
    sources: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    error: str | None = None
    wall_time_s: float = 0.0


@dataclass
class ReportDocument:
    """Everything the HTML report shows, before rendering (:meth:`html`, :meth:`save`)."""

    pump_name: str
    version: str
    pump_hash: str
    generated: str
    command: str
    inputs: list[tuple[str, list[tuple[str, str, str]]]]
    check: dict
    sections: list[Section]
    wall_time_s: float = 0.0

    @property
    def figure_count(self) -> int:
        """Figures in all sections [-]."""
        return sum(len(s.figures) for s in self.sections)

    def html(self) -> str:
        """Render the report to one self-contained HTML string."""
        from gearpump.report.html import render

        return render(self)

    def save(self, path) -> Path:
        """Write :meth:`html` to ``path`` atomically and return the path."""
        from gearpump.results.io import write_text_atomic

        path = Path(path)
        write_text_atomic(path, self.html())
        return path


def figure_png(fig, dpi: int = 90) -> bytes:
    """Render a matplotlib Figure to PNG bytes (nothing written to disk)."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=dpi)
    return buffer.getvalue()


def pump_hash(pump) -> str:
    """SHA-256 of the resolved pump: the study store's content hash with analysis "report".

    :func:`gearpump.studies.study_points.point_key`: every input in SI, the package version;
    not the file's path, name or description.
    """
    from gearpump.studies.study_points import point_key

    return point_key(pump, "report")


def _rows(model, location: tuple, root) -> list[tuple[str, str, str]]:
    """Key / value / unit rows of a section of the pump (sub-tables inline, dotted keys)."""
    from pydantic import BaseModel

    rows = []
    for name in type(model).model_fields:
        value = getattr(model, name)
        here = (*location, name)
        key = ".".join(here[1:])
        if isinstance(value, BaseModel):
            rows += _rows(value, here, root)
            continue
        if isinstance(value, tuple) and value and isinstance(value[0], BaseModel):
            for i, item in enumerate(value):
                rows += [(f"{name}[{i}].{k}", v, u) for k, v, u in _rows(item, (*here, i), root)]
            continue
        unit = input_unit(here, value, root) if value is not None else None
        if value is None:
            rows.append((key, "not set", ""))
        elif unit is not None:
            rows.append((key, format_number(convert(value, unit[1])), unit[0]))
        else:
            rows.append((key, format_number(value), "-"))
    return rows


def input_tables(pump) -> list[tuple[str, list[tuple[str, str, str]]]]:
    """One key / value / display-unit table per pump-file section (from the SI PumpInput)."""
    from pydantic import BaseModel

    tables = []
    for name in type(pump).model_fields:
        value = getattr(pump, name)
        if isinstance(value, BaseModel):
            tables.append((name, _rows(value, (name,), type(pump))))
    return tables


class _Runner:
    """Run the analyses in order, keeping the LP solution for the loads."""

    def __init__(self, pump, workers: int):
        self.pump = pump
        self.workers = workers
        self.lp_result = None

    def geometry(self, section: Section) -> None:
        from gearpump.studies.geometry import run_geometry

        result = run_geometry(self.pump)
        section.figures += [("gear pair at the driving-gear angle 0", figure_png(result.plot())),
                            ("tooth-space volumes, kinematic flow and trapped volume against "
                             "the angle", figure_png(result.kinematics.plot()))]
        section.tables.append(("key results", summary_table(result.summary())))
        section.notes += [f"warning: {w}" for w in result.warnings]

    def _lp(self):
        if self.lp_result is None:
            from gearpump.studies.efficiency import add_efficiency
            from gearpump.studies.lp import run_lp

            self.lp_result = add_efficiency(run_lp(self.pump, use_cache=True,
                                                   workers=self.workers))
        return self.lp_result

    def lp(self, section: Section) -> None:
        result = self._lp()
        section.figures.append(("tooth-space pressures of both gears and the delivery ripple "
                                "with its spectrum", figure_png(result.plot())))
        if result.budget():
            section.figures.append(("loss budget in percent of the ideal flow",
                                    figure_png(result.budget_figure())))
        section.tables.append(("key results", summary_table(result.summary())))

    def loads(self, section: Section) -> None:
        from gearpump.loads.pressure_methods import gear_loads
        from gearpump.results.loads import LoadsResult
        from gearpump.studies.inputs import gear_pair

        lp = self._lp()
        pair = gear_pair(self.pump.gears)
        result = LoadsResult.from_loads(gear_loads(lp.solution, pair, "CM",
                                                   self.pump.lp.hydromechanical_efficiency),
                                        lp.solution, pair, self.pump)
        section.figures.append(("force magnitude, direction and torque of both gears over a "
                                "mesh cycle", figure_png(result.plot())))
        section.tables.append(("key results", summary_table(result.summary(), limit=2)))

    def _needs_dynamics(self) -> None:
        if getattr(self.pump, "dynamics", None) is None:
            raise InputError("dynamics", "<missing>", "the pump has no [dynamics] section")

    def modal(self, section: Section) -> None:
        from gearpump.studies.dynamics import run_modal

        self._needs_dynamics()
        result = run_modal(self.pump, speeds_rpm=np.array(REPORT_SPEEDS_RPM))
        section.figures += [("mode shapes", figure_png(result.plot_modes())),
                            ("Campbell diagram", figure_png(result.plot_campbell()))]
        section.tables.append(("key results", summary_table(result.summary(), limit=6)))

    def dynamics(self, section: Section) -> None:
        from gearpump.studies.dynamics import run_sweep

        self._needs_dynamics()
        op = self.pump.operating
        result = run_sweep(self.pump, np.array(REPORT_SPEEDS_RPM), np.array([op.outlet_pressure]))
        names = ("mesh-force RMS against speed", "bearing-force RMS against speed")
        for i, fig in enumerate(result.figures()):
            section.figures.append((names[i] if i < len(names) else f"sweep figure {i + 1}",
                                    figure_png(fig)))
        section.tables.append(("key results", summary_table(result.summary())))

    def map(self, section: Section) -> None:
        from gearpump.studies.efficiency import run_map

        op = self.pump.operating
        speeds = np.array([f * op.speed * 30.0 / math.pi for f in MAP_SPEED_FACTORS])
        dp = op.outlet_pressure - op.inlet_pressure
        outlet = op.inlet_pressure + np.array([f * dp for f in MAP_PRESSURE_FACTORS])
        result = run_map(self.pump, speeds, outlet, None, workers=self.workers)
        section.figures.append(("overall efficiency over speed x pressure, eta_v and eta_hm "
                                "against pressure", figure_png(result.plot())))
        section.tables.append(("key results", summary_table(result.summary())))
        section.notes.append(f"{len(speeds)} speeds x {len(outlet)} pressures around the "
                             "operating point")


def dynamics_works(pump) -> bool:
    """Whether the pump's ``[dynamics]`` section builds the Chapter 2 model (for the default)."""
    from gearpump.studies.dynamics import build_model

    if getattr(pump, "dynamics", None) is None:
        return False
    try:
        build_model(pump)
    except (InputError, ValueError, ArithmeticError):
        return False
    return True


def check_analyses(analyses) -> tuple[str, ...]:
    """Refuse an unknown analysis name (the standing one-line refusal)."""
    names = tuple(a.strip() for a in analyses)
    for name in names:
        if name not in ANALYSES:
            raise InputError("analyses", name, f"must be among {', '.join(ANALYSES)}")
    if not names:
        raise InputError("analyses", "", "names no analysis")
    return tuple(dict.fromkeys(names))


def _study_section(study) -> Section:
    """The study's counts (always) and, when a point is done, its collected table and figures."""
    from gearpump.studies.study import collect_study, study_status

    section = Section("section-study", f"{TITLES['study']}: {study.name} ({study.analysis})",
                      sources=["docs/studies.md: the store, Monte Carlo quantiles, Sobol' and "
                               "Morris indices"])
    status = study_status(study)
    section.tables.append(("points", [("points", str(status.total), "-"),
                                      ("done", str(status.done), "-"),
                                      ("failed", str(status.failed), "-"),
                                      ("missing", str(status.missing), "-")]))
    if status.missing:
        section.notes.append(f"{status.missing} of {status.total} points are missing (not run "
                             "by the report; gearpump study run computes them)")
    for label, error in status.errors[:5]:
        section.notes.append(f"failed: {label}: {error}")
    if not status.done:
        return section
    result = collect_study(study)
    rows = []
    for name, entry in result.summary().get("outputs", {}).items():
        label, unit, factor = summary_unit(name)
        for stat in ("mean", "min", "max"):
            if stat in entry:
                rows.append((f"{label} {stat}", format_number(convert(entry[stat], factor)), unit))
    if rows:
        section.tables.append(("outputs of the done points", rows))
    for stem, fig in result.figures().items():
        section.figures.append((f"study figure {stem.replace('_', ' ')}", figure_png(fig)))
    return section


def build_report(pump, analyses=None, study=None, progress: bool = False, command: str = "",
                 workers: int = 1) -> ReportDocument:
    """Run ``analyses`` on ``pump`` and gather the report's inputs, figures and tables.

    Parameters
    ----------
    pump : PumpInput
        The validated pump.
    analyses : sequence of str, optional
        Among :data:`ANALYSES`; default :data:`DEFAULT_ANALYSES`, with ``modal`` when the pump
        has a ``[dynamics]`` section that builds the model (:func:`dynamics_works`).
    study : StudyInput, optional
        A study whose collected result (done points only; nothing is run) gets a section.
    progress : bool
        Print each analysis's name on stderr as it starts.
    command : str
        The command line shown in the header.
    workers : int
        Processes for the LP geometry tables and the map.

    Returns
    -------
    ReportDocument
        Render with ``.html()`` or write with ``.save(path)``.
    """
    from gearpump.studies.geometry import check_pump
    from gearpump.studies.inputs import PUMP_KEYS, edge_keys

    start = time.perf_counter()
    if analyses is None:
        analyses = DEFAULT_ANALYSES + (("modal",) if dynamics_works(pump) else ())
    names = check_analyses(analyses)
    ordered = [a for a in ANALYSES if a in names]
    with edge_keys(PUMP_KEYS):
        checked = check_pump(pump).to_dict()
    runner = _Runner(pump, workers)
    sections = []
    for name in ordered:
        section = Section(f"section-{name}", TITLES[name], sources=list(CITATIONS[name]))
        if progress:
            print(f"report: {name} ...", file=sys.stderr)
        t0 = time.perf_counter()
        try:
            with edge_keys(PUMP_KEYS):
                getattr(runner, name)(section)
        except BudgetError:
            raise                        # --max-time: the standing refusal, not a box
        except InputError as exc:
            name = "" if type(exc) is InputError else f"{type(exc).__name__}: "
            section.error = name + exc.one_line()
        except Exception as exc:  # noqa: BLE001 - a failed analysis is shown, not raised
            section.error = f"{type(exc).__name__}: {exc}"
        section.wall_time_s = time.perf_counter() - t0
        sections.append(section)
    if study is not None:
        try:
            sections.append(_study_section(study))
        except InputError as exc:
            sections.append(Section("section-study", TITLES["study"], error=exc.one_line()))
    generated = datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M:%S UTC")
    return ReportDocument(pump.pump.name, __version__, pump_hash(pump), generated, command,
                          input_tables(pump), checked, sections, time.perf_counter() - start)


__all__ = ["ANALYSES", "CITATIONS", "DEFAULT_ANALYSES", "ReportDocument", "Section",
           "build_report", "figure_png", "input_tables", "pump_hash"]
