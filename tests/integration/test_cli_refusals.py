"""The refusals of issue #9 at the edge: every bad value gets one line naming the input that
is really at fault, the value and the rule, exit 2; sweep sizes are capped; empty list items
are refused; measured-data tables obey the pump file's rules; --max-time stops a run."""

import time
from pathlib import Path

import pytest

from gearpump.budget import check_time, remaining_time, time_budget
from gearpump.cli.main import main
from gearpump.errors import BudgetError, InputError, abbreviate
from gearpump.studies.inputs import CLI_FLAGS, PUMP_KEYS

ROOT = Path(__file__).resolve().parents[2]
CH2 = ROOT / "examples" / "ch2_table1.toml"
CH3 = ROOT / "examples" / "ch3_table6.toml"
TESTS_CSV = ROOT / "examples" / "lp_tests_synthetic.csv"


def refusal(capsys, *argv) -> str:
    """Run the CLI; assert the standing refusal (exit 2, one stderr line); return the line."""
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    lines = err.strip().splitlines()
    assert code == 2, (code, out, err)
    assert len(lines) == 1, err
    assert lines[0].startswith("error: ")
    assert len(lines[0]) < 600
    return lines[0]


@pytest.mark.parametrize(("argv", "fragment"), [
    (("modal", CH2, "--set", 'dynamics.density="1e9 kg/m^3"'), "dynamics.density ="),
    (("modal", CH2, "--set", 'dynamics.mesh_stiffness="1e30 N/m"'), "dynamics.mesh_stiffness ="),
    (("dynamics", CH2, "--speeds", "3000", "--pressures", "20bar",
      "--set", "dynamics.steps_per_mesh_period=100000000"), "dynamics.steps_per_mesh_period ="),
    (("dynamics", CH2, "--speeds", "3000", "--pressures", "20bar",
      "--set", 'dynamics.masses=["1e-9 kg", "1 kg"]'), "dynamics.masses[0] ="),
    (("dynamics", CH2, "--speeds", "", "--pressures", "20bar"), "--speeds = \"\": is empty"),
    (("dynamics", CH2, "--speeds", "3000", "--pressures", "10,,20bar"), "empty item"),
    (("dynamics", CH2, "--speeds", "1000:2000:100000000"), "at most 5000"),
    (("dynamics", CH2, "--speeds", "1000:2000:5001"), "asks for 5001 speeds; at most 5000"),
    (("dynamics", CH2, "--speeds", "1e-300:1e-300:1"), "must lie in [1, 30000] rpm"),
    (("dynamics", CH2, "--speeds", "2000:40000:3"), "must lie in [1, 30000] rpm"),
    (("dynamics", CH2, "--speeds", "1000:2000:5000", "--pressures",
      ",".join(str(p) for p in range(2, 12)) + "bar"), "at most 20000"),
    (("check", CH3, "--set", 'casing.radial_clearance="1e30 um"'), "casing.radial_clearance[0]"),
    (("check", CH3, "--set", 'casing.radial_clearance="1 km"'), "x the normal module"),
    (("check", CH3, "--set", 'casing.lateral_clearance="10 m"'), "casing.lateral_clearance ="),
    (("check", CH3, "--set", 'oil.bulk_modulus="1 Pa"'), "oil.bulk_modulus ="),
    (("check", CH2, "--set", "dynamics.bearing_damping_pattern=[[[nan, 0], [0, 1]], [[1, 0], [0, 1]]]"),
     "must be finite"),
    (("check", CH2, "--set", "gears.teeth=" + "[" * 40 + "14" + "]" * 40), "deeper than 16"),
    (("check", CH2, "--set", "gears.teeth=" + "[" * 3000 + "14" + "]" * 3000), "deeper than 16"),
    (("lp",), "the following arguments are required: file"),
    (("lp", CH3, "--no-such-flag"), "unrecognized arguments"),
    (("check", CH2, "--max-time", "-1"), "not a positive number of seconds"),
    (("bearing", "--diameter", "20 mm", "--length", "1 km", "--radial-clearance", "20 um",
      "--viscosity", "18 mPa*s", "--speed", "3020 rpm", "--load", "2 kN"), "L/D"),
    (("bearing", "--diameter", "20 mm", "--length", "20 mm", "--radial-clearance", "20 um",
      "--viscosity", "18 mPa*s", "--speed", "1e9 rpm", "--load", "2 kN"), "--speed ="),
])
def test_refusal_names_the_input_at_fault(capsys, argv, fragment):
    assert fragment in refusal(capsys, *argv)


