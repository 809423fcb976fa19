"""The documentation site (issue 10, item 6): the four tutorials execute, their numbers obey the
physics their text claims, and ``mkdocs build --strict`` passes.

Each tutorial (``docs/tutorials/*.py``, a jupytext percent script) runs once, in this process,
with :func:`runpy.run_path`; the tests then read the variables it leaves behind. The docs tools
are in the ``test`` extra, so a missing ``mkdocs`` is a failure here, never a skip: CI must
build the site.
"""

import math
import os
import re
import runpy
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
TUTORIALS = ROOT / "docs" / "tutorials"
TUTORIAL_NAMES = ("geometry_new_pump", "ch2_sweep_campbell", "lp_loads_micromotion",
                  "clearance_study", "cavitation_detection", "study_at_scale")


def run_tutorial(name: str, tmp_path_factory) -> dict:
    """Execute one tutorial like a notebook (top to bottom) and return its namespace."""
    import matplotlib.pyplot as plt

    mp = pytest.MonkeyPatch()
    mp.setattr(tempfile, "tempdir", str(tmp_path_factory.mktemp(name)))  # its files land here
    try:
        return runpy.run_path(str(TUTORIALS / f"{name}.py"), run_name="__main__")
    finally:
        mp.undo()
        plt.close("all")


@pytest.fixture(scope="module")
def tutorial(tmp_path_factory):
    runs: dict[str, dict] = {}

    def get(name: str) -> dict:
        if name not in runs:
            runs[name] = run_tutorial(name, tmp_path_factory)
        return runs[name]
    return get


def test_every_tutorial_is_in_the_site_navigation():
    scripts = {p.stem for p in TUTORIALS.glob("*.py") if not p.name.startswith("_")}
    assert scripts == set(TUTORIAL_NAMES)
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    for name in TUTORIAL_NAMES:
        assert f"tutorials/{name}.md" in nav


def percent_pages():
    sys.path.insert(0, str(TUTORIALS))
    try:
        import _percent_pages
    finally:
        sys.path.remove(str(TUTORIALS))
    return _percent_pages


def test_percent_script_renders_markdown_and_code_cells():
    pages = percent_pages()
    script = "# %% [markdown]\n# # Title\n#\n# Text $x$.\n\n# %%\nx = 1\n"
    page = pages.percent_to_markdown(script, "t.py")
    assert page.startswith("# Title\n\nText $x$.")
    assert "```python\nx = 1\n```" in page
    assert "[`t.py`](t.py)" in page and "```text" not in page   # not executed by default


def test_executed_page_shows_printed_text_and_figures():
    """GEARPUMP_DOCS_EXECUTE=1: each cell runs in one namespace; its output follows it."""
    pages = percent_pages()
    script = ("# %% [markdown]\n# # T\n\n# %%\nfrom matplotlib.figure import Figure\n"
              "x = 6 * 7\n\n# %%\nprint('x =', x)\nfig = Figure()\nfig.subplots().plot([0, 1])\n")
    runner = pages.CellRunner("t.py")
    page = pages.percent_to_markdown(script, "t.py", runner)
    assert "```text\nx = 42\n```" in page
    assert "![figure t_1.png](t_1.png)" in page
    assert list(runner.images) == ["t_1.png"] and runner.images["t_1.png"][:4] == b"\x89PNG"


def test_new_pump_displacement_equals_the_closed_form(tutorial):
    """Tooth-space volumes against 2 pi b (r_a^2 - r_w^2 - p_bt^2/12), ideal relief grooves."""
    ns = tutorial("geometry_new_pump")
    s = ns["summary"]
    b = ns["pump"].gears.facewidth
    r_a, a, p_bt = s["tip_radius_m"][0], s["center_distance_m"], s["base_pitch_m"]
    closed = 2 * math.pi * b * (r_a**2 - (a / 2) ** 2 - p_bt**2 / 12)
    assert ns["displacement_volumes"] == pytest.approx(closed, rel=2e-3)
    # the tutorial's own number is the same formula, and the page's claim holds
    assert ns["displacement_closed_form"] == pytest.approx(closed, rel=1e-12)
    m, z = ns["pump"].gears.normal_module, ns["pump"].gears.teeth[0]
    assert a > m * z                         # positive profile shifts move the gears apart
    assert s["undercut"] == [False, False]   # x = 0.3 is above 1 - z sin^2(alpha)/2 = 0.298
    assert 1.0 < s["transverse_contact_ratio"] < 2.0
    assert ns["fig_pair"].axes and ns["fig_kinematics"].axes


