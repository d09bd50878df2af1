"""Precedence and the allocator choice in missions: scenario keys, the CLI, the world, the example."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from del_core.errors import ConfigError
from epiplan.cli import main
from robotics_adapter import load_scenario, run_mission
from robotics_adapter.allocation import Allocator, Solver
from robotics_adapter.config import scenario_from_dict
from robotics_adapter.tasks import MissionTask, TaskTracker

EXAMPLE = Path(__file__).parents[2] / "examples" / "missions" / "precedence.toml"
GATE = {"position": [10.0, 10.0], "requires": {"ground": 1}}


def _placed(*tasks: dict) -> dict:
    return {"team": ["uav", "ugv", "ugv"], "tasks": {"placed": list(tasks)}}


@pytest.mark.parametrize(("data", "message"), [
    (_placed(GATE | {"after": ["tau3"]}, GATE),
     r"^key 'tasks.placed\[0\].after': unknown task 'tau3' \(the placed tasks are tau1 to tau2, in the order "
     r"listed\)$"),
    (_placed(GATE, GATE | {"after": ["tau2"]}), r"^key 'tasks.placed\[1\].after': tau2 cannot come after itself$"),
    (_placed(GATE | {"after": ["tau2"]}, GATE | {"after": ["tau1"]}),
     r"^key 'tasks.placed': tasks wait for one another in a cycle: tau1 after tau2 after tau1$"),
    (_placed(GATE | {"after": "tau1"}), r"^key 'tasks.placed\[0\].after': expected an array, got 'tau1'$"),
    ({"allocator": "best"}, r"^key 'allocator': expected one of 'auto', 'paper-ga', got 'best'$"),
])
def test_bad_keys_are_one_line_naming_the_key(data, message):
    with pytest.raises(ConfigError, match=message):
        scenario_from_dict(data)


def test_allocator_key_and_after_are_read():
    scenario = scenario_from_dict(_placed(GATE, GATE | {"after": ["tau1"]}) | {"allocator": "paper-ga"})
    assert scenario.allocator is Allocator.PAPER_GA
    assert scenario.tasks.placed[1].predecessors() == (0,)


def test_cli_rejects_an_unknown_allocator_with_exit_2(capsys):
    assert main(["sim", "run", str(EXAMPLE), "--allocator", "best", "--no-progress"]) == 2
    assert "--allocator: unknown allocator 'best' (choose one of: auto, paper-ga)" in capsys.readouterr().err
    assert main(["sweep", "--allocator", "best", "--out", "unused", "--no-progress"]) == 2


def test_the_world_holds_a_task_until_its_predecessors_are_done():
    tasks = [MissionTask(0, (0.0, 0.0), {"ground": 1}, 1.0), MissionTask(1, (5.0, 0.0), {"ground": 1}, 1.0, (0,))]
    tracker = TaskTracker(tasks, radius_m=1.0)
    caps = [frozenset({"ground"})] * 2
    at_lift = np.array([[9.0, 9.0], [5.0, 0.0]])  # only the lift is staffed: it waits
    assert [tracker.update(t, 0.5, at_lift, caps) for t in (0.5, 1.0, 1.5)] == [[], [], []]
    both = np.array([[0.0, 0.0], [5.0, 0.0]])
    assert [tracker.update(t, 0.5, both, caps) for t in (2.0, 2.5, 3.0, 3.5)] == [[], [0], [], [1]]


@pytest.mark.parametrize("method", ["proposed", "flock"])
def test_the_example_completes_in_order(method):
    result = run_mission(load_scenario(EXAMPLE), method)
    gate, load = sorted(result.tasks, key=lambda t: t.id)
    assert result.completed and gate.completed_at_s < load.completed_at_s
    assert set(result.plans_by_solver) <= {Solver.ENUMERATION, Solver.GA} and result.plans_by_solver


def test_paper_ga_missions_count_only_its_plans():
    result = run_mission(load_scenario(EXAMPLE).with_allocator(Allocator.PAPER_GA), "proposed")
    assert result.completed and set(result.to_dict()["plans_by_solver"]) == {"paper-ga"}
