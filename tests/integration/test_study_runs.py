"""Studies at scale (issue 14 items 2, 3 and 5): kill and resume, Dask against the local pool,
failed points, and the study commands."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import gearpump as gp
from gearpump.batch.store import PointStore
from gearpump.cli.main import main

ROOT = Path(__file__).resolve().parents[2]
PUMP = ROOT / "examples" / "ch3_table6.toml"


def _write(tmp_path, name, body, analysis="geometry"):
    path = tmp_path / f"{name}.toml"
    path.write_text(f'[study]\nname = "{name}"\npump = "{PUMP}"\nanalysis = "{analysis}"\n'
                    'outputs = ["displacement_m3_per_rev"]\n' + body)
    return path


GRID = """
[set]
"kinematics.angular_step" = "1 deg"
[grid]
"gears.facewidth" = { start = "6 mm", stop = "9 mm", num = 6 }
"gears.profile_shift[0]" = [0.0, 0.1, 0.2, 0.3]
"""


def _outputs(store):
    return {k: (r["status"], r.get("outputs"), r.get("error"))
            for k, r in PointStore(store).records().items()}


def test_a_killed_run_resumes_with_nothing_lost_nothing_twice_and_the_same_results(tmp_path):
    study = _write(tmp_path, "kill", GRID)
    trace = tmp_path / "trace.txt"
    env = {**os.environ, "GEARPUMP_STUDY_TRACE": str(trace)}
    command = [sys.executable, "-m", "gearpump.cli.main", "study", "run", str(study),
               "--workers", "2", "--json"]
    child = subprocess.Popen(command, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and child.poll() is None:
        if trace.exists() and len(trace.read_text().split()) >= 5:
            break
        time.sleep(0.02)
    assert child.poll() is None, "the run ended before it could be killed"
    child.send_signal(signal.SIGKILL)
    child.communicate(timeout=30)
    killed_at = len(trace.read_text().split())
    assert 5 <= killed_at < 24
    assert main(["study", "status", str(study), "--json"]) == 0
    rerun = subprocess.run(command, env=env, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    report = json.loads(rerun.stdout)
    executions = trace.read_text().split()
    assert len(executions) == len(set(executions)) == 24          # none lost, none twice
    assert report["reused"] >= killed_at and report["reused"] + report["run"] == 24
    again = subprocess.run([*command[:-1], "--store", str(tmp_path / "clean.store"), "--json"],
                           capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert _outputs(tmp_path / "kill.store") == _outputs(tmp_path / "clean.store")
    assert not list((tmp_path / "kill.store").rglob("*.part"))


def test_the_dask_local_cluster_gives_the_local_pool_results_bit_for_bit(tmp_path):
    study = gp.load_study(_write(tmp_path, "dask", """
[set]
"kinematics.angular_step" = "2 deg"
[sample]
method = "lhs"
n = 4
seed = 3
"gears.facewidth" = { dist = "uniform", low = "7 mm", high = "8 mm" }
"gears.profile_shift[1]" = { dist = "normal", mean = 0.1, std = 0.05 }
"""))
    pool = gp.run_study(study, workers=2, store=tmp_path / "pool")
    dask = gp.run_study(study, workers=2, scheduler="local", store=tmp_path / "dask")
    assert (pool.backend, dask.backend) == ("processes", "dask")
    assert pool.done == dask.done == 4
    assert _outputs(tmp_path / "pool") == _outputs(tmp_path / "dask")
    from distributed import LocalCluster

    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:                 # a running scheduler
        remote = gp.run_study(study, workers=1, scheduler=cluster.scheduler_address,
                              store=tmp_path / "remote")
    assert remote.done == 4 and cluster.scheduler_address.startswith("tcp://")
    assert _outputs(tmp_path / "remote") == _outputs(tmp_path / "pool")
    a = gp.collect_study(study, store=tmp_path / "pool").to_xarray()
    b = gp.collect_study(study, store=tmp_path / "dask").to_xarray()
    assert a["displacement_m3_per_rev"].equals(b["displacement_m3_per_rev"])


def test_a_failed_point_is_recorded_and_the_study_goes_on(tmp_path, capsys):
    study = _write(tmp_path, "fail", """
[set]
"kinematics.angular_step" = "2 deg"
[grid]
"gears.profile_shift[0]" = [0.1, 2.5, 0.2]
""")
    assert main(["study", "run", str(study), "--workers", "1", "--json"]) == 0
    run = json.loads(capsys.readouterr().out)
    assert (run["done"], run["failed"]) == (2, 1)
    assert main(["study", "status", str(study), "--json"]) == 0
    status = json.loads(capsys.readouterr().out)
    assert (status["done"], status["failed"], status["missing"]) == (2, 1, 0)
    assert "pointed teeth" in status["errors"][0]["error"]
    out = tmp_path / "fail.nc"
    assert main(["study", "collect", str(study), "--out", str(out), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["files"] == [str(out)]
    data = gp.load_result(out).to_xarray()
    assert list(data["status"].values) == ["done", "failed", "done"]
    displacement = data["displacement_m3_per_rev"].values
    assert displacement[0] < displacement[2]           # more profile shift, more displacement
    assert main(["study", "run", str(study), "--json"]) == 0                    # nothing to do
    assert json.loads(capsys.readouterr().out)["run"] == 0


def test_the_overhead_analysis_and_a_second_run_through_the_cli(tmp_path, capsys):
    study = _write(tmp_path, "none", """
