"""The paper's scripted missions run with the proposed method, and their statements hold when asked.

Each statement is asked through ``MissionResult.ask`` at the time of the event it is about, found in
the mission's event list (never at hard-coded times), so the tests follow the story step by step.
Every story runs in both readings of ``K``: ``sound`` (knowledge is true; what a robot heard of an
absent teammate, or assumes nothing happened to it, is belief) and ``paper`` (``K`` read as the paper's
KD45 belief); where the two differ, the test says which formula each reading makes true. The robots
act the same in both (``test_both_readings_give_the_same_mission``).
"""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest

from del_core.errors import ConfigError
from robotics_adapter import MissionResult, load_scenario, run_mission
from robotics_adapter.config import scenario_from_dict
from robotics_adapter.controller import Event
from tests.robotics.stories import story

MISSIONS = Path(__file__).resolve().parents[2] / "examples" / "missions"


READINGS = ("sound", "paper")


@pytest.fixture(scope="module", params=READINGS)
def reading(request: pytest.FixtureRequest) -> str:
    return str(request.param)


def _story(name: str, reading: str) -> MissionResult:
    """The story run once per session (the sound reading, :func:`tests.robotics.stories.story`), asked in
    ``reading``; ``test_both_readings_give_the_same_mission`` runs one story in the paper's reading too
    (``benchmarks/readings_agree.py`` runs 60 missions both ways)."""
    return story(name).in_reading(reading)


@pytest.fixture(scope="module")
def one_task(reading: str) -> MissionResult:
    return _story("one_task", reading)


@pytest.fixture(scope="module")
def lab(reading: str) -> MissionResult:
    return _story("lab", reading)


@pytest.fixture(scope="module")
def two_tasks(reading: str) -> MissionResult:
    return _story("two_tasks", reading)


def test_both_readings_give_the_same_mission() -> None:
    paper = run_mission(load_scenario(MISSIONS / "one_task.toml"), "proposed", knowledge="paper")
    assert paper.to_json(reproducible=True) == _story("one_task", "sound").to_json(reproducible=True)
    questions = [("ugv2", 10.6, "K[ugv2] B[uav1] track(ugv2, 1)"), ("uav1", 6.0, "K[uav1] track(ugv2, 1)")]
    for robot, time_s, formula in questions:
        assert paper.ask(robot, time_s, formula) == _story("one_task", "paper").ask(robot, time_s, formula)


def _events(result: MissionResult, action: str, robot: str | None = None, text: str | None = None) -> list[Event]:
    return [e for e in result.events if e.action == action and (robot is None or robot in e.robots)
            and (text is None or text in e.text)]


def _finished_at_base(result: MissionResult) -> None:
    assert result.completed
    assert all(t.completed_at_s is not None for t in result.tasks)
    assert all(r.at_base for r in result.robots)


@pytest.mark.parametrize("name", ["one_task", "lab", "two_tasks"])
def test_scripted_missions_finish_with_every_task_done_and_everyone_home(name: str, reading: str) -> None:
    _finished_at_base(_story(name, reading))


def _first(result: MissionResult, action: str, robots: set[str], text: str, after: float = -1.0,
           within: bool = False) -> Event:
    """The first such event; ``within``: its robots include ``robots`` (else they are exactly those)."""
    found = [e for e in result.events if e.action == action and text in e.text and e.time_s >= after
             and (robots <= set(e.robots) if within else set(e.robots) == robots)]
    assert found, f"no {action} by {sorted(robots)} with {text!r} after {after}"
    return found[0]


