"""LP model robustness (issue 9): a result keeps its promise, or the run is refused.

One test per wrong-answer class of the reliability campaign (each once delivered as a
result with exit status 0), the bounds of the [lp] numbers, the time budget, and the
physics of the guards (the delivery falls monotonically as the clearance opens, and stays
positive up to the thin-film bound). Runs use a 1 deg step on the Table 6 example pump.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from gearpump.budget import time_budget
from gearpump.config import load_pump_file
from gearpump.errors import BudgetError, ConvergenceError, InputError
from gearpump.lp.network import banded_order
from gearpump.studies.geometry import gear_pair_from_input
from gearpump.studies.lp import (
    MASS_BALANCE_PROMISE,
    accept_solution,
    check_lp_inputs,
    lp_budget,
    run_lp,
    solve_lp,
)

EXAMPLE = "examples/ch3_table6.toml"
COARSE = 'kinematics.angular_step="1 deg"'
#: the campaign's "converged" class: leakage above the displacement flow at the asked pressure
UNREACHABLE = ('casing.radial_clearance="60 um"', 'operating.outlet_pressure="215 bar"',
               'operating.speed="600 rpm"')


def pump_with(*overrides):
    return load_pump_file(EXAMPLE, [COARSE, *overrides])


_SOLUTIONS: dict = {}


def reference_solution():
    if "base" not in _SOLUTIONS:
        _SOLUTIONS["base"] = solve_lp(pump_with())
    return _SOLUTIONS["base"]


def test_an_unreachable_delivery_pressure_is_refused_not_delivered():
    """Was: converged, eta_v ~ 1e-14, 43 bar delivered for 215 bar asked, exit 0."""
    with pytest.raises(ConvergenceError) as err:
        run_lp(pump_with(*UNREACHABLE))
    assert err.value.key == "operating.outlet_pressure"
    assert "cannot reach" in err.value.rule and "bar" in err.value.rule


def test_a_prescribed_pressure_the_pump_cannot_hold_is_refused():
    """With the pressure imposed behind the line the same pump would run backwards."""
    with pytest.raises(ConvergenceError) as err:
        run_lp(pump_with(*UNREACHABLE, 'lp.delivery="pressure"'))
    assert err.value.key == "operating.outlet_pressure"
    assert "eta_v = -" in err.value.rule


@pytest.mark.parametrize("key, value, si", [("casing.lateral_clearance", '"10 m"', 10.0),
                                            ("casing.radial_clearance", '"1e30 um"', (1e24, 1e24))])
def test_absurd_clearances_are_refused_by_the_schema_and_by_the_lp(key, value, si):
    """Was: a negative eta_v (10 m) and a ZeroDivisionError (1e30 um). The pump file refuses
    them (relative to the module); a pump built around the schema meets the LP's own check."""
    with pytest.raises(InputError) as err:
        pump_with(f"{key}={value}")
    assert err.value.key.startswith(key) and "x the normal module" in err.value.rule
    pump = pump_with()
    bad = pump.model_copy(update={"casing": pump.casing.model_copy(
        update={key.split(".")[1]: si})})
    with pytest.raises(InputError) as err:
        check_lp_inputs(bad, gear_pair_from_input(pump.gears))
    assert err.value.key == key
    assert "thin film" in err.value.rule and "must lie in (0, " in err.value.rule


def test_clearances_beyond_the_thin_film_law_are_refused_by_key():
    """Within the pump file's rule (half a module) but beyond the LP's thin-film law."""
    key = "casing.radial_clearance"
    pump = pump_with(f'{key}=["20 um", "200 um"]')
    with pytest.raises(InputError) as err:
        check_lp_inputs(pump, gear_pair_from_input(pump.gears))
    assert err.value.key == key
    assert "thin film" in err.value.rule and "must lie in (0, " in err.value.rule


def test_a_non_positive_clearance_that_bypassed_the_schema_is_refused():
    """``validate`` builds pumps from CSV rows; the LP checks the sign itself."""
    pump = pump_with()
    bad = pump.model_copy(update={"casing": pump.casing.model_copy(
        update={"lateral_clearance": -1e-5})})
    with pytest.raises(InputError) as err:
        check_lp_inputs(bad, gear_pair_from_input(pump.gears))
    assert err.value.key == "casing.lateral_clearance" and "-10 um" in err.value.one_line()


def test_delivery_falls_with_clearance_and_stays_positive_up_to_the_bound():
    """Leakage grows as h^3: eta_v falls monotonically; near the bound it is small but a
    sane result (0 < eta_v < 1, mass balance kept), never negative."""
    etas = []
    for h in ("20 um", "60 um", "120 um"):      # the bound is 126 um for this pump
        d = run_lp(pump_with(f'casing.radial_clearance="{h}"')).to_dict()
        assert d["converged"] and d["mass_balance_error"] <= MASS_BALANCE_PROMISE
        assert abs(d["mean_outlet_pressure_pa"] - 29.01325e5) < 0.01 * 28e5
        etas.append(d["volumetric_efficiency"])
    assert 1.0 > etas[0] > etas[1] > etas[2] > 0.0
    # laminar leakage ~ h^3 dominates at 120 um: the loss grows far faster than h
    assert (1 - etas[2]) / (1 - etas[1]) > 2.0


