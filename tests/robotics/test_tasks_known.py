"""A known number of tasks (issue 21, the paper's "may be known a priori"): once a robot knows that many
done it stops exploring and goes home, in every method; a wrong count is refused up front."""

from __future__ import annotations

import dataclasses

import pytest

from del_core.errors import ConfigError
from epiplan.cli import main
from robotics_adapter import run_mission
from robotics_adapter.config import load_scenario, scenario_from_dict
from tests.robotics.stories import MISSIONS, story

ONE_TASK = MISSIONS / "one_task.toml"


def test_a_count_that_is_not_the_scenarios_is_refused_naming_the_key():
    with pytest.raises(ConfigError, match=r"key 'tasks_known': the scenario has 2 task\(s\), got 3"):
        scenario_from_dict({"tasks_known": 3})
    with pytest.raises(ConfigError, match="key 'tasks_known': expected an integer"):
        scenario_from_dict({"tasks_known": "two"})
    assert scenario_from_dict({"tasks_known": 2}).tasks_known == 2


def test_the_command_line_says_which_option_is_wrong(capsys):
    assert main(["sim", "run", str(ONE_TASK), "--tasks-known", "2", "--no-progress"]) == 2
    assert capsys.readouterr().err.strip() == "epiplan sim: error: --tasks-known: the scenario has 1 task(s), got 2"


def test_the_one_task_story_ends_soon_after_its_task():
    scenario = load_scenario(ONE_TASK)
    assert scenario.tasks_known == 1
    known = story("one_task")  # the same scenario file, run once per session
    unknown = run_mission(dataclasses.replace(scenario, tasks_known=None), "proposed")
    (task,) = known.tasks
    assert known.completed and task.completed_at_s is not None
    assert known.mission_time_s - task.completed_at_s < 20.0  # home, not exploring on
    assert unknown.completed and unknown.mission_time_s > known.mission_time_s + 30.0


@pytest.mark.parametrize("method", ["ideal", "reference", "flock"])
def test_every_method_goes_home_once_the_known_tasks_are_done(method):
    scenario = dataclasses.replace(load_scenario(ONE_TASK), time_limit_s=400.0)
    result = run_mission(scenario, method)
    (task,) = result.tasks
    assert result.completed and task.completed_at_s is not None
    assert result.coverage[-1][1] < 0.99  # it did not explore on to the end
