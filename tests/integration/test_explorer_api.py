"""The explorer's server without a browser (issue 15 item 2): the design edits with --set
semantics, the JSON API, a background job with its cache, and the command's refusals."""

import json
import socket
import subprocess
import sys
import time
import tomllib
import urllib.error
import urllib.request
from pathlib import Path

import pytest

import gearpump as gp
from gearpump.cli.main import main
from gearpump.explorer.designs import Design, field_rows

ROOT = Path(__file__).resolve().parents[2]
PUMP = ROOT / "examples" / "ch3_table6.toml"


def test_an_edit_has_the_semantics_of_set_and_a_refusal_changes_nothing():
    design = Design.from_file(PUMP)
    assert design.edit("gears.facewidth", "9 mm").ok
    assert design.pump == gp.load_pump(PUMP, ['gears.facewidth="9 mm"'])
    refused = design.edit("gears.facewidth", "-3 mm")
    assert not refused.ok and refused.error == 'gears.facewidth = "-3 mm": must be > 0'
    assert design.pump.gears.facewidth == pytest.approx(9e-3)              # unchanged
    row = next(r for r in design.rows() if r["key"] == "gears.facewidth")
    assert row["invalid"] and row["text"] == "-3 mm"
    assert design.edit("gears.teeth", "[15, 19]").ok                        # a TOML literal
    assert design.pump.gears.teeth == (15, 19)
    assert not design.edit("gears.colour", "red").ok                        # unknown key
    assert design.edit("lp.max_cycles", "70").ok                            # a key not in the file
    assert design.pump.lp.max_cycles == 70


def test_the_downloaded_text_loads_back_to_the_same_pump(tmp_path):
    design = Design.from_file(PUMP)
    design.edit("casing.radial_clearance", "[22 um, 18 um]")
    design.edit("casing.radial_clearance", '["22 um", "18 um"]')
    path = tmp_path / "edited.toml"
    path.write_text(design.toml())
    again = gp.load_pump(path)
    assert again.casing.radial_clearance == pytest.approx((22e-6, 18e-6))
    assert again.model_dump(exclude={"source"}) == design.pump.model_dump(exclude={"source"})
    keys = [r["key"] for r in field_rows(tomllib.loads(PUMP.read_text()))]
    assert "gears.facewidth" in keys and "casing.relief_grooves.bridge_width" in keys


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    import os

    env = {**os.environ, "GEARPUMP_CACHE": str(tmp_path_factory.mktemp("cache"))}
    process = subprocess.Popen([sys.executable, "-m", "gearpump.cli.main", "serve", str(PUMP),
                                "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True, env=env)
    line = process.stdout.readline()
    assert "http://127.0.0.1:" in line, line + process.stderr.read()
    yield line.split(" on ", 1)[1].split()[0]
    process.terminate()
    process.wait(timeout=10)
    process.stdout.close()
    process.stderr.close()


def _call(url, path, body=None):
    data = None if body is None else json.dumps(body).encode()
    with urllib.request.urlopen(urllib.request.Request(url + path.lstrip("/"), data=data),
                                timeout=120) as answer:
        return answer.read(), answer.headers


def test_the_api_edits_previews_runs_and_caches(server):
    state = json.loads(_call(server, "/api/state")[0])
    assert state["designs"]["A"]["source"] == "ch3_table6.toml" and not state["compare"]
    edit = json.loads(_call(server, "/api/edit", {"design": "A", "key": "kinematics.angular_step",
                                                  "value": "2 deg"})[0])
    assert edit["ok"]
    preview = json.loads(_call(server, "/api/preview", {"design": "A"})[0])
    assert preview["displacement_cm3_per_rev"] == pytest.approx(0.81, rel=2e-3)
    assert {f["id"] for f in preview["figures"]} == {"pair", "kinematics"}
    job = json.loads(_call(server, "/api/run", {"design": "A", "analysis": "lp"})[0])
    deadline = time.monotonic() + 180
    while job["state"] == "running" and time.monotonic() < deadline:
        time.sleep(0.3)
        job = json.loads(_call(server, f"/api/job/{job['id']}")[0])
    assert job["state"] == "done", job["message"]
    eta = next(r for r in job["result"]["summary"] if r["name"] == "volumetric_efficiency")
    direct = gp.run_lp(gp.load_pump(PUMP, ['kinematics.angular_step="2 deg"'])).summary()
    assert eta["si"] == pytest.approx(direct["volumetric_efficiency"], rel=1e-12)
    netcdf, headers = _call(server, f"/download/result/{job['id']}")
    assert netcdf[:4] == b"\x89HDF" and "attachment" in headers["Content-Disposition"]
    again = json.loads(_call(server, "/api/run", {"design": "A", "analysis": "lp"})[0])
    assert again["state"] == "done" and again["cached"]
    pump_text, _ = _call(server, "/download/pump/A")
    assert tomllib.loads(pump_text.decode())["kinematics"]["angular_step"] == "2 deg"


def test_bad_requests_are_refused_and_the_server_goes_on(server):
    for path, body, code in (("/api/run", {"design": "A", "analysis": "cfd"}, 400),
                             ("/api/edit", {"design": "C", "key": "a.b", "value": "1"}, 404),
                             ("/api/job/job999", None, 404)):
        with pytest.raises(urllib.error.HTTPError) as caught:
            _call(server, path, body)
        assert caught.value.code == code
        caught.value.close()                       # it holds the connection
    assert json.loads(_call(server, "/api/state")[0])["designs"]["A"]


def test_serve_refuses_a_bad_port_and_a_port_in_use(capsys):
    assert main(["serve", str(PUMP), "--port", "70000"]) == 2
    assert "--port = 70000: must lie in [0, 65535]" in capsys.readouterr().err
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", _free_port()))
        taken.listen()
        port = taken.getsockname()[1]
        assert main(["serve", str(PUMP), "--port", str(port)]) == 2
        assert "is in use" in capsys.readouterr().err
    assert main(["serve", str(ROOT / "missing.toml")]) == 2
    assert "no such file" in capsys.readouterr().err
