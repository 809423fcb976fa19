"""The report in the Python API: :func:`build_report` (``gearpump report``, issue 15 item 1)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from gearpump.config.schema import PumpInput
    from gearpump.report.build import ReportDocument


def build_report(pump: PumpInput, analyses: Sequence[str] | None = None, study=None,
                 progress: bool = False, command: str = "") -> ReportDocument:
    """Run analyses on a pump and gather a self-contained HTML report.

    Parameters
    ----------
    pump : PumpInput
        The validated pump.
    analyses : sequence of str, optional
        Among ``geometry, modal, dynamics, lp, loads, map``; default ``geometry, lp, loads``
        (and ``modal`` when the pump's ``[dynamics]`` section builds the model).
    study : StudyInput or str or Path, optional
        A study whose collected result (its done points; nothing is run) gets a section.
    progress : bool
        Print each analysis's name on stderr as it starts.
    command : str
        The command shown in the report's header.

    Returns
    -------
    ReportDocument
        ``.html()`` gives the page, ``.save(path)`` writes it atomically; a failed analysis is
        an error box in its section.

    Raises
    ------
    InputError
        On an unknown analysis name.
    """
    from gearpump.report.build import build_report as build

    if study is not None:
        from gearpump.api_study import load_study

        study = load_study(study)
    return build(pump, analyses=analyses, study=study, progress=progress, command=command)


__all__ = ["build_report"]
