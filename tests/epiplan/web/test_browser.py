"""The two pages in a real headless Chromium (Playwright) against a server on a free local port.

With ``EPIPLAN_SCREENSHOTS=1`` the tests write the README's pictures, docs/images/serve_*.png.
"""

from __future__ import annotations

import os
from typing import Any

from playwright.sync_api import expect

from tests.epiplan.web.conftest import ROOT

SCREENSHOTS = ROOT / "docs" / "images"

# The README's one-task story, asked at its times (tests/robotics/test_missions_scripted.py has the story)
QUESTIONS = [
    ("ugv2", "6", "K[ugv2] track(ugv2, 2) & K[ugv2] B[uav1] track(ugv2, 1)", "true"),
    ("uav1", "10.6", "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & B[uav1] B[ugv1] track(ugv2, 1)", "true"),
    ("ugv2", "10.6", "B[ugv2] B[uav1] track(ugv2, 1) & ~K[ugv2] B[uav1] track(ugv2, 1)", "true"),
    ("ugv2", "37", "~K[ugv2] done(tau1)", "true"),
    ("ugv2", "10.6", "K[ugv2] B[uav1] track(ugv2, 1)", "false"),  # only the paper's reading says so
]


def _screenshot(page: Any, name: str) -> None:
    if os.environ.get("EPIPLAN_SCREENSHOTS") == "1":
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / name), full_page=True)


def _open(page: Any, url: str) -> None:
    page.goto(url)
    page.wait_for_selector("body[data-ready=true]")


def _by(page: Any, testid: str) -> Any:
    return page.get_by_test_id(testid)


def test_a_formula_is_answered_and_its_worlds_shaded(page, server):
    _open(page, server + "/?example=puzzles/muddy3.toml")
    _by(page, "model-picture").locator("svg").wait_for()
    _by(page, "formula-input").fill("K[c1] m2 & ~Kw[c1] m1")
    _by(page, "check-button").click()
    expect(_by(page, "answer")).to_have_text("true")
    expect(page.locator("#picture g[data-holds=true]")).to_have_count(4)  # m2 true, c1 unsure of m1: 4 of 8 worlds
    expect(_by(page, "explanation")).to_contain_text("is true at")
    _by(page, "formula-input").fill("K[c1] m1")
    _by(page, "check-button").click()
    expect(_by(page, "answer")).to_have_text("false")


def test_an_announcement_updates_the_picture_and_undo_goes_back(page, server):
    _open(page, server + "/?example=puzzles/muddy3.toml")
    boxes = page.locator("#picture g[id^=box-]:not([id$=-text])")
    boxes.first.wait_for()
    assert boxes.count() == 8
    _by(page, "announce-input").fill("m1 | m2 | m3")
    _by(page, "announce-button").click()
    page.wait_for_function("document.querySelectorAll('#picture g[id^=box-]:not([id$=-text])').length == 7")
    _by(page, "formula-input").fill("~Kw[c1] m1 & ~Kw[c2] m2")
    _by(page, "check-button").click()
    expect(_by(page, "answer")).to_have_text("true")
    _screenshot(page, "serve_models.png")
    _by(page, "undo-button").click()
    page.wait_for_function("document.querySelectorAll('#picture g[id^=box-]:not([id$=-text])').length == 8")
    expect(_by(page, "steps").locator("li")).to_have_count(0)


def test_an_action_model_is_applied_from_the_examples(page, server):
    _open(page, server + "/?example=puzzles/muddy3.toml")
    _by(page, "action-select").select_option("puzzles/father.toml")
    _by(page, "action-button").click()
    page.wait_for_function("document.querySelectorAll('#picture g[id^=box-]:not([id$=-text])').length == 7")
    expect(_by(page, "steps")).to_contain_text("action puzzles/father.toml")


def test_a_bad_formula_shows_its_error_beside_the_input(page, server):
    _open(page, server + "/")
    _by(page, "formula-input").fill("K[c1] (m1 &")
    _by(page, "check-button").click()
    expect(_by(page, "formula-error")).to_contain_text("line 1, column 12: unexpected end of input")
    expect(_by(page, "answer")).to_have_text("")


def test_the_one_task_mission_runs_and_answers_the_readme_questions(page, server):
    _open(page, server + "/missions")
    _by(page, "mission-select").select_option("one_task")
    _by(page, "run-button").click()
    page.wait_for_selector("body[data-run=done]", timeout=120_000)
    assert _by(page, "event-list").locator("li").count() > 20
    for robot, time_s, formula, expected in QUESTIONS:
        _by(page, "robot-select").select_option(robot)
        _by(page, "time-slider").fill(time_s)
        expect(_by(page, "ask-time")).to_have_text(f"{float(time_s):.1f}")
        _by(page, "ask-input").fill(formula)
        _by(page, "ask-button").click()
        expect(_by(page, "ask-answer")).to_have_text(expected)
    _by(page, "event-list").locator("li", has_text="~track(ugv2, 1)").first.click()
    expect(_by(page, "time-label")).to_have_text("10.6")
    _by(page, "robot-select").select_option("uav1")
    expect(page.locator("#map [data-particle]")).to_have_count(9)  # 3 robots x 3 particles, out of contact
    _by(page, "ask-input").fill("K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2)")
    _by(page, "ask-button").click()
    expect(_by(page, "ask-answer")).to_have_text("true")
    _screenshot(page, "serve_missions.png")
    _by(page, "ask-input").fill("K[uav1] flying(uav1)")
    _by(page, "ask-button").click()
    expect(_by(page, "ask-error")).to_contain_text("--ask: unknown atom flying(uav1)")
