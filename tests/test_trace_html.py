"""The HTML timeline of a counterexample, opened in a real headless Chromium (Debian's
`chromium` and `chromium-driver`, installed by .ci/run), driven by Selenium: what it
shows at two ticks, the step buttons and slider, that it loads nothing from the network,
and where its parts sit on the page (a screenshot of the layout)."""

from __future__ import annotations

from pathlib import Path

import pytest
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By

from btverify.cli import main
from btverify.trace.html import render_html
from btverify.trace.jsonio import read_trace

DATA = Path(__file__).resolve().parent / "data" / "robustness"
CHROMIUM, DRIVER = "/usr/bin/chromium", "/usr/bin/chromedriver"


@pytest.fixture(scope="module")
def page(tmp_path_factory) -> Path:
    """The timeline check wrote for patrol's keeps_moving (2 ticks: Move RUNNING, then
    IDLE with the world variable moving back to false)."""
    folder = tmp_path_factory.mktemp("timeline")
    assert main(["check", str(DATA / "patrol.xml"), "--spec", str(DATA / "patrol.toml"),
                 "--property", "keeps_moving", "--trace-dir", str(folder)]) == 1
    return folder / "keeps_moving.html"


@pytest.fixture(scope="module")
def browser():
    options = webdriver.ChromeOptions()
    options.binary_location = CHROMIUM
    for flag in ("--headless", "--no-sandbox", "--disable-gpu",
                 "--disable-background-networking", "--window-size=1200,900"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(options=options, service=Service(executable_path=DRIVER))
    yield driver
    driver.quit()


def status_of(browser, path: str) -> str:
    node = browser.find_element(By.CSS_SELECTOR, f'li[data-path="{path}"] > .status')
    return node.text


def rows(browser, table: str) -> dict[str, str]:
    cells = browser.find_elements(By.CSS_SELECTOR, f"#{table} tr")
    return {row.find_elements(By.TAG_NAME, "td")[0].text:
            row.find_elements(By.TAG_NAME, "td")[1].text for row in cells}


def test_the_timeline_shows_each_tick(browser, page):
    browser.get(page.as_uri())
    assert browser.find_element(By.ID, "property").text == "keeps_moving is violated"
    assert "G (started(Move) -> G[<=2] world.moving)" in \
        browser.find_element(By.ID, "formula").text
    assert browser.find_element(By.ID, "tick-label").text == "tick 1 of 2"
    assert status_of(browser, "Move") == "RUNNING"
    assert rows(browser, "world") == {"world variable moving": "true"}
    assert rows(browser, "inputs")["outcome of Move"] == "RUNNING"
    assert "Move started" in rows(browser, "events")
    browser.find_element(By.ID, "next").click()
    assert browser.find_element(By.ID, "tick-label").text == "tick 2 of 2"
    assert status_of(browser, "Move") == "IDLE"
    assert rows(browser, "world") == {"world variable moving": "false"}
    assert rows(browser, "events") == {}
    assert browser.find_element(By.ID, "next").get_attribute("disabled") == "true"
    browser.find_element(By.ID, "prev").click()
    assert status_of(browser, "Move") == "RUNNING"
    xml = browser.find_element(By.ID, "xml").text
    assert 'patrol.xml:5:7' in xml and '<MoveTo name="Move"/>' in xml


def test_the_page_loads_nothing_and_runs_without_errors(browser, page):
    browser.get(page.as_uri())
    errors = [entry for entry in browser.get_log("browser") if entry["level"] == "SEVERE"]
    assert errors == []
    resources = browser.execute_script(
        "return performance.getEntriesByType('resource').map(e => e.name)")
    assert resources == []


def test_the_layout_puts_the_tree_beside_the_values(browser, page, tmp_path):
    browser.get(page.as_uri())
    shot = tmp_path / "timeline.png"
    assert browser.save_screenshot(str(shot))
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 5000
    tree = browser.find_element(By.ID, "tree").rect
    values = browser.find_element(By.ID, "values").rect
    controls = browser.find_element(By.ID, "controls").rect
    assert tree["x"] + tree["width"] <= values["x"], (tree, values)
    assert controls["y"] + controls["height"] <= tree["y"]
    assert tree["width"] > 200 and values["width"] > 100


def test_text_from_the_trace_is_never_markup(browser, page, tmp_path):
    trace = read_trace(str(page.with_suffix(".json")))
    hostile = trace.__class__(**{**trace.__dict__,
                                 "property": "<img src=x onerror=alert(1)>",
                                 "formula": "</script><script>alert(2)</script>"})
    target = tmp_path / "hostile.html"
    target.write_text(render_html(hostile), encoding="utf-8")
    browser.get(target.as_uri())
    assert browser.find_elements(By.TAG_NAME, "img") == []
    assert browser.find_element(By.ID, "formula").text == \
        "</script><script>alert(2)</script>"
    assert browser.find_element(By.ID, "tick-label").text == "tick 1 of 2"


def test_every_entry_and_world_variable_is_labelled_by_what_it_is(browser, tmp_path):
    """Entries and world variables the property does not name are shown too, labelled
    as those it names are ("blackboard entry K", "world variable W"), never by their
    state name (`bb.K`, `world.W`)."""
    root = Path(__file__).resolve().parent.parent
    assert main(["check", str(root / "trees" / "mutants" / "look_no_name_check.xml"),
                 "--spec", str(root / "properties" / "look_for_user.toml"),
                 "--property", "right_user", "--trace-dir", str(tmp_path)]) == 1
    browser.get((tmp_path / "right_user.html").as_uri())
    browser.find_element(By.ID, "next").click()
    entries, world = rows(browser, "entries"), rows(browser, "world")
    assert entries["blackboard entry POIgoal"] == "PointA"
    assert world["world variable moving"] == "false"
    assert all(label.startswith("blackboard entry ") for label in entries), entries
    assert all(label.startswith("world variable ") for label in world), world
