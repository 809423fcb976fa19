"""LP table cache (issue 9): an entry is used only when it is intact and built for these inputs;
anything else is reported in one line, rebuilt and replaced; an unusable cache folder costs one
warning line and the tables are computed without it."""

from dataclasses import fields, replace

import numpy as np
import pytest

from gearpump.lp import cache
from gearpump.lp.tables import CycleTables

KEY = "0123456789abcdef0123"
OTHER_KEY = "fedcba9876543210fedc"


def small_tables(scale: float = 1.0) -> CycleTables:
    """A synthetic, consistent set of tables: 8 frames, 3 + 4 spaces, 2 links per frame."""
    n, z = 8, 7
    rng = np.random.default_rng(0)

    def per_cv(lo=0.0):
        return lo + rng.random((n, z))

    return CycleTables(
        step=0.1, n_steps=n, teeth=(3, 4), area=scale * per_cv(1.0), port_outlet=per_cv(),
        port_inlet=per_cv(), groove_outlet=per_cv(), groove_inlet=per_cv(),
        covered_arc=per_cv(), tip_sealed=per_cv(), tip_angle=per_cv(), space_angle=per_cv(),
        link_a=np.zeros((n, 2), dtype=np.int64), link_b=np.ones((n, 2), dtype=np.int64),
        link_width=rng.random((n, 2)), link_kind=np.zeros((n, 2), dtype=np.int64),
        link_radius=rng.random((n, 2)),
        jump=np.zeros((n, z)), load=rng.random((n, z, 2, 3)),
        in_window=rng.random((n, z)) > 0.5, min_throat=rng.random(n),
        full_area=(2.0, 2.0), tip_land=(1e-3, 1e-3), mid_thickness=(2e-3, 2e-3))


def assert_same(a: CycleTables, b: CycleTables):
    for f in fields(CycleTables):
        np.testing.assert_array_equal(np.asarray(getattr(a, f.name)),
                                      np.asarray(getattr(b, f.name)), err_msg=f.name)


def entry(tmp_path, tables=None, key=KEY):
    path = tmp_path / f"{KEY}.npz"
    path.write_bytes(cache._entry_bytes(tables or small_tables(), key))
    return path


def rewrite(path, **changes):
    """Rewrite the entry's arrays with ``changes``, keeping its stored checksum."""
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    arrays.update(changes)
    with open(path, "wb") as handle:
        np.savez(handle, **arrays)


def test_an_intact_entry_reads_back_identically(tmp_path):
    t = small_tables()
    assert_same(cache._load(entry(tmp_path, t), KEY), t)