[grid]
"operating.speed" = { start = "1000 rpm", stop = "2000 rpm", num = 50 }
""", analysis="none")
    assert main(["study", "run", str(study), "--workers", "2", "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert (first["points"], first["run"], first["done"]) == (50, 50, 50)
    assert main(["study", "run", str(study), "--fresh", "--workers", "1", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["run"] == 50
    # the output the study file names is not one the analysis gives: one line, status 2
    assert main(["study", "collect", str(study)]) == 2
    err = capsys.readouterr().err
    assert 'study.outputs = "displacement_m3_per_rev": is not an output' in err
    budget = _write(tmp_path, "slow", '[set]\n"kinematics.angular_step" = "0.5 deg"\n[grid]\n'
                    '"gears.facewidth" = { start = "6 mm", stop = "9 mm", num = 60 }\n')
    assert main(["study", "run", str(budget), "--workers", "1", "--max-time", "2"]) == 2
    assert "--max-time" in capsys.readouterr().err
    assert main(["study", "status", str(budget), "--json"]) == 0
    status = json.loads(capsys.readouterr().out)
    assert 0 < status["missing"] < 60 and status["failed"] == 0   # the finished points stay


@pytest.mark.parametrize(("argv", "words"), [
    (["study", "run", "missing.toml"], "STUDY"),
    (["study", "run", "{study}", "--workers", "0"], "--workers"),
    (["study", "run", "{study}", "--scheduler", "http://x"], "--scheduler"),
    (["study", "optimise", "{study}"], "no [optimise] table"),
])
def test_bad_study_commands_are_one_line_with_status_2(tmp_path, capsys, argv, words):
    study = _write(tmp_path, "bad", "", analysis="none")
    code = main([a.replace("{study}", str(study)) for a in argv])
    err = capsys.readouterr().err
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1


def test_collect_lays_each_record_at_its_grid_point(tmp_path):
    """Spur displacement is proportional to the facewidth: the ratio is constant along the
    facewidth axis and grows with the profile shift along the other (a transposed or
    mis-ordered layout breaks both)."""
    study = gp.load_study(_write(tmp_path, "layout", """
[set]
"kinematics.angular_step" = "2 deg"
[grid]
"gears.facewidth" = ["6 mm", "7.5 mm", "9 mm"]
"gears.profile_shift[0]" = [0.0, 0.2]
"""))
    gp.run_study(study, workers=1)
    data = gp.collect_study(study).to_xarray()
    assert data["status"].dims == ("gears.facewidth", "gears.profile_shift[0]")
    per_width = data["displacement_m3_per_rev"] / data["gears.facewidth"]
    assert float(per_width.std("gears.facewidth").max()) < 1e-12 * float(per_width.mean())
    assert bool((per_width.isel({"gears.profile_shift[0]": 1})
                 > per_width.isel({"gears.profile_shift[0]": 0})).all())
    records = PointStore(tmp_path / "layout.store").records()
    for i in range(3):
        for j in range(2):
            cell = data.isel({"gears.facewidth": i, "gears.profile_shift[0]": j})
            assert float(cell["displacement_m3_per_rev"]) == \
                records[str(cell["key"].values)]["outputs"]["displacement_m3_per_rev"]


def test_monte_carlo_quantiles_and_sensitivity_indices_of_a_known_output(tmp_path):
    """Displacement = k b for a spur pair: its quantiles are k times the facewidth's; the
    speed does not change it, so its total Sobol' index and its Morris mu* are exactly 0."""
    laws = """
"gears.facewidth" = { dist = "uniform", low = "6 mm", high = "9 mm" }
"operating.speed" = { dist = "uniform", low = "1000 rpm", high = "3000 rpm" }
"""
    mc = gp.load_study(_write(tmp_path, "mc", '[set]\n"kinematics.angular_step" = "2 deg"\n'
                              '[sample]\nmethod = "random"\nn = 12\nseed = 4\n' + laws))
    gp.run_study(mc, workers=1)
    data = gp.collect_study(mc).to_xarray()
    k = float((data["displacement_m3_per_rev"] / data["gears.facewidth"]).mean())
    expected = np.quantile(data["gears.facewidth"].values, [0.01, 0.05, 0.25, 0.5, 0.75, 0.95,
                                                            0.99]) * k
    assert data["displacement_m3_per_rev_quantiles"].values == pytest.approx(expected, rel=1e-9)
    assert float(data["displacement_m3_per_rev_std"]) == pytest.approx(
        k * np.std(data["gears.facewidth"].values, ddof=1), rel=1e-9)
    sobol = gp.load_study(_write(tmp_path, "sobol", '[set]\n"kinematics.angular_step" = '
                                 '"2 deg"\n[sample]\nmethod = "sobol"\nn = 8\nseed = 4\n' + laws))
    gp.run_study(sobol, workers=2)
    result = gp.collect_study(sobol)
    total = result.summary()["sobol_total"]["displacement_m3_per_rev"]
    assert total["operating.speed"] == 0.0 and total["gears.facewidth"] > 0.9
    assert set(result.figures()) == {"sobol_displacement_m3_per_rev"}
    morris = gp.load_study(_write(tmp_path, "morris", '[set]\n"kinematics.angular_step" = '
                                  '"2 deg"\n[sample]\nmethod = "morris"\nn = 3\nseed = 4\n' + laws))
    gp.run_study(morris, workers=1)
    mu_star = gp.collect_study(morris).summary()["morris_mu_star"]["displacement_m3_per_rev"]
    assert mu_star["operating.speed"] == 0.0
    # mu* of a linear output is |k| x the facewidth's support width (Morris scaling)
    assert mu_star["gears.facewidth"] == pytest.approx(k * 3e-3, rel=1e-9)