def test_ch2_modes_campbell_and_sweep(tutorial):
    ns = tutorial("ch2_sweep_campbell")
    f = ns["natural_frequencies_hz"]
    assert f.shape == (6,) and np.all(np.isfinite(f)) and np.all(f > 0)
    assert np.all(np.diff(f) > 0)
    share = np.array(ns["modes"]["mesh_participation"])
    assert 0.0 <= share.min() and share.max() <= 1.0
    assert int(np.argmax(share)) == 5        # the stiff mesh spring owns the highest mode
    campbell = ns["campbell"].values
    assert campbell.shape == (23, 6) and np.all(campbell > 0)
    # 1 x mesh meets mode 1 inside the diagram's speed range: z1 n / 60 = f1
    n = ns["first_mode_crossing_rpm"]
    assert 500 < n < 6000 and ns["z1"] * n / 60 == pytest.approx(f[0])
    # mean mesh force = (torque from dp + drag torque) / r_b: it rises with the outlet
    # pressure, by less than the ratio of the pressure rises (20 bar over 10 bar)
    mean = ns["mesh_force_mean_n"]
    ratio = mean[1] / mean[0]
    assert np.all(ratio > 1.0) and np.all(ratio <= 2.0)
    assert np.all(ns["mesh_force_rms_n"] > 0)
    assert ns["sweep"].summary()["converged_points"] == 6


def test_lp_point_loads_and_micromotion(tutorial):
    ns = tutorial("lp_loads_micromotion")
    point = ns["point"]
    assert point["converged"] and point["mass_balance_error"] < 1e-6
    # theoretical flow = displacement x speed, and less is delivered at 28 bar
    assert point["theoretical_flow_m3_s"] == pytest.approx(ns["theoretical_flow"], rel=1e-9)
    assert 0.9 < ns["eta_v"] < 1.0
    assert point["mean_outlet_flow_m3_s"] < ns["theoretical_flow"]
    # mirror symmetry of the pair: the x forces (along the centre line) oppose each other, the
    # y forces (towards the inlet) share their sign. The symmetry is not exact: the contact
    # runs on the drive flanks, so the mesh CVs and the trapped volume differ between the two
    # gears (4 % with the regularised mesh orifice, 6 % with the gap-orifice law of issue 11)
    fx, fy = ns["mean_force_n"][:, 0], ns["mean_force_n"][:, 1]
    assert fx[0] * fx[1] < 0 and abs(fx[0] + fx[1]) < 0.10 * abs(fx[0])
    assert fy[0] * fy[1] > 0
    # the pressure acts over less than the projected width 2 r_a, over more than a third of it
    assert np.all((ns["normalised_force"] > 0.3) & (ns["normalised_force"] < 1.0))
    eps = ns["eccentricity"]
    assert np.all((eps > 0) & (eps < 1))
    c = ns["pump"].bearings.radial_clearance
    assert ns["min_film_m"] == pytest.approx(c * (1 - eps), rel=1e-6)   # plain bearing h_min
    coupled = ns["coupled"]
    assert coupled["micromotion_converged"]
    radial = ns["pump"].casing.radial_clearance
    assert min(coupled["min_tip_clearance_m"]) < min(radial)   # the gears move towards the bore
    assert 0.9 < coupled["volumetric_efficiency"] < 1.0


def test_clearance_study_trends(tutorial):
    ns = tutorial("clearance_study")
    eta_v, leak = ns["eta_v"], ns["tip_leakage"]
    assert np.all(np.diff(eta_v) < 0)          # eta_v falls as the clearance opens ...
    assert np.all(np.diff(leak) > 0)           # ... because the tip leakage grows
    assert np.all((eta_v > 0.8) & (eta_v < 1.0))
    # Couette part ~ h, Poiseuille part ~ h^3: doubling 20 -> 40 um scales the leakage by 2..8
    assert ns["clearances_um"][1] == 20 and ns["clearances_um"][3] == 40
    assert 2.0 < leak[3] / leak[1] < 8.0
    assert ns["refusal"].startswith("casing.radial_clearance") and "must be > 0" in ns["refusal"]


def test_cavitation_detection_finds_the_known_onset(tutorial):
    """The tutorial's claims: the collapse channels find the synthetic campaign's inception
    within one speed step at both temperatures, earlier in hot oil, with a lead over the
    efficiency drop, and the cavitating campaign is far louder than its healthy twin."""
    ns = tutorial("cavitation_detection")
    s, truth = ns["s"], ns["truth"]
    step = ns["speeds_rpm"][1] - ns["speeds_rpm"][0]
    for ch in ("acc", "hyd", "p_in"):
        found = s["onset_speed_rpm_by_temperature"][ch]
        for f, t in zip(found, truth["inception_speed_rpm"]):
            assert f is not None and abs(f - t) <= step
        assert found[1] < found[0]
        assert s["lead_rpm"][ch] > 0
    assert ns["intensity_max"] > 10.0
    assert {p.name for p in ns["written"]} >= {"band_rms.png", "kurtogram.png", "intensity.png"}