def test_modal_never_blames_speeds_it_does_not_have(capsys):
    # stiff and light: the fastest mode is far above the mesh frequency; modal integrates
    # nothing, so it answers, and a sweep names the stiffness, not --speeds
    stiff = ["--set", 'dynamics.mesh_stiffness="1e11 N/m"', "--set", 'dynamics.inertias=["1e-10 kg*m^2", '
             '"1e-10 kg*m^2"]']
    assert main(["modal", str(CH2), "--json", *stiff]) == 0
    capsys.readouterr()
    line = refusal(capsys, "dynamics", CH2, "--speeds", "3000", "--pressures", "20bar", *stiff)
    assert "--speeds" not in line.split("=")[0]
    assert "mesh_stiffness" in line


def test_a_slow_speed_is_blamed_on_the_flag_that_gave_it(capsys):
    line = refusal(capsys, "dynamics", CH2, "--speeds", "10", "--pressures", "20bar")
    assert line.startswith('error: --speeds = "10 rpm"')
    line = refusal(capsys, "dynamics", CH2, "--set", 'operating.speed="10 rpm"')
    assert line.startswith('error: operating.speed = "10 rpm"')


def test_long_values_are_abbreviated(capsys):
    line = refusal(capsys, "check", CH2, "--set", "gears.teeth=[" + ", ".join(["14"] * 100000) + "]")
    assert " ... " in line and len(line) < 600
    assert abbreviate("x" * 1000, 50) == "x" * 22 + " ... " + "x" * 22


def test_tables_obey_the_pump_file_rules(capsys, tmp_path):
    lines = TESTS_CSV.read_text().splitlines()
    header = [ln for ln in lines if not ln.startswith("#")][0]
    empty = tmp_path / "empty.csv"
    empty.write_text(header + "\n")
    assert "header but no data rows" in refusal(capsys, "validate", CH3, empty)
    negative = tmp_path / "negative.csv"
    negative.write_text("# comment line\n" + header + "\n1,-25.3,13.1,11.2,1500,10,50,1.2\n")
    line = refusal(capsys, "validate", CH3, negative)
    assert "data row 1, radial_clearance_1" in line and "must be > 0" in line
    fast = tmp_path / "fast.csv"
    fast.write_text(header + "\n1,25.3,13.1,11.2,1e9,10,50,1.2\n")
    assert "data row 1, speed" in refusal(capsys, "validate", CH3, fast)
    bad = tmp_path / "bad.csv"
    bad.write_text("# comment\n" + header + "\n1,25.3,13.1,abc,1500,10,50,1.2\n")
    assert "line 3, lateral_clearance" in refusal(capsys, "validate", CH3, bad)


def test_time_budget_stops_work_and_closes():
    assert remaining_time() is None
    check_time("nothing")                       # no budget: never raises
    with time_budget(0.01):
        assert 0 < remaining_time() <= 0.01
        time.sleep(0.02)
        with pytest.raises(BudgetError) as info:
            check_time("a test loop")
    # the core names its field; the CLI's names give the flag and the pump-file key
    assert isinstance(info.value, InputError) and info.value.field == "max_time"
    assert "a test loop" in info.value.rule
    shown = info.value.named({**PUMP_KEYS, **CLI_FLAGS}).one_line()
    assert shown.startswith('--max-time = "0.01 s": ')
    assert shown.endswith("or use a coarser kinematics.angular_step")
    assert remaining_time() is None


def test_max_time_refuses_a_long_sweep(capsys):
    line = refusal(capsys, "dynamics", CH2, "--speeds", "1000:6000:60", "--pressures", "20bar",
                   "--max-time", "0.001")
    assert line.startswith('error: --max-time = "0.001 s"')


@pytest.mark.parametrize("depth", [40, 3000])
def test_a_pump_file_nested_too_deep_is_refused(capsys, tmp_path, depth):
    deep = tmp_path / "deep.toml"
    deep.write_text("x = " + "[" * depth + "1" + "]" * depth + "\n" + CH2.read_text())
    line = refusal(capsys, "check", deep)
    assert line.startswith(f'error: FILE = "{deep}": nests arrays or tables deeper than 16')
