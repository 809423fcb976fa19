"""Fixtures of the browser tests: Debian's Chromium driven by Playwright, and a live explorer.

Nothing downloads a browser: the executable is ``$GEARPUMP_CHROMIUM`` or the ``chromium``
(``chromium-browser``) on the PATH, as Debian's package installs it (``.ci/run`` installs it
when it is missing). Where it is absent the tests skip, saying so.
"""

import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
#: set GEARPUMP_UPDATE_SCREENSHOTS=1 to copy the screenshots into docs/images/
SCREENSHOTS = ROOT / "docs" / "images"


def chromium_path() -> str | None:
    given = os.environ.get("GEARPUMP_CHROMIUM")
    if given:
        return given if Path(given).is_file() else None
    return shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.fixture(scope="module")
def browser():
    """Chromium for one test module (its Playwright driver, a child process, ends with it)."""
    path = chromium_path()
    if path is None:
        pytest.skip("no Chromium: install Debian's chromium package (apt-get install chromium) "
                    "or set GEARPUMP_CHROMIUM; .ci/run installs it")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        pytest.skip("playwright is not installed (pip install -e '.[test]')")
    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=path,
                                              args=["--no-sandbox", "--disable-gpu"])
        yield chromium
        chromium.close()


def keep_screenshot(path: Path, name: str) -> None:
    """Copy a screenshot the test took into docs/images/ when asked to."""
    assert path.stat().st_size > 10_000
    if os.environ.get("GEARPUMP_UPDATE_SCREENSHOTS") == "1":
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, SCREENSHOTS / name)


@pytest.fixture(scope="session")
def screenshot():
    """The screenshot keeper: ``screenshot(path, name)``."""
    return keep_screenshot


class Explorer:
    """A ``gearpump serve`` process on a free port."""

    def __init__(self, pump: Path, env: dict):
        self.started = time.monotonic()
        self.process = subprocess.Popen(
            [sys.executable, "-m", "gearpump.cli.main", "serve", str(pump), "--port", "0"],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
        line = self.process.stdout.readline()
        if "http://" not in line:
            self.process.kill()
            raise RuntimeError(f"the explorer did not start: {line}{self.process.stderr.read()}")
        self.url = line.split(" on ", 1)[1].split()[0]
        self.listening_after_s = time.monotonic() - self.started

    def stop(self) -> None:
        self.process.terminate()
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.process.kill()
        for stream in (self.process.stdout, self.process.stderr):
            stream.close()


@pytest.fixture(scope="module")
def explorer(tmp_path_factory):
    env = {**os.environ, "GEARPUMP_CACHE": str(tmp_path_factory.mktemp("explorer-cache"))}
    server = Explorer(ROOT / "examples" / "ch3_table6.toml", env)
    yield server
    server.stop()
