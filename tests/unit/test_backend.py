"""Importing gearpump never changes the matplotlib backend (a notebook keeps its inline
figures; issue #10): every module is imported in a fresh interpreter that chose a non-Agg
backend first, and the figures of the results are drawn there too."""

import os
import subprocess
import sys
from pathlib import Path

import gearpump

SCRIPT = r"""
import importlib, pkgutil, sys
import matplotlib
matplotlib.use("{backend}")
before = matplotlib.get_backend()
import gearpump
names = [m.name for m in pkgutil.walk_packages(gearpump.__path__, "gearpump.")]
for name in names:
    importlib.import_module(name)
import gearpump as gp
fig = gp.run_bearing(diameter=0.02, length=0.02, radial_clearance=20e-6, viscosity=0.018,
                     speed_rpm=3020, load=2000.0).plot()
after = matplotlib.get_backend()
print(len(names), before, after, "matplotlib.pyplot" in sys.modules, type(fig).__name__)
"""


def _run(backend: str) -> list[str]:
    env = {**os.environ, "PYTHONPATH": str(Path(gearpump.__file__).parents[1])}
    env.pop("MPLBACKEND", None)
    done = subprocess.run([sys.executable, "-c", SCRIPT.format(backend=backend)], env=env,
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    return done.stdout.split()


def test_importing_every_module_keeps_the_backend():
    count, before, after, pyplot, figure = _run("svg")
    assert int(count) > 60                      # the walk found the package, not nothing
    assert before.lower() == "svg" and after == before
    assert pyplot == "False"                    # figures need no pyplot (no backend choice)
    assert figure == "Figure"
