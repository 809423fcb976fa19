"""Where numba keeps the compiled code of the ``@njit(cache=True)`` functions (no physics).

numba looks, per function, for a usable folder: ``$NUMBA_CACHE_DIR``, then the
``__pycache__`` beside the source, then the user-wide cache (``$XDG_CACHE_HOME/numba`` or
``~/.cache/numba``); when none takes a file it fails at import with "cannot cache function".
:func:`ensure_numba_cache` runs once when :mod:`gearpump` is imported, before numba is: if no
folder is usable it points numba at a private temporary folder, removed at exit (the code is
compiled in each run, without a persistent cache), and prints one warning line; if only the
user's ``NUMBA_CACHE_DIR`` is unusable it says so in one line, and numba uses the next folder.
"""

from __future__ import annotations

import atexit
import os
import shutil
import sys
import tempfile
from pathlib import Path

#: package folders whose modules hold ``@njit(cache=True)`` functions
JIT_PACKAGES = ("numerics", "bearings", "fluid", "lp")

_ALL_LOCATORS = ("UserProvidedCacheLocator", "InTreeCacheLocator", "UserWideCacheLocator")


def _usable(folder) -> str | None:
    """None if ``folder`` exists or can be made and takes a new file, else the reason."""
    try:
        os.makedirs(folder, exist_ok=True)
        tempfile.TemporaryFile(dir=folder).close()
    except OSError as exc:
        return exc.strerror or type(exc).__name__
    return None


def _user_wide() -> Path:
    root = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(root) / "numba"


def _warn(message: str) -> None:
    print(f"gearpump: warning: {message}", file=sys.stderr)


def _set_cache_dir(folder: str, locators: str) -> None:
    os.environ["NUMBA_CACHE_DIR"] = folder
    if locators and "UserProvidedCacheLocator" not in locators:
        os.environ["NUMBA_CACHE_LOCATOR_CLASSES"] = "UserProvidedCacheLocator," + locators
    numba = sys.modules.get("numba")
    if numba is not None:                 # imported already: its configuration is read
        numba.config.CACHE_DIR = folder
        numba.config.CACHE_LOCATOR_CLASSES = os.environ.get("NUMBA_CACHE_LOCATOR_CLASSES", "")


def ensure_numba_cache() -> None:
    """Make sure numba finds a folder for its cache (see the module docstring).

    Sets ``NUMBA_CACHE_DIR`` to a private temporary folder when no folder numba would try
    takes a file, and warns in one line on standard error.
    """
    locators = os.environ.get("NUMBA_CACHE_LOCATOR_CLASSES", "")
    allowed = [c.strip().rsplit(".", 1)[-1] for c in locators.split(",")] if locators \
        else list(_ALL_LOCATORS)
    user_dir = os.environ.get("NUMBA_CACHE_DIR", "")
    problem = None
    if user_dir and "UserProvidedCacheLocator" in allowed:
        problem = _usable(user_dir)
        if problem is None:
            return
    package = Path(__file__).resolve().parent
    if ("InTreeCacheLocator" in allowed and all(
            _usable(package / sub / "__pycache__") is None for sub in JIT_PACKAGES)) or (
            "UserWideCacheLocator" in allowed and _usable(_user_wide()) is None):
        if problem is not None:
            _warn(f"NUMBA_CACHE_DIR={user_dir} cannot be used ({problem}); numba caches its "
                  "compiled code in its next folder")
        return
    private = tempfile.mkdtemp(prefix="gearpump-numba-")
    atexit.register(shutil.rmtree, private, ignore_errors=True)
    _set_cache_dir(private, locators)
    shown = f"NUMBA_CACHE_DIR={user_dir}" if user_dir else "the __pycache__ and user folders"
    _warn(f"no writable folder for numba's compiled-code cache ({shown}"
          f"{': ' + problem if problem else ''}); compiling in this run without a persistent "
          "cache")
