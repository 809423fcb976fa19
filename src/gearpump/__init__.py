"""gearpump: an open-source workbench for the performance of external gear pumps.

Layers (imports point downwards only)::

    config/      pump-file schema, unit parsing (the edge: units live only here)
    geometry/    involute + trochoid flanks, gear pair, path of contact
    kinematics/  tooth-space volumes, kinematic flow, trapped volume, flank distance
    results/     result objects that save / load / plot themselves
    cli/         one module per subcommand

Everything below ``config`` works in SI units on plain floats and numpy arrays.
"""

from gearpump._version import __version__  # noqa: F401  (the one place: _version.py)
from gearpump.jit_cache import ensure_numba_cache as _ensure_numba_cache  # noqa: E402

_ensure_numba_cache()
