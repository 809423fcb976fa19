"""The campaign manifest (issue 13 item 1): SI values, resolved paths, one refusal per rule.

The expected SI values are computed here by hand (rpm -> rad/s, degC -> K, bar -> Pa,
L/min -> m^3/s, standard gravity 9.80665 m/s^2), not by the unit parser under test. Every
error class is checked for the key it names and for the CLI line starting with that key.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest

from gearpump.campaign import (
    CHANNEL_UNITS,
    campaign_from_dict,
    load_campaign,
    write_manifest,
)
from gearpump.errors import InputError

CHANNELS = [
    {"name": "acc", "kind": "accelerometer", "column": 0, "scale": "1 g"},
    {"name": "hyd", "kind": "hydrophone", "column": 1, "scale": "2 kPa"},
    {"name": "p_in", "kind": "pressure", "column": 3, "scale": "1 bar"},
]


def _runs():
    return [
        {"file": "runs/r00.wav", "speed": "1500 rpm", "temperature": "40 degC",
         "inlet_pressure": "1.0 bar", "outlet_pressure": "21 bar", "flow": "12.3 L/min",
         "sample_rate": "100 kHz"},
        {"file": "runs/r01.csv", "speed": "2000 rpm", "temperature": "313.15 K",
         "inlet_pressure": "0.9 bar", "outlet_pressure": "2.1 MPa", "sample_rate": "51.2 kHz"},
        {"file": "r02.h5", "speed": "2500 rpm", "temperature": "40 degC",
         "inlet_pressure": "80 kPa", "outlet_pressure": "21 bar"},
    ]


@pytest.fixture()
def folder(tmp_path):
    """A campaign folder: the pump file and the run files exist (contents are not read)."""
    (tmp_path / "runs").mkdir()
    for name in ("pump.toml", "runs/r00.wav", "runs/r01.csv", "r02.h5"):
        (tmp_path / name).write_bytes(b"")
    return tmp_path


def _write(folder: Path, runs=None, channels=None, name="prototype A, 40 degC",
           pump="pump.toml") -> Path:
    return write_manifest(folder / "campaign.toml", name, pump,
                          CHANNELS if channels is None else channels,
                          _runs() if runs is None else runs)


def test_a_valid_manifest_in_si_with_paths_resolved_against_its_folder(folder, monkeypatch):
    path = _write(folder)
    monkeypatch.chdir(folder / "runs")  # relative paths must not depend on the cwd
    campaign = load_campaign(Path("..") / "campaign.toml")
    assert campaign.name == "prototype A, 40 degC"
    assert campaign.path == path.resolve()
    assert campaign.pump == (folder / "pump.toml").resolve()
    assert [c.name for c in campaign.channels] == ["acc", "hyd", "p_in"]
    acc, hyd, p_in = campaign.channels
    assert (acc.kind, acc.column, acc.unit) == ("accelerometer", 0, "m/s^2")
    assert acc.scale == pytest.approx(9.80665, rel=1e-12)      # "1 g" is standard gravity
    assert hyd.scale == pytest.approx(2000.0) and hyd.unit == "Pa"
    assert p_in.scale == pytest.approx(1e5) and p_in.column == 3
    first, second, third = campaign.runs
    assert [r.index for r in campaign.runs] == [0, 1, 2]
    assert first.file == folder.resolve() / "runs" / "r00.wav" and first.file.is_absolute()
    assert third.file == folder.resolve() / "r02.h5"
    assert first.speed == pytest.approx(1500 * 2 * math.pi / 60, rel=1e-12)
    assert first.temperature == pytest.approx(313.15, rel=1e-12)
    assert second.temperature == pytest.approx(313.15, rel=1e-12)
    assert first.inlet_pressure == pytest.approx(1.0e5) and first.outlet_pressure == 21e5
    assert second.outlet_pressure == pytest.approx(2.1e6)
    assert first.flow == pytest.approx(12.3e-3 / 60, rel=1e-12)
    assert second.flow is None and third.flow is None
    assert first.sample_rate == pytest.approx(1e5) and second.sample_rate == pytest.approx(51200)
    assert third.sample_rate is None and third.inlet_pressure == pytest.approx(8e4)
    assert campaign.channel("hyd") is hyd
    assert CHANNEL_UNITS == {"accelerometer": "m/s^2", "hydrophone": "Pa", "pressure": "Pa"}


def test_scales_in_other_units_and_the_name_default(folder):
    channels = [{"name": "a-1", "kind": "accelerometer", "column": 2, "scale": "9.81 m/s^2"},
                {"name": "b_2", "kind": "accelerometer", "column": 0, "scale": "0.5 g_n"}]
    text = _write(folder, channels=channels).read_text(encoding="utf-8")
    text = text.replace('name = "prototype A, 40 degC"\n', "")
    (folder / "sweep_40C.toml").write_text(text, encoding="utf-8")
    campaign = load_campaign(folder / "sweep_40C.toml")
    assert campaign.name == "sweep_40C"
    assert [c.scale for c in campaign.channels] == pytest.approx([9.81, 0.5 * 9.80665])


def _edit(run=None, channel=None, top=None):
    """A change to apply to the valid manifest's data, given as a function of it."""
    return {"run": run, "channel": channel, "top": top}


