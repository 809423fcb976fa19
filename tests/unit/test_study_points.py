"""Study files (issue 14 item 1): grid and sample expansion, content hashes, refusals, store."""

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from gearpump.batch.store import PointStore
from gearpump.config.study import load_study, point_count, study_from_dict
from gearpump.errors import InputError
from gearpump.studies.study_points import apply_updates, expand_points, point_key, value_at

ROOT = Path(__file__).resolve().parents[2]
PUMP = ROOT / "examples" / "ch3_table6.toml"


def _study(tmp_path, **tables):
    raw = {"study": {"name": "t", "pump": str(PUMP), "analysis": "none"}, **tables}
    return study_from_dict(raw, tmp_path / "t.toml")


def test_a_grid_is_the_full_factorial_in_row_major_order(tmp_path):
    study = _study(tmp_path, grid={
        "casing.relief_grooves.bridge_width": ["2.5 mm", "2.7 mm", "2.9 mm", "3.1 mm"],
        "operating.speed": {"start": "1000 rpm", "stop": "6000 rpm", "num": 11}})
    points = expand_points(study)
    assert len(points) == point_count(study) == 44
    speeds = [value_at(p.pump, "operating.speed") * 30 / np.pi for p in points]
    widths = [value_at(p.pump, "casing.relief_grooves.bridge_width") for p in points]
    assert speeds[:11] == pytest.approx(np.linspace(1000, 6000, 11), rel=1e-12)
    assert widths[:11] == [pytest.approx(2.5e-3)] * 11 and widths[-1] == pytest.approx(3.1e-3)
    assert [p.index for p in points[:2]] == [(0, 0), (0, 1)]
    assert len({p.key for p in points}) == 44


def test_an_lhs_sample_follows_its_laws_and_stays_inside_the_truncation(tmp_path):
    study = _study(tmp_path, sample={
        "method": "lhs", "n": 200, "seed": 1,
        "casing.radial_clearance": {"dist": "normal", "mean": "20 um", "std": "2 um",
                                    "truncate": ["12 um", "28 um"]},
        "casing.lateral_clearance": {"dist": "uniform", "low": "8 um", "high": "14 um"}})
    points = expand_points(study)
    radial = np.array([p.pump.casing.radial_clearance for p in points])
    lateral = np.array([p.pump.casing.lateral_clearance for p in points])
    assert radial.shape == (200, 2) and np.all(radial[:, 0] == radial[:, 1])   # both gears
    assert abs(radial[:, 0].mean() - 20e-6) < 3 * 2e-6 / np.sqrt(200)
    assert np.all((radial >= 12e-6) & (radial <= 28e-6))
    # Latin hypercube: exactly one lateral clearance in each of the 200 strata of [8, 14] um
    strata = np.floor((lateral - 8e-6) / 6e-6 * 200).astype(int)
    assert sorted(strata) == list(range(200))
    again = expand_points(study)
    assert [p.key for p in again] == [p.key for p in points]           # seeded


def test_a_sample_times_a_grid_and_an_item_key(tmp_path):
    study = _study(tmp_path, sample={
        "method": "random", "n": 3, "seed": 2,
        "casing.radial_clearance[1]": {"dist": "uniform", "low": "15 um", "high": "25 um"}},
        grid={"operating.speed": ["1500 rpm", "3000 rpm"]})
    points = expand_points(study)
    assert len(points) == 6 and points[1].index == (0, 1)
    for p in points:
        first, second = p.pump.casing.radial_clearance
        assert first == pytest.approx(20e-6) and 15e-6 <= second <= 25e-6


def test_the_saltelli_and_morris_designs_have_their_row_counts(tmp_path):
    laws = {"casing.lateral_clearance": {"dist": "uniform", "low": "8 um", "high": "14 um"},
            "oil.viscosity": {"dist": "uniform", "low": "15 mPa*s", "high": "25 mPa*s"},
            "casing.radial_clearance": {"dist": "uniform", "low": "15 um", "high": "25 um"}}
    sobol = _study(tmp_path, sample={"method": "sobol", "n": 8, **laws})
    morris = _study(tmp_path, sample={"method": "morris", "n": 4, **laws})
    assert point_count(sobol) == 8 * (3 + 2) == len(expand_points(sobol))
    assert point_count(morris) == 4 * (3 + 1) == len(expand_points(morris))


def test_the_key_is_the_content_not_the_path(tmp_path):
    base = expand_points(_study(tmp_path))[0]
    assert len(base.key) == 64
    assert point_key(base.pump, "none") == base.key
    assert point_key(base.pump, "lp") != base.key                           # the analysis
    assert point_key(base.pump, "map", {"speeds": (100.0,)}) != \
        point_key(base.pump, "map", {"speeds": (101.0,)})                   # its options
    moved = apply_updates(base.pump, [("operating.speed", "3020.0001 rpm")])
    assert point_key(moved, "none") != base.key                             # any input
    renamed = apply_updates(base.pump, [("pump.name", "another name")])
    assert point_key(renamed, "none") == base.key                           # not its name
    same = apply_updates(base.pump, [("operating.speed", "3020 rpm")])
    assert point_key(same, "none") == base.key                              # same value


