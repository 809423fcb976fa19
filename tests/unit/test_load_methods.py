"""The registry of pressure-load methods (issue 10 item 3): names, validity ranges and their
refusals, the typed inputs, and no module-level caches in the moved modules."""

import ast
import dataclasses
from pathlib import Path

import numpy as np
import pytest

import gearpump as gp
from gearpump import api
from gearpump.config import load_pump_file
from gearpump.errors import InputError
from gearpump.loads.inputs import LoadInputs, load_inputs
from gearpump.loads.pressure_methods import (
    LOAD_METHODS,
    LoadMethodError,
    gear_loads,
    load_method,
)
from gearpump.studies.geometry import gear_pair_from_input

SRC = Path(__file__).resolve().parents[2] / "src" / "gearpump"


@pytest.fixture(scope="module")
def lp(cache):
    pump = load_pump_file("examples/ch3_table6.toml", ['kinematics.angular_step="1 deg"'])
    return gp.run_lp(pump), gear_pair_from_input(pump.gears)


@pytest.fixture(scope="module")
def inputs(lp):
    result, pair = lp
    return load_inputs(result.solution, pair)


def test_registry_lists_the_three_methods_with_their_ranges():
    assert list(LOAD_METHODS) == ["CM", "PM1", "PM2"]
    assert tuple(LOAD_METHODS) == api.LOAD_METHODS          # the facade's names
    for name, m in LOAD_METHODS.items():
        assert m.name == name
        assert m.description and m.validity and m.section.startswith("§3.4")
    assert "[1, 2)" in LOAD_METHODS["PM2"].validity
    assert "control-volume division" in LOAD_METHODS["CM"].validity


def test_inputs_are_frozen_and_hold_no_solution(inputs):
    assert isinstance(inputs, LoadInputs)
    with pytest.raises(dataclasses.FrozenInstanceError):
        inputs.pressures = None
    names = {f.name for f in dataclasses.fields(LoadInputs)}
    assert not names & {"network", "tables", "solution", "sol"}
    n = inputs.n_steps
    assert inputs.rotation.shape == (n, 2) and inputs.double_contact.shape == (n,)
    # gear 1's rotation is the frame angle; gear 2 turns the other way, z1/z2 as fast
    z1, z2 = inputs.pair.teeth
    np.testing.assert_allclose(np.diff(inputs.rotation, axis=0)[:, 1],
                               -z1 / z2 * np.diff(inputs.rotation, axis=0)[:, 0], rtol=1e-12)


def test_methods_take_the_typed_inputs(lp, inputs):
    result, pair = lp
    for name, m in LOAD_METHODS.items():
        direct = m(inputs)
        via = gear_loads(result.solution, pair, name)
        assert direct["method"] == name
        np.testing.assert_array_equal(direct["force"], via["force"])


def test_pm2_outside_its_contact_ratio_is_refused_naming_the_method(inputs):
    wide = dataclasses.replace(inputs, pair=dataclasses.replace(
        inputs.pair, transverse_contact_ratio=2.1))
    with pytest.raises(LoadMethodError) as info:
        LOAD_METHODS["PM2"](wide)
    assert isinstance(info.value, InputError)
    assert info.value.key == "method" and info.value.value == "PM2"
    assert "PM2" in info.value.rule and "[1, 2)" in info.value.rule
    assert "2.1" in info.value.one_line()
    # at the edge of the range: 2 is out, just below 2 and exactly 1 are in
    for eps, ok in ((2.0, False), (1.999, True), (1.0, True), (0.99, False)):
        field = dataclasses.replace(inputs, pair=dataclasses.replace(
            inputs.pair, transverse_contact_ratio=eps))
        assert (LOAD_METHODS["PM2"].out_of_range(field) is None) is ok, eps
    # PM1 ignores the mesh: any contact ratio; CM too
    assert LOAD_METHODS["PM1"](wide)["method"] == "PM1"
    assert LOAD_METHODS["CM"](wide)["method"] == "CM"


