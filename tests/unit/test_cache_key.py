"""The LP-table cache key: a content hash of the inputs that change the tables, plus the
package version and the source of the modules that build them (no hand-bumped version)."""

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from shapely.geometry import Polygon

from gearpump.config import load_pump_file
from gearpump.lp import cache
from gearpump.studies.geometry import gear_pair_from_input

ROOT = Path(__file__).resolve().parents[2]
PUMP = ROOT / "examples" / "ch3_table6.toml"
OUTLET, INLET = Polygon([(0, 0), (1e-3, 0), (1e-3, 2e-3)]), Polygon([(0, 0), (0, 1e-3), (1e-3, 0)])


@pytest.fixture(scope="module")
def pair():
    return gear_pair_from_input(load_pump_file(PUMP).gears)


def key(pair, outlet=0.5, inlet=0.6, grooves=(OUTLET, INLET), step=0.01, points=120):
    return cache.tables_key(pair, outlet, inlet, grooves, step, points)


def test_every_table_input_changes_the_key_and_equal_inputs_share_it(pair):
    base = key(pair)
    assert key(gear_pair_from_input(load_pump_file(PUMP).gears)) == base   # rebuilt, same
    moved = Polygon([(0, 0), (1e-3, 0), (1e-3, 2e-3 + 1e-6)])            # one point, 1 um
    variants = [
        key(dataclasses.replace(pair, tip_radius=(pair.tip_radius[0] + 1e-9, pair.tip_radius[1]))),
        key(dataclasses.replace(pair, profile_shift=(pair.profile_shift[0] + 1e-6,
                                                     pair.profile_shift[1]))),
        key(pair, outlet=0.5 + 1e-9), key(pair, inlet=0.6 + 1e-9),
        key(pair, grooves=(moved, INLET)), key(pair, grooves=(INLET, OUTLET)),
        key(pair, grooves=None), key(pair, step=0.01 * (1 + 1e-12)), key(pair, points=121),
    ]
    assert len({base, *variants}) == len(variants) + 1


def test_the_builder_modules_are_the_table_code_and_its_imports_only():
    modules = set(cache.builder_modules())
    assert {"gearpump.lp.tables", "gearpump.lp.mesh_cells", "gearpump.kinematics.mesh_frame",
            "gearpump.geometry.gear_pair", "gearpump.geometry.involute"} <= modules
    assert "gearpump.parallel" in modules          # imported inside a function of lp.tables
    assert not any(m.startswith(("gearpump.cli", "gearpump.studies", "gearpump.plotting",
                                 "gearpump.results", "gearpump.dynamics", "gearpump.config"))
                   for m in modules)


@pytest.mark.parametrize("module", ["gearpump.lp.tables", "gearpump.geometry.involute",
                                    "gearpump.parallel"])
def test_editing_a_builder_module_changes_the_key(monkeypatch, module):
    before = cache.builders_hash()
    real = cache._source_of
    monkeypatch.setattr(cache, "_source_of",
                        lambda name: real(name) + (b"\n# edited\n" if name == module else b""))
    after = cache.builders_hash()
    assert after != before
    monkeypatch.undo()
    assert cache.builders_hash() == before          # a pure function of the sources


def test_editing_an_unrelated_module_keeps_the_key(monkeypatch):
    before = cache.builders_hash()
    real = cache._source_of
    monkeypatch.setattr(cache, "_source_of", lambda name: real(name) + (
        b"# edited\n" if name == "gearpump.cli.main" else b""))
    assert cache.builders_hash() == before


def test_a_new_package_version_changes_the_key(monkeypatch):
    before = cache.builders_hash()
    monkeypatch.setattr(cache, "_package_version", lambda: "99.0.0")
    assert cache.builders_hash() != before


# --- a stale entry is detected, reported, rebuilt and replaced --------------------------------

KEY = "00112233445566778899"


def small_tables():
    from gearpump.lp.tables import CycleTables

    n, z = 8, (3, 3)
    values = {}
    for f in dataclasses.fields(CycleTables):
        values[f.name] = None
    values.update(step=0.1, n_steps=n, teeth=z, full_area=(1.0, 1.0), tip_land=(1.0, 1.0),
                  mid_thickness=(1.0, 1.0), in_window=np.zeros((n, 6), dtype=bool),
                  link_a=np.zeros((n, 1), dtype=np.int64), link_b=np.zeros((n, 1), dtype=np.int64),
                  link_kind=np.zeros((n, 1), dtype=np.int64), min_throat=np.ones(n),
                  load=np.ones((n, 6, 2, 5)))
    for name, v in values.items():
        if v is None:
            values[name] = np.ones((n, 6))
    return CycleTables(**values)


FAKE_INPUTS = cache.TableInputs(outlet_port_angle=1.0, inlet_port_angle=1.0, angular_step=0.1,
                               flank_points=10)


def test_an_entry_built_by_other_code_is_reported_rebuilt_and_replaced(monkeypatch, tmp_path,
                                                                        capsys):
    builds = []
    monkeypatch.setattr(cache, "build_cycle_tables", lambda *a, **k: builds.append(1) or
                        small_tables())
    monkeypatch.setattr(cache, "tables_key", lambda *a: KEY)
    monkeypatch.setenv("GEARPUMP_CACHE", str(tmp_path))
    monkeypatch.delenv(cache._WARNED_ENV, raising=False)
    path = cache.cache_dir() / f"{KEY}.npz"
    path.parent.mkdir(parents=True)
    path.write_bytes(cache._entry_bytes(small_tables(), KEY, builders="f" * 20))  # other code
    cache.cached_cycle_tables(None, FAKE_INPUTS, None)
    err = capsys.readouterr().err
    assert builds == [1] and "is stale" in err and "f" * 20 in err and err.count("\n") == 1
    with np.load(path) as data:                                 # replaced by this code's entry
        assert str(data["_builders"]) == cache.builders_hash()
    cache.cached_cycle_tables(None, FAKE_INPUTS, None)             # now read, not rebuilt
    assert builds == [1] and capsys.readouterr().err == ""
