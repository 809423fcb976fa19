"""The package version, in one place.

``pyproject.toml`` reads it from here at build time (``[tool.setuptools.dynamic]``), the
installed metadata carries it, and ``gearpump --version`` prints it. A literal string, so that
the build reads it without importing the package.
"""

__version__ = "0.1.0"
