"""The objective on hand-computed plans: simultaneity, gossip search order, violations, bad plans."""

from __future__ import annotations

import math

import pytest

from del_core.errors import ConfigError
from robotics_adapter.allocation import (
    AllocationProblem,
    Gossip,
    PerformTask,
    ReturnToBase,
    Robot,
    Task,
    evaluate,
)
from robotics_adapter.allocation.result import build_allocation

P = 1e6  # default penalty

UAV = Robot("uav", ["aerial"], speed=2, position=(0, 0))
UGV = Robot("ugv", ["ground"], position=(0, 6))
UGV2 = Robot("ugv2", ["ground"], free_at=1, position=(10, 3))
DOOR = Task("door", (0, 3), {"aerial": 1, "ground": 1}, duration=2)
LIFT = Task("lift", (4, 3), {"ground": 2}, duration=1)


def test_uav_and_ugv_together_start_when_the_last_arrives():
    problem = AllocationProblem([UAV, UGV], [DOOR])
    # UAV arrives at 1.5, UGV at 3: the door starts at 3 and ends at 5 for both.
    a = build_allocation(problem, {"uav": [PerformTask("door")], "ugv": [PerformTask("door")]}, method="hand")
    assert a.cost == 10 and a.feasible and a.makespans == {"uav": 5, "ugv": 5}
    uav_step = a.plans[0].steps[0]
    assert (uav_step.arrival, uav_step.start, uav_step.end) == (1.5, 3, 5)


def test_two_ugvs_and_the_next_step_starts_when_the_task_ends():
    problem = AllocationProblem([UAV, UGV, UGV2], [DOOR, LIFT])
    plans = {
        "uav": [PerformTask("door")],
        "ugv": [PerformTask("door"), PerformTask("lift")],
        "ugv2": [PerformTask("lift")],
    }
    # door 3..5; ugv reaches lift at 5 + 4 = 9, ugv2 at 1 + 6 = 7: lift 9..10.
    a = build_allocation(problem, plans, method="hand")
    assert a.makespans == {"uav": 5, "ugv": 10, "ugv2": 10} and a.cost == 25
    assert evaluate(problem, plans) == 25


def test_gossip_searches_particles_in_order():
    lost = Robot("lost", ["ground"], particles=[(4, 0), (4, 3)])
    problem = AllocationProblem([Robot("uav", ["aerial"], position=(0, 0)), lost], [Task("t", (4, 5), {"ground": 1})])
    at_first = {"uav": [Gossip("lost", 0)], "lost": [PerformTask("t")]}
    at_second = {"uav": [Gossip("lost", 1)], "lost": [PerformTask("t")]}
    # particle 0: uav 4, lost 4 + 5 = 9; particle 1: uav 4 + 3 = 7, lost 7 + 2 = 9
    assert evaluate(problem, at_first) == 13
    assert evaluate(problem, at_second) == 16
    assert evaluate(problem, {"lost": [PerformTask("t")]}) == P  # never informed: its step never starts


def test_gossiped_robot_waits_for_its_free_time():
    lost = Robot("lost", ["ground"], free_at=10, particles=[(3, 4)])
    problem = AllocationProblem([Robot("a", ["aerial"], position=(0, 0)), lost], [Task("t", (3, 4), {"ground": 1})])
    assert evaluate(problem, {"a": [Gossip("lost", 0)], "lost": [PerformTask("t")]}) == 5 + 10


def test_relay_gossip_and_duplicate_gossip():
    b = Robot("b", ["aerial"], particles=[(0, 5)])
    c = Robot("c", ["ground"], particles=[(0, 8)])
    problem = AllocationProblem([Robot("a", ["aerial"], position=(0, 0)), b, c], [Task("t", (0, 8), {"ground": 1})])
    relay = {"a": [Gossip("b", 0)], "b": [Gossip("c", 0)], "c": [PerformTask("t")]}
    assert evaluate(problem, relay) == 5 + 8 + 8
    twice = {"a": [Gossip("c", 0)], "b": [Gossip("c", 0)], "c": [PerformTask("t")]}
    assert evaluate(problem, twice) == 8 + 8 + 2 * P  # b's step never starts, and c is gossiped twice


