"""The HTML report in a real browser (issue 15 item 3): every figure of the self-contained
page renders (a decoded image with a width), offline, and the page names its pump's hash."""

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_every_figure_of_the_report_renders_offline(browser, tmp_path, screenshot):
    out = tmp_path / "report.html"
    env = {**os.environ, "GEARPUMP_CACHE": str(tmp_path / "cache")}
    done = subprocess.run([sys.executable, "-m", "gearpump.cli.main", "report",
                           str(ROOT / "examples" / "ch3_table6.toml"),
                           "--set", 'kinematics.angular_step="2 deg"',
                           "--analyses", "geometry,lp,loads", "--out", str(out), "--json"],
                          capture_output=True, text=True, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    context = browser.new_context(offline=True, viewport={"width": 1300, "height": 1000})
    page = context.new_page()
    requests = []
    page.on("request", lambda request: requests.append(request.url))
    page.goto(out.as_uri())
    page.wait_for_load_state("load")
    images = page.locator("img.figure")
    count = images.count()
    assert count == summary["figures"] >= 4
    widths = images.evaluate_all("imgs => imgs.map(i => i.complete ? i.naturalWidth : 0)")
    assert all(w > 100 for w in widths), widths
    assert all(url.startswith(("file:", "data:")) for url in requests), requests
    for section in ("geometry", "lp", "loads"):
        assert page.locator(f"#section-{section}").count() == 1
    assert summary["pump_hash"][:12] in page.content()
    shot = tmp_path / "report.png"
    page.screenshot(path=str(shot))
    screenshot(shot, "report.png")
    context.close()