def test_one_task_follows_the_paper_step_by_step(one_task: MissionResult, reading: str) -> None:
    """Fig. 6 and the design note's table: fault, discovery, a plan with ugv2's first particle, a miss,
    ugv2 found at its second particle, a re-plan that sends ugv2 home and fetches ugv1, the task done."""
    ask = one_task.ask
    sound = reading == "sound"
    fault = _first(one_task, "assign", {"ugv2"}, "track(ugv2, 2) := true", within=True)  # ugv1, with it, sees it
    assert ask("ugv2", fault.time_s, "K[ugv2] track(ugv2, 2) & K[ugv2] B[uav1] track(ugv2, 1)")
    assert ask("uav1", fault.time_s, "B[uav1] track(ugv2, 1)")  # uav1 was not told ...
    # ... and, soundly, does not know it either; the paper's reading takes its belief for knowledge
    assert ask("uav1", fault.time_s, "~K[uav1] track(ugv2, 1)") is sound

    found = _first(one_task, "perceive", {"uav1"}, "present(tau1)")
    assert found.time_s > fault.time_s
    assert ask("uav1", found.time_s, "K[uav1] present(tau1) & K[uav1] ~K[ugv2] present(tau1)")
    plan = _first(one_task, "allocate", {"uav1"}, "gossip ugv2 (particle 1)", found.time_s)
    assert plan.time_s == found.time_s and "task tau1" in plan.text

    miss = _first(one_task, "perceive", {"uav1"}, "~track(ugv2, 1)", plan.time_s)
    assert ask("uav1", miss.time_s, "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & ~B[uav1] track(ugv2, 1)")
    assert ask("uav1", miss.time_s, "B[uav1] B[ugv1] track(ugv2, 1)")  # the others still believe the old place
    # ugv2 does not know it was missed: it believes uav1 still looks at particle 1, which is no longer so, so
    # it does not know it (the paper's reading says it does)
    assert ask("ugv2", miss.time_s, "B[ugv2] B[uav1] track(ugv2, 1)")
    assert ask("ugv2", miss.time_s, "K[ugv2] B[uav1] track(ugv2, 1)") is not sound
    assert not ask("uav1", miss.time_s, "B[uav1] track(ugv2, 1)")
    _first(one_task, "allocate", {"uav1"}, "gossip ugv2 (particle 2)", miss.time_s)

    meet = _first(one_task, "announce", {"uav1", "ugv2"}, "track(ugv2, 2)", miss.time_s)
    for robot in ("uav1", "ugv2"):
        assert ask(robot, meet.time_s, "C[uav1,ugv2] (present(tau1) & track(ugv2, 2))")
    replan = _first(one_task, "allocate", {"uav1", "ugv2"}, "gossip ugv1", meet.time_s)
    assert replan.time_s == meet.time_s and "ugv1: task tau1" in replan.text
    home = _first(one_task, "assign", {"uav1", "ugv2"}, "status(ugv2, returning) := true", meet.time_s)
    assert ask("uav1", home.time_s, "C[uav1,ugv2] status(ugv2, returning)")
    assert ask("uav1", home.time_s, "B[uav1] track(ugv1, 1) & K[uav1] ~K[ugv1] present(tau1)")

    fetch = _first(one_task, "announce", {"uav1", "ugv1"}, "present(tau1)", home.time_s)
    # uav1 tells ugv1 that ugv2 went home: heard, not seen, so a belief (the paper: knowledge)
    assert ask("ugv1", fetch.time_s, "C[uav1,ugv1] present(tau1) & B[ugv1] status(ugv2, returning)")
    assert ask("ugv1", fetch.time_s, "K[ugv1] status(ugv2, returning)") is not sound
    _first(one_task, "assign", {"uav1", "ugv1"}, "status(ugv1, tasking) := true", fetch.time_s)

    done = _first(one_task, "assign", {"uav1", "ugv1"}, "done(tau1) := true", fetch.time_s)
    assert ask("uav1", done.time_s, "C[uav1,ugv1] done(tau1)")
    assert ask("ugv2", done.time_s, "~K[ugv2] done(tau1)")
    task = one_task.tasks[0]
    assert task.completed_at_s == pytest.approx(done.time_s)


def test_one_task_search_indices_only_increase_between_meetings(one_task: MissionResult) -> None:
    for seeker in ("uav1", "ugv1", "ugv2"):
        for sought in ("uav1", "ugv1", "ugv2"):
            if seeker == sought:
                continue
            last = 0
            for e in one_task.events:
                if seeker in e.robots and (e.action in ("reset", "lose_contact") or
                                           (e.action == "announce" and sought in e.robots)):
                    last = 0  # a new epoch, or the pair met
                if e.action == "perceive" and e.robots == (seeker,) and e.text.startswith(f"~track({sought},"):
                    b = int(e.text.split(",")[1].strip(" )"))
                    assert b > last, f"{seeker} searched {sought}'s particle {b} after {last}"
                    last = b


def test_one_task_meetings_make_the_task_common_knowledge(one_task: MissionResult) -> None:
    meetings = [e for e in _events(one_task, "announce") if "present(tau1)" in e.text]
    assert meetings
    for e in meetings:
        group = ",".join(e.robots)
        for robot in e.robots:
            assert one_task.ask(robot, e.time_s, f"C[{group}] present(tau1)")
    first = meetings[0]
    group = ",".join(first.robots)
    for outsider in {"uav1", "ugv1", "ugv2"} - set(first.robots):
        # the first time the task is shared, the others learn nothing of it, and the members know that
        # the others do not know it is common knowledge among them
        assert one_task.ask(outsider, first.time_s, f"~K[{outsider}] C[{group}] present(tau1)")
        member = first.robots[0]
        assert one_task.ask(member, first.time_s, f"K[{member}] ~K[{outsider}] C[{group}] present(tau1)")