def _set_run(i, key, value):
    def change(runs):
        if value is None:
            del runs[i][key]
        else:
            runs[i][key] = value
    return change


def _set_channel(i, key, value):
    def change(channels):
        channels[i][key] = value
    return change


CASES = {
    "bad kind": (None, _set_channel(0, "kind", "microphone"), "channels.acc.kind"),
    "bare number scale": (None, _set_channel(1, "scale", 1.0), "channels.hyd.scale"),
    "wrong dimension scale": (None, _set_channel(1, "scale", "1 m/s^2"), "channels.hyd.scale"),
    "a gram is no acceleration": (None, _set_channel(2, "scale", "1 g"), "channels.p_in.scale"),
    "zero scale": (None, _set_channel(1, "scale", "0 Pa"), "channels.hyd.scale"),
    "duplicate column": (None, _set_channel(1, "column", 0), "channels.hyd.column"),
    "negative column": (None, _set_channel(2, "column", -1), "channels.p_in.column"),
    "column as text": (None, _set_channel(2, "column", "3"), "channels.p_in.column"),
    "bad channel name": (None, _set_channel(1, "name", '"h y"'), "channels.h y"),
    "bare number speed": (_set_run(1, "speed", 1500), None, "runs[1].speed"),
    "wrong dimension speed": (_set_run(1, "speed", "50 Hz"), None, "runs[1].speed"),
    "negative speed": (_set_run(0, "speed", "-1500 rpm"), None, "runs[0].speed"),
    "temperature in bar": (_set_run(2, "temperature", "40 bar"), None, "runs[2].temperature"),
    "below absolute zero": (_set_run(2, "temperature", "-300 degC"), None,
                            "runs[2].temperature"),
    "outlet below inlet": (_set_run(2, "outlet_pressure", "0.5 bar"), None,
                           "runs[2].outlet_pressure"),
    "outlet equal to inlet": (_set_run(0, "outlet_pressure", "100 kPa"), None,
                              "runs[0].outlet_pressure"),
    "zero flow": (_set_run(1, "flow", "0 L/min"), None, "runs[1].flow"),
    "rate in rpm": (_set_run(1, "sample_rate", "100 rpm"), None, "runs[1].sample_rate"),
    "missing speed": (_set_run(1, "speed", None), None, "runs[1].speed"),
    "missing file": (_set_run(1, "file", "runs/r99.wav"), None, "runs[1].file"),
    "unknown suffix": (_set_run(0, "file", "pump.toml"), None, "runs[0].file"),
    "unknown run key": (_set_run(2, "sped", "1 rpm"), None, "runs[2].sped"),
}