def test_return_to_base_and_its_absence():
    problem = AllocationProblem([UGV], [Task("t", (0, 3), {"ground": 1}, duration=1)], base=(0, 0))
    assert evaluate(problem, {"ugv": [PerformTask("t"), ReturnToBase()]}) == 3 + 1 + 3
    assert evaluate(problem, {"ugv": [PerformTask("t")]}) == 4
    assert evaluate(problem, {"ugv": [ReturnToBase()]}) == 6 + P  # home, but the task is not done


def test_missing_robot_and_deadlock_are_violations_with_reasons():
    problem = AllocationProblem([UAV, UGV], [DOOR, Task("window", (2, 2), {"aerial": 1, "ground": 1})])
    crossed = {"uav": [PerformTask("door"), PerformTask("window")], "ugv": [PerformTask("window"), PerformTask("door")]}
    a = build_allocation(problem, crossed, method="hand")
    assert a.violations == 4 and not a.feasible and a.cost == 4 * P
    assert any("can never start" in r for r in a.reasons)
    short = build_allocation(problem, {"uav": [PerformTask("door"), PerformTask("window")]}, method="hand")
    assert "task 'door' lacks 1 robot(s) with 'ground'" in short.reasons


def test_idle_team_costs_zero_and_robots_absent_from_plans_do_nothing():
    problem = AllocationProblem([UAV, UGV], [])
    assert evaluate(problem, {}) == 0
    assert evaluate(AllocationProblem([UAV, UGV], [DOOR]), {}) == 2 * P


def test_custom_travel_time_is_used_and_checked():
    def manhattan(robot, a, b):
        return sum(abs(x - y) for x, y in zip(a, b, strict=True)) / robot.speed

    problem = AllocationProblem([UGV2], [Task("t", (7, 7), {"ground": 1})], travel_time=manhattan)
    assert evaluate(problem, {"ugv2": [PerformTask("t")]}) == 1 + 7
    broken = AllocationProblem([UGV2], [Task("t", (7, 7), {"ground": 1})], travel_time=lambda r, a, b: -1.0)
    with pytest.raises(ConfigError):
        evaluate(broken, {})


@pytest.mark.parametrize(
    "plans",
    [
        {"ghost": []},
        {"ugv": [PerformTask("nope")]},
        {"ugv": [PerformTask("door"), PerformTask("door")]},
        {"ugv": [Gossip("uav", 0)]},  # uav is connected
        {"lost": [Gossip("lost", 0)]},
        {"ugv": [Gossip("lost", 5)]},
        {"ugv": [ReturnToBase(), PerformTask("door")]},
        {"ugv": ["door"]},
    ],
)
def test_malformed_plans_raise_config_error(plans):
    lost = Robot("lost", ["ground"], particles=[(1, 1)])
    with pytest.raises(ConfigError):
        evaluate(AllocationProblem([UAV, UGV, lost], [DOOR]), plans)


def test_a_task_starts_with_the_robots_assigned_even_if_too_few():
    a = build_allocation(AllocationProblem([UAV, UGV], [DOOR]), {"uav": [PerformTask("door")]}, method="hand")
    assert a.makespans["uav"] == 3.5 and a.violations == 1


def test_nan_times_of_steps_that_never_start():
    lost = Robot("lost", ["ground"], particles=[(1, 1)])
    a = build_allocation(AllocationProblem([UAV, lost], [DOOR]), {"lost": [PerformTask("door")]}, method="hand")
    assert math.isnan(a.plans[1].steps[0].start) and a.makespans["lost"] == 0
    assert '"start": null' in a.to_json()