def test_one_task_done_is_common_to_the_doers_and_unknown_to_the_others(one_task: MissionResult) -> None:
    done = [e for e in _events(one_task, "assign", text="done(tau1) := true") if len(e.robots) > 1]
    if not done:  # the task was finished while the whole team was connected
        done = _events(one_task, "reset", text="done(tau1)")
    e = done[0]
    group = ",".join(e.robots)
    assert one_task.ask(e.robots[0], e.time_s, f"C[{group}] done(tau1)")
    for outsider in {"uav1", "ugv1", "ugv2"} - set(e.robots):
        assert one_task.ask(outsider, e.time_s, f"~K[{outsider}] done(tau1)")


def test_one_task_ends_in_common_knowledge_at_the_base(one_task: MissionResult) -> None:
    end = one_task.mission_time_s
    assert one_task.ask("ugv1", end, "C[ugv1,ugv2,uav1] done(tau1)")
    for a in ("uav1", "ugv1", "ugv2"):
        for j in ("uav1", "ugv1", "ugv2"):
            assert one_task.ask(a, end, f"K[{a}] track({j}, 1)")


def test_one_task_plans_come_from_the_allocator_and_name_gossip(one_task: MissionResult) -> None:
    plans = _events(one_task, "allocate")
    assert plans and any("gossip" in e.text for e in plans)
    assert any("task tau1" in e.text for e in plans)


def test_lab_the_slow_ugv_is_found_at_its_third_particle_after_two_misses(lab: MissionResult) -> None:
    """Sec. VII: ugv2 tracks its third particle; uav1 iterates through its beliefs (two misses), finds
    ugv2 at the third, and the two complete the simultaneous (aerial and ground) task."""
    fault = next(f for f in lab.fault_plan if f.robot == "ugv2")
    assert fault.factor == pytest.approx(0.2)
    track = _first(lab, "assign", {"ugv2"}, "track(ugv2, 3) := true", within=True)  # once on it
    assert lab.ask("ugv2", track.time_s, "K[ugv2] track(ugv2, 3)")
    meet = next(e for e in _events(lab, "announce") if set(e.robots) == {"uav1", "ugv2"}
                and "track(ugv2, 3)" in e.text)
    misses = [e for e in _events(lab, "perceive", "uav1") if e.robots == ("uav1",) and e.time_s <= meet.time_s
              and e.text.startswith("~track(ugv2,")]
    assert [e.text for e in misses][-2:] == ["~track(ugv2, 1)", "~track(ugv2, 2)"]
    before = misses[-1].time_s
    assert lab.ask("uav1", before, "K[uav1] ~(track(ugv2, 1) | track(ugv2, 2)) & B[uav1] track(ugv2, 3)")
    assert lab.ask("uav1", meet.time_s, "K[uav1] track(ugv2, 3) & C[uav1,ugv2] track(ugv2, 3)")
    joint = next(t for t in lab.tasks if dict(t.requires) == {"aerial": 1, "ground": 1})
    done = [e for e in _events(lab, "assign") if set(e.robots) == {"uav1", "ugv2"} and "done(" in e.text]
    assert done and joint.completed_at_s == pytest.approx(done[0].time_s)


def test_lab_tasks_are_discovered_in_order_and_all_done(lab: MissionResult) -> None:
    names = [t for e in lab.events for t in ("tau1", "tau2", "tau3") if f"present({t})" in e.text]
    first_seen = list(dict.fromkeys(names))
    assert first_seen == ["tau1", "tau2", "tau3"]
    end = lab.mission_time_s
    assert lab.ask("uav1", end, "C[uav1,ugv1,ugv2] (done(tau1) & done(tau2) & done(tau3))")


@pytest.mark.parametrize("joint", [(3.0, 4.8), (2.6, 0.6)])
def test_lab_with_the_joint_task_elsewhere_every_task_is_found_and_done(joint: tuple[float, float]) -> None:
    """Two places of the joint task where the team once went home with a task never found: a robot
    sent from its frontier goal to the meeting place kept the goal, and arriving at the meeting marked
    the 2 m around the goal visited."""
    data = tomllib.loads((MISSIONS / "lab.toml").read_text())
    placed = data["tasks"]["placed"]
    data["tasks"]["placed"] = [dict(placed[0], position=list(joint)), *placed[1:]]
    result = run_mission(scenario_from_dict(data), "proposed")
    assert result.completed and all(t.completed_at_s is not None for t in result.tasks)


