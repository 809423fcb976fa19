"""The Python facade (issue #10): the example of the issue against the CLI's --json for the
same inputs, ``pump.replace`` with the rules of ``--set``, loads without a second LP solve."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from pydantic import ValidationError

import gearpump as gp
from gearpump.cli.main import main as cli_main
from gearpump.results.protocol import same_summary

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
LP_PUMP = str(EXAMPLES / "ch3_table6.toml")
CH2_PUMP = str(EXAMPLES / "ch2_table1.toml")
DRAG_TESTS = str(EXAMPLES / "drag_tests_synthetic.csv")
COARSE = 'kinematics.angular_step="1 deg"'
#: summary keys that are measured times, not results
TIMINGS = ("wall_time_s", "preprocessing_time_s", "derived_solve_time_s")


def cli_json(capsys, *argv) -> dict:
    capsys.readouterr()
    assert cli_main([*argv, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data.pop("files") == []
    return data


def without_timings(d: dict) -> dict:
    return {k: v for k, v in d.items() if k not in TIMINGS}


@pytest.fixture(scope="module")
def pump(cache):
    return gp.load_pump(LP_PUMP, [COARSE])


@pytest.fixture(scope="module")
def pump2(pump):
    return pump.replace({"operating.speed": "1500 rpm", "casing.radial_clearance": "30 um"})


@pytest.fixture(scope="module")
def lp(pump2):
    return gp.run_lp(pump2)


# ----------------------------------------------------------------------------- replace

@pytest.mark.parametrize("path", [LP_PUMP, CH2_PUMP])
def test_model_dump_validates_back_to_the_same_pump(path):
    p = gp.load_pump(path)
    assert gp.PumpInput.model_validate(p.model_dump()) == p


def test_replace_equals_set_and_stays_frozen(pump, pump2):
    by_set = gp.load_pump(LP_PUMP, [COARSE, 'operating.speed="1500 rpm"',
                                    'casing.radial_clearance="30 um"'])
    assert pump2 == by_set
    assert pump2.operating.speed == pytest.approx(1500 * 2 * 3.141592653589793 / 60, rel=1e-12)
    assert pump.operating.speed != pump2.operating.speed       # the original is untouched
    with pytest.raises(ValidationError, match="frozen"):
        pump2.operating.speed = 1.0


@pytest.mark.parametrize("key, value", [("operating.speed", "-1500 rpm"),
                                        ("casing.radial_clearance", "3 m"),
                                        ("gears.facewidht", "30 mm")])
def test_replace_refuses_like_set(pump, key, value):
    with pytest.raises(gp.InputError) as by_replace:
        pump.replace({key: value})
    with pytest.raises(gp.InputError) as by_set:
        gp.load_pump(LP_PUMP, [COARSE, f'{key}="{value}"'])
    assert by_replace.value.one_line() == by_set.value.one_line()
    assert by_replace.value.key.startswith(key)


# ----------------------------------------------------------------------------- the facade = the CLI

def test_geometry_equals_cli(capsys, pump2):
    cli = cli_json(capsys, "geometry", LP_PUMP, "--set", COARSE, "--set",
                   'operating.speed="1500 rpm"', "--set", 'casing.radial_clearance="30 um"')
    api = gp.run_geometry(pump2).summary()
    api["source"] = cli["source"] = None          # "<dict>" after replace, the path from the CLI
    assert same_summary(api, cli)


def test_lp_and_loads_equal_cli(capsys, lp):
    sets = ["--set", COARSE, "--set", 'operating.speed="1500 rpm"', "--set",
            'casing.radial_clearance="30 um"']
    assert same_summary(without_timings(lp.summary()),
                        without_timings(cli_json(capsys, "lp", LP_PUMP, *sets)))
    assert 0.9 < lp.summary()["volumetric_efficiency"] < 1.0      # leakage at 28 bar
    for method in ("CM", "PM2"):
        cli = cli_json(capsys, "loads", LP_PUMP, *sets, "--method", method)
        assert same_summary(gp.run_loads(lp, method=method).summary(), cli)


def test_modal_and_dynamics_equal_cli(capsys, cache):
    ch2 = gp.load_pump(CH2_PUMP)
    assert same_summary(gp.run_modal(ch2).summary(), cli_json(capsys, "modal", CH2_PUMP))
    inlet = ch2.operating.inlet_pressure
    sweep = gp.run_dynamics(ch2, speeds_rpm=[1000, 2000], outlet_pressures_pa=[20e5, 30e5])
    cli = cli_json(capsys, "dynamics", CH2_PUMP, "--speeds", "1000:2000:2", "--pressures", "20,30bar")
    assert same_summary(without_timings(sweep.summary()), without_timings(cli))
    assert sweep.summary()["outlet_pressures_pa"] == [20e5, 30e5] and inlet < 20e5


def test_bearing_equals_cli(capsys):
    brg = gp.run_bearing(diameter=0.02, length=0.02, radial_clearance=20e-6, viscosity=0.018,
                         speed_rpm=3020, load=2000.0)
    cli = json.loads(_cli_stdout(capsys, "bearing", "--diameter", "20 mm", "--length", "20 mm",
                                 "--radial-clearance", "20 um", "--viscosity", "18 mPa*s",
                                 "--speed", "3020 rpm", "--load", "2 kN", "--json"))
    assert same_summary(brg.summary(), cli, rel=1e-12)   # "20 mm" parses to 0.02 +- 1 ulp
    assert 0 < brg.summary()["eccentricity_ratio"] < 1


def test_micromotion_and_drag_fit_equal_cli(capsys, pump):
    cli = cli_json(capsys, "lp", LP_PUMP, "--set", COARSE, "--micromotion")
    mm = gp.run_micromotion(pump).summary()
    assert same_summary(without_timings(mm), without_timings(cli))
    assert mm["volumetric_efficiency"] != mm["volumetric_efficiency_centred"]
    cli = cli_json(capsys, "fit-drag", DRAG_TESTS, "--pump", LP_PUMP)
    assert same_summary(gp.fit_drag(pump, DRAG_TESTS).summary(), cli)


def _cli_stdout(capsys, *argv) -> str:
    capsys.readouterr()
    assert cli_main(list(argv)) == 0
    return capsys.readouterr().out


# ----------------------------------------------------------------------------- loads reuse the LP

def test_loads_solve_no_second_lp(lp, monkeypatch):
    import gearpump.studies.lp as studies_lp

    calls = []
    real = studies_lp.solve_lp
    monkeypatch.setattr(studies_lp, "solve_lp", lambda *a, **k: calls.append(1) or real(*a, **k))
    loads = [gp.run_loads(lp, method=m) for m in ("CM", "PM1", "PM2")]
    assert calls == []
    # the same solution reaches all three methods: CM and PM1 differ only at the mesh
    assert loads[0].summary()["method"] == "CM" and loads[2].summary()["method"] == "PM2"
    assert loads[0].summary()["mean_torque_nm"] != loads[1].summary()["mean_torque_nm"]


def test_loads_of_a_loaded_lp_are_refused(lp, tmp_path):
    loaded = gp.LPResult.load(lp.save(tmp_path / "lp.nc"))
    with pytest.raises(gp.InputError) as info:
        gp.run_loads(loaded)
    assert info.value.key == "lp"
    with pytest.raises(gp.InputError) as info:
        gp.run_loads(lp, method="XX")
    assert info.value.key == "method"


# ----------------------------------------------------------------------------- refusals name the argument

@pytest.mark.parametrize("kw, key", [({"speed_rpm": 0.0}, "speed_rpm"),
                                     ({"speed_rpm": "3000 rpm"}, "speed_rpm"),
                                     ({"radial_clearance": 2e-3}, "radial_clearance"),
                                     ({"load": float("nan")}, "load"),
                                     ({"length": 0.5}, "length")])
def test_bearing_refusals_name_the_argument(kw, key):
    args = dict(diameter=0.02, length=0.02, radial_clearance=20e-6, viscosity=0.018,
                speed_rpm=3020, load=2000.0) | kw
    with pytest.raises(gp.InputError) as info:
        gp.run_bearing(**args)
    assert info.value.key == key


@pytest.mark.parametrize("kw, key", [({"speeds_rpm": [-100.0]}, "speeds_rpm"),
                                     ({"speeds_rpm": [40000.0]}, "speeds_rpm"),
                                     ({"speeds_rpm": []}, "speeds_rpm"),
                                     ({"outlet_pressures_pa": [1e3]}, "outlet_pressures_pa"),
                                     ({"outlet_pressures_pa": [float("inf")]}, "outlet_pressures_pa")])
def test_dynamics_refusals_name_the_argument(kw, key):
    with pytest.raises(gp.InputError) as info:
        gp.run_dynamics(gp.load_pump(CH2_PUMP), **kw)
    assert info.value.key == key


def test_cli_keeps_its_flag_in_refusals_of_the_facade(capsys):
    assert cli_main(["dynamics", CH2_PUMP, "--speeds", "1:3:3", "--json"]) == 2
    assert capsys.readouterr().err.startswith('error: --speeds = "1 rpm": too slow')


# ----------------------------------------------------------------------------- import

def test_import_is_lazy_and_exports_the_api():
    code = ("import sys, gearpump as gp; heavy = [m for m in ('gearpump.api', 'matplotlib', "
            "'xarray', 'gearpump.lp.network') if m in sys.modules]; print(heavy); "
            "print(all(callable(getattr(gp, n)) for n in gp.__all__ if n != '__version__'))")
    env = {**os.environ, "PYTHONPATH": str(Path(gp.__file__).parents[1])}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True,
                         env=env).stdout.split("\n")
    assert out[0] == "[]" and out[1] == "True"
    assert set(gp.__all__) - {"__version__"} == set(gp._EXPORTS)
    with pytest.raises(AttributeError):
        gp.run_everything  # noqa: B018
