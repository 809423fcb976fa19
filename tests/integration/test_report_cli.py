"""``gearpump report`` on the command line, with a study, and the demo's index.html (issue 15)."""

import importlib.util
import json
from pathlib import Path

import gearpump as gp
from gearpump.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
CH3 = ROOT / "examples" / "ch3_table6.toml"
STEP = 'kinematics.angular_step="2 deg"'
_spec = importlib.util.spec_from_file_location("report_html", ROOT / "tests" / "unit" / "report_html.py")
report_html = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(report_html)


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, out, err


def test_report_json_contract_and_the_file(capsys, tmp_path):
    out_file = tmp_path / "r.html"
    code, out, err = run(capsys, "report", CH3, "--set", STEP, "--analyses", "geometry,lp",
                         "--out", out_file, "--json")
    assert code == 0, err
    d = json.loads(out)
    assert set(d) == {"file", "sections", "figures", "pump_hash", "wall_time_s"}
    assert d["sections"] == ["section-geometry", "section-lp"]
    page = report_html.parse(out_file.read_text())
    assert d["figures"] == len(page.imgs) == 4
    pump = gp.load_pump(CH3, overrides=[STEP])
    assert d["pump_hash"] == gp.build_report(pump, analyses=["geometry"]).pump_hash
    assert d["wall_time_s"] > 0
    assert not page.errors


def test_an_unknown_analysis_is_one_line_exit_2_and_writes_nothing(capsys, tmp_path):
    out_file = tmp_path / "r.html"
    code, out, err = run(capsys, "report", CH3, "--analyses", "geometry,thermal",
                         "--out", out_file)
    assert code == 2
    assert err.strip().count("\n") == 0
    assert err.startswith('error: --analyses = "thermal": must be among')
    assert not out_file.exists()


def test_a_bad_key_is_one_line_exit_2(capsys, tmp_path):
    code, out, err = run(capsys, "report", CH3, "--set", "gears.facewidth=\"-1 mm\"",
                         "--out", tmp_path / "r.html")
    assert code == 2 and err.strip().count("\n") == 0 and "gears.facewidth" in err


def test_a_failing_analysis_gives_an_error_box_and_exit_0(capsys, tmp_path):
    out_file = tmp_path / "r.html"
    code, out, err = run(capsys, "report", CH3, "--set", STEP, "--analyses", "geometry,modal",
                         "--out", out_file)
    assert code == 0, err
    assert "section-modal: error:" in out
    page = report_html.parse(out_file.read_text())
    assert "dynamics.shaft" in page.errors["section-modal"]
    assert sum(i["section"] == "section-geometry" for i in page.imgs) == 2


STUDY = """
[set]
"kinematics.angular_step" = "2 deg"
[grid]
"gears.facewidth" = ["6 mm", "7 mm", "8 mm"]
"gears.profile_shift[0]" = [0.1, 3.0]
"""


def test_the_study_section_lists_done_failed_and_missing(capsys, tmp_path):
    study = tmp_path / "s.toml"
    study.write_text(f'[study]\nname = "s"\npump = "{CH3}"\nanalysis = "geometry"\n'
                     'outputs = ["displacement_m3_per_rev"]\n' + STUDY)
    out_file = tmp_path / "r.html"
    argv = ("report", CH3, "--set", STEP, "--analyses", "geometry", "--study", study,
            "--out", out_file)
    assert run(capsys, *argv)[0] == 0
    page = report_html.parse(out_file.read_text())
    counts = {k: int(v[0]) for k, v in page.table("section-study", "Points").items()}
    assert counts == {"points": 6, "done": 0, "failed": 0, "missing": 6}
    assert "6 of 6 points are missing" in out_file.read_text()
    gp.run_study(study)
    status = gp.study_status(study)
    assert (status.done, status.failed, status.missing) == (3, 3, 0)   # x = 3.0 is refused
    assert run(capsys, *argv)[0] == 0
    page = report_html.parse(out_file.read_text())
    counts = {k: int(v[0]) for k, v in page.table("section-study", "Points").items()}
    assert counts == {"points": 6, "done": status.done, "failed": status.failed, "missing": 0}
    assert sum(i["section"] == "section-study" for i in page.imgs) >= 1
    assert "failed: point (0, 1): gears.profile_shift[0] = 3.0" in out_file.read_text()


def test_the_demo_writes_index_html(capsys, tmp_path):
    from gearpump.cli.demo import write_demo_report

    path = write_demo_report(tmp_path, [STEP])
    assert path == tmp_path / "index.html"
    page = report_html.parse(path.read_text())
    for name in ("section-inputs", "section-geometry", "section-lp", "section-loads"):
        assert name in page.sections
    assert len(page.imgs) == 5 and not page.errors
    assert "gearpump demo" in path.read_text()
