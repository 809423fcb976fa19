"""The fuzz harness's judge: each class of outcome is recognised, so that the campaign can fail
for the right reasons (a harness that calls everything "ok" would be a test that cannot fail)."""

from __future__ import annotations

import copy
import json
import math
import warnings

import pytest

from fuzz.harness import classify, run_case
from fuzz.strategies import ROOT, Case

LP_ARGV = ("lp", "examples/ch3_table6.toml", "--json", "--max-time", "60")
ASKED = {"outlet_pressure": 29.01325e5, "inlet_pressure": 1.01325e5, "speed": 3020 * math.pi / 30}
LP_RESULT = {
    "volumetric_efficiency": 0.99755, "mass_balance_error": 2.6e-13, "converged": True,
    "theoretical_flow_m3_s": 4.07698e-5, "mean_outlet_flow_m3_s": 0.99755 * 4.07698e-5,
    "displacement_m3_per_rev": 8.09996e-7,
    "mean_outlet_pressure_pa": 29.0137e5, "min_pressure_pa": 861.2,
    "leakage_m3_s": {"tip_drive": 3.7e-7, "lateral_drive": 6.9e-8}, "files": [],
}
REFUSAL = 'error: gears.facewidth = "-1 mm": must be > 0\n'


def lp_outcome(change=None, **kwargs):
    data = copy.deepcopy(LP_RESULT)
    (change or (lambda d: None))(data)
    arguments = {"code": 0, "out": json.dumps(data), "err": "", **kwargs}
    return classify(Case("lp", LP_ARGV, "design", ASKED), **arguments)


def test_a_result_that_holds_its_checks_is_ok():
    assert lp_outcome().kind == "ok"


@pytest.mark.parametrize("change, words", [
    (lambda d: d.update(mass_balance_error=40.0), "mass balance"),
    (lambda d: d.update(converged=False), "converged"),
    (lambda d: d.update(volumetric_efficiency=1e-14 - 1e-13), "volumetric efficiency"),
    (lambda d: d.update(mean_outlet_pressure_pa=19e5), "asked"),
    (lambda d: d.update(min_pressure_pa=-3e4), "negative absolute pressure"),
    (lambda d: d.update(volumetric_efficiency=None), "null"),
    (lambda d: d.pop("mass_balance_error"), "lacks"),
    (lambda d: d.update(theoretical_flow_m3_s=2 * 4.07698e-5,
                        mean_outlet_flow_m3_s=0.99755 * 2 * 4.07698e-5), "theoretical flow"),
    (lambda d: d.update(mean_outlet_flow_m3_s=4.07698e-5), "mean outlet flow"),
])
def test_a_result_that_breaks_its_checks_is_wrong(change, words):
    outcome = lp_outcome(change)
    assert outcome.kind == "wrong" and words in outcome.reason and outcome.failed


def test_nan_in_the_json_is_wrong():
    outcome = lp_outcome(out=json.dumps(LP_RESULT).replace("0.99755", "NaN"))
    assert outcome.kind == "wrong"


def test_the_one_line_refusal_is_a_refusal_and_anything_messier_is_not():
    assert lp_outcome(code=2, out="", err=REFUSAL).kind == "refusal"
    assert lp_outcome(code=2, out="", err="error: gearpump lp: bad flag (see help)\n").kind == "refusal"
    assert lp_outcome(code=2, out="", err="usage: gearpump lp\n" + REFUSAL).kind == "messy"
    assert lp_outcome(code=2, out="", err="something went wrong\n").kind == "messy"
    long_line = f'error: lp.x = "{"1" * 700}": too long\n'
    assert lp_outcome(code=2, out="", err=long_line).kind == "messy"
    with warnings.catch_warnings(record=True) as leaked:
        warnings.simplefilter("always")
        warnings.warn("divide by zero", RuntimeWarning, stacklevel=1)
    assert lp_outcome(code=2, out="", err=REFUSAL, leaked=leaked).kind == "messy"


