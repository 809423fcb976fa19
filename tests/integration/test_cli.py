"""End-to-end CLI contracts (issue #2): check, geometry, demo; bad input -> one line, exit 2."""

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
import xarray as xr

from gearpump.cli.main import main
from gearpump.results.geometry import REQUIRED_JSON_KEYS
from gearpump.results.io import write_atomic

ROOT = Path(__file__).resolve().parents[2]
CH2 = ROOT / "examples" / "ch2_table1.toml"
CH3 = ROOT / "examples" / "ch3_table6.toml"
FAST = ["--set", 'kinematics.angular_step="1 deg"']


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_check_reports_and_warns_on_stated_displacement(capsys):
    code, out, err = run(capsys, "check", CH2)
    assert code == 0, err
    assert "OK" in out
    assert "stated_displacement" in out and "disagrees" in out


def test_check_json_is_si_and_finite(capsys):
    code, out, _ = run(capsys, "check", CH3, "--json")
    assert code == 0
    assert "NaN" not in out and "Infinity" not in out
    data = json.loads(out)
    assert data["displacement_closed_form_m3_per_rev"] == pytest.approx(8.1e-7, rel=1e-4)
    assert data["base_radius_m"][0] == pytest.approx(8.5e-3 * math.cos(math.radians(20)), rel=1e-12)
    assert all(k.endswith(("_m", "_deg", "_m3_per_rev")) or k in (
        "pump", "source", "teeth", "warnings", "transverse_contact_ratio", "overlap_ratio",
        "total_contact_ratio", "generating_profile_shift", "flow_irregularity_closed_form",
        "undercut", "transverse_contact_ratio_nominal", "contact_ratio_undercut_loss",
        "undercut_free_profile_shift")
        for k in data)


def test_geometry_json_contract(capsys, tmp_path):
    code, out, err = run(capsys, "geometry", CH3, "--json", *FAST, "--out", tmp_path / "k.nc",
                         "--plot", tmp_path / "g.png")
    assert code == 0, err
    data = json.loads(out)
    for key in REQUIRED_JSON_KEYS:
        assert key in data, key
    for key in ("pitch_radius_m", "base_radius_m", "tip_radius_m", "root_radius_m",
                "operating_pitch_radius_m"):
        assert len(data[key]) == 2
    assert data["displacement_m3_per_rev"] == pytest.approx(
        data["displacement_closed_form_m3_per_rev"], rel=5e-3)
    assert data["trapped_volume_min_m3"] < data["trapped_volume_max_m3"]
    assert (tmp_path / "g.png").stat().st_size > 10_000
    assert (tmp_path / "g_kinematics.png").stat().st_size > 10_000
    with xr.open_dataset(tmp_path / "k.nc", engine="h5netcdf") as ds:
        assert ds["kinematic_flow"].attrs["units"] == "m^3/s"
        assert ds["tooth_space_volume_drive"].attrs["units"] == "m^3"
        assert ds.attrs["displacement_m3_per_rev"] == pytest.approx(data["displacement_m3_per_rev"])
    assert not list(tmp_path.glob("*.part"))


def test_set_overrides_change_the_result(capsys):
    code, out, _ = run(capsys, "check", CH2, "--json")
    base = json.loads(out)["displacement_closed_form_m3_per_rev"]
    code, out, _ = run(capsys, "check", CH2, "--json", "--set", 'gears.facewidth="30 mm"')
    assert code == 0
    assert json.loads(out)["displacement_closed_form_m3_per_rev"] == pytest.approx(base * 0.75,
                                                                                  rel=1e-12)
    code, out, _ = run(capsys, "check", CH2, "--json", "--set", "gears.teeth=[12,13]",
                       "--set", "gears.profile_shift=[0.1,0.1]")
    assert code == 0
    assert json.loads(out)["teeth"] == [12, 13]


BAD = [
    (["--set", "gears.facewdith=\"40 mm\""], "gears.facewdith", "unknown key"),
    (["--set", 'gears.facewidth="40 bar"'], "gears.facewidth", "length"),
    (["--set", 'casing.radial_clearance="0 um"'], "casing.radial_clearance", ">"),
    (["--set", 'casing.lateral_clearance="-5 um"'], "casing.lateral_clearance", ">"),
    (["--set", "gears.backlash=false"], "gears.backlash", ""),
    (["--tight", "--set", 'gears.center_distance="39.1 mm"'], "gears.center_distance",
     "tight-mesh"),
    (["--tight", "--set", 'gears.center_distance="44 mm"'], "gears.center_distance",
     "contact ratio"),
    (["--set", 'gears.center_distance="39.3 mm"', "--set", 'gears.backlash="1 um"'],
     "gears.backlash", "impossible"),
    (["--set", "gears.teeth=[8,8]", "--set", 'gears.normal_pressure_angle="20 deg"'],
     "gears.profile_shift[0]", "undercut"),
    (["--set", "gears.profile_shift=[1.3,0.0]"], "gears.addendum_coefficient", "pointed"),
    (["--set", 'gears.tip_diameter=["46.4 mm","46.4 mm"]'], "gears.tip_diameter",
     "cuts the root"),
    (["--set", "gears.root_fillet_coefficient=0.5"], "gears.root_fillet_coefficient", "overlap"),
    (["--set", 'gears.tip_diameter=["40 mm","40 mm"]'], "gears", "contact ratio"),
    (["--set", "gears.teeth"], "--set", "="),
]


