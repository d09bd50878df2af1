"""The robot team on the symbolic backend: the joint state of all components, one belief structure,
answers every question of the story missions exactly as the factored explicit state does.

The three stories run once per session with the proposed method (``tests/robotics/stories.py``, shared with
``test_missions_scripted.py``).
Asked are the README's one-task questions, the questions the story tests ask, in both readings of
``K``, and random
belief questions (every operator, announcements and upgrades inside, over three components) at random
times: ``mission_structure(result, t).holds(robot, f)`` must equal ``result.ask(robot, t, f)``.
"""

from __future__ import annotations

from collections.abc import Iterator

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import ConfigError
from robotics_adapter import MissionResult
from robotics_adapter.epistemic.atoms import done, present, status, track
from robotics_adapter.epistemic.symbolic import TeamStructure, mission_structure, team_structure
from robotics_adapter.epistemic.team import TeamModel
from robotics_adapter.epistemic.vocabulary import UnknownAtomError
from tests.robotics.stories import story
from tests.robotics.test_missions_scripted import _events, _first
from tests.strategies import formulas

Question = tuple[str, float, str]


def _story(name: str) -> MissionResult:
    """The story as ``test_missions_scripted.py`` asks it (run once per session, shared with those tests)."""
    return story(name)


def _one_task(r: MissionResult) -> Iterator[Question]:
    yield from [("ugv2", 6.0, "K[ugv2] track(ugv2, 2) & K[ugv2] B[uav1] track(ugv2, 1)"),  # the README's
                ("uav1", 10.6, "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & B[uav1] B[ugv1] track(ugv2, 1)"),
                ("ugv2", 10.6, "B[ugv2] B[uav1] track(ugv2, 1) & ~K[ugv2] B[uav1] track(ugv2, 1)"),
                ("ugv2", 37.0, "~K[ugv2] done(tau1)"), ("ugv2", 10.6, "K[ugv2] B[uav1] track(ugv2, 1)"),
                ("uav1", 6.0, "K[uav1] track(ugv2, 1)"), ("ugv1", 13.8, "K[ugv1] status(ugv2, returning)")]
    fault = _first(r, "assign", {"ugv2"}, "track(ugv2, 2) := true", within=True)
    yield from [("uav1", fault.time_s, "B[uav1] track(ugv2, 1)"), ("uav1", fault.time_s, "~K[uav1] track(ugv2, 1)")]
    found = _first(r, "perceive", {"uav1"}, "present(tau1)")
    yield "uav1", found.time_s, "K[uav1] present(tau1) & K[uav1] ~K[ugv2] present(tau1)"
    miss = _first(r, "perceive", {"uav1"}, "~track(ugv2, 1)", found.time_s)
    yield from [(r_, miss.time_s, f) for r_, f in [
        ("uav1", "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & ~B[uav1] track(ugv2, 1)"),
        ("uav1", "B[uav1] B[ugv1] track(ugv2, 1)"), ("uav1", "B[uav1] track(ugv2, 1)"),
        ("ugv2", "B[ugv2] B[uav1] track(ugv2, 1)"), ("ugv2", "K[ugv2] B[uav1] track(ugv2, 1)")]]
    meet = _first(r, "announce", {"uav1", "ugv2"}, "track(ugv2, 2)", miss.time_s)
    yield from [(a, meet.time_s, "C[uav1,ugv2] (present(tau1) & track(ugv2, 2))") for a in ("uav1", "ugv2")]
    home = _first(r, "assign", {"uav1", "ugv2"}, "status(ugv2, returning) := true", meet.time_s)
    yield from [("uav1", home.time_s, "C[uav1,ugv2] status(ugv2, returning)"),
                ("uav1", home.time_s, "B[uav1] track(ugv1, 1) & K[uav1] ~K[ugv1] present(tau1)")]
    fetch = _first(r, "announce", {"uav1", "ugv1"}, "present(tau1)", home.time_s)
    yield from [("ugv1", fetch.time_s, "C[uav1,ugv1] present(tau1) & B[ugv1] status(ugv2, returning)"),
                ("ugv1", fetch.time_s, "K[ugv1] status(ugv2, returning)")]
    finished = _first(r, "assign", {"uav1", "ugv1"}, "done(tau1) := true", fetch.time_s)
    yield from [("uav1", finished.time_s, "C[uav1,ugv1] done(tau1)"), ("ugv2", finished.time_s, "~K[ugv2] done(tau1)")]
    for e in (e for e in _events(r, "announce") if "present(tau1)" in e.text):
        group = ",".join(e.robots)
        yield from [(a, e.time_s, f"C[{group}] present(tau1)") for a in e.robots]
        outsiders = sorted({"uav1", "ugv1", "ugv2"} - set(e.robots))
        yield from [(o, e.time_s, f"~K[{o}] C[{group}] present(tau1)") for o in outsiders]
        yield from [(e.robots[0], e.time_s, f"K[{e.robots[0]}] ~K[{o}] C[{group}] present(tau1)") for o in outsiders]
    end = r.mission_time_s
    yield "ugv1", end, "C[ugv1,ugv2,uav1] done(tau1)"
    yield from [(a, end, f"K[{a}] track({j}, 1)") for a in ("uav1", "ugv1", "ugv2") for j in ("uav1", "ugv1", "ugv2")]


