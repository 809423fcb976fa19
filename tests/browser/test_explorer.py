"""The design explorer in a real browser (issue 15 item 3): load the example, change the
facewidth and see the displacement follow, enter an invalid value and see its refusal beside
the field, run an LP point and see the pressure figure, compare two designs, cancel a job,
and download the pump file, which loads back with the edits."""

import re

import pytest

import gearpump as gp

FACEWIDTH = '[data-design="{d}"][data-key="gears.facewidth"]'
STEP = '[data-design="{d}"][data-key="kinematics.angular_step"]'


def _displacement(page, design="A") -> float:
    return float(page.locator(f"#design-{design} .displacement").inner_text())


def _edit(page, selector: str, text: str, design="A") -> None:
    before = page.locator(f"#design-{design}").get_attribute("data-previewed")
    field = page.locator(selector)
    field.fill(text)
    field.press("Enter")
    page.wait_for_function(
        "([d, n]) => document.getElementById('design-' + d).dataset.previewed !== n",
        arg=[design, before], timeout=30_000)


@pytest.fixture(scope="module")
def page(browser, explorer):
    context = browser.new_context(accept_downloads=True, viewport={"width": 1500, "height": 1100})
    page = context.new_page()
    page.goto(explorer.url)
    page.wait_for_selector("body[data-ready=true]", timeout=60_000)
    yield page
    context.close()


def test_the_page_loads_the_example_with_its_displacement(page):
    # the Table 6 pump: 0.81 cm^3/rev (thesis Table 6), geometry at the preview's 1 deg step
    assert _displacement(page) == pytest.approx(0.81, rel=2e-3)
    assert page.locator(FACEWIDTH.format(d="A")).input_value() == "7.4973 mm"
    pair = page.locator("#fig-A-preview-pair")
    assert pair.evaluate("img => img.complete && img.naturalWidth > 0")


def test_a_wider_gear_gives_a_proportional_displacement(page):
    before = _displacement(page)
    _edit(page, FACEWIDTH.format(d="A"), "10 mm")
    # spur gears: the displacement is proportional to the facewidth
    assert _displacement(page) == pytest.approx(before * 10 / 7.4973, rel=1e-4)


def test_an_invalid_value_is_refused_beside_its_field_and_changes_nothing(page):
    before = _displacement(page)
    field = page.locator(FACEWIDTH.format(d="A"))
    field.fill("-3 mm")
    field.press("Enter")
    error = page.locator('[id="error-A-gears.facewidth"]')
    error.wait_for(state="visible")
    page.wait_for_function("() => document.getElementById('error-A-gears.facewidth')"
                           ".textContent.length > 0")
    assert 'gears.facewidth = "-3 mm": must be > 0' in error.inner_text()
    assert "invalid" in field.get_attribute("class")
    assert _displacement(page) == before
    _edit(page, FACEWIDTH.format(d="A"), "10 mm")             # valid again: the error goes
    assert error.inner_text() == ""


def test_an_lp_point_runs_in_the_background_and_shows_its_pressures(page, tmp_path,
                                                                   screenshot):
    _edit(page, STEP.format(d="A"), "2 deg")
    page.click('#design-A button[data-analysis="lp"]')
    page.wait_for_selector("#design-A[data-job-state=done]", timeout=180_000)
    image = page.locator("#fig-A-lp-pressures")
    assert image.evaluate("img => img.complete && img.naturalWidth > 100")
    row = page.locator('#result-A-lp tr[data-name="volumetric_efficiency"] td.value')
    eta = float(row.inner_text())
    assert 0.9 < eta < 1.0
    shot = tmp_path / "explorer.png"
    page.evaluate("window.scrollTo(0, 0)")
    page.screenshot(path=str(shot), full_page=False)
    screenshot(shot, "explorer.png")
    # the same design and analysis again: answered from the content-hash cache
    page.click('#design-A button[data-analysis="lp"]')
    page.wait_for_selector("#design-A[data-job-state=done]")
    assert "(cached)" in page.locator("#result-A-lp h3").inner_text()


def test_the_downloaded_pump_file_loads_back_with_the_edits(page, tmp_path):
    for selector, text in ((FACEWIDTH, "10 mm"), (STEP, "2 deg")):
        if page.locator(selector.format(d="A")).input_value() != text:
            _edit(page, selector.format(d="A"), text)
    field = page.locator(FACEWIDTH.format(d="A"))
    field.fill("-3 mm")                                   # refused: must not reach the file
    field.press("Enter")
    page.wait_for_function("() => document.getElementById('error-A-gears.facewidth')"
                           ".textContent.length > 0")
    with page.expect_download() as download:
        page.click("#design-A .download-pump")
    path = tmp_path / "edited.toml"
    download.value.save_as(path)
    pump = gp.load_pump(path)
    assert pump.gears.facewidth == pytest.approx(10e-3, rel=1e-12)     # not the refused -3 mm
    assert pump.kinematics.angular_step == pytest.approx(0.0349065850398866, rel=1e-12)
    assert pump.gears.teeth == (17, 17)


def test_a_running_job_can_be_cancelled(page):
    page.click('#design-A button[data-analysis="dynamics"]')
    page.click("#design-A .cancel")
    page.wait_for_selector("#design-A[data-job-state=cancelled]", timeout=30_000)
    assert "cancelled" in page.locator("#design-A .job-error").inner_text()


def test_two_designs_side_by_side(page):
    page.check("#compare")
    page.wait_for_selector("body[data-ready=true] #design-B", timeout=60_000)
    assert _displacement(page, "B") == _displacement(page, "A")
    _edit(page, FACEWIDTH.format(d="B"), "5 mm", design="B")
    assert _displacement(page, "B") == pytest.approx(_displacement(page, "A") * 0.5, rel=1e-4)
    assert re.search(r"design B", page.locator("#design-B h2").inner_text())


def test_the_design_report_downloads_as_one_page(page, tmp_path):
    for selector, text in ((FACEWIDTH, "10 mm"), (STEP, "2 deg")):
        if page.locator(selector.format(d="A")).input_value() != text:
            _edit(page, selector.format(d="A"), text)
    with page.expect_download(timeout=300_000) as download:
        page.click("#design-A .download-report")
    path = tmp_path / "report.html"
    download.value.save_as(path)
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!doctype html>") or text.lower().startswith("<!doctype html>")
    assert text.count('class="figure"') >= 4 and "http://" not in text and "https://" not in text
    # the edited design, not the file: its inputs table shows the 10 mm facewidth
    assert '<td>facewidth</td><td class="num">10</td><td>mm</td>' in text