def test_two_tasks_every_task_is_shared_before_it_is_done(two_tasks: MissionResult) -> None:
    for tau in ("tau1", "tau2"):
        done = [e for e in two_tasks.events if f"done({tau})" in e.text]
        assert done
        doers = done[0].robots
        assert two_tasks.ask(doers[0], done[0].time_s, f"C[{','.join(doers)}] (present({tau}) & done({tau}))")
    plans = _events(two_tasks, "allocate")
    assert any("tau2" in e.text for e in plans)


def test_two_tasks_follows_the_paper_step_by_step(two_tasks: MissionResult) -> None:
    """Fig. 7: uav2 finds A and brings ugv2 to it, where a UAV does it with ugv2 (here uav1, which the
    re-allocation on meeting them sends instead of uav2); uav2 finds B and plans it for ugv1 and ugv3,
    fetches both (ugv3 before its fault at 28 s), and the two do B; the whole team meets and goes home.
    (The paper's re-plan to ugv2, after two misses tell uav2 that ugv3 is slow, does not happen here:
    uav2 meets ugv3 before the fault. Before relays were fixed, a rumoured miss at a teammate's first
    particle made it look lost everywhere, which sent uav2 that way.)"""
    found_a = next(e for e in two_tasks.events if e.action == "perceive" and e.text == "present(tau1)")
    assert found_a.robots == ("uav2",)
    assert two_tasks.ask("uav2", found_a.time_s, "K[uav2] present(tau1) & ~K[ugv2] present(tau1)")
    plan_a = next(e for e in _events(two_tasks, "allocate", "uav2") if e.time_s >= found_a.time_s)
    assert "uav2: gossip ugv2" in plan_a.text and "ugv2: task tau1" in plan_a.text
    done_a = next(e for e in _events(two_tasks, "assign", text="done(tau1) := true") if "ugv2" in e.robots)
    uav = next(r for r in done_a.robots if r.startswith("uav"))
    assert two_tasks.ask("ugv2", done_a.time_s, f"C[{uav},ugv2] done(tau1)")
    found_b = next(e for e in two_tasks.events if "present(tau2)" in e.text)
    assert "uav2" in found_b.robots and "ugv2" not in found_b.robots
    plan_b = next(e for e in _events(two_tasks, "allocate") if e.time_s >= found_b.time_s)
    assert "ugv1: task tau2" in plan_b.text and "ugv3: task tau2" in plan_b.text
    assert two_tasks.ask("uav2", plan_b.time_s, "K[uav2] present(tau2) & B[uav2] ~K[ugv3] present(tau2)")
    told = [e for e in _events(two_tasks, "announce", "uav2") if e.time_s > plan_b.time_s and "present(tau2)" in e.text]
    assert {"ugv1", "ugv3"} <= {r for e in told for r in e.robots}
    done_b = next(e for e in two_tasks.events if "done(tau2) := true" in e.text)
    assert {"ugv1", "ugv3"} <= set(done_b.robots)
    meeting = next(e for e in _events(two_tasks, "reset") if e.time_s > done_b.time_s)
    everyone = ",".join(r.name for r in two_tasks.robots)
    assert two_tasks.ask("ugv3", meeting.time_s, f"C[{everyone}] (done(tau1) & done(tau2))")


def test_results_json_tells_the_story(one_task: MissionResult) -> None:
    data = json.loads(one_task.to_json(reproducible=True))
    assert data["method"] == "proposed"
    assert [r["name"] for r in data["robots"]] == ["uav1", "ugv1", "ugv2"]
    assert data["fault_plan"] == [{"robot": "ugv2", "time_s": 5.0, "factor": 0.6}]
    times = [e["time_s"] for e in data["events"]]
    assert times == sorted(times)
    assert {e["action"] for e in data["events"]} <= {"lose_contact", "perceive", "announce", "assign", "reset",
                                                    "allocate"}
    perceived = [e for e in data["events"] if e["action"] == "perceive"]
    assert perceived and all(len(e["robots"]) == 1 for e in perceived)


def test_asking_bad_questions_is_a_clear_error(one_task: MissionResult) -> None:
    with pytest.raises(ConfigError, match="unknown robot"):
        one_task.ask("ugv7", 1.0, "p")
    with pytest.raises(ConfigError, match="outside the mission"):
        one_task.ask("uav1", one_task.mission_time_s + 5, "K[uav1] present(tau1)")
    with pytest.raises(KeyError, match="unknown atom"):
        one_task.ask("uav1", 1.0, "K[uav1] flying(uav1)")


def test_same_seed_same_story_byte_for_byte() -> None:
    again = run_mission(load_scenario(MISSIONS / "one_task.toml"), "proposed")
    assert again.to_json(reproducible=True) == story("one_task").to_json(reproducible=True)
