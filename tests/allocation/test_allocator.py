"""allocate() and solve_exact() on hand-computed cases; result forms; seeds, budgets, settings."""

from __future__ import annotations

import json

import numpy as np
import pytest

import robotics_adapter
from del_core.errors import ConfigError
from robotics_adapter.allocation import (
    AllocationProblem,
    GAConfig,
    Gossip,
    PerformTask,
    ReturnToBase,
    Robot,
    Task,
    allocate,
    as_generator,
    evaluate,
    random_problem,
    solve_exact,
)

SOLVERS = [lambda p: allocate(p, seed=0), solve_exact]


@pytest.mark.parametrize("solve", SOLVERS)
def test_task_needing_a_uav_and_a_ugv_together(solve):
    team = [
        Robot("uav", ["aerial"], speed=2, position=(0, 0)),
        Robot("ugv_far", ["ground"], position=(20, 0)),
        Robot("ugv_near", ["ground"], position=(0, 6)),
    ]
    problem = AllocationProblem(team, [Task("door", (0, 3), {"aerial": 1, "ground": 1}, duration=2)])
    a = solve(problem)
    # the near UGV arrives at 3 (the UAV at 1.5): both finish at 5; the far UGV stays idle.
    assert a.feasible and a.cost == 10
    assert a.steps() == {"uav": (PerformTask("door"),), "ugv_far": (), "ugv_near": (PerformTask("door"),)}


@pytest.mark.parametrize("solve", SOLVERS)
def test_task_needing_two_ugvs(solve):
    team = [
        Robot("uav", ["aerial"], position=(0, 0)),
        Robot("g1", ["ground"], position=(3, 0)),
        Robot("g2", ["ground"], free_at=2, position=(0, 4)),
    ]
    problem = AllocationProblem(team, [Task("lift", (0, 0), {"ground": 2}, duration=1)])
    a = solve(problem)
    # g1 arrives at 3, g2 at 2 + 4 = 6: lift 6..7 for both.
    assert a.feasible and a.cost == 14 and a.makespans == {"uav": 0, "g1": 7, "g2": 7}


@pytest.mark.parametrize("solve", SOLVERS)
def test_only_capable_robot_disconnected_needs_gossip(solve):
    team = [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], particles=[(4, 0), (4, 3)])]
    problem = AllocationProblem(team, [Task("t", (4, 5), {"ground": 1})])
    a = solve(problem)
    # meeting at particle 0 (uav 4, ugv 4 + 5 = 9) beats particle 1 (uav 7, ugv 9).
    assert a.feasible and a.cost == 13
    assert a.steps() == {"uav": (Gossip("ugv", 0),), "ugv": (PerformTask("t"),)}


@pytest.mark.parametrize("solve", SOLVERS)
def test_infeasible_task_is_reported_with_its_reason(solve):
    team = [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], position=(0, 2))]
    tasks = [Task("lift", (5, 5), {"ground": 2}), Task("look", (0, 1), {"aerial": 1})]
    a = solve(AllocationProblem(team, tasks))
    assert not a.feasible and a.violations == 1
    assert a.reasons[0] == "task 'lift' needs 2 robot(s) with 'ground' but the team has 1"
    assert PerformTask("look") in a.steps()["uav"]  # the possible task is still planned
    assert "INFEASIBLE" in str(a) and "reason: task 'lift'" in str(a)


def test_return_to_base_closes_every_busy_plan():
    team = [Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], position=(9, 9))]
    problem = AllocationProblem(team, [Task("t", (0, 4), {"ground": 1})], base=(0, 0), return_to_base=True)
    for a in (allocate(problem, seed=1), solve_exact(problem)):
        assert a.steps() == {"a": (PerformTask("t"), ReturnToBase()), "b": ()}
        assert a.cost == 8 == evaluate(problem, a.steps())


def test_no_tasks_means_nothing_to_do():
    problem = AllocationProblem([Robot("a", ["ground"], position=(0, 0))], [])
    for a in (allocate(problem, seed=0), solve_exact(problem)):
        assert a.cost == 0 and a.feasible and a.steps() == {"a": ()}
        assert "idle" in str(a)


def test_same_seed_same_allocation_and_generator_seeds():
    problem = random_problem(3, 5, 6)
    first, again = allocate(problem, seed=11), allocate(problem, seed=11)
    assert first == again
    assert allocate(problem, seed=np.random.default_rng(11)) == first
    assert allocate(problem, seed=np.random.SeedSequence(11)) == first


def test_result_forms():
    a = allocate(random_problem(5, 3, 3), seed=2)
    data = json.loads(a.to_json())
    assert data["cost"] == pytest.approx(a.cost) and data["feasible"] is True
    assert [r["robot"] for r in data["robots"]] == [p.robot for p in a.plans]
    assert data["stopped_by"] in {"generations", "stall"} and data["generations"] == a.generations
    text = str(a)
    assert text.startswith("allocation (ga): cost") and all(p.robot in text for p in a.plans)


def test_budget_stops_the_search_anytime():
    a = allocate(random_problem(1, 8, 10), seed=0, budget_s=1e-9)
    assert a.stopped_by == "budget" and a.generations == 0 and a.feasible
    assert a.cost == a.warm_start_cost


def test_generation_limit_and_stall():
    problem = random_problem(4, 4, 5)
    assert allocate(problem, seed=0, config=GAConfig(generations=3)).generations == 3
    assert allocate(problem, seed=0, config=GAConfig(generations=3), budget_s=60) == allocate(
        problem, seed=0, config=GAConfig(generations=3)
    )
    stalled = allocate(problem, seed=0, config=GAConfig(stall=1))
    assert stalled.stopped_by == "stall"


@pytest.mark.parametrize(
    "kwargs",
    [
        {"population": 1},
        {"elite": 10, "population": 10},
        {"generations": -1},
        {"stall": 0},
        {"crossover_rate": 1.5},
        {"beta": 0},
    ],
)
def test_bad_ga_settings(kwargs):
    with pytest.raises(ConfigError):
        GAConfig(**kwargs)


def test_bad_seed_and_budget():
    with pytest.raises(ConfigError):
        as_generator("seed")
    with pytest.raises(ConfigError):
        allocate(random_problem(0, 2, 2), budget_s=0)


def test_exact_solver_refuses_large_instances():
    with pytest.raises(ConfigError, match="too large"):
        solve_exact(random_problem(0, 5, 8), method="enumerate", max_candidates=1000)


def test_public_api_is_re_exported():
    # the simulator's task type is MissionTask, so Task is the allocation's (issue 6's entry points)
    for name in ("Robot", "Task", "AllocationProblem", "allocate", "solve_exact", "evaluate", "Allocation"):
        assert getattr(robotics_adapter, name) is getattr(robotics_adapter.allocation, name)
        assert name in robotics_adapter.__all__


def test_a_custom_travel_time_equal_to_the_default_gives_the_same_allocation():
    calls = []

    def straight(robot, a, b):
        calls.append((a, b))
        return float(np.hypot(a[0] - b[0], a[1] - b[1])) / robot.speed

    for k in range(5):
        p = random_problem(k, 3, 4, return_to_base=k % 2 == 0)
        q = AllocationProblem(p.robots, p.tasks, base=p.base, travel_time=straight, return_to_base=p.return_to_base)
        a, b = allocate(p, seed=k), allocate(q, seed=k)
        assert a.steps() == b.steps() and a.cost == pytest.approx(b.cost)
        assert solve_exact(p).cost == pytest.approx(solve_exact(q).cost)
    assert calls