def test_an_optimisation_finds_the_bound_and_resumes_from_the_store(tmp_path, capsys):
    study = _write(tmp_path, "opt", """
[set]
"kinematics.angular_step" = "2 deg"
[optimise]
trials = 8
batch = 4
seed = 2
objectives = [{ output = "displacement_m3_per_rev", sense = "maximise", aggregate = "mean" }]
[optimise.parameters]
"gears.facewidth" = { low = "6 mm", high = "9 mm" }
[optimise.over]
"gears.profile_shift[0]" = [0.0, 0.3]
""")
    pumps = tmp_path / "pumps"
    assert main(["study", "optimise", str(study), "--workers", "1", "--pumps", str(pumps),
                 "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert (first["trials"], first["points_run"], first["points_reused"]) == (8, 16, 0)
    best = first["best"]
    trials = gp.optimise_study(gp.load_study(study)).to_xarray()       # all from the store
    widths = trials["gears.facewidth"].values
    assert np.all((widths >= 6e-3) & (widths <= 9e-3))
    # the displacement grows with b: the best trial is the widest, and its objective the mean
    # over the two speeds of the displacement, k b
    assert best["parameters"]["gears.facewidth"] == widths.max()
    ratio = trials["objective_displacement_m3_per_rev"].values / widths
    assert np.ptp(ratio) < 1e-12 * ratio.mean()
    records = PointStore(tmp_path / "opt.store").records()
    shifts = {}
    for record in records.values():
        shifts.setdefault(record["coordinates"]["gears.profile_shift[0]"], []).append(
            record["outputs"]["displacement_m3_per_rev"] / record["coordinates"]["gears.facewidth"])
    mean_of_the_two = np.mean([np.mean(v) for v in shifts.values()])
    assert ratio.mean() == pytest.approx(mean_of_the_two, rel=1e-12)      # aggregate = mean
    shown = gp.load_pump(pumps / "best.toml")
    assert shown.gears.facewidth == best["parameters"]["gears.facewidth"]
    assert main(["study", "optimise", str(study), "--workers", "1", "--json"]) == 0
    again = json.loads(capsys.readouterr().out)
    assert (again["points_run"], again["points_reused"]) == (0, 16)
    assert again["best"] == best


@pytest.mark.parametrize(("analysis", "pump", "options", "output", "low", "high"), [
    ("modal", "ch2_table1.toml", "", "natural_frequencies_hz", 1.0, 1e6),
    ("dynamics", "ch2_table1.toml", "", "mesh_force_rms_n", 0.0, 1e6),
    ("loads", "ch3_table6.toml", '[options]\nmethod = "PM1"\n', "method", None, None),
    ("map", "ch3_table6.toml", '[options]\nspeeds = ["1500 rpm"]\noutlet_pressures = '
     '["21 bar"]\n', "volumetric_efficiency", 0.9, 1.0),
])
def test_each_analysis_runs_as_a_study_point(tmp_path, analysis, pump, options, output, low,
                                             high):
    path = tmp_path / f"{analysis}.toml"
    path.write_text(f'[study]\nname = "{analysis}"\npump = "{ROOT / "examples" / pump}"\n'
                    f'analysis = "{analysis}"\n[set]\n"kinematics.angular_step" = "2 deg"\n'
                    + options)
    study = gp.load_study(path)
    report = gp.run_study(study, workers=1)
    records = PointStore(study.store).records()
    (record,) = records.values()
    assert report.done == 1, record.get("error")
    value = record["outputs"][output]
    if low is None:
        assert value == "PM1"
    else:
        value = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
        assert np.all((value > low) & (value < high)), value