def test_the_key_is_stable_across_processes_and_hash_seeds(tmp_path):
    key = expand_points(_study(tmp_path))[0].key
    code = ("from gearpump.config.study import study_from_dict as s;"
            "from gearpump.studies.study_points import expand_points as e;"
            f"print(e(s({{'study': {{'name': 'x', 'pump': {str(PUMP)!r}, 'analysis': 'none'}}}},"
            f" {str(tmp_path / 'u.toml')!r}))[0].key)")
    for seed in ("1", "12345"):
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env={**os.environ, "PYTHONHASHSEED": seed}, check=True)
        assert out.stdout.strip() == key


@pytest.mark.parametrize(("tables", "key", "words"), [
    ({"grid": {"operating.sped": ["1 rpm"]}}, 'grid."operating.sped"', "not a key"),
    ({"grid": {"operating.speed": ["1000"]}}, 'grid."operating.speed"[0]', "no unit"),
    ({"grid": {"operating.speed": ["1000 mm"]}}, 'grid."operating.speed"[0]', "expected"),
    ({"grid": {"operating.speed": {"start": "1 rpm", "num": 3}}}, 'grid."operating.speed".stop',
     "start, stop and num"),
    ({"sample": {"method": "lhs", "n": 4, "casing.lateral_clearance": {"dist": "normal",
                                                                       "mean": "10 um"}}},
     'sample."casing.lateral_clearance".std', "needs mean, std"),
    ({"sample": {"method": "sobol", "n": 6, "a.b": {}}}, "sample.n", "power of 2"),
    ({"sample": {"method": "halton", "n": 6}}, "sample.method", "one of"),
    ({"optimise": {"objectives": []}}, "optimise.objectives", "non-empty"),
    ({"colour": 1}, "colour", "unknown key"),
])
def test_a_bad_study_is_one_line_naming_its_key(tmp_path, tables, key, words):
    with pytest.raises(InputError) as caught:
        _study(tmp_path, **tables)
    assert caught.value.key == key and words in caught.value.rule


def test_one_invalid_point_refuses_the_study_naming_key_and_point(tmp_path):
    study = _study(tmp_path, grid={"casing.lateral_clearance": ["10 um", "-1 um"]})
    with pytest.raises(InputError) as caught:
        expand_points(study)
    assert caught.value.key == "casing.lateral_clearance (point (1,))"


def test_a_study_file_resolves_its_pump_and_store_beside_itself(tmp_path):
    (tmp_path / "sub").mkdir()
    path = tmp_path / "sub" / "s.toml"
    path.write_text(f'[study]\nname = "s"\npump = "{os.path.relpath(PUMP, path.parent)}"\n'
                    'analysis = "none"\n')
    study = load_study(path)
    assert study.pump_path == PUMP and study.store == tmp_path / "sub" / "s.store"


def test_the_store_keeps_each_record_once_and_exactly(tmp_path):
    store = PointStore(tmp_path / "store")
    records = [{"key": f"{i:064x}", "status": "done", "outputs": {"x": 0.1 * i + 1e-17}}
               for i in range(7)]
    for r in records[:5]:
        store.write(r)
    assert store.pack() == 5 and not list((tmp_path / "store" / "records").glob("*/*.json"))
    for r in records[4:]:                 # record 4 twice: a kill between shard and journal
        store.write(r)
    reopened = PointStore(tmp_path / "store")
    got = reopened.records()
    assert sorted(got) == [r["key"] for r in records]
    assert all(got[r["key"]]["outputs"] == r["outputs"] for r in records)      # exact floats
    assert reopened.remove([records[0]["key"], records[6]["key"]]) == 2
    assert len(PointStore(tmp_path / "store").keys()) == 5
    with reopened.locked():
        with pytest.raises(InputError, match="in use"):
            with PointStore(tmp_path / "store").locked():
                pass
    assert json.loads((tmp_path / "store" / "lock").read_text().strip() or "0") > 0


@pytest.mark.parametrize(("name", "points"), [("relief_bridge", 44),
                                              ("clearance_tolerance_mc", 200),
                                              ("sobol_eta_v", 64 * 7),
                                              ("batch20", 20 * 16)])
def test_the_shipped_example_studies_load_and_expand(name, points):
    study = load_study(ROOT / "examples" / "studies" / f"{name}.toml")
    assert point_count(study) == points
    assert len({p.key for p in expand_points(study)}) == points


def test_a_summary_splits_into_outputs_and_run_to_run_timings():
    from gearpump.studies.study_points import flatten_summary

    outputs, timing = flatten_summary({
        "volumetric_efficiency": 0.98, "converged": True, "cavitation_model": "none",
        "wall_time_s": 1.25, "files": ["a.nc"], "ripple_harmonics_pa": [3.0, 2.0],
        "leakage_m3_s": {"tip_drive": 1e-7, "solve_time_s": 0.5}, "shape": [[1, 2], [3, 4]]})
    assert outputs == {"volumetric_efficiency": 0.98, "converged": True,
                       "cavitation_model": "none", "ripple_harmonics_pa": [3.0, 2.0],
                       "leakage_m3_s.tip_drive": 1e-7, "shape": [[1, 2], [3, 4]]}
    assert timing == {"wall_time_s": 1.25, "leakage_m3_s.solve_time_s": 0.5}
