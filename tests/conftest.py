"""Shared fixtures: one LP-table cache for the whole test run, never the user's."""

import pytest


@pytest.fixture(scope="session", autouse=True)
def lp_table_cache(tmp_path_factory):
    """``$GEARPUMP_CACHE`` for the run: a fresh folder, shared by every module (entries are
    keyed by the content of their inputs and checksummed, so sharing them is safe and
    computes each geometry's tables once). Tests of the cache itself set their own."""
    mp = pytest.MonkeyPatch()
    mp.setenv("GEARPUMP_CACHE", str(tmp_path_factory.mktemp("lp-cache")))
    yield
    mp.undo()


@pytest.fixture(scope="module")
def cache(lp_table_cache):
    """The run's cache, under the name the LP, loads and micromotion modules ask for."""
    return lp_table_cache