def test_study_at_scale_resumes_and_shows_the_leakage_trends(tutorial):
    """The tutorial's claims: the second run computes nothing; every pump loses eta_v with
    the pressure; eta_v falls with the lateral clearance (rank correlation below -0.6)."""
    ns = tutorial("study_at_scale")
    assert ns["first"].executed == 16 and ns["first"].failed == 0
    assert (ns["second"].executed, ns["second"].reused) == (0, 16)
    assert np.all(ns["high"] < ns["low"])
    assert np.all((ns["high"] > 0.9) & (ns["high"] < 1.0))
    assert ns["spearman"] < -0.6
    assert set(ns["figures"]) == {"grid_volumetric_efficiency", "grid_peak_pressure_pa"}


def test_mkdocs_build_strict(tmp_path):
    """The site builds with no warning. mkdocs is in the test extra: missing, this fails."""
    import mkdocs  # noqa: F401  (an ImportError here means the test extra is not installed)

    site = tmp_path / "site"
    done = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet",
                           "--site-dir", str(site)], cwd=ROOT, capture_output=True, text=True,
                          env={**os.environ, "NO_MKDOCS_2_WARNING": "1"},
                          timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    for page in ("index.html", "api/functions/index.html", "api/results/index.html",
                 *(f"tutorials/{name}/index.html" for name in TUTORIAL_NAMES)):
        assert (site / page).is_file(), page
    api = (site / "api" / "functions" / "index.html").read_text(encoding="utf-8")
    assert "run_lp" in api and "volumetric efficiency" in api   # rendered from the docstrings
    assert ":func:" not in api and ":class:" not in api            # Sphinx roles dropped
    results = (site / "api" / "results" / "index.html").read_text(encoding="utf-8")
    assert ":math:" not in results                                  # typeset by MathJax
    assert '<span class="arithmatex">\\(F^* = F/(2 r_a \\Delta P b)\\)</span>' in results
    assert_offline(site)


SCRIPT_SRC = re.compile(r"<script\b[^>]*\bsrc\s*=\s*[\"']?([^\"'\s>]+)", re.IGNORECASE)
STYLESHEET = re.compile(r"<link\b(?=[^>]*\bstylesheet\b)[^>]*\bhref\s*=\s*[\"']?([^\"'\s>]+)",
                        re.IGNORECASE)
REMOTE = re.compile(r"^(?:https?:)?//", re.IGNORECASE)


def assert_offline(site: Path) -> None:
    """No page loads a script or a style sheet from the network; MathJax is served locally."""
    pages = sorted(site.rglob("*.html"))
    assert len(pages) > 10
    math_pages = 0
    for page in pages:
        html = page.read_text(encoding="utf-8")
        scripts = SCRIPT_SRC.findall(html)
        remote = [url for url in scripts + STYLESHEET.findall(html) if REMOTE.match(url)]
        assert not remote, f"{page.relative_to(site)} loads {remote}"
        local = [url for url in scripts if url.endswith("assets/mathjax/tex-mml-chtml.js")]
        if local:
            math_pages += 1
            # the relative URL resolves to the bundle inside the site
            assert (page.parent / local[0]).resolve().is_file() or local[0].startswith("/")
    assert math_pages >= len(pages) - 1
    mathjax = site / "assets" / "mathjax"
    assert (mathjax / "LICENSE").is_file()
    assert len(list((mathjax / "output" / "chtml" / "fonts" / "woff-v2").glob("*.woff"))) > 10
    assert (mathjax / "input" / "tex" / "extensions" / "boldsymbol.js").is_file()   # autoloaded


def test_offline_check_sees_a_remote_script(tmp_path):
    """The check above fails on a page that loads a script from a CDN (so it can fail)."""
    page = tmp_path / "a" / "index.html"
    page.parent.mkdir()
    page.write_text('<script src="https://cdn.example/x.js"></script>', encoding="utf-8")
    for extra in range(11):
        (tmp_path / f"{extra}.html").write_text("<p>no script</p>", encoding="utf-8")
    with pytest.raises(AssertionError, match="cdn.example"):
        assert_offline(tmp_path)
    assert SCRIPT_SRC.findall("<script defer src='//x.org/m.js'>") == ["//x.org/m.js"]
    assert STYLESHEET.findall('<link href="http://f.org/a.css" rel="stylesheet">') == ["http://f.org/a.css"]
