"""Parts of the explorer without a server: display rows, the preview's step and its reuse of
the pair drawing, and a job that is cancelled."""

import math
from pathlib import Path

import pytest

import gearpump as gp
from gearpump.explorer.compute import PREVIEW_STEP, preview_payload, summary_rows
from gearpump.explorer.jobs import Jobs

PUMP = Path(__file__).resolve().parents[2] / "examples" / "ch3_table6.toml"


def test_summary_rows_show_si_values_in_display_units():
    rows = {r["name"]: r for r in summary_rows({
        "peak_pressure_pa": 2.5e6, "mean_outlet_flow_m3_s": 4e-5, "tip_radius_m": 9.6e-3,
        "displacement_m3_per_rev": 8.1e-7, "volumetric_efficiency": 0.986, "converged": True,
        "cavitation_model": "none", "nan_value": float("nan")})}
    assert (rows["peak_pressure_pa"]["value"], rows["peak_pressure_pa"]["unit"]) == ("25", "bar")
    assert (rows["mean_outlet_flow_m3_s"]["value"], rows["mean_outlet_flow_m3_s"]["unit"]) == \
        ("2.4", "L/min")
    assert (rows["tip_radius_m"]["value"], rows["tip_radius_m"]["unit"]) == ("9.6", "mm")
    assert rows["displacement_m3_per_rev"]["value"] == "0.81"
    assert rows["volumetric_efficiency"]["si"] == 0.986
    assert set(rows) == {"peak_pressure_pa", "mean_outlet_flow_m3_s", "tip_radius_m",
                         "displacement_m3_per_rev", "volumetric_efficiency"}


def test_the_preview_is_coarse_and_redraws_the_pair_only_when_its_section_changes():
    pump = gp.load_pump(PUMP)                                    # the file's 0.1 deg step
    first = preview_payload(pump)
    assert first["step_deg"] == pytest.approx(math.degrees(PREVIEW_STEP))
    pngs = {f["id"]: f["png"] for f in first["figures"]}
    from gearpump.explorer import compute

    drawn = len(compute._PAIR_PNGS)
    wider = {f["id"]: f["png"] for f in preview_payload(
        pump.replace({"gears.facewidth": "9 mm"}))["figures"]}
    assert wider["pair"] == pngs["pair"] and wider["kinematics"] != pngs["kinematics"]
    assert len(compute._PAIR_PNGS) == drawn                     # reused, not drawn again
    other = {f["id"]: f["png"] for f in preview_payload(
        pump.replace({"gears.teeth": [15, 15]}))["figures"]}
    assert other["pair"] != pngs["pair"]
    # displacement at the preview's step against the file's step (Table 6: 0.81 cm^3/rev)
    fine = gp.run_geometry(pump).summary()["displacement_m3_per_rev"] * 1e6
    assert first["displacement_cm3_per_rev"] == pytest.approx(fine, rel=5e-4)


def test_a_cancelled_job_stops_its_process_and_another_design_is_not_the_cache():
    jobs = Jobs()
    pump = gp.load_pump(PUMP, ['kinematics.angular_step="2 deg"'])
    job = jobs.start("A", "dynamics", pump)
    assert job.state == "running" and not job.cached
    jobs.cancel(job.id)
    assert job.state == "cancelled" and not job.process.is_alive()
    jobs._remember(job.key, {"summary": [], "figures": []})           # as if it had finished
    assert jobs.start("A", "dynamics", pump).cached
    other = jobs.start("B", "dynamics", pump.replace({"oil.viscosity": "20 mPa*s"}))
    assert not other.cached
    jobs.cancel(other.id)
    jobs.shutdown()
