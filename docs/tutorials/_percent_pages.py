"""MkDocs hook: render each tutorial, a jupytext percent script, as a page of the site.

``# %% [markdown]`` cells become Markdown (their ``# `` prefix dropped), code cells become
Python code blocks. Nothing is executed here: ``tests/integration/test_docs.py`` runs every
tutorial (so CI executes them once) and then builds the site. The script stays on the site too,
for download.
"""

from __future__ import annotations

import re
from pathlib import PurePosixPath

from mkdocs.structure.files import File, Files

CELL = re.compile(r"^# %%(?P<kind>.*)$")


def percent_to_markdown(text: str, script_name: str) -> str:
    """Return the Markdown page of a percent script ``text``."""
    cells: list[tuple[str, list[str]]] = []
    for line in text.splitlines():
        match = CELL.match(line)
        if match:
            cells.append(("markdown" if "[markdown]" in match["kind"] else "code", []))
        elif cells:
            cells[-1][1].append(line)
    blocks = []
    for kind, lines in cells:
        if kind == "markdown":
            blocks.append("\n".join(line[2:] if line.startswith("# ") else line.lstrip("#")
                                    for line in lines).strip())
        else:
            code = "\n".join(lines).strip()
            if code:
                blocks.append(f"```python\n{code}\n```")
    note = (f"*This page is the executed tutorial script [`{script_name}`]({script_name}); "
            "run it with `python docs/tutorials/" + script_name + "` from the repository root, "
            "or open it as a notebook with jupytext.*")
    return "\n\n".join(blocks[:1] + [note] + blocks[1:]) + "\n"


def on_files(files: Files, config) -> Files:
    """Add one generated page per ``docs/tutorials/*.py`` (not those starting with ``_``)."""
    for file in list(files):
        path = PurePosixPath(file.src_uri)
        if path.parent.name == "tutorials" and path.suffix == ".py" and not path.name.startswith("_"):
            page = File.generated(config, str(path.with_suffix(".md")),
                                  content=percent_to_markdown(file.content_string, path.name))
            files.append(page)
    return files
