"""Rendering a :class:`~gearpump.report.build.ReportDocument` to one self-contained HTML page.

Inline CSS, figures as ``data:image/png;base64`` URIs, no script and no remote resource; every
text from the pump file or a result goes through :func:`html.escape`.
"""

from __future__ import annotations

import base64
from html import escape

_CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",sans-serif;margin:2em auto;max-width:70em;
color:#222;line-height:1.4;padding:0 1em}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;
margin-top:2em}table{border-collapse:collapse;margin:.5em 0 1em}td,th{border:1px solid #ddd;
padding:.2em .6em;text-align:left;font-size:.9em}th{background:#f4f4f4}td.num{text-align:right;
font-variant-numeric:tabular-nums}img.figure{max-width:100%;height:auto;display:block;
margin:.5em 0;border:1px solid #eee}.error{border:2px solid #c00;background:#fee;padding:.6em;
margin:.5em 0}.warning{border-left:4px solid #e90;background:#fff8e8;padding:.3em .6em;
margin:.3em 0}.note{color:#555}.meta td{border:none;padding:.1em .6em .1em 0}
details{margin:.3em 0}code{font-size:.9em}
"""


def _table(rows, header=("key", "value", "unit")) -> str:
    head = "".join(f"<th>{escape(h)}</th>" for h in header)
    cells = ('<td class="num">' if i == 1 else "<td>" for i in range(3))
    starts = tuple(cells)
    body = "".join("<tr>" + "".join(f"{starts[min(i, 2)]}{escape(str(c))}</td>"
                                    for i, c in enumerate(row)) + "</tr>" for row in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _img(alt: str, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    return f'<img class="figure" alt="{escape(alt)}" src="data:image/png;base64,{data}">'


def _derived_rows(check: dict) -> list[tuple[str, str, str]]:
    from gearpump.report.units import summary_table

    return summary_table({k: v for k, v in check.items() if k not in ("warnings", "source")})


def _section(section) -> str:
    parts = [f'<section id="{escape(section.id)}">', f"<h2>{escape(section.title)}</h2>"]
    if section.error:
        parts.append(f'<div class="error"><strong>This analysis failed:</strong> '
                     f"{escape(section.error)}</div>")
    for note in section.notes:
        css = "warning" if note.startswith("warning:") else "note"
        parts.append(f'<p class="{css}">{escape(note)}</p>')
    for alt, png in section.figures:
        parts.append(_img(alt, png))
    for caption, rows in section.tables:
        parts.append(f"<h3>{escape(caption.capitalize())}</h3>" + _table(
            rows, ("quantity", "value", "unit")))
    if section.sources:
        parts.append("<h3>Sources</h3><ul>" + "".join(
            f"<li>{escape(s)}</li>" for s in section.sources) + "</ul>")
    if not section.error and section.wall_time_s:
        parts.append(f'<p class="note">computed in {section.wall_time_s:.2f} s</p>')
    parts.append("</section>")
    return "\n".join(parts)


def render(doc) -> str:
    """Return the report as one HTML document (UTF-8 text).

    Parameters
    ----------
    doc : ReportDocument
        What to show.

    Returns
    -------
    str
        The page: header, inputs, derived values and warnings, one section per analysis.
    """
    title = f"gearpump report: {doc.pump_name}"
    meta = [("pump", doc.pump_name), ("gearpump version", doc.version),
            ("pump hash (SHA-256 of the resolved pump, study-store key)", doc.pump_hash),
            ("command", doc.command or "(Python API)")]
    rows = "".join(f"<tr><td>{escape(k)}</td><td><code>{escape(v)}</code></td></tr>"
                   for k, v in meta)
    rows += (f'<tr><td>generated</td><td id="generated">{escape(doc.generated)}</td></tr>')
    parts = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
             f"<title>{escape(title)}</title>", f"<style>{_CSS}</style>", "</head>", "<body>",
             f"<h1>{escape(title)}</h1>", f'<table class="meta" id="header">{rows}</table>']
    nav = [("section-inputs", "Inputs"), ("section-derived", "Derived values and warnings")]
    nav += [(s.id, s.title) for s in doc.sections]
    parts.append("<nav><ul>" + "".join(f'<li><a href="#{escape(i)}">{escape(t)}</a></li>'
                                       for i, t in nav) + "</ul></nav>")
    parts.append('<section id="section-inputs"><h2>Inputs</h2>'
                 '<p class="note">The validated pump file, shown in display units from its SI '
                 "values.</p>")
    for name, table in doc.inputs:
        parts.append(f'<h3 id="inputs-{escape(name)}">[{escape(name)}]</h3>' + _table(table))
    parts.append("</section>")
    parts.append('<section id="section-derived"><h2>Derived values and warnings</h2>')
    warnings = doc.check.get("warnings", [])
    parts += [f'<p class="warning">warning: {escape(str(w))}</p>' for w in warnings]
    if not warnings:
        parts.append('<p class="note">no warnings</p>')
    parts.append(_table(_derived_rows(doc.check), ("quantity", "value", "unit")))
    parts.append("</section>")
    parts += [_section(s) for s in doc.sections]
    parts += [f'<p class="note">{doc.figure_count} figures; built in {doc.wall_time_s:.1f} s.'
              "</p>", "</body>", "</html>"]
    return "\n".join(parts) + "\n"


__all__ = ["render"]
