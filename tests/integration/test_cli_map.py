"""``gearpump map`` (issue 11 item 6): JSON keys and shapes (speed-major), a point of the map
against the same operating point run alone, the NetCDF file, one-line refusals of bad flags,
and the industrial example (item 9)."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

import gearpump as gp
from gearpump.cli.main import main
from gearpump.results.efficiency_map import MAP_JSON_KEYS

ROOT = Path(__file__).resolve().parents[2]
CH3 = ROOT / "examples" / "ch3_table6.toml"
INDUSTRIAL = ROOT / "examples" / "industrial_8cc.toml"
COARSE = 'kinematics.angular_step="1 deg"'


def refusal(capsys, *argv) -> str:
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2, (code, out, err)
    assert len(lines) == 1 and lines[0].startswith("error: "), err
    return lines[0]


@pytest.mark.parametrize(("extra", "fragment"), [
    (("--speeds", "0:1000:3", "--pressures", "20bar"), "--speeds = \"0:1000:3\""),
    (("--speeds", "1000:500:3", "--pressures", "20bar"), "--speeds ="),
    (("--speeds", "1000", "--pressures", "0.5bar"), "must exceed the inlet pressure"),
    (("--speeds", "1000", "--pressures", "20,,30bar"), "empty item"),
    (("--speeds", "1000", "--pressures", "20bar", "--viscosities", "20,30"), "needs a unit"),
    (("--speeds", "1000", "--pressures", "20bar", "--viscosities", "1e6mPa*s"), "--viscosities ="),
    (("--speeds", "1:30000:100", "--pressures", ",".join(str(10 + i) for i in range(30)) + "bar"),
     "at most"),
    (("--speeds", "1000", "--pressures", "20bar", "--plot", "map.txt"), "--plot ="),
])
def test_bad_flags_are_refused_in_one_line(capsys, extra, fragment):
    line = refusal(capsys, "map", CH3, *extra)
    assert fragment in line


def test_viscosities_need_a_constant_oil():
    data = gp.load_pump(CH3).model_dump(exclude_none=True)
    data["oil"] = {"model": "VG46"}
    pump = gp.PumpInput.model_validate(data)
    with pytest.raises(gp.InputError, match="constant-property oil"):
        gp.run_map(pump, speeds_rpm=[1000.0], outlet_pressures_pa=[20e5], viscosities=[0.02])


@pytest.fixture(scope="module")
def small_map(cache, tmp_path_factory):
    folder = tmp_path_factory.mktemp("map")
    out = folder / "map.nc"
    import contextlib
    import io

    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(["map", str(CH3), "--set", COARSE, "--speeds", "1500:3000:2",
                     "--pressures", "11.01325,29.01325,51.01325bar", "--json", "--out", str(out)])
    assert code == 0
    return json.loads(buffer.getvalue()), out


def test_json_keys_and_shapes(small_map):
    data, out = small_map
    for key in MAP_JSON_KEYS:
        assert key in data
    assert data["speeds_rpm"] == [1500.0, 3000.0]
    assert data["outlet_pressures_pa"] == pytest.approx([11.01325e5, 29.01325e5, 51.01325e5])
    for key in MAP_JSON_KEYS[2:-1]:
        grid = np.asarray(data[key])
        assert grid.shape == (2, 3), key                 # speed-major
        assert np.all(np.isfinite(grid))
    eta_v = np.asarray(data["volumetric_efficiency"])
    eta_hm = np.asarray(data["hydromechanical_efficiency"])
    assert np.all((eta_hm > 0) & (eta_hm < 1))
    np.testing.assert_allclose(data["overall_efficiency"], eta_v * eta_hm, rtol=1e-12)
    # leakage grows with pressure: eta_v falls along each speed's row
    assert np.all(np.diff(eta_v, axis=1) < 0)
    assert data["wall_time_s"] > 0 and data["files"] == [str(out)]


def test_a_map_point_is_the_point_run_alone(small_map):
    """Speed-major order and the warm start: the (3000 rpm, 51 bar) entry against run_lp."""
    data, _ = small_map
    pump = gp.load_pump(CH3, [COARSE]).replace({"operating.speed": "3000 rpm",
                                                 "operating.outlet_pressure": "51.01325 bar"})
    s = gp.run_lp(pump).summary()
    for key in ("volumetric_efficiency", "hydromechanical_efficiency", "shaft_torque_nm"):
        assert data[key][1][2] == pytest.approx(s[key], rel=2e-4), key


def test_netcdf_has_units_and_loads_back(small_map):
    data, out = small_map
    with xr.open_dataset(out, engine="h5netcdf") as ds:
        assert ds["overall_efficiency"].dims == ("speed", "outlet_pressure")
        assert ds["shaft_torque_nm"].attrs["units"] == "N m"
        assert ds["speed"].attrs["units"] == "rpm"
        assert ds["outlet_pressure"].attrs["units"] == "Pa"
    loaded = gp.load_result(out)
    assert isinstance(loaded, gp.EfficiencyMapResult)
    assert loaded.summary()["shaft_torque_nm"] == data["shaft_torque_nm"]


def test_run_map_refuses_bad_arguments():
    pump = gp.load_pump(CH3, [COARSE])
    with pytest.raises(gp.InputError, match="outlet_pressures_pa"):
        gp.run_map(pump, speeds_rpm=[1000.0], outlet_pressures_pa=[0.5e5])
    with pytest.raises(gp.InputError, match="viscosities"):
        gp.run_map(pump, speeds_rpm=[1000.0], outlet_pressures_pa=[20e5], viscosities=[-1.0])
    with pytest.raises(gp.InputError, match="speeds_rpm"):
        gp.run_map(pump, speeds_rpm=[], outlet_pressures_pa=[20e5])


def test_industrial_example_loads_and_has_8_cc():
    from gearpump.kinematics.closed_form import displacement_closed_form
    from gearpump.studies.geometry import gear_pair_from_input

    pump = gp.load_pump(INDUSTRIAL)
    disp = displacement_closed_form(gear_pair_from_input(pump.gears))
    assert disp == pytest.approx(8e-6, abs=0.5e-6)
    assert pump.operating.speed == pytest.approx(1500 * 2 * math.pi / 60)
    assert pump.operating.outlet_pressure - pump.operating.inlet_pressure == pytest.approx(250e5)
    nu = pump.oil.viscosity / pump.oil.density            # VG 46 at 50 degC: 28-30 mm^2/s
    assert 28e-6 <= nu <= 30e-6
    report = gp.check_pump(pump).to_dict()
    assert not any(report.get("undercut", [False, False]))
