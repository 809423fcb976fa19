"""One result protocol for every analysis (issue #10 item 2): summary() is the --json dict,
to_xarray(), save() as NetCDF or JSON, Cls.load() round-trips the summary, plot() returns a
Figure and writes nothing."""

import json
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from matplotlib.figure import Figure

import gearpump as gp
from gearpump.api import result_classes
from gearpump.cli.common import _finite
from gearpump.results.protocol import DatasetResult, same_summary

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
LP_PUMP = str(EXAMPLES / "ch3_table6.toml")
CH2_PUMP = str(EXAMPLES / "ch2_table1.toml")
DRAG_TESTS = str(EXAMPLES / "drag_tests_synthetic.csv")
COARSE = 'kinematics.angular_step="1 deg"'


def _validation(pump):
    from gearpump.results.validation import ValidationResult
    from gearpump.studies.validation import read_tests

    table = read_tests(EXAMPLES / "lp_tests_synthetic.csv")
    measured = np.linspace(0.95, 0.99, len(table["speed"]))
    predicted = measured - 0.004 * np.cos(np.arange(measured.size))
    return ValidationResult.build(table, measured, predicted, {"lateral_clearance": -1e3}, pump,
                                  micromotion=False)


def _detection(folder):
    gp.synthesize_campaign(folder, LP_PUMP, onset_speed=3200 * np.pi / 30,
                           speeds=np.linspace(1000.0, 6000.0, 8) * np.pi / 30,
                           temperatures=(313.15,), duration=0.1, sample_rate=20e3)
    return gp.detect_cavitation(folder / "wav" / "campaign.toml")


def _studies(folder):
    """A 2-point geometry grid collected, and a 4-trial optimisation of it."""
    path = folder / "study.toml"
    path.write_text(f'[study]\nname = "protocol"\npump = "{LP_PUMP}"\nanalysis = "geometry"\n'
                    'outputs = ["displacement_m3_per_rev"]\n[set]\n'
                    '"kinematics.angular_step" = "2 deg"\n[grid]\n'
                    '"gears.facewidth" = ["7 mm", "8 mm"]\n[optimise]\ntrials = 4\nbatch = 2\n'
                    'objectives = [{ output = "displacement_m3_per_rev", sense = "maximise" }]\n'
                    '[optimise.parameters]\n"gears.facewidth" = { low = "7 mm", high = "8 mm" }\n')
    study = gp.load_study(path)
    gp.run_study(study)
    return gp.collect_study(study), gp.optimise_study(study)


@pytest.fixture(scope="module")
def results(cache, tmp_path_factory):
    pump = gp.load_pump(LP_PUMP, [COARSE])
    ch2 = gp.load_pump(CH2_PUMP)
    geometry = gp.run_geometry(pump)
    lp = gp.run_lp(pump)
    out = {
        "GeometryResult": geometry,
        "KinematicsResult": geometry.kinematics,
        "ModalResult": gp.run_modal(ch2, speeds_rpm=[1000.0, 2000.0, 3000.0]),
        "SweepResult": gp.run_dynamics(ch2, speeds_rpm=[1500.0, 2500.0]),
        "LPResult": lp,
        "LoadsResult": gp.run_loads(lp, method="PM2"),
        "MicromotionResult": gp.run_micromotion(pump),
        "BearingResult": gp.run_bearing(diameter=0.02, length=0.02, radial_clearance=20e-6,
                                        viscosity=0.018, speed_rpm=3020, load=2000.0),
        "ValidationResult": _validation(pump),
        "DragFitResult": gp.fit_drag(pump, DRAG_TESTS),
        "EfficiencyMapResult": gp.run_map(pump, speeds_rpm=[1500.0, 3000.0],
                                          outlet_pressures_pa=[11e5, 29e5]),
        "CavitationSweepResult": gp.run_cavitation_sweep(
            pump.replace({"oil.cavitation_model": "equilibrium"}), speeds_rpm=[1500.0, 3000.0]),
        "CavitationDetectionResult": _detection(tmp_path_factory.mktemp("campaign")),
    }
    out["StudyResult"], out["OptimisationResult"] = _studies(tmp_path_factory.mktemp("study"))
    return out


NAMES = sorted(result_classes())


def test_every_result_class_is_exercised(results):
    assert set(results) == set(NAMES)
    for name, result in results.items():
        assert type(result).__name__ == name


@pytest.mark.parametrize("name", NAMES)
def test_summary_is_plain_json(results, name):
    s = results[name].summary()
    text = json.dumps(_finite(s), allow_nan=False)         # what the CLI prints
    assert json.loads(text) == _finite(s)
    assert results[name].to_dict() == s
    s["injected"] = 1                                      # a copy: the result is unchanged
    assert "injected" not in results[name].summary()


@pytest.mark.parametrize("name", NAMES)
def test_to_xarray_is_a_dataset(results, name):
    ds = results[name].to_xarray()
    assert isinstance(ds, xr.Dataset) and ds.data_vars


@pytest.mark.parametrize("suffix", [".nc", ".json"])
@pytest.mark.parametrize("name", NAMES)
def test_save_then_load_gives_the_same_summary(results, name, suffix, tmp_path):
    result = results[name]
    path = result.save(tmp_path / f"r{suffix}")
    assert [p.name for p in tmp_path.iterdir()] == [f"r{suffix}"]      # no .part left behind
    loaded = type(result).load(path)
    assert type(loaded) is type(result)
    assert same_summary(loaded.summary(), result.summary())
    again = gp.load_result(loaded.save(tmp_path / f"again{suffix}"))
    assert type(again) is type(result) and same_summary(again.summary(), result.summary())
    assert set(loaded.to_xarray().data_vars) == set(result.to_xarray().data_vars)


@pytest.mark.parametrize("name", NAMES)
def test_plot_returns_a_figure_and_writes_nothing(results, name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    fig = results[name].plot()
    assert isinstance(fig, Figure) and fig.axes
    own = Figure()
    ax = own.subplots()
    assert results[name].plot(ax=ax) is own and ax.lines + ax.collections
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", NAMES)
def test_a_loaded_result_plots(results, name, tmp_path):
    loaded = type(results[name]).load(results[name].save(tmp_path / "r.nc"))
    assert isinstance(loaded.plot(), Figure)
    if isinstance(results[name], DatasetResult) or name == "ModalResult":    # rebuilt from data
        assert same_summary(loaded._summary(), results[name].summary())


def test_a_directory_is_refused_as_a_target(results, tmp_path):
    with pytest.raises(gp.InputError):
        results["BearingResult"].save(tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_a_file_that_is_no_result_is_refused(tmp_path):
    bad = tmp_path / "x.json"
    bad.write_text("[1, 2]")
    with pytest.raises(gp.InputError):
        gp.LPResult.load(bad)
    with pytest.raises(gp.InputError):
        gp.load_result(bad)
