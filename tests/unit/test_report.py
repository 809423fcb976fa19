"""The self-contained HTML report (issue 15 item 1): figures, inputs, tables, hash, refusals.

The page is read back with the standard library's ``html.parser`` (tests/unit/report_html.py);
the expected numbers come from the pump file's own text (parsed here by hand) and from the
Python API's summaries, not from the report's code.
"""

import base64
import re
import struct
import tomllib
from html import escape
from pathlib import Path

import pytest
from report_html import parse

import gearpump as gp
from gearpump.errors import ConvergenceError, InputError

ROOT = Path(__file__).resolve().parents[2]
CH3 = ROOT / "examples" / "ch3_table6.toml"
STEP = 'kinematics.angular_step="2 deg"'
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: how the pump file writes a unit -> how the report shows it
SHOWN = {"mm": "mm", "um": "um", "deg": "deg", "bar": "bar", "rpm": "rpm", "mPa*s": "mPa s",
         "GPa": "GPa", "degC": "degC"}


@pytest.fixture(scope="module")
def pump():
    return gp.load_pump(CH3, overrides=[STEP])


@pytest.fixture(scope="module")
def report(pump):
    doc = gp.build_report(pump, command="pytest")
    return doc, doc.html()


@pytest.fixture(scope="module")
def page(report):
    return parse(report[1])


def _png_size(data: bytes) -> tuple[int, int]:
    assert data[:8] == PNG_SIGNATURE
    assert data[12:16] == b"IHDR"
    return struct.unpack(">II", data[16:24])


def test_every_figure_is_an_embedded_png_with_alt_text_and_class(report, page):
    doc, _ = report
    assert len(page.imgs) == doc.figure_count >= 5      # gear pair, kinematics, LP x2, loads
    for img in page.imgs:
        assert img["alt"].strip(), img
        assert "figure" in img["class"].split()
        head, _, data = img["src"].partition(",")
        assert head == "data:image/png;base64"
        raw = base64.b64decode(data, validate=True)
        width, height = _png_size(raw)
        assert 200 <= width <= 4000 and 200 <= height <= 4000
        assert len(raw) > 5000
    per_section = {s: sum(i["section"] == s for i in page.imgs) for s in page.sections}
    assert per_section["section-geometry"] == 2
    assert per_section["section-lp"] == 2
    assert per_section["section-loads"] == 1


def test_no_remote_resource_no_script(page, report):
    assert page.refs
    for ref in page.refs:
        assert not ref.lower().startswith(("http://", "https://", "//")), ref
        assert ref.startswith(("data:image/png;base64,", "#")), ref[:40]
    assert "script" not in page.tags and "link" not in page.tags
    assert "http://" not in report[1] and "https://" not in report[1]


def test_sections_and_header(page, report, pump):
    doc, text = report
    for name in ("section-inputs", "section-derived", "section-geometry", "section-lp",
                 "section-loads"):
        assert name in page.sections
    assert "section-modal" not in page.sections        # Table 6's [dynamics] builds no model
    assert gp.__version__ in text and doc.pump_hash in text
    assert re.fullmatch(r"[0-9a-f]{64}", doc.pump_hash)
    assert re.fullmatch(r"\d{4}-\d\d-\d\d \d\d:\d\d:\d\d UTC", page.generated)
    assert text.count('id="generated"') == 1
    assert "pytest" in text
    from gearpump.report.build import CITATIONS

    for name in ("geometry", "lp", "loads"):
        assert CITATIONS[name] and all(escape(c) in text for c in CITATIONS[name]), name
    assert text.count("<h3>Sources</h3>") == 3


def _quantities(table: dict, prefix=""):
    """(dotted key, number, unit) of every "number unit" string in a TOML table."""
    for key, value in table.items():
        if isinstance(value, dict):
            yield from _quantities(value, f"{prefix}{key}.")
        elif isinstance(value, str):
            m = re.fullmatch(r"\s*([-+0-9.eE]+)\s*(\S+)\s*", value)
            if m:
                yield prefix + key, float(m.group(1)), m.group(2)


def test_inputs_show_the_pump_file_values_in_display_units(page):
    data = tomllib.loads(CH3.read_text())
    checked = 0
    for key, number, unit in _quantities(data):
        if unit not in SHOWN or key.startswith("kinematics."):
            continue
        section, _, rest = key.partition(".")
        rows = page.table("section-inputs", f"[{section}]")
        value, shown_unit = rows[rest]      # a sub-table's key: relief_grooves.bridge_width
        assert shown_unit == SHOWN[unit], key
        got = [float(v) for v in value.split(",")]
        assert all(g == pytest.approx(number, rel=1e-5) for g in got), (key, value, number)
        checked += 1
    assert checked >= 15
    assert page.table("section-inputs", "[gears]")["facewidth"] == ["7.4973", "mm"]
    assert page.table("section-inputs", "[kinematics]")["angular_step"] == ["2", "deg"]