def _lab(r: MissionResult) -> Iterator[Question]:
    on = _first(r, "assign", {"ugv2"}, "track(ugv2, 3) := true", within=True)
    yield "ugv2", on.time_s, "K[ugv2] track(ugv2, 3)"
    meet = next(e for e in _events(r, "announce") if set(e.robots) == {"uav1", "ugv2"} and "track(ugv2, 3)" in e.text)
    misses = [e for e in _events(r, "perceive", "uav1") if e.robots == ("uav1",) and e.time_s <= meet.time_s
              and e.text.startswith("~track(ugv2,")]
    yield "uav1", misses[-1].time_s, "K[uav1] ~(track(ugv2, 1) | track(ugv2, 2)) & B[uav1] track(ugv2, 3)"
    yield "uav1", meet.time_s, "K[uav1] track(ugv2, 3) & C[uav1,ugv2] track(ugv2, 3)"
    yield "uav1", r.mission_time_s, "C[uav1,ugv1,ugv2] (done(tau1) & done(tau2) & done(tau3))"


def _two_tasks(r: MissionResult) -> Iterator[Question]:
    for tau in ("tau1", "tau2"):
        e = next(e for e in r.events if f"done({tau})" in e.text)
        yield e.robots[0], e.time_s, f"C[{','.join(e.robots)}] (present({tau}) & done({tau}))"
    found_a = next(e for e in r.events if e.action == "perceive" and e.text == "present(tau1)")
    yield "uav2", found_a.time_s, "K[uav2] present(tau1) & ~K[ugv2] present(tau1)"
    done_a = next(e for e in _events(r, "assign", text="done(tau1) := true") if "ugv2" in e.robots)
    uav = next(a for a in done_a.robots if a.startswith("uav"))
    yield "ugv2", done_a.time_s, f"C[{uav},ugv2] done(tau1)"
    found_b = next(e for e in r.events if "present(tau2)" in e.text)
    plan_b = next(e for e in _events(r, "allocate") if e.time_s >= found_b.time_s)
    yield "uav2", plan_b.time_s, "K[uav2] present(tau2) & B[uav2] ~K[ugv3] present(tau2)"
    done_b = next(e for e in r.events if "done(tau2) := true" in e.text)
    meeting = next(e for e in _events(r, "reset") if e.time_s > done_b.time_s)
    yield "ugv3", meeting.time_s, f"C[{','.join(a.name for a in r.robots)}] (done(tau1) & done(tau2))"


STORIES = {"one_task": _one_task, "lab": _lab, "two_tasks": _two_tasks}


@pytest.mark.parametrize("reading", ["sound", "paper"])
@pytest.mark.parametrize("name", list(STORIES))
def test_the_story_questions_are_answered_alike(name: str, reading: str) -> None:
    result = _story(name).in_reading(reading)
    questions = list(STORIES[name](result))
    assert len(questions) >= 4
    joint: dict[float, TeamStructure] = {}
    for robot, time_s, formula in questions:
        structure = joint.setdefault(time_s, mission_structure(result, time_s))
        assert structure.holds(robot, formula) == result.ask(robot, time_s, formula), (robot, time_s, formula)


# random questions over three components of each story (every operator; upgrades inside formulas)
RANDOM = {
    "one_task": (track("ugv2", 1), track("ugv2", 2), status("ugv2", "returning"), track("uav1", 1),
                 present("tau1"), done("tau1")),
    "two_tasks": (track("ugv3", 1), status("ugv3", "tasking"), track("uav2", 2), present("tau2"), done("tau2")),
    "lab": (track("ugv2", 2), track("ugv2", 3), status("uav1", "meeting"), present("tau3"), done("tau3")),
}


@pytest.mark.parametrize("name", list(STORIES))
@settings(max_examples=10)
@given(data=st.data())
def test_random_belief_questions_at_random_times_are_answered_alike(name: str, data: st.DataObject) -> None:
    result = _story(name)
    robots = tuple(r.name for r in result.robots)
    time_s = data.draw(st.floats(0.0, result.mission_time_s), label="time")
    robot = data.draw(st.sampled_from(robots), label="robot")
    formula = data.draw(formulas(RANDOM[name], robots, max_leaves=6, upgrades=True), label="formula")
    assert mission_structure(result, time_s).holds(robot, formula) == result.ask(robot, time_s, formula)


def test_safe_belief_is_asked_on_the_components_it_mentions() -> None:
    """A sum of ranks lets a component the formula does not mention shift a safe-belief comparison: after
    contact is lost, at a world where ugv2 is on its second particle (rank 1 for ugv1) and uav1 on its
    second too (rank 1), the joint product's rank 2 lets in ugv2's third particle. So the joint product
    answers this question unlike the snapshot, and the structure asks it on ugv2's component alone."""
    team = TeamModel(["uav1", "ugv1", "ugv2"])
    team.lose_contact()
    joint = team_structure(team.snapshot())
    question = "track(ugv2, 2) -> SB[ugv1] (track(ugv2, 1) | track(ugv2, 2))"
    assert team.holds("ugv1", question) and joint.holds("ugv1", question)
    assert not joint.structure.holds(f"K[ugv1] ({question})")  # the product of all three components


def test_what_a_team_structure_refuses() -> None:
    team = TeamModel(["uav1", "ugv1"])
    joint = team_structure(team.snapshot())
    assert joint.components == ("uav1", "ugv1")
    with pytest.raises(UnknownAtomError, match="not in this structure"):
        joint.holds("uav1", "K[uav1] done(tau1)")
    assert team_structure(team.snapshot(), ["tau1"]).holds("uav1", "~K[uav1] ~done(tau1) & B[uav1] ~done(tau1)")
    with pytest.raises(UnknownAtomError, match="unknown robot"):
        joint.holds("ugv9", "true")
    result = _story("one_task")
    with pytest.raises(ConfigError, match="outside the mission"):
        mission_structure(result, result.mission_time_s + 5)
