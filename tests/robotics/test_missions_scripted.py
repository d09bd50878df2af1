"""The paper's scripted missions run with the proposed method, and their statements hold when asked.

Each statement is asked through ``MissionResult.ask`` at the time of the event it is about, found in
the mission's event list (never at hard-coded times), so the tests follow the story step by step.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from del_core.errors import ConfigError
from robotics_adapter import MissionResult, load_scenario, run_mission
from robotics_adapter.controller import Event

MISSIONS = Path(__file__).resolve().parents[2] / "examples" / "missions"


@pytest.fixture(scope="module")
def one_task() -> MissionResult:
    return run_mission(load_scenario(MISSIONS / "one_task.toml"), "proposed")


@pytest.fixture(scope="module")
def lab() -> MissionResult:
    return run_mission(load_scenario(MISSIONS / "lab.toml"), "proposed")


@pytest.fixture(scope="module")
def two_tasks() -> MissionResult:
    return run_mission(load_scenario(MISSIONS / "two_tasks.toml"), "proposed")


def _events(result: MissionResult, action: str, robot: str | None = None, text: str | None = None) -> list[Event]:
    return [e for e in result.events if e.action == action and (robot is None or robot in e.robots)
            and (text is None or text in e.text)]


def _finished_at_base(result: MissionResult) -> None:
    assert result.completed
    assert all(t.completed_at_s is not None for t in result.tasks)
    assert all(r.at_base for r in result.robots)


@pytest.mark.parametrize("name", ["one_task", "lab", "two_tasks"])
def test_scripted_missions_finish_with_every_task_done_and_everyone_home(name: str, request) -> None:
    _finished_at_base(request.getfixturevalue(name))


def test_one_task_fault_is_private_to_the_faulty_robot(one_task: MissionResult) -> None:
    fault = next(f for f in one_task.fault_plan if f.robot == "ugv2")
    assign = next(e for e in _events(one_task, "assign", "ugv2", "track(ugv2, 2) := true") if e.time_s >= fault.time_s)
    t = assign.time_s
    assert one_task.ask("ugv2", t, "K[ugv2] track(ugv2, 2)")
    if "uav1" not in assign.robots:
        # uav1 was not told: it still believes ugv2 follows its first particle, and ugv2 knows it does
        assert one_task.ask("uav1", t, "B[uav1] track(ugv2, 1) | K[uav1] ~track(ugv2, 1)")
        assert not one_task.ask("uav1", t, "K[uav1] track(ugv2, 2)")


def test_one_task_a_miss_at_a_particle_moves_the_belief_to_the_next(one_task: MissionResult) -> None:
    """The paper's two equations: K_i ~track(j, b) and B_i track(j, b + 1), while i knows that the
    robots it has not met since still believe track(j, 1)."""
    misses = _events(one_task, "perceive", "uav1", "~track(ugv2, 1)")
    assert misses, "uav1 looks for ugv2 at its first particle and misses it"
    t = misses[0].time_s
    before = max(e.time_s for e in one_task.events if e.time_s < t and "uav1" in e.robots)
    assert one_task.ask("uav1", before, "~K[uav1] ~track(ugv2, 1)")
    assert one_task.ask("uav1", t, "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & ~B[uav1] track(ugv2, 1)")
    assert one_task.ask("uav1", t, "K[uav1] B[ugv2] ~K[uav1] ~track(ugv2, 1)")  # ugv2 does not know it was missed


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


def test_lab_the_slow_ugv_is_found_at_its_third_particle(lab: MissionResult) -> None:
    fault = next(f for f in lab.fault_plan if f.robot == "ugv2")
    assert fault.factor == pytest.approx(0.2)
    tracks = _events(lab, "assign", "ugv2", "track(ugv2, 3) := true")
    assert tracks and lab.ask("ugv2", tracks[0].time_s, "K[ugv2] track(ugv2, 3)")
    met = [e for e in _events(lab, "announce") if "ugv2" in e.robots and "track(ugv2, 3)" in e.text]
    assert met, "someone meets ugv2 while it follows its third particle"
    e = met[0]
    other = next(r for r in e.robots if r != "ugv2")
    assert lab.ask(other, e.time_s, f"K[{other}] track(ugv2, 3) & C[{','.join(e.robots)}] track(ugv2, 3)")


def test_lab_tasks_are_discovered_in_order_and_all_done(lab: MissionResult) -> None:
    names = [t for e in lab.events for t in ("tau1", "tau2", "tau3") if f"present({t})" in e.text]
    first_seen = list(dict.fromkeys(names))
    assert first_seen == ["tau1", "tau2", "tau3"]
    end = lab.mission_time_s
    assert lab.ask("uav1", end, "C[uav1,ugv1,ugv2] (done(tau1) & done(tau2) & done(tau3))")


def test_two_tasks_every_task_is_shared_before_it_is_done(two_tasks: MissionResult) -> None:
    for tau in ("tau1", "tau2"):
        done = [e for e in two_tasks.events if f"done({tau})" in e.text]
        assert done
        doers = done[0].robots
        assert two_tasks.ask(doers[0], done[0].time_s, f"C[{','.join(doers)}] (present({tau}) & done({tau}))")
    plans = _events(two_tasks, "allocate")
    assert any("tau2" in e.text for e in plans)


def test_results_json_tells_the_story(one_task: MissionResult) -> None:
    data = json.loads(one_task.to_json(reproducible=True))
    assert data["method"] == "proposed"
    assert [r["name"] for r in data["robots"]] == ["uav1", "ugv1", "ugv2"]
    assert data["fault_plan"] == [{"robot": "ugv2", "time_s": 8.0, "factor": 0.6}]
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


def test_same_seed_same_story_byte_for_byte(one_task: MissionResult) -> None:
    again = run_mission(load_scenario(MISSIONS / "one_task.toml"), "proposed")
    assert again.to_json(reproducible=True) == one_task.to_json(reproducible=True)
