"""Missions that could never finish, or would take for ever, are refused when the scenario is built,
naming the key and the cap (issue 25)."""

from __future__ import annotations

import logging
import re

import pytest

from del_core.errors import ConfigError
from epiplan.cli import main
from robotics_adapter.config import (
    MAX_GRID_CELLS,
    MAX_OBSTACLE_VERTICES,
    MAX_OBSTACLES,
    MAX_STEPS,
    MAX_TASKS,
    scenario_from_dict,
)

SQUARE = [[10.0, 10.0], [12.0, 10.0], [12.0, 12.0]]


def _placed(requires: dict[str, int]) -> dict[str, object]:
    return {"team": ["uav", "ugv", "ugv"], "tasks": {"placed": [{"position": [20.0, 20.0], "requires": requires}]}}


@pytest.mark.parametrize(
    ("data", "key", "words"),
    [
        (_placed({"ground": 5}), "tasks.placed[0].requires", "cannot staff"),
        (_placed({"ground": 10**12}), "tasks.placed[0].requires", "cannot staff"),
        (_placed({"aerial": 2}), "tasks.placed[0].requires", "cannot staff"),
        (_placed({"swimming": 1}), "tasks.placed[0].requires", "unknown capability 'swimming'"),
        ({"dt_s": 1e-6}, "dt_s", f"at most {MAX_STEPS}"),
        ({"time_limit_s": 1e7}, "dt_s", f"at most {MAX_STEPS}"),
        ({"world": {"width_m": 1000.0, "height_m": 1000.0}}, "world.cell_m", f"at most {MAX_GRID_CELLS}"),
        ({"world": {"obstacles": [SQUARE] * (MAX_OBSTACLES + 1)}}, "world.obstacles", f"at most {MAX_OBSTACLES}"),
        ({"world": {"obstacles": [[[1.0, 1.0]] * (MAX_OBSTACLE_VERTICES + 1)]}}, "world.obstacles[0]",
         f"3 to {MAX_OBSTACLE_VERTICES}"),
        ({"world": {"obstacles": [SQUARE, [[60.0, 1.0], [70.0, 1.0], [65.0, 9.0]]]}}, "world.obstacles[1]",
         "wholly outside the world"),
        ({"world": {"obstacles": [[[-9.0, -9.0], [-1.0, -9.0], [-5.0, -1.0]]]}}, "world.obstacles[0]",
         "wholly outside the world"),
        ({"tasks": {"count": 10**9}}, "tasks.count", f"[0, {MAX_TASKS}]"),
    ],
)
def test_missions_beyond_the_caps_or_the_team_name_the_key(data, key, words):
    with pytest.raises(ConfigError, match=re.escape(f"key '{key}'") + ".*" + re.escape(words)):
        scenario_from_dict(data)


def test_a_task_the_team_can_staff_and_an_obstacle_across_the_border_are_accepted():
    scenario = scenario_from_dict({**_placed({"aerial": 1, "ground": 2}),
                                   "world": {"obstacles": [[[-2.0, 20.0], [3.0, 20.0], [0.0, 25.0]]]}})
    assert len(scenario.tasks.placed) == 1 and len(scenario.world.obstacles) == 1


def test_changing_the_team_rechecks_the_placed_tasks():
    scenario = scenario_from_dict(_placed({"aerial": 1}))
    with pytest.raises(ConfigError, match=re.escape("key 'tasks.placed[0].requires'")):
        scenario.with_team(("ugv", "ugv"))


def test_the_cli_refuses_an_unstaffable_mission_in_one_line(tmp_path, capsys):
    path = tmp_path / "m.toml"
    path.write_text('team = ["ugv", "ugv"]\ntime_limit_s = 10000000.0\ndt_s = 100.0\n'
                    "[[tasks.placed]]\nposition = [20.0, 20.0]\nrequires = {ground = 5}\n", encoding="utf-8")
    assert main(["sim", "run", str(path), "--no-progress", "--method", "ideal"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(path) in err and "tasks.placed[0].requires" in err


def test_a_mission_that_does_not_complete_says_why(tmp_path, capsys):
    path = tmp_path / "short.toml"
    path.write_text("time_limit_s = 60.0\n", encoding="utf-8")  # one UGV covers nowhere near the map in 60 s
    assert main(["sim", "run", str(path), "--team", "ugv", "--method", "ideal", "--no-progress"]) == 1
    out = capsys.readouterr().out
    assert "not completed: time limit 60 s reached" in out and "not at the base: ugv1" in out


def test_simulator_logs_name_robots_and_tasks_as_the_events_do(caplog):
    caplog.set_level(logging.INFO)  # in-process, pytest's handler takes the log lines
    assert main(["sim", "run", "examples/missions/small.toml", "--seed", "1", "--method", "ideal", "--no-progress",
                 "-v"]) == 0
    err = caplog.text
    assert "uav1 discovered tau1" in err and "tau1 completed" in err and "robot " not in err
