"""User flow maps in the LP network (issue 11 item 2): a map of ones changes no bit, a tip map
of factor 2 doubles the tip's pressure flow as built and in the loss budget (same pressure
field) and leaves its drag alone, refusals at load time (clearance) and at solve time
(pressure difference) name the key, and ``extrapolate`` clamps to the edge values. Runs use a
1 deg step on the Table 6 example."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gearpump.config import load_pump_file
from gearpump.errors import InputError
from gearpump.fluid.flow_laws import gap_flows
from gearpump.lp.network import LINEAR_KINDS
from gearpump.lp.postprocess import branch_flows, leakage_budget
from gearpump.studies.lp import derived_solution, lp_problem, solve_lp, zero_pressure_pump

EXAMPLE = "examples/ch3_table6.toml"
COARSE = 'kinematics.angular_step="1 deg"'
_RUNS: dict = {}


@pytest.fixture(scope="module")
def maps_dir(tmp_path_factory):
    d = tmp_path_factory.mktemp("maps")

    def write(name, hs, ps, value):
        rows = ["clearance [um],delta_p [bar],factor [-]"]
        rows += [f"{h},{p},{value}" for h in hs for p in ps]
        (d / name).write_text("\n".join(rows) + "\n", encoding="utf-8")

    wide = ((1, 500), (0, 1000))
    write("ones.csv", *wide, 1)
    write("two.csv", *wide, 2)
    write("two_narrow.csv", (25, 30), (1, 2), 2)     # 20 um and most dp lie outside
    return d


def run(*overrides):
    if overrides not in _RUNS:
        _RUNS[overrides] = solve_lp(load_pump_file(EXAMPLE, [COARSE, *overrides]))
    return _RUNS[overrides]


def maps(d, extrapolate=False, **kinds):
    out = [f'lp.flow_maps.{k}="{d / v}"' for k, v in kinds.items()]
    return (*out, f"lp.flow_maps.extrapolate={'true' if extrapolate else 'false'}")


def test_a_map_of_ones_on_every_gap_changes_no_bit(maps_dir):
    base = run()
    ones = run(*maps(maps_dir, True, tip="ones.csv", lateral="ones.csv", mesh="ones.csv"))
    assert ones.network.map_kinds == ("tip", "lateral", "mesh")
    assert np.count_nonzero(ones.network.maps.orifice_map >= 0) > 0
    assert np.array_equal(ones.pressures, base.pressures)
    assert np.array_equal(ones.boundary_flow, base.boundary_flow)
    assert ones.cycles == base.cycles


def test_tip_factor_two_doubles_the_tip_pressure_flow_as_built(maps_dir):
    """At the same pressure field, every tip column's Q - q0 doubles (the lateral and the
    other columns do not move), and the kernels' q0 is the network's drag."""
    base = run()
    pump2 = load_pump_file(EXAMPLE, [COARSE, *maps(maps_dir, tip="two.csv")])
    net2 = lp_problem(pump2, tables=base.tables).network
    assert np.array_equal(net2.linear_g, base.network.linear_g)     # the law is not frozen
    q_or, q_lin = branch_flows(base)
    q_or2, q_lin2 = branch_flows(dataclasses.replace(base, network=net2))
    n = base.tables.n_steps
    tip = net2.linear_kind[0] == LINEAR_KINDS.index("tip")
    live = net2.linear_a[:n] >= 0
    q0 = np.where(live, net2.linear_q0[:n], 0.0)
    assert np.any(live[:, tip])
    assert np.allclose((q_lin2 - q0)[:, tip], 2.0 * (q_lin - q0)[:, tip], rtol=1e-12,
                       atol=1e-22)
    assert np.array_equal(q_lin2[:, ~tip], q_lin[:, ~tip])
    assert np.array_equal(q_or2, q_or)
    # the array wrapper without maps is the built-in law (the factor is the map's only)
    pa = np.full(3, 20e5)
    assert np.array_equal(gap_flows(pa, 1e5, 1e-12, 0.0, 0.0, 1e5), 1e-12 * 19e5 * np.ones(3))


def test_tip_factor_two_doubles_the_tip_poiseuille_entry_of_the_budget(maps_dir):
    """The budget books the factor in the tip's Poiseuille entry, not its drag: on the same
    pressure fields (operating and dp -> 0), tip_poiseuille doubles within 1 %."""
    base = run()
    pump = load_pump_file(EXAMPLE, [COARSE])
    zero = derived_solution(pump, base.tables)[0]
    pump2 = load_pump_file(EXAMPLE, [COARSE, *maps(maps_dir, tip="two.csv")])
    net2 = lp_problem(pump2, tables=base.tables).network
    net2z = lp_problem(zero_pressure_pump(pump2), tables=base.tables).network
    b1 = leakage_budget(base, zero)
    b2 = leakage_budget(dataclasses.replace(base, network=net2),
                        dataclasses.replace(zero, network=net2z))
    assert b1["tip_poiseuille"] > 0.0
    assert b2["tip_poiseuille"] == pytest.approx(2.0 * b1["tip_poiseuille"], rel=0.01, abs=0)
    assert b2["tip_drag"] == pytest.approx(b1["tip_drag"], abs=1e-15)


def test_a_solved_tip_factor_two_raises_the_tip_leakage(maps_dir):
    """Solved with the map, the tip's pressure flow at the cut rises, by more than the factor
    (measured 2.26: the stiffer tip ladder carries the pressure further against the face
    drains), and the delivery falls."""
    base, two = run(), run(*maps(maps_dir, tip="two.csv"))
    pump = load_pump_file(EXAMPLE, [COARSE])
    pump2 = load_pump_file(EXAMPLE, [COARSE, *maps(maps_dir, tip="two.csv")])
    b1 = leakage_budget(base, derived_solution(pump, base.tables)[0])
    b2 = leakage_budget(two, derived_solution(pump2, two.tables)[0])
    assert b2["tip_poiseuille"] > 2.0 * b1["tip_poiseuille"]
    assert two.boundary_flow[:, 1].mean() < base.boundary_flow[:, 1].mean()


def test_a_clearance_outside_the_map_is_refused_at_load_time(maps_dir):
    pump = load_pump_file(EXAMPLE, [COARSE, *maps(maps_dir, tip="two_narrow.csv")])
    with pytest.raises(InputError) as err:
        lp_problem(pump)
    assert err.value.key == "lp.flow_maps.tip"
    assert err.value.value == "20 um"
    assert "clearance outside the map's range [25, 30] um" in err.value.rule
    assert "extrapolate" in err.value.rule


def test_a_pressure_difference_outside_the_map_is_refused_at_solve_time():
    with pytest.raises(InputError) as err:
        run('lp.flow_maps.tip="flow_maps/tip_factor.csv"')      # relative to the pump file
    assert err.value.key == "lp.flow_maps.tip"
    assert err.value.value.endswith(" bar")
    assert "pressure difference outside the map's range [0.02, 10] bar" in err.value.rule


def test_extrapolate_clamps_to_the_edge_values(maps_dir):
    """A constant-2 map over 25-30 um and 1-2 bar, clamped, is the constant-2 map that
    covers everything: the same bits."""
    narrow = run(*maps(maps_dir, True, tip="two_narrow.csv"))
    wide = run(*maps(maps_dir, tip="two.csv"))
    assert np.array_equal(narrow.pressures, wide.pressures)
    assert not np.array_equal(wide.pressures, run().pressures)
