"""``kss747 view`` in a real browser, offline, from a file:// URL: Debian's ``chromium`` driven
by Playwright (the ``playwright`` package of the test extra; no browser of its own). The page
loads with no console error and no request but its own file; moving the time slider (a click on
it, the arrow keys) shows frames whose leg lengths, as the page computes and draws them from the
poses, are the file's; play advances the frames; achieved motion is shown where the file has it.

``.ci/run`` installs chromium when it is missing; elsewhere the test is skipped, saying why,
when there is no chromium (or no playwright)."""
from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

from helpers.views import achieved, arrays, saved_flight, view, with_arrays

CHROMIUM = "/usr/bin/chromium"
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
HANG = 120.0
"""s: a hang guard for the page to load or to play (not a speed requirement)."""


def _unavailable(reason: str) -> None:
    if os.environ.get("CI"):
        pytest.fail(f"{reason}: .ci/run installs it")
    pytest.skip(reason)


@pytest.fixture(scope="module")
def browser():
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        _unavailable("no playwright (pip install -e '.[test]')")
    if not Path(CHROMIUM).is_file():
        _unavailable(f"no {CHROMIUM} (apt-get install chromium, as root)")
    with sync_playwright() as p:
        b = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        yield b
        b.close()


@pytest.fixture(scope="module")
def flight(tmp_path_factory):
    return saved_flight(tmp_path_factory.mktemp("browser") / "aileron.npz")


def open_page(browser, path: Path, fake_clock: bool = False):
    """The page ``path`` opened offline, with its console errors and requests recorded; with
    ``fake_clock`` its clock (timers, animation frames) moves only by ``page.clock.run_for``."""
    context = browser.new_context(offline=True, viewport={"width": 1400, "height": 900})
    page = context.new_page()
    if fake_clock:
        page.clock.install(time=0)
        page.clock.pause_at(1000)
    page.errors, page.requests = [], []
    page.on("console", lambda m: m.type == "error" and page.errors.append(m.text))
    page.on("pageerror", lambda e: page.errors.append(str(e)))
    page.on("request", lambda r: page.requests.append(r.url))
    page.goto(path.resolve().as_uri())
    page.wait_for_selector("body[data-ready], body[data-error]", state="attached",
                           timeout=HANG * 1000)
    assert page.get_attribute("body", "data-error") is None, page.errors
    return page


def state(page) -> dict:
    s = page.locator("#state")
    legs = [s.get_attribute(f"data-{k}") for k in ("legs", "drawn-legs", "achieved-legs")]
    return {"frame": int(s.get_attribute("data-frame")),
            "legs": [[float(x) for x in v.split(",")] if v else None for v in legs],
            "slider": int(page.input_value("#time"))}


def file_legs(a: dict, k: int, prefix="leg") -> np.ndarray:
    return np.array([a[f"{prefix}{i}"][k] for i in range(1, 7)])


def test_the_slider_shows_the_files_legs_at_three_times(browser, flight, tmp_path):
    out = tmp_path / "page.html"
    assert view(str(flight), "-o", str(out)).exit_code == 0
    page = open_page(browser, out)
    a = arrays(flight)
    seen = []
    for share in (0.25, 0.5, 0.9):        # click the slider there: the page follows it
        box = page.locator("#time").bounding_box()
        page.mouse.click(box["x"] + share * box["width"], box["y"] + box["height"] / 2)
        s = state(page)
        k = s["frame"]
        assert s["slider"] == k and abs(k / 399 - share) < 0.1, (share, s)
        for legs in s["legs"][:2]:        # computed from the poses, and as drawn
            np.testing.assert_allclose(legs, file_legs(a, k), rtol=0, atol=1e-9)
        assert s["legs"][2] is None       # no achieved motion in this file
        seen.append(k)
    page.focus("#time")
    page.keyboard.press("ArrowLeft")      # the slider's own keys: one frame back
    s = state(page)
    assert s["frame"] == seen[-1] - 1
    np.testing.assert_allclose(s["legs"][0], file_legs(a, s["frame"]), rtol=0, atol=1e-9)
    assert len(set(seen)) == 3
    assert page.evaluate("kssView.seek(20)") == 20 and page.evaluate("kssView.frames") == 400
    np.testing.assert_allclose(page.evaluate("kssView.legs()"), file_legs(a, 20), atol=1e-9)
    text = page.inner_text("#readout")
    assert "over now: acceleration phi" in text          # the aileron onset, frame 20
    assert "400 frames x 50 ms = 20 s; kinematic motion" in page.inner_text("#subtitle")
    assert page.evaluate("[3600, 1000, 0.25, -200.03, 2.5e-5].map(KSS.format)") == [
        "3600", "1000", "0.25", "-200", "2.50e-5"]      # the charts' and the clock's numbers
    assert page.errors == [] and page.requests == [out.resolve().as_uri()]


def test_play_advances_and_pause_stops(browser, flight, tmp_path):
    """Played on the page's own clock, faked: the frames follow the clock, whatever the
    machine's speed, and a pause holds the frame however long the clock then runs."""
    out = tmp_path / "page.html"
    assert view(str(flight), "-o", str(out)).exit_code == 0
    page = open_page(browser, out, fake_clock=True)
    page.select_option("#speed", "10")
    page.click("#play")
    page.clock.run_for(500)          # 0.5 s at 10x = 5 s of flight = 100 frames, less up to
    playing = page.evaluate("kssView.frame()")       # two animation frames (~17 ms each)
    assert 93 <= playing <= 100 and page.evaluate("kssView.playing()"), playing
    page.click("#play")
    stopped = page.evaluate("kssView.frame()")
    assert not page.evaluate("kssView.playing()") and stopped == playing
    page.clock.run_for(2000)
    assert page.evaluate("kssView.frame()") == stopped == state(page)["frame"]
    page.click("#play")              # on again, to the end: it stops at the last frame
    page.clock.run_for(5000)
    assert page.evaluate("kssView.frame()") == 399 and not page.evaluate("kssView.playing()")
    episodes = page.locator("#episodes li")
    assert episodes.count() == 2
    episodes.nth(1).click()                              # the stop at 6 s: its first frame
    s = state(page)
    assert s["frame"] == s["slider"] == 120              # the slider follows
    assert page.errors == []


def test_achieved_motion_is_drawn_beside_the_commanded(browser, flight, tmp_path):
    path = with_arrays(tmp_path, flight, "ach.npz", achieved)
    out = tmp_path / "ach.html"
    assert view(path, "-o", str(out)).exit_code == 0
    page = open_page(browser, out)
    a = arrays(path)
    for k in (0, 130, 399):
        page.evaluate(f"kssView.seek({k})")
        commanded, drawn, achieved_legs = state(page)["legs"]
        np.testing.assert_allclose(commanded, file_legs(a, k), atol=1e-9)
        np.testing.assert_allclose(drawn, file_legs(a, k), atol=1e-9)   # the dashed base
        # from float32 poses: within a micrometre of the file's
        np.testing.assert_allclose(achieved_legs, file_legs(a, k, "achieved_leg"), atol=1e-6)
        np.testing.assert_allclose(page.evaluate("kssView.drawnAchievedLegs()"),
                                   file_legs(a, k, "achieved_leg"), atol=1e-6)
    assert page.is_visible("#ghost-box") and "achieved" in page.inner_text("#subtitle")
    assert page.errors == []
