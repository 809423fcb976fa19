"""MkDocs hook: render each tutorial, a jupytext percent script, as a page of the site.

``# %% [markdown]`` cells become Markdown (their ``# `` prefix dropped), code cells become
Python code blocks. By default nothing is executed: ``tests/integration/test_docs.py`` runs every
tutorial (so CI executes them once) and then builds the site, which stays fast. With
``GEARPUMP_DOCS_EXECUTE=1`` the build also executes each script, cell by cell in one namespace,
and puts under each code cell what it printed and the figures it made (PNG files beside the
page): the site to publish. The script stays on the site too, for download.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import PurePosixPath

from mkdocs.structure.files import File, Files

CELL = re.compile(r"^# %%(?P<kind>.*)$")
EXECUTE_ENV = "GEARPUMP_DOCS_EXECUTE"


def split_cells(text: str) -> list[tuple[str, str]]:
    """Return the ``(kind, source)`` cells of a percent script; kind is markdown or code."""
    cells: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        match = CELL.match(line)
        if match:
            cells.append(("markdown" if "[markdown]" in match["kind"] else "code", []))
        elif cells:
            cells[-1][1].append(line)
    out = []
    for kind, lines in cells:
        if kind == "markdown":
            source = "\n".join(line[2:] if line.startswith("# ") else line.lstrip("#")
                               for line in lines).strip()
        else:
            source = "\n".join(lines).strip()
        if source:
            out.append((kind, source))
    return out


class CellRunner:
    """Executes code cells in one namespace; collects their printed text and new figures."""

    def __init__(self, script_name: str):
        import matplotlib

        matplotlib.use("Agg")          # a build tool, not the library: no window opens here
        self.script_name = script_name
        self.namespace: dict = {"__name__": "__main__"}
        self.seen: set[int] = set()
        self.images: dict[str, bytes] = {}

    def run(self, source: str, index: int) -> tuple[str, list[str]]:
        """Execute one cell; return what it printed and the names of its figure files."""
        import matplotlib.pyplot as plt
        from matplotlib.figure import Figure

        printed = io.StringIO()
        with contextlib.redirect_stdout(printed):
            exec(compile(source, f"{self.script_name} (cell {index})", "exec"), self.namespace)
        figures = [plt.figure(n) for n in plt.get_fignums()]
        figures += [v for v in self.namespace.values() if isinstance(v, Figure)]
        names = []
        for fig in figures:
            if id(fig) in self.seen:
                continue
            self.seen.add(id(fig))
            png = io.BytesIO()
            fig.savefig(png, format="png", dpi=80, bbox_inches="tight")
            name = f"{PurePosixPath(self.script_name).stem}_{len(self.images) + 1}.png"
            self.images[name] = png.getvalue()
            names.append(name)
        plt.close("all")
        return printed.getvalue().rstrip(), names


def percent_to_markdown(text: str, script_name: str, runner: CellRunner | None = None) -> str:
    """Return the Markdown page of a percent script ``text`` (with outputs if ``runner``)."""
    blocks = []
    for index, (kind, source) in enumerate(split_cells(text), 1):
        if kind == "markdown":
            blocks.append(source)
            continue
        blocks.append(f"```python\n{source}\n```")
        if runner is not None:
            printed, images = runner.run(source, index)
            if printed:
                blocks.append(f"```text\n{printed}\n```")
            blocks.extend(f"![figure {name}]({name})" for name in images)
    how = "executed while building this page" if runner else "executed by the test suite"
    note = (f"*This page is the tutorial script [`{script_name}`]({script_name}), {how}; run it "
            f"with `python docs/tutorials/{script_name}` or open it as a notebook with jupytext.*")
    return "\n\n".join(blocks[:1] + [note] + blocks[1:]) + "\n"


def on_files(files: Files, config) -> Files:
    """Add one generated page per ``docs/tutorials/*.py`` (not those starting with ``_``)."""
    execute = os.environ.get(EXECUTE_ENV, "") not in ("", "0")
    for file in list(files):
        path = PurePosixPath(file.src_uri)
        if path.parent.name == "tutorials" and path.suffix == ".py" and not path.name.startswith("_"):
            runner = CellRunner(path.name) if execute else None
            page = percent_to_markdown(file.content_string, path.name, runner)
            files.append(File.generated(config, str(path.with_suffix(".md")), content=page))
            for name, png in (runner.images.items() if runner else ()):
                files.append(File.generated(config, str(path.parent / name), content=png))
    return files
