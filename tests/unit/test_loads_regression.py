"""Regression check of the loads across the move of ``lp/loads.py`` to ``gearpump.loads``
(issue 10 item 3): CM, PM1 and PM2 on the thesis Table 6 pump, spur and helical, must give
the numbers the code gave before the move, to 1e-12 relative.

This is a regression check only, not a physics test: the stored values
(``data/loads_regression.json``) were computed by the code before the refactor; the physics
of the loads is tested against independent computations in ``test_lp_loads.py``,
``test_survivors_loads.py`` and ``test_helical_axial.py``. Each array is reduced to its sum,
a sum with fixed oscillating weights (so that a permutation of frames or gears changes it)
and its largest magnitude.

First validation: the stored values were written by the code before the move (commit
ac359d5), and the moved code reproduced them bit for bit. The values depend on the LP
pressures too, so a change of the LP physics (issue 11: the drain paths, the gap-orifice law)
changes them while the loads code does not change: then, and only then, regenerate with

    PYTHONPATH=src python tests/unit/test_loads_regression.py --regenerate

and say in the commit which LP change moved them. It is kept because it is the only test that
catches a loads method ignoring the helical slice shifts (mutation round of issue 10)."""

import json
from pathlib import Path

import numpy as np
import pytest

import gearpump as gp
from gearpump.config import load_pump_file
from gearpump.loads.pressure_methods import gear_loads
from gearpump.studies.geometry import gear_pair_from_input

STORED = json.loads((Path(__file__).parent / "data" / "loads_regression.json").read_text())
CASES = {"spur": (['kinematics.angular_step="1 deg"'], 1.0),
         "helical": (['kinematics.angular_step="1 deg"', 'gears.helix_angle="15 deg"',
                      "lp.axial_slices=4"], 0.9)}
REL = 1e-12


def _digest(x):
    x = np.asarray(x, dtype=float)
    w = np.cos(0.7 * np.arange(x.size)).reshape(x.shape)
    return [float(x.sum()), float((x * w).sum()), float(np.abs(x).max())]


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request, cache):
    sets, eta = CASES[request.param]
    pump = load_pump_file("examples/ch3_table6.toml", sets)
    return request.param, gp.run_lp(pump), gear_pair_from_input(pump.gears), eta


@pytest.mark.parametrize("method", ["CM", "PM1", "PM2"])
def test_loads_equal_the_values_before_the_move(case, method):
    name, lp, pair, eta = case
    new = gear_loads(lp.solution, pair, method, eta)
    assert new["method"] == method
    old = STORED[f"{name}/{method}"]
    assert sorted(k for k in new if k != "method") == sorted(old)
    for key, before in old.items():
        after = _digest(new[key])
        scale = before[2] * np.asarray(new[key]).size     # bounds either sum
        for a, b in zip(after, before, strict=True):
            assert a == pytest.approx(b, rel=REL, abs=REL * scale), key


@pytest.mark.parametrize("method", ["CM", "PM1", "PM2"])
def test_run_loads_summary_equals_the_values_before_the_move(case, method):
    name, lp, _, _ = case
    summary = gp.run_loads(lp, method=method).summary()
    for key, before in STORED[f"{name}/{method}/summary"].items():
        before = np.asarray(before, dtype=float)
        np.testing.assert_allclose(np.asarray(summary[key], dtype=float), before, rtol=REL,
                                   atol=REL * np.abs(before).max(), err_msg=key)


def _regenerate() -> None:
    """Write the stored values from the current code (see the module docstring)."""
    out = {}
    for name in sorted(CASES):
        sets, eta = CASES[name]
        pump = load_pump_file("examples/ch3_table6.toml", sets)
        lp = gp.run_lp(pump)
        pair = gear_pair_from_input(pump.gears)
        for method in ("CM", "PM1", "PM2"):
            new = gear_loads(lp.solution, pair, method, eta)
            out[f"{name}/{method}"] = {k: _digest(v) for k, v in new.items() if k != "method"}
            summary = gp.run_loads(lp, method=method).summary()
            out[f"{name}/{method}/summary"] = {
                k: np.asarray(summary[k], dtype=float).tolist()
                for k in STORED[f"{name}/{method}/summary"]}
    path = Path(__file__).parent / "data" / "loads_regression.json"
    path.write_text(json.dumps(out, indent=1, sort_keys=True) + "\n")


if __name__ == "__main__":
    import sys

    if sys.argv[1:] == ["--regenerate"]:
        _regenerate()