@pytest.mark.parametrize("case", CASES, ids=list(CASES))
def test_every_manifest_error_names_its_key(folder, case):
    run_change, channel_change, key = CASES[case]
    runs, channels = _runs(), [dict(c) for c in CHANNELS]
    if run_change:
        run_change(runs)
    if channel_change:
        channel_change(channels)
    path = _write(folder, runs=runs, channels=channels)
    with pytest.raises(InputError) as caught:
        load_campaign(path)
    assert caught.value.key == key
    assert caught.value.one_line().startswith(f"{key} = ")


def test_an_unknown_run_key_lists_the_known_ones(folder):
    runs = _runs()
    runs[2]["sped"] = "1 rpm"
    with pytest.raises(InputError) as caught:
        load_campaign(_write(folder, runs=runs))
    assert caught.value.rule.startswith("unknown key; expected one of file, speed")


@pytest.mark.parametrize("count", [0, 1, 2])
def test_fewer_than_three_runs_are_refused(folder, count):
    with pytest.raises(InputError) as caught:
        load_campaign(_write(folder, runs=_runs()[:count]))
    assert caught.value.key == "runs"
    assert caught.value.one_line().startswith("runs = ")


@pytest.mark.parametrize("pump, key", [("absent.toml", "campaign.pump"), ("", "campaign.pump")])
def test_the_pump_file_must_exist(folder, pump, key):
    with pytest.raises(InputError) as caught:
        load_campaign(_write(folder, pump=pump))
    assert caught.value.key == key


@pytest.mark.parametrize("change, key", [
    (lambda raw: raw["campaign"].pop("pump"), "campaign.pump"),
    (lambda raw: raw.pop("campaign"), "campaign"),
    (lambda raw: raw["campaign"].update(name=""), "campaign.name"),
    (lambda raw: raw["campaign"].update(owner="me"), "campaign.owner"),
    (lambda raw: raw.update(extra={}), "extra"),
    (lambda raw: raw.pop("channels"), "channels"),
    (lambda raw: raw.update(channels={}), "channels"),
    (lambda raw: raw["channels"]["acc"].pop("scale"), "channels.acc.scale"),
    (lambda raw: raw["channels"]["acc"].update(gain="2"), "channels.acc.gain"),
    (lambda raw: raw.update(runs={"file": "x"}), "runs"),
])
def test_structural_errors_name_their_key(folder, change, key):
    import tomllib

    path = _write(folder)
    raw = tomllib.loads(path.read_text(encoding="utf-8"))
    change(raw)
    with pytest.raises(InputError) as caught:
        campaign_from_dict(raw, path)
    assert caught.value.key == key
    assert caught.value.one_line().startswith(f"{key} = ")


def test_malformed_toml_and_a_missing_manifest_name_the_file(folder):
    path = folder / "broken.toml"
    path.write_text("[campaign\nname = 1\n", encoding="utf-8")
    with pytest.raises(InputError) as caught:
        load_campaign(path)
    assert caught.value.key == "broken.toml" and "is not valid TOML" in caught.value.rule
    assert "\n" not in caught.value.one_line()
    with pytest.raises(InputError) as caught:
        load_campaign(folder / "nowhere.toml")
    assert caught.value.key == "nowhere.toml"


def test_an_unknown_channel_is_refused(folder):
    campaign = load_campaign(_write(folder))
    with pytest.raises(InputError) as caught:
        campaign.channel("mic")
    assert caught.value.key == "channels" and "acc, hyd, p_in" in caught.value.rule


def test_write_manifest_is_atomic_and_escapes_strings(folder):
    path = _write(folder, name='quote " and \\ back, 40 °C')
    assert load_campaign(path).name == 'quote " and \\ back, 40 °C'
    assert sorted(p.name for p in folder.iterdir() if p.suffix == ".part") == []
    assert os.path.getsize(path) > 0
