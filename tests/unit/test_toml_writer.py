"""Writing TOML and quantities (gearpump.config.toml_writer).

Every check reads the text back with an independent reader: ``tomllib`` (the standard
library's TOML 1.0 parser) for the documents, :func:`parse_quantity` (pint) for the
quantities and :func:`load_pump_file` (the schema) for the pump files.
"""

import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from gearpump.config import load_pump_file
from gearpump.config.toml_writer import dumps_toml, format_quantity, pump_file_text
from gearpump.config.units import parse_quantity
from gearpump.errors import InputError

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.toml"))
TABLE6 = Path(__file__).resolve().parents[2] / "examples" / "ch3_table6.toml"


def same(a, b) -> bool:
    """Equal values of equal types, floats bit for bit (0.0 is not -0.0 here)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return set(a) == set(b) and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float):
        return a.hex() == b.hex()
    return a == b


# ---------------------------------------------------------------- dumps_toml

@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.name)
def test_the_example_pump_files_round_trip(path):
    data = tomllib.loads(path.read_text(encoding="utf-8"))
    assert same(tomllib.loads(dumps_toml(data)), data)


def test_keys_that_need_quotes_and_strings_that_need_escapes():
    data = {
        "bare-key_1": 1,
        "casing.relief_grooves.bridge_width": ["2.5 mm", "2.7 mm"],   # a dot: quoted
        "with space": "tab\there, newline\n, quote \", backslash \\, bell \a, del \x7f",
        "": "empty key",
        "ünïcode": "µm and μm",
        "table with 'quote'": {"nested \"key\"": {"deep": -0.0}},
        "grid": {"operating.speed": {"start": "1000 rpm", "stop": "6000 rpm", "num": 11}},
    }
    text = dumps_toml(data)
    assert same(tomllib.loads(text), data)
    assert '"casing.relief_grooves.bridge_width" = ["2.5 mm", "2.7 mm"]' in text
    assert "bare-key_1 = 1" in text
    assert '["table with \'quote\'"."nested \\"key\\""]' in text
    assert "\\u0007" in text and "\\u007F" in text


def test_scalars_come_before_tables_and_arrays_of_tables_use_double_brackets():
    data = {"sub": {"x": 1}, "top": 2.5,
            "points": [{"speed": "1000 rpm", "extra": {"flag": True}}, {"speed": "2000 rpm"}],
            "inline": [[1, 2], [{"a": 1}], []], "mixed": [1, "two", 3.0, False]}
    text = dumps_toml(data)
    assert same(tomllib.loads(text), data)
    lines = text.splitlines()
    assert lines.index("top = 2.5") < lines.index("[sub]")
    assert lines.count("[[points]]") == 2 and "[points.extra]" in lines


@pytest.mark.parametrize("value", [0.1, 1e-300, 5e-324, 1.7976931348623157e308, 2.0 ** 53 + 2,
                                   1 / 3, 2.7e-3, 1e16, 123456789012345.6, -0.0, 1e22])
def test_floats_are_written_exactly(value):
    text = dumps_toml({"x": value, "as_numpy": np.float64(value)})
    back = tomllib.loads(text)
    assert back["x"].hex() == value.hex() and back["as_numpy"].hex() == value.hex()


_KEYS = st.text(max_size=8)
_SCALARS = (st.booleans() | st.integers(-(2 ** 63), 2 ** 63 - 1)
            | st.floats(allow_nan=False, allow_infinity=False) | st.text(max_size=12))
_VALUES = st.recursive(
    _SCALARS,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(_KEYS, inner, max_size=4),
    max_leaves=12)


@settings(max_examples=150, deadline=None)
@given(st.dictionaries(_KEYS, _VALUES, max_size=5))
def test_any_nested_document_round_trips(data):
    assert same(tomllib.loads(dumps_toml(data)), data)


@pytest.mark.parametrize("data, key", [
    ({"a": None}, "a"),
    ({"a": {"b": [1.0, math.nan]}}, "a.b[1]"),
    ({"a": [{"x": math.inf}]}, "a[0].x"),
    ({"big": 2 ** 63}, "big"),
    ({"when": object()}, "when"),
    ({"t": {1: "x"}}, "t"),
    ({"s": "\ud800"}, "s"),
])
def test_values_without_a_toml_form_are_refused_on_their_key(data, key):
    with pytest.raises(InputError) as error:
        dumps_toml(data)
    assert error.value.key == key


# ---------------------------------------------------------------- format_quantity

#: (unit, SI unit, realistic SI range) of the quantities a study writes
UNITS = [("mm", "m", (1e-4, 0.2)), ("um", "m", (1e-6, 2e-4)), ("bar", "Pa", (1e4, 5e7)),
         ("rpm", "rad/s", (10.0, 2000.0)), ("degC", "K", (233.15, 473.15)),
         ("mPa*s", "Pa*s", (1e-3, 1.0)), ("cm^3/rev", "m^3/rev", (1e-7, 1e-4)),
         ("deg", "rad", (-1.0, 1.0)), ("GPa", "Pa", (5e8, 3e9)), ("kg/m^3", "kg/m^3", (700, 1100))]


@pytest.mark.parametrize("index", range(len(UNITS)), ids=[u[0] for u in UNITS])
def test_quantities_parse_back_to_the_same_float_or_the_next(index):
    unit, si_unit, (low, high) = UNITS[index]
    rng = np.random.default_rng(index)
    values = list(rng.uniform(low, high, size=120)) + list(np.geomspace(abs(low) or 1e-3, high, 30))
    values += [float(np.nextafter(high, 0.0)), high * (1 + 1e-15)]
    if unit != "degC":      # an offset unit cancels digits near 0 K: no such pump
        values += [0.0, -high, low * 1e-9, high * 1e9]
    exact = 0
    for value in map(float, values):
        text = format_quantity(value, unit)
        number, written_unit = text.split(" ", 1)
        assert written_unit == unit and len(number) <= 24
        back = parse_quantity("k", text, si_unit)
        assert abs(back - value) <= np.spacing(abs(value)), (value, text)
        exact += back == value
    # pint's factor is exact for kg/m^3 (1) and its offset for degC in this range
    assert exact == len(values) or unit not in ("kg/m^3", "degC")


def test_quantities_are_written_with_the_fewest_digits():
    assert format_quantity(2.7e-3, "mm") == "2.7 mm"
    assert format_quantity(parse_quantity("k", "20 um", "m"), "um") == "20 um"
    assert format_quantity(parse_quantity("k", "3020 rpm", "rad/s"), "rpm") == "3020 rpm"
    assert format_quantity(323.15, "degC") == "50 degC"
    assert format_quantity(29.01325e5, "bar") == "29.01325 bar"
    assert format_quantity(1e-30, "mm") == "1e-27 mm"
    assert format_quantity(parse_quantity("k", "1.25e20 Pa", "Pa"), "Pa") == "1.25e+20 Pa"
    assert format_quantity(-1e-4, "m") == "-0.0001 m"
    value = 2.7134527345012345e-3
    assert parse_quantity("k", format_quantity(value, "m"), "m") == value


@pytest.mark.parametrize("value, unit, key", [
    (1.0, "furlongs_per_blah", "unit"), (1.0, "mm", None), (math.nan, "mm", "value"),
    (math.inf, "bar", "value"), ("3 mm", "mm", "value"), (True, "mm", "value")])
def test_format_quantity_refusals(value, unit, key):
    if key is None:                               # a length in a unit of another dimension
        with pytest.raises(InputError) as error:
            format_quantity(1.0, "bar", si_unit="m")
        assert error.value.key == "unit"
        return
    with pytest.raises(InputError) as error:
        format_quantity(value, unit)
    assert error.value.key == key


# ---------------------------------------------------------------- pump_file_text

def test_a_written_pump_file_loads_with_the_new_values(tmp_path):
    raw = tomllib.loads(TABLE6.read_text(encoding="utf-8"))
    before = load_pump_file(TABLE6)
    bridge = 2.9134e-3
    updates = {
        "casing.relief_grooves.bridge_width": format_quantity(bridge, "mm"),
        "casing.radial_clearance[1]": format_quantity(23e-6, "um"),
        "casing.lateral_clearance": format_quantity(12e-6, "um"),
        "operating.speed": "4000 rpm",
        "gears.profile_shift[0]": 0.15,
    }
    header = "best design of trial 12\nobjectives: peak_pressure_pa, volumetric_efficiency"
    text = pump_file_text(raw, updates, header=header)
    assert text.startswith("# best design of trial 12\n# objectives: peak_pressure_pa")
    assert raw["casing"]["radial_clearance"] == "20 um"            # the input is not changed
    path = tmp_path / "best.toml"
    path.write_text(text, encoding="utf-8")
    pump = load_pump_file(path)
    assert pump.casing.relief_grooves.bridge_width == bridge
    assert pump.casing.radial_clearance == (before.casing.radial_clearance[0], 23e-6)
    assert abs(pump.casing.lateral_clearance - 12e-6) <= np.spacing(12e-6)
    assert pump.operating.speed == parse_quantity("k", "4000 rpm", "rad/s")
    assert pump.gears.profile_shift == (0.15, 0.1)
    assert pump.gears.facewidth == before.gears.facewidth


@pytest.mark.parametrize("updates, key", [
    ({"casing.radial_clearance.inner": "1 um"}, "casing.radial_clearance.inner"),
    ({"casing.radial_clearance[2]": "1 um"}, "casing.radial_clearance[2]"),
    ({"casing.nothing[0]": "1 um"}, "casing.nothing[0]"),
    ({"casing.relief_grooves[0]": "1 um"}, "casing.relief_grooves[0]"),
    ({"casing..x": 1}, "casing..x"),
    ({"casing.x]": 1}, "casing.x]"),
    ({"casing.lateral_clearance": None}, "casing.lateral_clearance"),
])
def test_pump_file_text_refusals(updates, key):
    raw = tomllib.loads(TABLE6.read_text(encoding="utf-8"))
    with pytest.raises(InputError) as error:
        pump_file_text(raw, updates)
    assert error.value.key == key


def test_missing_tables_are_made_and_pairs_keep_their_other_item():
    raw = {"casing": {"radial_clearance": ["20 um", "21 um"]}}
    text = pump_file_text(raw, {"casing.radial_clearance[0]": "19 um",
                                "kinematics.angular_step": "0.5 deg"})
    assert tomllib.loads(text) == {"casing": {"radial_clearance": ["19 um", "21 um"]},
                                   "kinematics": {"angular_step": "0.5 deg"}}


def test_control_characters_in_the_header_stay_in_the_comment():
    text = pump_file_text({"pump": {"name": "x"}}, {}, header="line\x00one\r\nline two\x1b")
    assert tomllib.loads(text) == {"pump": {"name": "x"}}
    assert text.splitlines()[:2] == ["# line one", "# line two"]