def test_cm_and_pm2_need_the_cv_division(inputs):
    bare = dataclasses.replace(inputs, influence=None, in_window=None)
    for name in ("CM", "PM2"):
        with pytest.raises(LoadMethodError, match=f"the {name} load method needs the LP "):
            LOAD_METHODS[name](bare)
    assert LOAD_METHODS["PM1"](bare)["method"] == "PM1"
    short = dataclasses.replace(inputs, influence=inputs.influence[:-1])
    with pytest.raises(LoadMethodError, match="frames"):
        LOAD_METHODS["CM"](short)


def test_unknown_method_is_refused(lp):
    result, pair = lp
    with pytest.raises(LoadMethodError, match="must be one of CM, PM1, PM2"):
        load_method("PM3")
    with pytest.raises(LoadMethodError):
        gear_loads(result.solution, pair, "cm")
    with pytest.raises(InputError) as info:
        gp.run_loads(result, method="PM3")
    assert info.value.key == "method"


def test_refusal_pickles_intact():
    import pickle

    err = pickle.loads(pickle.dumps(LoadMethodError("PM2", "out of range")))
    assert (err.key, err.value, err.rule) == ("method", "PM2", "out of range")


MOVED = ("loads/inputs.py", "loads/pressure_methods.py", "loads/helical.py",
         "loads/mesh_force.py", "bearings/bushing.py", "numerics/anderson.py")
#: module-level containers that are constants (registries), not caches
CONSTANTS = {"LOAD_METHODS", "LOAD_ARRAYS"}


@pytest.mark.parametrize("module", MOVED)
def test_no_module_level_caches(module):
    tree = ast.parse((SRC / module).read_text(encoding="utf-8"))
    for node in ast.walk(tree):
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            for dec in node.decorator_list:
                assert "cache" not in ast.unparse(dec), f"{module}: {node.name} is cached"
        assert not isinstance(node, ast.Global), f"{module}: a function rebinds a global"
    for node in tree.body:
        if isinstance(node, (ast.Assign, ast.AnnAssign)):
            targets = node.targets if isinstance(node, ast.Assign) else [node.target]
            value = ast.unparse(node.value) if node.value is not None else ""
            mutable = (isinstance(node.value, (ast.Dict, ast.List, ast.Set, ast.DictComp))
                       or value.startswith(("dict(", "list(", "set(", "{", "[")))
            for t in targets:
                assert not mutable or ast.unparse(t) in CONSTANTS, \
                    f"{module}: module-level container {ast.unparse(t)}"


def test_cli_refuses_a_method_out_of_range_and_plots_without_it(capsys, tmp_path, monkeypatch,
                                                                  cache):
    """A method outside its range: asked for, one line and exit 2, nothing written; as one
    of the dashed comparison curves of another method's plot, left out."""
    from gearpump.cli.main import main

    monkeypatch.setitem(LOAD_METHODS, "PM2", dataclasses.replace(
        LOAD_METHODS["PM2"], out_of_range=lambda inp: "is out of range here (test)"))
    base = ["loads", "examples/ch3_table6.toml", "--set", 'kinematics.angular_step="1 deg"']
    code = main(base + ["--method", "PM2", "--out", str(tmp_path / "pm2.nc")])
    err = capsys.readouterr().err
    assert code == 2 and err.count("\n") == 1
    assert err.startswith('error: method = "PM2": the PM2 load method is out of range')
    assert not (tmp_path / "pm2.nc").exists()
    code = main(base + ["--method", "CM", "--plot", str(tmp_path / "cm.png")])
    assert code == 0, capsys.readouterr().err
    assert (tmp_path / "cm.png").stat().st_size > 10_000


def test_lp_does_not_import_loads():
    """The adapter from the LP solution lives in loads/ (loads may use lp, same layer); lp
    itself never imports loads, so the LP tables and their cache key stay free of it."""
    for path in sorted((SRC / "lp").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import)
                     else [node.module or ""] if isinstance(node, ast.ImportFrom) else [])
            assert not any(n.startswith("gearpump.loads") for n in names), path.name
