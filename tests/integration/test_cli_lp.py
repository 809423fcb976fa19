"""CLI contract of issue #4: ``gearpump lp FILE --json``."""

import json
from pathlib import Path

import pytest
import xarray as xr

from gearpump.cli.main import main
from gearpump.results.lp import REQUIRED_JSON_KEYS, LPResult

ROOT = Path(__file__).resolve().parents[2]
CH3 = ROOT / "examples" / "ch3_table6.toml"


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_lp_json_contract(capsys, tmp_path):
    code, out, err = run(capsys, "lp", CH3, "--json", "--set", 'kinematics.angular_step="1 deg"',
                         "--plot", tmp_path / "lp.png", "--out", tmp_path / "lp.nc")
    assert code == 0, err
    d = json.loads(out)
    for key in REQUIRED_JSON_KEYS:
        assert isinstance(d[key], float), key
    assert 0.9 < d["volumetric_efficiency"] < 1.01
    # issue 11: eta_v refers to the derived displacement, the flow ratio to the geometric one
    assert d["mean_outlet_flow_m3_s"] == pytest.approx(
        d["flow_ratio_geometric"] * d["theoretical_flow_m3_s"], rel=1e-12)
    assert d["theoretical_flow_m3_s"] == pytest.approx(
        d["geometric_displacement_m3_per_rev"] * 3020 / 60, rel=1e-12)
    assert d["mean_outlet_flow_m3_s"] == pytest.approx(
        d["volumetric_efficiency"] * d["derived_displacement_m3_per_rev"] * 3020 / 60, rel=1e-12)
    assert (tmp_path / "lp_budget.png").stat().st_size > 10_000
    assert (tmp_path / "lp.png").stat().st_size > 10_000
    loaded = LPResult.load(tmp_path / "lp.nc")
    assert loaded.to_dict()["volumetric_efficiency"] == d["volumetric_efficiency"]
    with xr.open_dataset(tmp_path / "lp.nc", engine="h5netcdf") as ds:
        assert ds["cv_pressure"].attrs["units"] == "Pa"
        assert ds["delivery_flow"].attrs["units"] == "m^3/s"


def test_lp_bad_input_is_one_line_and_exit_2(capsys):
    code, out, err = run(capsys, "lp", CH3, "--set", 'lp.discharge_coefficients.port=1.5')
    assert code == 2
    assert err.strip().count("\n") == 0
    assert "lp.discharge_coefficients.port" in err and "1.5" in err


@pytest.mark.parametrize("overrides, key", [
    (['casing.radial_clearance="60 um"', 'operating.outlet_pressure="215 bar"',
      'operating.speed="600 rpm"'], "operating.outlet_pressure"),
    (['casing.radial_clearance="1e30 um"'], "casing.radial_clearance"),
    (['casing.lateral_clearance="10 m"'], "casing.lateral_clearance"),
    (['lp.newton_tolerance="1e-30 Pa"'], "lp.newton_tolerance"),
])
def test_lp_wrong_answers_are_one_line_refusals_and_write_nothing(capsys, tmp_path, overrides,
                                                                  key):
    """The campaign's exit-0 wrong answers and crashes: now exit 2, the key named."""
    argv = ["lp", CH3, "--json", "--out", tmp_path / "lp.nc", "--set",
            'kinematics.angular_step="1 deg"']
    for item in overrides:
        argv += ["--set", item]
    code, out, err = run(capsys, *argv)
    assert code == 2, err
    assert err.strip().count("\n") == 0 and key in err
    assert "Traceback" not in err and out == ""
    assert not (tmp_path / "lp.nc").exists()


def test_lp_refuses_an_unwritable_output_before_computing(capsys, tmp_path):
    code, out, err = run(capsys, "lp", CH3, "--out", tmp_path / "missing" / "x.nc")
    assert code == 2 and "does not exist" in err


BEARING_ARGS = ["--diameter", "20 mm", "--length", "20 mm", "--radial-clearance", "20 um",
                "--viscosity", "18 mPa*s", "--speed", "3020 rpm"]


def test_bearing_json_contract(capsys):
    code, out, err = run(capsys, "bearing", *BEARING_ARGS, "--load", "2 kN", "--json")
    assert code == 0, err
    d = json.loads(out)
    for key in ("eccentricity_ratio", "attitude_angle_deg", "min_film_thickness_m",
                "sommerfeld_number"):
        assert isinstance(d[key], float), key
    assert 0 < d["eccentricity_ratio"] < 1
    assert len(d["stiffness_n_per_m"]) == 2 and len(d["damping_ns_per_m"][1]) == 2


@pytest.mark.parametrize(("option", "value", "needle"), [
    ("--load", "200 kN", "too high"), ("--load", "2 m", "force"), ("--load", "-2 kN", "> 0")])
def test_bearing_bad_input(capsys, option, value, needle):
    args = [a for a in BEARING_ARGS]
    code, out, err = run(capsys, "bearing", *args, option, value)
    assert code == 2 and err.count("\n") == 1 and needle in err


def test_lp_micromotion_json_contract(capsys):
    code, out, err = run(capsys, "lp", CH3, "--micromotion", "--json", "--set",
                         'kinematics.angular_step="1 deg"')
    assert code == 0, err
    d = json.loads(out)
    for key in ("eccentricity_ratio", "min_film_thickness_m", "min_tip_clearance_m"):
        assert len(d[key]) == 2 and all(isinstance(v, float) for v in d[key]), key
    assert d["micromotion_converged"] is True


def test_lp_micromotion_needs_bearings(capsys, tmp_path):
    text = CH3.read_text()
    start = text.index("[bearings]")
    end = text.index("[operating]")
    pump = tmp_path / "no_bearings.toml"
    pump.write_text(text[:start] + text[end:])
    code, out, err = run(capsys, "lp", pump, "--micromotion", "--set",
                         'kinematics.angular_step="1 deg"')
    assert code == 2 and err.count("\n") == 1 and "bearings" in err


def test_loads_json_contract(capsys, tmp_path):
    code, out, err = run(capsys, "loads", CH3, "--method", "PM1", "--json", "--set",
                         'kinematics.angular_step="1 deg"', "--plot", tmp_path / "l.png")
    assert code == 0, err
    d = json.loads(out)
    assert d["method"] == "PM1" and len(d["mean_force_n"]) == 2
    assert (tmp_path / "l.png").stat().st_size > 10_000


SYNTHETIC = ROOT / "examples" / "lp_tests_synthetic.csv"


def test_validate_recovers_the_synthetic_noise(capsys, tmp_path):
    """The shipped synthetic tests come from the model with 0.3 % flow noise: validating them
    against the same model gives a mean error near zero and an RMS error of about 0.3 %."""
    code, out, err = run(capsys, "validate", CH3, SYNTHETIC, "--json", "--set",
                         'kinematics.angular_step="1 deg"', "--plot", tmp_path / "v.png")
    assert code == 0, err
    d = json.loads(out)
    assert d["tests"] == 24
    assert abs(d["mean_error"]) < 0.0015
    assert 0.001 < d["rms_error"] < 0.005
    s = d["sensitivity_per_m"]
    assert s["radial_clearance_1"] < 0 and s["radial_clearance_2"] < 0
    assert s["lateral_clearance"] < 0
    assert (tmp_path / "v_conditions.png").stat().st_size > 10_000


def test_validate_refuses_a_table_without_a_column(capsys, tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("sample,speed [rpm]\n1,1500\n")
    code, out, err = run(capsys, "validate", CH3, bad)
    assert code == 2 and err.count("\n") == 1 and "missing column" in err
