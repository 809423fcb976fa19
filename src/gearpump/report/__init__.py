"""The self-contained HTML report (``gearpump report``, issue 15 item 1).

:func:`~gearpump.report.build.build_report` runs the analyses and gathers figures (PNG bytes)
and tables into a :class:`~gearpump.report.build.ReportDocument`; :mod:`gearpump.report.html`
renders it to one HTML file with inline CSS and base64 images (no script, no network).
"""

from gearpump.report.build import ANALYSES, CITATIONS, DEFAULT_ANALYSES, ReportDocument, build_report

__all__ = ["ANALYSES", "CITATIONS", "DEFAULT_ANALYSES", "ReportDocument", "build_report"]