@pytest.mark.parametrize("setting, needle", [
    ('lp.newton_tolerance="1e-30 Pa"', "lp.newton_tolerance"),
    ('lp.newton_tolerance="1 kPa"', "lp.newton_tolerance"),
    ("lp.periodic_tolerance=0", "lp.periodic_tolerance"),
    ("lp.periodic_tolerance=1e-30", "lp.periodic_tolerance"),
    ('lp.micromotion_tolerance="0 m"', "lp.micromotion_tolerance"),
    ("lp.transition_reynolds=1e9", "lp.transition_reynolds"),
    ('lp.outlet_volume="5 m^3"', "lp.outlet_volume"),
    ('lp.line_diameter="3 m"', "lp.line_diameter"),
    ("lp.max_cycles=1", "lp.max_cycles"),
])
def test_every_lp_number_is_bounded(setting, needle):
    with pytest.raises(InputError) as err:
        pump_with(setting)
    assert err.value.key == needle
    assert "must" in err.value.rule


def test_too_few_cycles_is_a_refusal_naming_max_cycles():
    with pytest.raises(ConvergenceError) as err:
        run_lp(pump_with("lp.max_cycles=3"))
    assert err.value.key == "lp.max_cycles" and err.value.value == 3
    assert "periodic state was not reached" in err.value.rule


def test_a_spent_time_budget_stops_the_table_build_and_the_cycles():
    pump = pump_with()
    with time_budget(0.0), pytest.raises(BudgetError) as err:
        solve_lp(pump, use_cache=False)       # the table build checks it per frame
    # neutral field (the CLI shows --max-time); the study names the rule's angular step
    assert err.value.field == "max_time" and err.value.key == "max_time"
    assert "LP table frame 1 of 21" in err.value.rule
    assert err.value.rule.endswith("use a coarser kinematics.angular_step")
    tables = reference_solution().tables
    with time_budget(0.0), pytest.raises(BudgetError) as err:
        solve_lp(pump, tables=tables)         # tables given: the cycles check it
    assert "LP cycle 1 of at most 2000" in err.value.rule


def test_the_budget_is_stated_before_the_run_and_reported():
    pump = pump_with()
    b = lp_budget(pump)
    assert b["table_frames"] == 21 and b["max_cycles"] == pump.lp.max_cycles
    assert b["max_newton_iterations"] >= b["max_cycles"] * b["table_frames"]
    d = run_lp(pump).to_dict()
    assert d["budget"] == b
    assert d["cycles"] <= b["max_cycles"]


@pytest.mark.parametrize("field, value, key", [
    ("mass_balance_error", 3e-6, "lp.newton_tolerance"),     # the campaign's 3e-6 class
    ("converged", False, "lp.max_cycles"),
])
def test_the_guard_refuses_a_broken_promise(field, value, key):
    sol = dataclasses.replace(reference_solution(), **{field: value})
    with pytest.raises(ConvergenceError) as err:
        accept_solution(sol, pump_with(), pressure_match=0.01)
    assert err.value.key == key


def test_the_guard_refuses_negative_absolute_pressures_and_non_finite_numbers():
    sol = reference_solution()
    pressures = sol.pressures.copy()
    pressures[3, 0] = -2e4
    with pytest.raises(ConvergenceError) as err:
        accept_solution(dataclasses.replace(sol, pressures=pressures), pump_with(), None)
    assert err.value.key == "operating.speed" and "negative absolute" in err.value.rule
    pressures[3, 0] = math.nan
    with pytest.raises(ConvergenceError) as err:
        accept_solution(dataclasses.replace(sol, pressures=pressures), pump_with(), None)
    assert err.value.key == "kinematics.angular_step"


def test_the_guard_accepts_the_reference_solution():
    accept_solution(reference_solution(), pump_with(), pressure_match=0.01)


def test_bandwidth_order_of_two_rings_is_narrow_and_a_permutation():
    """Two rings of 30 and 40 nodes joined at one point: natural numbering has bandwidth
    ~ the ring size (the wrap-around link), the order found keeps it a few nodes wide."""
    a = np.concatenate([np.arange(30), 30 + np.arange(40), [0]])
    b = np.concatenate([(np.arange(30) + 1) % 30, 30 + (np.arange(40) + 1) % 40, [30]])
    order, band = banded_order(70, [(a, b)])
    assert sorted(order.tolist()) == list(range(70))
    assert band <= 4


def test_the_fine_grid_keeps_sizing_the_load_to_the_asked_pressure():
    """Grid sequencing: the fine grid leaks differently from the 1 deg start, so the load
    orifice is sized on; the line then sits at the asked pressure (measured 2e-5 of the
    rise; with the coarse load kept, 6.6e-4 here and 5.6e-2 on the Table 1 pump)."""
    d = run_lp(pump_with('kinematics.angular_step="0.5 deg"')).to_dict()
    assert abs(d["mean_outlet_pressure_pa"] - 29.01325e5) < 2e-4 * 28e5


def test_every_jacobian_entry_of_the_pump_lies_in_the_stated_band():
    """The banded elimination is exact only if no branch joins two CVs further apart than
    the stated half-bandwidth in the block's order (outside it a wrong Jacobian would only
    slow Newton down, the residual being exact, so the results alone cannot show it)."""
    net = reference_solution().network
    n_cv = net.n_slices * net.cvs_per_slice
    assert sorted(net.block_nodes[0].tolist()) == list(range(n_cv))
    assert np.array_equal(net.node_local[net.block_nodes[0]], np.arange(n_cv))
    band = int(net.block_band[0])
    assert band < n_cv // 3                     # the natural numbering needs ~ z1 + z2
    for a, b in ((net.orifice_a, net.orifice_b), (net.linear_a, net.linear_b)):
        cv = (a >= 0) & (a < n_cv) & (b >= 0) & (b < n_cv)
        assert np.all(np.abs(net.node_local[a[cv]] - net.node_local[b[cv]]) <= band)
