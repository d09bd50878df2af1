"""Problem data: validation errors are EpiplanErrors, impossibility is reported with its reason."""

from __future__ import annotations

import dataclasses

import pytest

from del_core.errors import ConfigError, EpiplanError
from robotics_adapter.allocation import AllocationProblem, Robot, Task, euclidean_travel_time, random_problem

UAV = Robot("uav", ["aerial"], position=(0, 0))


@pytest.mark.parametrize(
    "make",
    [
        lambda: Robot("r", ["ground"]),  # neither position nor particles
        lambda: Robot("r", ["ground"], position=(0, 0), particles=[(1, 1)]),  # both
        lambda: Robot("r", ["ground"], position=(0, 0), speed=0),
        lambda: Robot("r", ["ground"], position=(0, 0), free_at=-1),
        lambda: Robot("", ["ground"], position=(0, 0)),
        lambda: Robot("r", ["ground"], position=("x", 0)),
        lambda: Task("t", (0, 0), {}),
        lambda: Task("t", (0, 0), {"ground": -1}),
        lambda: Task("t", (0, 0), {"ground": 1}, duration=-2),
        lambda: AllocationProblem([Robot("g", ["ground"], particles=[(1, 1)])], []),  # nobody connected
        lambda: AllocationProblem([UAV, UAV], []),
        lambda: AllocationProblem([UAV], [], allocator="ghost"),
        lambda: AllocationProblem([UAV], [], penalty=0),
        lambda: AllocationProblem([UAV], [], travel_time=3),
        lambda: AllocationProblem([UAV], [Task("t", (0, 0, 0), {"aerial": 1})]),  # mixed dimensions
        # non-numbers were TypeErrors, fractional counts were silently truncated (1.7 -> 1, 0.5 -> dropped)
        lambda: Robot("r", ["ground"], position=(0, 0), speed="fast"),
        lambda: Robot("r", ["ground"], position=(0, 0), free_at=None),
        lambda: Task("t", (0, 0), {"ground": 1.7}),
        lambda: Task("t", (0, 0), {"ground": 1, "aerial": 0.5}),
        lambda: Task("t", (0, 0), {"ground": True}),
        lambda: Task("t", (0, 0), {"ground": "2"}),
        lambda: Task("t", (0, 0), 5),
        lambda: Task("t", (0, 0), {"ground": 1}, duration="3"),
        lambda: AllocationProblem([UAV], [], penalty="high"),
    ],
)
def test_bad_input_raises_config_error(make):
    with pytest.raises(ConfigError) as info:
        make()
    assert isinstance(info.value, EpiplanError)


def test_connected_sets_and_defaults():
    ugv = Robot("ugv", "ground", particles=[(1, 2), (3, 4)])
    problem = AllocationProblem([ugv, UAV], [Task("t", (1, 1), {"ground": 1, "aerial": 0})])
    assert problem.allocator == "uav"
    assert problem.connected == (UAV,) and problem.disconnected == (ugv,)
    assert ugv.capabilities == frozenset({"ground"}) and ugv.particles == ((1.0, 2.0), (3.0, 4.0))
    assert problem.tasks[0].requires == (("ground", 1),)
    assert problem.robot_index("ugv") == 0 and problem.task_index("t") == 0
    with pytest.raises(ConfigError):
        problem.robot_index("nobody")


def test_infeasibility_reason_names_task_and_capability():
    problem = AllocationProblem([UAV], [Task("lift", (1, 1), {"ground": 2}), Task("look", (2, 2), {"aerial": 1})])
    assert problem.infeasibility_reasons() == ("task 'lift' needs 2 robot(s) with 'ground' but the team has 0",)


def test_default_travel_time_is_distance_over_speed():
    assert euclidean_travel_time(Robot("r", ["ground"], speed=4, position=(0, 0)), (0, 0), (6, 8)) == 2.5


def test_random_problem_is_feasible_and_reproducible():
    a, b = random_problem(7, 5, 6), random_problem(7, 5, 6)
    assert a == b and a.infeasibility_reasons() == ()
    assert len(a.robots) == 5 and len(a.tasks) == 6


def test_dataclasses_replace_revalidates():
    problem = random_problem(2, 3, 2)
    assert dataclasses.replace(problem, return_to_base=True).return_to_base
    task = Task("t", (0, 0), {"ground": 2.0})  # an integral float is a count
    assert dataclasses.replace(task, duration=3).requires == (("ground", 2),)
    with pytest.raises(ConfigError):
        dataclasses.replace(problem.robots[0], speed=-1)
