"""User flow maps (issue 11 item 2): the compiled interpolation against scipy's, its slope and
the mapped kernels' derivatives against central differences, the factor on the Poiseuille
term only, the edge's refusals (key, value, rule), the flow and discharge-coefficient columns
against closed forms written here, and the shipped example against its stated model."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from gearpump.config.flow_maps import read_flow_map
from gearpump.errors import InputError
from gearpump.fluid.flow_laws import (
    gap_flow,
    gap_orifice_flow,
    mapped_gap_flow,
    mapped_opening_flow,
)
from gearpump.fluid.flow_maps import FlowMap, MapTables, map_factor, map_factors, pack_grids
from gearpump.studies.flow_maps import map_factor_of

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_MAP = ROOT / "examples" / "flow_maps" / "tip_factor.csv"
KEY = "lp.flow_maps.tip"


def write_map(tmp_path, rows, header="clearance [um],delta_p [bar],factor [-]", name="m.csv"):
    path = tmp_path / name
    path.write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    return path


def tables_of(*maps):
    hh, pp, ff, size = pack_grids(maps)
    empty_i, empty_f = np.zeros(0, dtype=np.int64), np.zeros((0, 0))
    return MapTables(empty_i, empty_f, empty_i, empty_f, hh, pp, ff, size)


def uneven_map():
    """A map with uneven grids and a factor that varies in both directions."""
    h = np.array([5e-6, 12e-6, 20e-6, 45e-6, 130e-6])
    p = np.array([0.0, 2e3, 4.3e4, 1e5, 6e5, 1e6])
    f = 1.0 + 0.3 * np.sin(h[:, None] * 3e4) * np.cos(p[None, :] / 4e5) + 0.1 * p[None, :] / 1e6
    return FlowMap(h, p, f)


# --- the interpolation ---------------------------------------------------------------------------

def test_compiled_interpolation_equals_scipy_on_the_example_map():
    table = read_flow_map(EXAMPLE_MAP, KEY, "tip")
    assert table.values.shape == (14, 11)          # thesis Tables 4 and 5
    fm = FlowMap(table.clearance, table.pressure_drop, table.values)
    rng = np.random.default_rng(11)
    h = rng.uniform(table.clearance[0], table.clearance[-1], 400)
    p = rng.uniform(table.pressure_drop[0], table.pressure_drop[-1], 400)
    # grid nodes and cell edges included
    hn, pn = np.meshgrid(table.clearance, table.pressure_drop, indexing="ij")
    h, p = np.concatenate([h, hn.ravel()]), np.concatenate([p, pn.ravel()])
    reference = table.interpolator()(np.column_stack([h, p]))
    assert np.allclose(map_factors(fm, h, p), reference, rtol=0, atol=1e-14)


def test_compiled_interpolation_equals_scipy_on_an_uneven_map():
    fm = uneven_map()
    from scipy.interpolate import RegularGridInterpolator

    scipy_map = RegularGridInterpolator((fm.clearance, fm.pressure_drop), fm.factor)
    rng = np.random.default_rng(5)
    h = rng.uniform(5e-6, 130e-6, 500)
    p = rng.uniform(0.0, 1e6, 500)
    assert np.allclose(map_factors(fm, h, p), scipy_map(np.column_stack([h, p])), rtol=0,
                       atol=1e-14)
    # the sign of the pressure difference does not matter
    assert np.array_equal(map_factors(fm, h, -p), map_factors(fm, h, p))


def test_outside_the_grid_the_factor_is_clamped_to_the_edge_values():
    fm = uneven_map()
    from scipy.interpolate import RegularGridInterpolator

    scipy_map = RegularGridInterpolator((fm.clearance, fm.pressure_drop), fm.factor)
    h = np.array([1e-6, 300e-6, 30e-6, 30e-6, 1e-6, 300e-6])
    p = np.array([5e4, 5e4, 3e6, 5e4, 9e9, 9e9])
    clamped = np.column_stack([np.clip(h, 5e-6, 130e-6), np.clip(p, 0.0, 1e6)])
    assert np.allclose(map_factors(fm, h, p), scipy_map(clamped), rtol=0, atol=1e-14)
    t = tables_of(fm)
    assert map_factor(t.clearance, t.pressure, t.factor, t.size, 0, 30e-6, 3e6)[1] == 0.0


def test_slope_is_the_derivative_of_the_interpolation():
    fm = uneven_map()
    t = tables_of(fm)
    for h, p in ((7e-6, 1e3), (30e-6, 2e4), (30e-6, 7e5), (100e-6, 9.9e5), (12e-6, 5e4)):
        step = 1e-3 * p
        up = map_factors(fm, h, p + step)
        down = map_factors(fm, h, p - step)
        slope = map_factor(t.clearance, t.pressure, t.factor, t.size, 0, h, p)[1]
        assert slope == pytest.approx((up - down) / (2 * step), rel=1e-9, abs=0)
        assert slope != 0.0


# --- the mapped kernels --------------------------------------------------------------------------

def test_factor_multiplies_the_poiseuille_term_only():
    """Factor 2: Q - q0 doubles, and at dP = 0 the gap still carries exactly its drag q0."""
    two = FlowMap(np.array([1e-6, 1e-3]), np.array([0.0, 1e8]), np.full((2, 2), 2.0))
    t = tables_of(two)
    g, q0, alpha, p_ref = 3e-12, 4e-7, 1.5e-8, 1e5
    for pa, pb in ((30e5, 1e5), (1e5, 20e5), (7e5, 6.9e5)):
        q_map = mapped_gap_flow(pa, pb, g, q0, alpha, p_ref, t, 0, 20e-6)[0]
        q = gap_flow(pa, pb, g, q0, alpha, p_ref)[0]
        assert q_map - q0 == pytest.approx(2.0 * (q - q0), rel=1e-13, abs=0)
    assert mapped_gap_flow(5e5, 5e5, g, q0, alpha, p_ref, t, 0, 20e-6)[0] == q0


def test_factor_on_the_discharge_coefficient_of_the_gap_orifice_law():
    """Factor F on C_d: the series law with k F, written here from dP = R Q + Q|Q|/(kF)^2."""
    half = FlowMap(np.array([1e-6, 1e-3]), np.array([0.0, 1e8]), np.full((2, 2), 0.5))
    t = tables_of(half)
    k, r = 2e-8, 3e9
    for dp in (1e3, 2e5, -8e6):
        q = mapped_opening_flow(dp, 0.0, k, 0.0, r, t, 0, 30e-6)[0]
        assert r * q + q * abs(q) / (0.5 * k) ** 2 == pytest.approx(dp, rel=1e-12, abs=0)
        assert q == pytest.approx(gap_orifice_flow(dp, 0.0, 0.5 * k, r)[0], rel=1e-14, abs=0)


@pytest.mark.parametrize("alpha", [0.0, 2e-8])
def test_mapped_gap_flow_derivatives_against_central_differences(alpha):
    fm = uneven_map()
    t = tables_of(fm)
    g, q0, p_ref, h = 4e-12, -3e-7, 1e5, 17e-6
    for pa, pb in ((3.2e5, 1.1e5), (1e5, 8e5), (9.5e5, 1.2e5)):
        _, dqa, dqb = mapped_gap_flow(pa, pb, g, q0, alpha, p_ref, t, 0, h)
        e = 1.0
        fa = [mapped_gap_flow(pa + s, pb, g, q0, alpha, p_ref, t, 0, h)[0] for s in (e, -e)]
        fb = [mapped_gap_flow(pa, pb + s, g, q0, alpha, p_ref, t, 0, h)[0] for s in (e, -e)]
        assert dqa == pytest.approx((fa[0] - fa[1]) / (2 * e), rel=1e-6, abs=0)
        assert dqb == pytest.approx((fb[0] - fb[1]) / (2 * e), rel=1e-6, abs=0)


def test_mapped_opening_flow_derivatives_against_central_differences():
    fm = uneven_map()
    t = tables_of(fm)
    k, r, h = 3e-8, 2e9, 40e-6
    for pa, pb in ((3.2e5, 1.1e5), (1e5, 8e5), (9.5e5, 1.2e5)):
        _, dqa, dqb = mapped_opening_flow(pa, pb, k, 0.0, r, t, 0, h)
        e = 1.0
        fa = [mapped_opening_flow(pa + s, pb, k, 0.0, r, t, 0, h)[0] for s in (e, -e)]
        fb = [mapped_opening_flow(pa, pb + s, k, 0.0, r, t, 0, h)[0] for s in (e, -e)]
        assert dqa == pytest.approx((fa[0] - fa[1]) / (2 * e), rel=1e-6, abs=0)
        assert dqb == pytest.approx((fb[0] - fb[1]) / (2 * e), rel=1e-6, abs=0)


# --- the edge: reading and refusing --------------------------------------------------------------

def grid_rows(hs=(10, 20, 40), ps=(0.5, 1, 5), value=lambda h, p: 1.0):
    return [f"{h},{p},{value(h, p)}" for h in hs for p in ps]


def test_a_map_is_read_in_any_row_order_with_units(tmp_path):
    rows = grid_rows(value=lambda h, p: 1.0 + h / 100 + p / 10)
    table = read_flow_map(write_map(tmp_path, rows[::-1]), KEY, "tip")
    assert np.allclose(table.clearance, [10e-6, 20e-6, 40e-6], rtol=1e-14)
    assert np.allclose(table.pressure_drop, [0.5e5, 1e5, 5e5], rtol=1e-14)
    assert table.values[2, 1] == pytest.approx(1.0 + 0.4 + 0.1, rel=1e-14, abs=0)


@pytest.mark.parametrize("rows, header, value, rule", [
    (grid_rows()[:-1], None, "m.csv", "regular grid"),                    # a point missing
    (grid_rows() + ["10,0.5,1"], None, "m.csv", "appears 2 times"),       # a point twice
    (grid_rows(value=lambda h, p: 0.0 if h == 20 else 1.0), None, "factor = 0", "> 0"),
    (grid_rows()[:-1] + ["40,5,abc"], None, "m.csv: line 10, factor = abc", "not a number"),
    (grid_rows(), "clearance,delta_p [bar],factor [-]", "m.csv: clearance = clearance",
     "needs a unit"),
    (grid_rows(), "clearance [um],delta_p [bar]", "m.csv", "exactly one of the columns"),
    (grid_rows(), "clearance [um],delta_p [bar],factor [mm]", "m.csv: factor = mm",
     "dimensionless"),
    (grid_rows(hs=(10,)), None, "m.csv", "at least 2 clearances"),
])
def test_bad_maps_are_refused_with_key_value_and_rule(tmp_path, rows, header, value, rule):
    path = write_map(tmp_path, rows, header or "clearance [um],delta_p [bar],factor [-]")
    with pytest.raises(InputError) as err:
        read_flow_map(path, KEY, "tip")
    assert err.value.key == KEY
    assert str(err.value.value).startswith(value)
    assert rule in err.value.rule


def test_a_column_for_another_gap_is_refused(tmp_path):
    path = write_map(tmp_path, grid_rows(), "clearance [um],delta_p [bar],"
                     "discharge_coefficient [-]")
    with pytest.raises(InputError, match="not for the tip gap"):
        read_flow_map(path, KEY, "tip")


def test_a_flow_column_gives_the_flow_over_the_poiseuille_flow(tmp_path):
    """flow = 2 x h^3 dp / (12 mu L), written here: factor 2 everywhere."""
    mu, length = 0.025, 1.2e-3
    rows = []
    for h in (10, 20, 40):
        for p in (0.5, 1, 5):
            q = 2.0 * (h * 1e-6) ** 3 * p * 1e5 / (12 * mu * length)
            rows.append(f"{h},{p},{q!r},1.2,25")
    path = write_map(tmp_path, rows, "clearance [um],delta_p [bar],flow [m^3/s/m],length [mm],"
                     "viscosity [mPa*s]")
    table = read_flow_map(path, KEY, "tip")
    assert table.length == pytest.approx(length, rel=1e-14, abs=0)
    assert table.viscosity == pytest.approx(mu, rel=1e-14, abs=0)
    assert np.allclose(map_factor_of(table, "tip", 0.6), 2.0, rtol=1e-12, atol=0)


def test_a_mesh_discharge_coefficient_is_a_factor_on_the_mesh_cd(tmp_path):
    path = write_map(tmp_path, grid_rows(value=lambda h, p: 0.72), "clearance [um],"
                     "delta_p [bar],discharge_coefficient [-]")
    table = read_flow_map(path, "lp.flow_maps.mesh", "mesh")
    assert np.allclose(map_factor_of(table, "mesh", 0.6), 1.2, rtol=1e-14, atol=0)


# --- the shipped example -------------------------------------------------------------------------

def _script():
    spec = importlib.util.spec_from_file_location(
        "make_tip_factor", ROOT / "examples" / "flow_maps" / "make_tip_factor.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_example_map_is_what_its_script_writes(tmp_path):
    _script().main(tmp_path / "again.csv")
    assert (tmp_path / "again.csv").read_bytes() == EXAMPLE_MAP.read_bytes()


def test_the_example_factors_solve_the_slot_with_entrance_and_exit_losses():
    """Each factor F gives q = F dp/R that satisfies dp = R q + K (rho/2)(q/h)^2 (the stated
    model, in its implicit form); thin films tend to 1."""
    mod = _script()
    table = read_flow_map(EXAMPLE_MAP, KEY, "tip")
    for i, h in enumerate(table.clearance):
        r = 12 * mod.VISCOSITY * mod.LAND / h ** 3
        for j, dp in enumerate(table.pressure_drop):
            q = table.values[i, j] * dp / r
            implicit = r * q + mod.LOSS * mod.DENSITY / 2 * (q / h) ** 2
            assert implicit == pytest.approx(dp, rel=1e-7, abs=0)
    assert table.values[0].min() > 0.9999
    assert 0.0 < table.values.min() < 0.5
    assert math.isclose(table.clearance[0], 5e-6) and math.isclose(table.pressure_drop[-1], 1e6)


def test_the_core_map_refuses_a_bad_grid_with_a_field_named_at_the_edge():
    from gearpump.errors import ModelError
    from gearpump.studies.inputs import PUMP_KEYS

    with pytest.raises(ModelError) as err:
        FlowMap(np.array([2e-5, 1e-5]), np.array([0.0, 1e5]), np.ones((2, 2)))
    assert PUMP_KEYS[err.value.field] == "lp.flow_maps"
    with pytest.raises(ModelError) as err:
        FlowMap(np.array([1e-5, 2e-5]), np.array([0.0, 1e5]), np.array([[1.0, 0.0], [1, 1]]))
    assert err.value.field == "flow_map_factor"