def test_internal_errors_and_hangs_are_failures():
    internal = "gearpump: internal error: ZeroDivisionError: float division by zero\n"
    assert lp_outcome(code=1, out="", err=internal).kind == "internal"
    assert lp_outcome(exc=RecursionError("deep")).kind == "internal"
    assert lp_outcome(wall=60 + 11.0).kind == "hang"
    assert lp_outcome(wall=60 + 9.0).kind == "ok"


def test_real_runs_are_judged_by_their_own_numbers(monkeypatch):
    monkeypatch.chdir(ROOT)
    ok = run_case(Case("check", ("check", "examples/ch2_table1.toml", "--json",
                                 "--max-time", "30"), "design"))
    assert ok.kind == "ok", ok.report()
    refused = run_case(Case("check", ("check", "examples/ch2_table1.toml", "--json", "--set",
                                      'gears.facewidth="-1 mm"', "--max-time", "30"), "malformed"))
    assert refused.kind == "refusal" and "gears.facewidth" in refused.reason


def test_a_bearing_result_is_held_against_the_sommerfeld_number():
    argv = ("bearing", "--json", "--max-time", "30")
    asked = {"diameter": 0.012, "length": 0.01, "radial_clearance": 12e-6, "viscosity": 0.018,
             "speed": 100 * math.pi, "load": 2000.0}
    result = {"eccentricity_ratio": 0.93, "min_film_thickness_m": 12e-6 * 0.07,
              "sommerfeld_number": 0.0135, "load_n": 2000.0,
              "stiffness_n_per_m": [[2.6e9, 1.1e9], [3e8, 3.1e8]],
              "damping_ns_per_m": [[6.1e6, 1.2e6], [1.2e6, 5e5]]}
    case = Case("bearing", argv, "design", asked)
    assert classify(case, 0, json.dumps(result), "").kind == "ok"
    result["sommerfeld_number"] *= 2
    assert classify(case, 0, json.dumps(result), "").kind == "wrong"


def test_a_refusal_that_blames_a_flag_the_run_was_not_given_is_misleading():
    case = Case("modal", ("modal", "examples/ch2_table1.toml", "--json", "--max-time", "30"),
                "issue-9", fault="dynamics.mesh_stiffness")
    err = 'error: --speeds = "2000 rpm": too slow for the explicit integrator; use higher speeds\n'
    assert classify(case, 2, "", err).kind == "misleading"
    assert classify(case, 2, "", REFUSAL).kind == "refusal"


def test_a_result_for_a_value_that_must_be_refused_is_wrong():
    argv = ("dynamics", "examples/ch2_table1.toml", "--json", "--pressures", "10,,20bar",
            "--max-time", "30")
    case = Case("dynamics", argv, "malformed:flag--pressures", fault="--pressures",
                must_refuse=True)
    result = {"converged_points": 2, "points": 2, "mesh_force_rms_n": [[70.0], [71.0]],
              "outlet_pressures_pa": [1e6, 2e6]}
    outcome = classify(case, 0, json.dumps(result), "")
    assert outcome.kind == "wrong" and "--pressures" in outcome.reason


def test_a_flag_blamed_for_a_hostile_pump_file_key_is_misleading():
    argv = ("dynamics", "examples/ch2_table1.toml", "--json", "--set",
            'dynamics.mesh_stiffness="1e20 N/m"', "--speeds", "2000:2000:1", "--max-time", "30")
    case = Case("dynamics", argv, "malformed:extreme", fault="dynamics.mesh_stiffness")
    err = 'error: --speeds = "2000 rpm": too slow for the explicit integrator; use higher speeds\n'
    assert classify(case, 2, "", err).kind == "misleading"


def test_blaming_the_set_flag_for_a_malformed_key_path_is_a_refusal():
    argv = ("check", "examples/ch2_table1.toml", "--json", "--set", 'gears.facewidth.x="1 mm"',
            "--max-time", "30")
    case = Case("check", argv, "malformed:key", fault="gears.facewidth.x", must_refuse=True)
    err = ("error: --set = \"gears.facewidth.x=\\\"1 mm\\\"\": 'gears.facewidth' is not a table, "
           "so 'gears.facewidth.x' cannot be set\n")
    assert classify(case, 2, "", err).kind == "refusal"
