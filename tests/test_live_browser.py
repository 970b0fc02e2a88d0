"""The gait picker in headless Chromium (Debian's chromium + chromium-driver, driven by Selenium):
it loads from the live bridge, a click on the plane sends a target, the page shows the planner's
answer, and the realized gait drawn on it moves toward the target. The screenshot is kept in the
test's tmp folder and in out/live_picker.png."""
from __future__ import annotations

import math
import shutil
import time

import pytest

from live_helpers import ROOT, LiveGraph

pytestmark = pytest.mark.ros

DURATION_S = 30.0
# from the self-selected gait (about 103 steps/min, 0.845 m) toward a faster one inside the
# library's covered region, where switches walk on (the Makefile's walk target): in-process, a
# switch there at 5 s or 15 s settles at about 118.7 steps/min, 0.785 m
TARGET = (117.0, 0.80)
HUMAN_RANGE = (135.0 - 91.0, 0.925 - 0.625)      # gait_region: one unit of each axis
STEPS_BEFORE, STEPS_AFTER = 6, 10


def _browser():
    chromium = shutil.which("chromium") or shutil.which("chromium-browser")
    driver = shutil.which("chromedriver")
    if not (chromium and driver):
        pytest.skip("no chromium/chromedriver on PATH (ros2_ws/setup.sh installs Debian's chromium and "
                    "chromium-driver where apt is available)")
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError:
        pytest.skip("selenium is not installed (ros2_ws/requirements.in pins it)")
    opts = webdriver.ChromeOptions()
    opts.binary_location = chromium
    for a in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=900,820",
              "--no-first-run", "--disable-extensions"):
        opts.add_argument(a)
    return webdriver.Chrome(service=Service(executable_path=driver), options=opts)


def _distance(gait) -> float:
    return math.hypot((gait["c"] - TARGET[0]) / HUMAN_RANGE[0], (gait["s"] - TARGET[1]) / HUMAN_RANGE[1])


def _wait(cond, timeout_s, what):
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        v = cond()
        if v:
            return v
        time.sleep(0.2)
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}")


def test_the_gait_picker_steers_the_walk_from_a_headless_browser(tmp_path):
    browser = _browser()
    g = LiveGraph(tmp_path, DURATION_S, pace="realtime")     # graph up's default; bounds a fast machine
    try:
        from selenium.webdriver.common.action_chains import ActionChains
        from selenium.webdriver.common.by import By

        g.wait_serving()
        browser.set_page_load_timeout(20)
        browser.get(g.page_url)
        js = browser.execute_script
        _wait(lambda: js("return window.picker && window.picker.ready()"), 20, "the page to connect")
        _wait(lambda: len(js("return window.picker.steps()")) >= STEPS_BEFORE, 40, f"{STEPS_BEFORE} steps on the page")
        before = js("return window.picker.trace()")[-1]
        n_before = len(js("return window.picker.steps()"))

        canvas = browser.find_element(By.ID, "plane")
        x, y = js("return window.picker.pixelOf(arguments[0], arguments[1])", *TARGET)
        w, h = canvas.size["width"], canvas.size["height"]
        ActionChains(browser).move_to_element_with_offset(canvas, int(x - w / 2), int(y - h / 2)).click().perform()
        answer = _wait(lambda: (lambda t: t if t.startswith(("accepted", "rejected")) else None)(
            browser.find_element(By.ID, "answer").text), 15, "the planner's answer on the page")
        assert answer.startswith("accepted"), answer
        target = browser.find_element(By.ID, "target").text
        c, s = (float(v) for v in target.replace(",", "").split()[0:4:2])
        assert abs(c - TARGET[0]) < 0.3 and abs(s - TARGET[1]) < 0.004, target      # the clicked point

        _wait(lambda: len(js("return window.picker.steps()")) >= n_before + STEPS_AFTER, 40,
              f"{STEPS_AFTER} steps after the switch")
        after = js("return window.picker.trace()")[-1]
        shot = tmp_path / "live_picker.png"
        browser.save_screenshot(str(shot))
        (ROOT / "out").mkdir(exist_ok=True)
        shutil.copy(shot, ROOT / "out" / "live_picker.png")
        assert _distance(after) < _distance(before) - 0.02, (before, after)
        assert after["c"] > before["c"] + 1.0                 # faster, as asked
        assert browser.find_element(By.ID, "realized").text.startswith(f"{after['c']:.1f}")
        assert shot.stat().st_size > 10_000
    finally:
        browser.quit()
        g.stop()