@pytest.mark.parametrize("damage, reason", [
    (lambda p: p.write_bytes(b""), "cannot be read"),
    (lambda p: p.write_bytes(p.read_bytes()[: len(p.read_bytes()) // 2]), "cannot be read"),
    (lambda p: p.write_bytes(b"PK\x03\x04" + b"\x00" * 200), "cannot be read"),
    (lambda p: rewrite(p, area=1.01 * small_tables().area), "checksum"),
    (lambda p: rewrite(p, _key=np.array(OTHER_KEY)), "other inputs"),
    (lambda p: rewrite(p, _format=np.array("gearpump-lp-tables-0")), "format"),
])
def test_a_damaged_or_edited_entry_is_never_used(tmp_path, damage, reason):
    path = entry(tmp_path)
    damage(path)
    with pytest.raises(cache.CacheEntryError, match=reason):
        cache._load(path, KEY)


def test_a_flipped_byte_anywhere_is_refused_or_harmless(tmp_path):
    """Bit rot at any offset: the entry is refused, or (a byte of zip metadata such as a time
    stamp) it still reads back as exactly the tables that were stored."""
    t = small_tables()
    path = entry(tmp_path, t)
    good = path.read_bytes()
    refused = 0
    for offset in range(0, len(good), 31):
        bad = bytearray(good)
        bad[offset] ^= 0x40
        path.write_bytes(bytes(bad))
        try:
            assert_same(cache._load(path, KEY), t)
        except cache.CacheEntryError:
            refused += 1
    assert refused > 0.5 * len(range(0, len(good), 31))      # most bytes are data


def test_another_geometrys_tables_under_this_key_are_refused(tmp_path):
    """A well-formed entry of other inputs, copied under this entry's name."""
    path = entry(tmp_path, small_tables(scale=1.3), key=OTHER_KEY)
    with pytest.raises(cache.CacheEntryError, match="other inputs"):
        cache._load(path, KEY)


def test_an_entry_without_checksum_is_refused(tmp_path):
    """The format written before issue 9 (the bare fields)."""
    path = tmp_path / f"{KEY}.npz"
    t = small_tables()
    with open(path, "wb") as handle:
        np.savez(handle, **{f.name: np.asarray(getattr(t, f.name)) for f in fields(t)})
    with pytest.raises(cache.CacheEntryError, match="no checksum"):
        cache._load(path, KEY)


def test_inconsistent_shapes_are_refused_even_with_a_fresh_checksum(tmp_path):
    bad = replace(small_tables(), n_steps=9)
    with pytest.raises(cache.CacheEntryError, match="frames"):
        cache._load(entry(tmp_path, bad), KEY)
    bad = replace(small_tables(), area=np.full((8, 7), np.nan))
    with pytest.raises(cache.CacheEntryError, match="finite"):
        cache._load(entry(tmp_path, bad), KEY)


class FakeBuild:
    """Stands in for the geometry sweep: counts the builds."""

    def __init__(self):
        self.calls = 0

    def __call__(self, *args, **kwargs):
        self.calls += 1
        return small_tables()


FAKE_INPUTS = cache.TableInputs(outlet_port_angle=1.0, inlet_port_angle=1.0, angular_step=0.1,
                               flank_points=10)


@pytest.fixture
def fake_geometry(monkeypatch, tmp_path):
    build = FakeBuild()
    monkeypatch.setattr(cache, "build_cycle_tables", build)
    monkeypatch.setattr(cache, "tables_key", lambda *a: KEY)
    monkeypatch.setenv("GEARPUMP_CACHE", str(tmp_path / "cache"))
    monkeypatch.delenv(cache._WARNED_ENV, raising=False)
    return build


def cached(use_cache=True):
    return cache.cached_cycle_tables(None, FAKE_INPUTS, None, use_cache=use_cache)


def test_the_cache_builds_once_then_reads(fake_geometry, capsys):
    assert_same(cached(), small_tables())
    assert_same(cached(), small_tables())
    assert fake_geometry.calls == 1 and capsys.readouterr().err == ""


def test_a_damaged_entry_is_reported_rebuilt_and_replaced(fake_geometry, capsys):
    cached()
    path = cache.cache_dir() / f"{KEY}.npz"
    path.write_bytes(path.read_bytes()[:100])
    assert_same(cached(), small_tables())
    err = capsys.readouterr().err
    assert fake_geometry.calls == 2
    assert err.count("\n") == 1 and "warning" in err and str(path) in err and "rebuilt" in err
    assert_same(cache._load(path, KEY), small_tables())       # replaced by a good entry
    assert not list(path.parent.glob(".*.part"))


@pytest.mark.parametrize("make_unusable", [
    lambda root: root.write_text("a file where the cache folder should be"),
    lambda root: (root.mkdir(), (root / "lp-tables").write_text("a file")),
])
def test_an_unusable_cache_folder_warns_once_and_computes(fake_geometry, capsys, tmp_path,
                                                          monkeypatch, make_unusable):
    root = tmp_path / "cache"
    make_unusable(root)
    for _ in range(3):
        assert_same(cached(), small_tables())
    err = capsys.readouterr().err
    assert fake_geometry.calls == 3
    assert err.count("\n") == 1 and "cannot be used" in err and "computing without it" in err


def test_a_cache_under_proc_warns_once_and_computes(fake_geometry, capsys, monkeypatch):
    """/proc takes no new folder, even for root (where permission bits do not bind)."""
    monkeypatch.setenv("GEARPUMP_CACHE", "/proc/gearpump-cache")
    assert_same(cached(), small_tables())
    assert_same(cached(), small_tables())
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "/proc/gearpump-cache" in err


def test_a_failed_cache_write_warns_and_returns_the_tables(fake_geometry, capsys, monkeypatch):
    """A full disk at the moment of saving (ENOSPC from the write)."""
    import errno

    def full(*args, **kwargs):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(cache, "replace_file_bytes", full)
    assert_same(cached(), small_tables())
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "No space left on device" in err
    assert not (cache.cache_dir() / f"{KEY}.npz").exists()


def test_no_cache_means_no_file(fake_geometry):
    cached(use_cache=False)
    assert fake_geometry.calls == 1 and not cache.cache_dir().exists()