def test_lp_table_shows_the_api_volumetric_efficiency(page, pump):
    expected = gp.run_lp(pump).summary()
    rows = page.table("section-lp", "Key results")
    assert float(rows["volumetric efficiency"][0]) == pytest.approx(
        expected["volumetric_efficiency"], rel=1e-6)
    value, unit = rows["mean outlet flow"]
    assert unit == "L/min"
    assert float(value) == pytest.approx(expected["mean_outlet_flow_m3_s"] * 60000, rel=1e-5)
    value, unit = rows["peak pressure"]
    assert unit == "bar"
    assert float(value) == pytest.approx(expected["peak_pressure_pa"] / 1e5, rel=1e-5)


def test_derived_values_show_the_check(page, pump):
    d = gp.check_pump(pump).to_dict()
    rows = page.table("section-derived")
    value, unit = rows["displacement closed form"]
    assert unit == "cm^3/rev"
    assert float(value) == pytest.approx(d["displacement_closed_form_m3_per_rev"] * 1e6, rel=1e-5)


def test_the_hash_follows_the_inputs_not_the_path(pump, tmp_path):
    from gearpump.report.build import pump_hash

    base = pump_hash(pump)
    for change in ({"gears.facewidth": "7.5 mm"}, {"operating.speed": "3000 rpm"},
                   {"casing.lateral_clearance": "11 um"}, {"oil.viscosity": "19 mPa*s"},
                   {"kinematics.angular_step": "1 deg"}):
        assert pump_hash(pump.replace(change)) != base, change
    copy = tmp_path / "elsewhere" / "same.toml"
    copy.parent.mkdir()
    copy.write_text(CH3.read_text())
    assert pump_hash(gp.load_pump(copy, overrides=[STEP])) == base
    metres = gp.load_pump(CH3, overrides=[STEP, 'gears.facewidth="0.0074973 m"'])
    assert pump_hash(metres) == base                 # the value, not how its unit was written


def test_values_are_escaped(pump):
    evil = pump.replace({"pump.name": "<script>alert(1)</script> & <b>co</b>"})
    text = gp.build_report(evil, analyses=["geometry"]).html()
    assert "<script>" not in text and "<b>co</b>" not in text
    assert "&lt;script&gt;alert(1)&lt;/script&gt; &amp; &lt;b&gt;co&lt;/b&gt;" in text


def test_a_failing_analysis_is_an_error_box_and_the_rest_is_kept(pump, monkeypatch):
    import gearpump.studies.lp as lp_module

    def fail(*args, **kwargs):
        raise ConvergenceError("lp.max_cycles", 3, "no periodic state after 3 cycles")

    monkeypatch.setattr(lp_module, "run_lp", fail)
    page = parse(gp.build_report(pump, analyses=["geometry", "lp", "loads"]).html())
    assert "no periodic state after 3 cycles" in page.errors["section-lp"]
    assert "ConvergenceError" in page.errors["section-lp"]
    assert "section-loads" in page.errors            # the loads need the LP solution
    assert "section-geometry" not in page.errors
    assert sum(i["section"] == "section-geometry" for i in page.imgs) == 2


def test_modal_on_a_pump_without_a_working_dynamics_section_is_an_error_box(pump):
    page = parse(gp.build_report(pump, analyses=["modal"]).html())
    assert "dynamics." in page.errors["section-modal"]


def test_an_unknown_analysis_is_refused(pump):
    with pytest.raises(InputError) as info:
        gp.build_report(pump, analyses=["geometry", "thermal"])
    assert info.value.one_line().startswith('analyses = "thermal": must be among')


def test_the_table1_pump_gets_its_modes_by_default(tmp_path):
    pump = gp.load_pump(ROOT / "examples" / "ch2_table1.toml", overrides=[STEP])
    from gearpump.report.build import dynamics_works

    assert dynamics_works(pump)
    doc = gp.build_report(pump, analyses=["modal"])
    page = parse(doc.html())
    assert sum(i["section"] == "section-modal" for i in page.imgs) == 2
    frequencies = gp.run_modal(pump).summary()["natural_frequencies_hz"]
    assert frequencies  # the table shows at most 6 of them, in Hz
    rows = page.table("section-modal", "Key results")
    if len(frequencies) <= 6:
        shown = [float(v) for v in rows["natural frequencies"][0].split(",")]
        assert shown == pytest.approx(frequencies, rel=1e-5)
        assert rows["natural frequencies"][1] == "Hz"


def test_save_is_atomic_and_writes_the_page(report, tmp_path):
    doc, text = report
    path = doc.save(tmp_path / "r.html")
    assert path.read_text() == text
    assert not list(tmp_path.glob("*.part"))