@pytest.mark.parametrize("extra, key, text", BAD)
def test_bad_input_one_line_exit_2(capsys, tmp_path, extra, key, text):
    out_file = tmp_path / "never.nc"
    pump = CH2
    if extra and extra[0] == "--tight":  # the same pump without a backlash key
        pump = tmp_path / "tight.toml"
        pump.write_text("\n".join(line for line in CH2.read_text().splitlines()
                                  if not line.startswith("backlash")))
        extra = extra[1:]
    code, out, err = run(capsys, "geometry", pump, *FAST, "--out", out_file, *extra)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"error: {key}")
    assert text in lines[0]
    assert "Traceback" not in err and out == ""
    assert not out_file.exists() and not list(tmp_path.glob("*.nc*"))


def test_interference_rule(capsys, tmp_path):
    pump = tmp_path / "p.toml"
    text = CH3.read_text().replace('teeth = [17, 17]', 'teeth = [12, 40]').replace(
        "profile_shift = [0.1, 0.1]", "profile_shift = [0.3, 0.0]").replace(
        'normal_module = "1 mm"', 'normal_module = "2 mm"').replace(
        'backlash = "30 um"', 'tip_diameter = ["29.2 mm", "84.8 mm"]')
    pump.write_text(text)
    code, _, err = run(capsys, "check", pump)
    assert code == 2 and "interference" in err and err.startswith("error: gears.tip_diameter")


@pytest.mark.parametrize("option, make", [
    ("--out", lambda d: d),                       # a directory
    ("--out", lambda d: d / "missing" / "x.nc"),  # a folder that does not exist
    ("--plot", lambda d: d / "missing" / ".png"),
])
def test_unwritable_outputs_are_refused_before_computing(capsys, tmp_path, option, make):
    code, out, err = run(capsys, "geometry", CH3, option, make(tmp_path))
    assert code == 2 and err.startswith(f"error: {option}") and out == ""


def test_missing_file_and_bad_plot_suffix(capsys, tmp_path):
    code, _, err = run(capsys, "check", tmp_path / "nope.toml")
    assert code == 2 and len(err.strip().splitlines()) == 1
    code, _, err = run(capsys, "geometry", CH3, "--plot", tmp_path / "x.jpg")
    assert code == 2 and err.startswith("error: --plot")


def test_atomic_write_leaves_nothing_on_failure(tmp_path):
    target = tmp_path / "out.nc"

    def failing(buffer):          # the writer fills an in-memory buffer (results.io)
        buffer.write(b"half")
        raise RuntimeError("disk full")

    with pytest.raises(RuntimeError):
        write_atomic(target, failing)
    assert not target.exists() and not list(tmp_path.iterdir())


def test_demo_writes_a_report(capsys, tmp_path):
    code, out, err = run(capsys, "demo", "--out", tmp_path / "report", *FAST)
    assert code == 0, err
    folder = tmp_path / "report"
    assert str(folder.resolve()) in out
    for name in ("report.md", "ch2_table1_kinematics.nc", "ch3_table6_geometry.json",
                 "ch2_table1_gear_pair.png", "ch3_table6_gear_pair_kinematics.png",
                 "ch3_lp.nc", "ch3_lp_pressures.png", "industrial_map.nc", "industrial_map.png",
                 "index.html"):
        assert (folder / name).stat().st_size > 0, name
    assert "volumetric efficiency" in (folder / "report.md").read_text()
    assert "section-lp" in (folder / "index.html").read_text()
    assert "HTML report with 5 figures" in out
    assert "## Efficiency map: Industrial 8 cm^3/rev" in (folder / "report.md").read_text()
    data = json.loads((folder / "ch3_table6_geometry.json").read_text())
    assert data["displacement_m3_per_rev"] == pytest.approx(8.1e-7, rel=5e-3)


def test_console_script_exit_status():
    # the README installs the package into the interpreter's environment: the script is beside it
    exe = Path(sys.executable).with_name("gearpump")
    assert exe.exists(), "console script missing: install with pip install -e ."
    proc = subprocess.run([str(exe), "check", str(CH2), "--set", 'gears.facewidth="4 bar"'],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "gears.facewidth" in proc.stderr


def test_written_files_have_ordinary_permissions(tmp_path):
    import os
    import stat

    from gearpump.results.io import write_text_atomic

    target = write_text_atomic(tmp_path / "a.txt", "x")
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE(target.stat().st_mode) == 0o666 & ~umask
