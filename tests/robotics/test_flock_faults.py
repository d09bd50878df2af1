"""The flock under faults: a robot slowed below half its speed (or stopped) leaves and goes home, the others
flock on, connected among themselves on every step; one at 60 % keeps up; the example missions it used to
stall in complete."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import networkx as nx
import pytest

from epiplan.sim import why_not_completed
from robotics_adapter import run_mission
from robotics_adapter.comms import edges
from robotics_adapter.config import Scenario, load_scenario
from robotics_adapter.controller import Command
from robotics_adapter.methods import make_controller, method_scenario
from robotics_adapter.results import MissionResult
from robotics_adapter.simulator import Simulator, StepResult

MISSIONS = Path(__file__).resolve().parents[2] / "examples" / "missions"
LEAVE_BELOW = 0.5  # FlockController's default


class Links(NamedTuple):
    """Of a frame, what these tests look at: the time, the communication links and the speed factors."""

    time_s: float
    links: tuple[tuple[int, int], ...]
    speed_factors: tuple[float, ...]


def _flock(scenario: Scenario) -> tuple[MissionResult, list[Links]]:
    """The flock's mission and its links at the start and after every step (what a simulator ``Frame`` of every
    step holds of them, without a frame's frontier, Voronoi cells and routes)."""
    simulator = Simulator(method_scenario("flock", scenario))
    frames: list[Links] = []

    def record() -> None:
        frames.append(Links(simulator.time_s, tuple(edges(simulator.adjacency)),
                            tuple(float(f) for f in simulator.speed_factor)))

    step = simulator.step

    def step_and_record(commands: Sequence[Command]) -> StepResult:
        outcome = step(commands)
        record()
        return outcome

    record()
    simulator.step = step_and_record  # type: ignore[method-assign]
    return simulator.run(make_controller("flock")), frames


def _members_connected_on_every_step(frames: list[Links]) -> bool:
    """Whether, at every step, the robots still at LEAVE_BELOW of their speed or more are connected by links
    among themselves."""
    for frame in frames:
        members = [k for k, f in enumerate(frame.speed_factors) if f >= LEAVE_BELOW]
        graph = nx.Graph([(i, j) for i, j in frame.links if i in members and j in members])
        graph.add_nodes_from(members)
        if members and not nx.is_connected(graph):
            return False
    return True


def test_a_robot_slowed_to_a_fifth_goes_home_and_the_others_flock_on():
    scenario = load_scenario(MISSIONS / "lab.toml")  # ugv2 slows to 20 % at 8 s
    result, frames = _flock(scenario)
    assert result.completed and all(t.completed_at_s is not None for t in result.tasks)
    assert result.connected_fraction < 1.0  # it left ...
    assert _members_connected_on_every_step(frames)  # ... and the others stayed together
    ugv2 = [r.name for r in result.robots].index("ugv2")
    assert not any(ugv2 in link for frame in frames if 30.0 <= frame.time_s <= 90.0 for link in frame.links)


def test_a_robot_at_sixty_percent_keeps_up_with_the_flock():
    scenario = load_scenario(MISSIONS / "one_task.toml")  # ugv2 slows to 60 % at 5 s
    assert [f.factor for f in scenario.faults.placed] == [0.6]
    result = run_mission(scenario, "flock")
    assert result.completed and result.connected_fraction == 1.0


def test_a_stopped_robot_does_not_hold_the_flock_back():
    scenario = load_scenario(MISSIONS / "lab.toml")
    stopped = dataclasses.replace(scenario, faults=dataclasses.replace(
        scenario.faults, placed=(dataclasses.replace(scenario.faults.placed[0], factor=0.0),)))
    result, frames = _flock(stopped)
    assert result.completed and _members_connected_on_every_step(frames)


@pytest.mark.parametrize("name", ["two_faults", "two_tasks"])  # (lab and one_task above; the others never stalled)
def test_flock_completes_the_example_missions_with_a_robot_at_a_fifth(name):
    result = run_mission(load_scenario(MISSIONS / f"{name}.toml"), "flock")
    assert result.completed, why_not_completed(result)
