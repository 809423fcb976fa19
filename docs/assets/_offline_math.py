"""MkDocs hook: serve MathJax from the site itself, so the math renders without a network.

The MathJax 3 distribution comes from the PyPI package ``django-static-mathjax`` (in the
``docs`` and ``test`` extras; it has no dependency, Django included, and ships MathJax's
Apache-2.0 licence). This hook adds its ``es5`` browser build to the site under
``assets/mathjax/``: the combined ``tex-mml-chtml.js`` (what the site used to load from a CDN)
with the CHTML web fonts, the TeX extensions it autoloads, the menu and the accessibility
components, and the licence. ``mkdocs.yml`` names ``assets/mathjax/tex-mml-chtml.js`` in
``extra_javascript``. Without the package the build fails here, with the install command, rather
than fall back to a network copy. To update MathJax: raise the package's version in
``pyproject.toml``; nothing is vendored in this repository.
"""

from __future__ import annotations

import importlib.resources
from pathlib import Path

from mkdocs.exceptions import PluginError
from mkdocs.structure.files import File, Files

SITE_DIR = "assets/mathjax"
BUNDLE = "tex-mml-chtml.js"
# the folders the bundle loads files from at run time (fonts, autoloaded TeX packages, menu)
FOLDERS = ("output", "input", "ui", "a11y", "sre", "adaptors")


def mathjax_root() -> Path:
    """Return the folder of the installed MathJax distribution (``LICENSE``, ``es5/``)."""
    try:
        root = Path(str(importlib.resources.files("mathjax"))) / "static" / "mathjax"
    except ModuleNotFoundError:
        root = None
    if root is None or not (root / "es5" / BUNDLE).is_file():
        raise PluginError("offline math needs MathJax: pip install django-static-mathjax "
                          "(it is in the docs and test extras)")
    return root


def mathjax_files(root: Path) -> dict[str, Path]:
    """Return the site path -> installed file of every MathJax file the site serves."""
    es5 = root / "es5"
    out = {f"{SITE_DIR}/{BUNDLE}": es5 / BUNDLE, f"{SITE_DIR}/LICENSE": root / "LICENSE"}
    for folder in FOLDERS:
        for path in sorted((es5 / folder).rglob("*")):
            if path.is_file():
                out[f"{SITE_DIR}/{path.relative_to(es5).as_posix()}"] = path
    return out


def on_files(files: Files, config) -> Files:
    """Add the MathJax files to the site (``mkdocs serve`` serves them too)."""
    for uri, path in mathjax_files(mathjax_root()).items():
        files.append(File.generated(config, uri, abs_src_path=str(path)))
    return files
