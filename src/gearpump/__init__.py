"""gearpump: an open-source workbench for the performance of external gear pumps.

Layers (imports point downwards only)::

    config/      pump-file schema, unit parsing (the edge: units live only here)
    geometry/    involute + trochoid flanks, gear pair, path of contact
    kinematics/  tooth-space volumes, kinematic flow, trapped volume, flank distance
    results/     result objects that save / load / plot themselves (one protocol)
    api.py       the Python API exported here
    cli/         one module per subcommand, a thin layer over api.py

Everything below ``config`` works in SI units on plain floats and numpy arrays.

Python API (the same analyses as the ``gearpump`` command, see :mod:`gearpump.api`)::

    import gearpump as gp
    pump = gp.load_pump("examples/ch3_table6.toml")
    lp = gp.run_lp(pump.replace({"operating.speed": "1500 rpm"}))
    loads = gp.run_loads(lp, method="CM")
    fig = lp.plot()

The names below are imported on first use, so ``import gearpump`` stays fast.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from gearpump._version import __version__  # noqa: E402  (the one place: _version.py)

#: public name -> module that defines it (imported lazily by ``__getattr__``)
_EXPORTS = {
    **dict.fromkeys(("load_pump", "check_pump", "run_geometry", "run_lp", "run_loads",
                     "run_micromotion", "run_modal", "run_dynamics", "run_bearing",
                     "run_validation", "fit_drag", "load_result", "run_efficiency", "run_map",
                     "run_cavitation_sweep", "detect_cavitation", "synthesize_campaign"),
                    "gearpump.api"),
    **dict.fromkeys(("load_study", "run_study", "study_status", "collect_study",
                     "optimise_study", "write_best_pumps"), "gearpump.api_study"),
    "build_report": "gearpump.api_report",
    "ReportDocument": "gearpump.report.build",
    "StudyResult": "gearpump.results.study",
    "OptimisationResult": "gearpump.results.study",
    "PumpInput": "gearpump.config.schema",
    "InputError": "gearpump.errors",
    "ConvergenceError": "gearpump.errors",
    "BudgetError": "gearpump.errors",
    "GeometryResult": "gearpump.results.geometry",
    "KinematicsResult": "gearpump.results.kinematics",
    "ModalResult": "gearpump.results.dynamics",
    "SweepResult": "gearpump.results.dynamics",
    "LPResult": "gearpump.results.lp",
    "LoadsResult": "gearpump.results.loads",
    "MicromotionResult": "gearpump.results.micromotion",
    "BearingResult": "gearpump.results.bearing",
    "ValidationResult": "gearpump.results.validation",
    "DragFitResult": "gearpump.results.drag",
    "EfficiencyMapResult": "gearpump.results.efficiency_map",
    "CavitationSweepResult": "gearpump.results.cavitation",
    "CavitationDetectionResult": "gearpump.results.detection",
}
__all__ = [
    "__version__", "load_pump", "check_pump", "run_geometry", "run_lp", "run_loads",
    "run_micromotion", "run_modal", "run_dynamics", "run_bearing", "run_validation", "fit_drag",
    "load_result", "PumpInput", "InputError", "ConvergenceError", "BudgetError",
    "GeometryResult", "KinematicsResult", "ModalResult", "SweepResult", "LPResult",
    "LoadsResult", "MicromotionResult", "BearingResult", "ValidationResult", "DragFitResult",
    "run_efficiency", "run_map", "EfficiencyMapResult", "run_cavitation_sweep",
    "CavitationSweepResult", "detect_cavitation", "synthesize_campaign",
    "CavitationDetectionResult", "load_study", "run_study", "study_status", "collect_study",
    "optimise_study", "write_best_pumps", "StudyResult", "OptimisationResult", "build_report",
    "ReportDocument",
]

if TYPE_CHECKING:
    from gearpump.api import (
        check_pump,
        detect_cavitation,
        fit_drag,
        load_pump,
        load_result,
        run_bearing,
        run_cavitation_sweep,
        run_dynamics,
        run_efficiency,
        run_geometry,
        run_loads,
        run_lp,
        run_map,
        run_micromotion,
        run_modal,
        run_validation,
        synthesize_campaign,
    )
    from gearpump.api_report import build_report
    from gearpump.api_study import (
        collect_study,
        load_study,
        optimise_study,
        run_study,
        study_status,
        write_best_pumps,
    )
    from gearpump.config.schema import PumpInput
    from gearpump.errors import BudgetError, ConvergenceError, InputError
    from gearpump.report.build import ReportDocument
    from gearpump.results.bearing import BearingResult
    from gearpump.results.cavitation import CavitationSweepResult
    from gearpump.results.detection import CavitationDetectionResult
    from gearpump.results.drag import DragFitResult
    from gearpump.results.dynamics import ModalResult, SweepResult
    from gearpump.results.efficiency_map import EfficiencyMapResult
    from gearpump.results.geometry import GeometryResult
    from gearpump.results.kinematics import KinematicsResult
    from gearpump.results.loads import LoadsResult
    from gearpump.results.lp import LPResult
    from gearpump.results.micromotion import MicromotionResult
    from gearpump.results.study import OptimisationResult, StudyResult
    from gearpump.results.validation import ValidationResult


def __getattr__(name: str):
    """Import a public name of :data:`__all__` on first use (PEP 562)."""
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'gearpump' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))

from gearpump.jit_cache import ensure_numba_cache as _ensure_numba_cache  # noqa: E402

_ensure_numba_cache()
