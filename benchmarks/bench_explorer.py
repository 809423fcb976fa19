"""Benchmark of the design explorer (issue 15): first page and geometry update, in Chromium.

1. Starts ``gearpump serve examples/ch3_table6.toml --port 0`` ``--repeats`` times (the first
   start warms the numba and LP caches; the median is over the later ones) and measures, in
   Debian's Chromium driven by Playwright, the wall time from the process start to the page
   being interactive (every field drawn and editable: ``body[data-interactive=true]``;
   target 3 s) and to the first preview shown (gear pair, kinematics, displacement:
   ``body[data-ready=true]``).
2. On the last page, edits the facewidth ``--edits`` times and takes the time from the
   Enter key to the new preview drawn (the page's own ``performance.now()`` stamps,
   ``window.gearpumpTimings.lastEditMs``). Target: 1 s.
3. The ratio against a straightforward reference in this process: the same preview computed
   at the pump file's own 0.1 deg step (``gp.run_geometry`` and both figures rendered), which
   is what an explorer that did not coarsen its preview would do.

Run:  python benchmarks/bench_explorer.py [--repeats 4] [--edits 5]
"""

from __future__ import annotations

import argparse
import io
import os
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PUMP = ROOT / "examples" / "ch3_table6.toml"


def start_server():
    started = time.monotonic()
    process = subprocess.Popen([sys.executable, "-m", "gearpump.cli.main", "serve", str(PUMP),
                                "--port", "0"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    line = process.stdout.readline()
    return process, line.split(" on ", 1)[1].split()[0], started


def reference_preview() -> float:
    import gearpump as gp

    pump = gp.load_pump(PUMP)
    start = time.perf_counter()
    geometry = gp.run_geometry(pump)
    for fig in (geometry.plot(), geometry.kinematics.plot()):
        fig.savefig(io.BytesIO(), format="png", dpi=90)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=4)
    parser.add_argument("--edits", type=int, default=5)
    args = parser.parse_args()
    from playwright.sync_api import sync_playwright

    chromium = os.environ.get("GEARPUMP_CHROMIUM") or shutil.which("chromium")
    firsts, interactive, edits = [], [], []
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
        for repeat in range(args.repeats):
            process, url, started = start_server()
            try:
                page = browser.new_page()
                page.goto(url)
                page.wait_for_selector("body[data-interactive=true]", timeout=120_000)
                interactive.append(time.monotonic() - started)
                page.wait_for_selector("body[data-ready=true]", timeout=120_000)
                firsts.append(time.monotonic() - started)
                if repeat == args.repeats - 1:
                    field = page.locator('[data-design="A"][data-key="gears.facewidth"]')
                    for i in range(args.edits):
                        before = page.evaluate("window.gearpumpTimings.lastEditMs")
                        field.fill(f"{8 + 0.1 * i:.1f} mm")
                        field.press("Enter")
                        page.wait_for_function(f"window.gearpumpTimings.lastEditMs !== {before}"
                                               if before is not None else
                                               "window.gearpumpTimings.lastEditMs !== null")
                        edits.append(page.evaluate("window.gearpumpTimings.lastEditMs") / 1e3)
                page.close()
            finally:
                process.terminate()
                process.wait(timeout=10)
        browser.close()
    reference = statistics.median(reference_preview() for _ in range(3))
    warm = statistics.median(firsts[1:]) if len(firsts) > 1 else firsts[0]
    usable = statistics.median(interactive[1:]) if len(interactive) > 1 else interactive[0]
    edit = statistics.median(edits)
    print(f"first page interactive (fields drawn, editable) after serve starts: {usable:.2f} s "
          f"median of {len(firsts) - 1} warm starts (cold: {interactive[0]:.2f} s); target 3 s")
    print(f"first preview drawn (gear pair, kinematics, displacement): {warm:.2f} s "
          f"(cold: {firsts[0]:.2f} s)")
    print(f"geometry update after an edit: {edit:.2f} s median of {len(edits)} "
          f"(min {min(edits):.2f}, max {max(edits):.2f}); target 1 s")
    print(f"reference preview at the file's 0.1 deg step: {reference:.2f} s; "
          f"reference / explorer update = {reference / edit:.1f}")


if __name__ == "__main__":
    main()
