"""End-to-end missions: a seeded mission completes, results are deterministic, the CLI works."""

import dataclasses
import json
from pathlib import Path

import numpy as np

from epiplan.cli import main
from robotics_adapter.config import load_scenario
from robotics_adapter.controller import Command, Controller
from robotics_adapter.missions import run_mission
from robotics_adapter.reference import ReferenceController
from robotics_adapter.simulator import Simulator

SMALL = Path(__file__).parents[2] / "examples" / "missions" / "small.toml"


def test_seeded_mission_completes_end_to_end():
    scenario = load_scenario(SMALL)
    result = run_mission(scenario, ReferenceController(), seed=1)
    assert result.completed and result.mission_time_s < scenario.time_limit_s
    for task in result.tasks:
        assert task.discovered_at_s is not None and task.completed_at_s is not None
        assert task.completed_at_s >= task.discovered_at_s + task.duration_s - 1e-6
        assert task.completed_at_s <= result.mission_time_s
    assert all(r.at_base and r.distance_m > 0 for r in result.robots)
    fractions = [c for _, c in result.coverage]
    assert fractions == sorted(fractions) and fractions[-1] > 0.95


def test_same_seed_same_bytes_other_seed_other_mission():
    scenario = load_scenario(SMALL)
    a = run_mission(scenario, ReferenceController(), seed=4).to_json(reproducible=True)
    b = run_mission(scenario, ReferenceController(), seed=4).to_json(reproducible=True)
    c = run_mission(scenario, ReferenceController(), seed=5).to_json(reproducible=True)
    assert a == b and a != c


def test_reset_replays_the_mission():
    sim = Simulator(load_scenario(SMALL), seed=2)
    first = sim.run(ReferenceController()).to_json(reproducible=True)
    sim.reset()
    assert sim.run(ReferenceController()).to_json(reproducible=True) == first
    sim.reset(seed=3)
    assert sim.seed == 3 and sim.run(ReferenceController()).to_json(reproducible=True) != first


class _Recorder(Controller):
    """Holds still and checks that each view only holds what its robot could know."""

    name = "recorder"

    def __init__(self, sim):
        self.sim = sim

    def decide(self, time_s, group):
        for view in group.values():
            assert view.map.log_odds is self.sim.maps.log_odds[view.id] or np.shares_memory(
                view.map.log_odds, self.sim.maps.log_odds[view.id])
            for task in view.tasks.values():
                assert task.discovered_at_s <= time_s
            assert view.id in view.component
            assert set(group) == set(view.component)  # structural: only the connected group's views
        return {m: Command(velocity=(0.0, 1.0)) if m == 0 else Command() for m in group}


def test_a_lone_robot_learns_nothing_from_out_of_range_teammates():
    scenario = load_scenario(SMALL)
    scenario = dataclasses.replace(scenario, comms=dataclasses.replace(scenario.comms, global_=False, range_m=1.5),
                                   time_limit_s=6.0)
    sim = Simulator(scenario, seed=1)
    result = sim.run(_Recorder(sim))
    assert not result.completed and result.mission_time_s == 6.0
    mover = sim.views()[0]
    assert mover.component == (0,) and mover.teammates[1].time_s < 6.0
    assert not np.array_equal(sim.maps.log_odds[0], sim.maps.log_odds[1])


def test_cli_run_writes_the_results_json(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["sim", "run", str(SMALL), "--seed", "1", "--json", str(out), "--reproducible", "--no-progress"]) == 0
    assert "completed" in capsys.readouterr().out
    data = json.loads(out.read_text())
    assert {"seed", "completed", "mission_time_s", "tasks", "robots", "wall_time_s"} <= set(data)
    assert data["seed"] == 1 and data["completed"] is True and data["wall_time_s"] is None
    assert set(data["tasks"][0]) >= {"id", "requires", "discovered_at_s", "completed_at_s"}
    assert set(data["robots"][0]) >= {"id", "type", "distance_m", "faults"}
    assert main(["sim", "run", str(SMALL), "--seed", "1", "--json", "-", "--reproducible",
                 "--no-progress"]) == 0
    assert json.loads(capsys.readouterr().out) == data


def test_cli_gif_of_a_tiny_mission(tmp_path):
    from PIL import Image

    gif = tmp_path / "m.gif"
    assert main(["sim", "run", str(SMALL), "--seed", "2", "--gif", str(gif), "--frame-every", "6",
                 "--no-progress"]) == 0
    with Image.open(gif) as im:
        assert im.format == "GIF" and im.n_frames >= 3
    assert main(["sim", "run", str(SMALL), "--gif", str(tmp_path / "m.png"), "--no-progress"]) == 2


def test_results_do_not_depend_on_the_process(tmp_path):
    import os
    import subprocess
    import sys

    outputs = []
    for hash_seed in ("1", "2"):
        env = dict(os.environ, PYTHONHASHSEED=hash_seed)
        command = [sys.executable, "-m", "epiplan", "sim", "run", str(SMALL), "--seed", "3", "--faults", "1",
                   "--json", "-", "--reproducible", "--no-progress"]
        done = subprocess.run(command,
                              capture_output=True, text=True, env=env, check=True)
        outputs.append(done.stdout)
    assert outputs[0] == outputs[1] and json.loads(outputs[0])["robots"]


def test_cli_options_change_the_scenario(tmp_path, capsys):
    out = tmp_path / "r.json"
    assert main(["sim", "run", str(SMALL), "--team", "ugv,ugv", "--faults", "2", "--json", str(out),
                 "--no-progress"]) == 0
    data = json.loads(out.read_text())
    assert data["team"] == ["ugv", "ugv"] and isinstance(data["wall_time_s"], float)
    assert sum(len(r["faults"]) for r in data["robots"]) <= 2


def test_a_frame_renders_to_png(tmp_path):
    from PIL import Image

    from robotics_adapter.render import save_frame

    scenario = load_scenario(SMALL)
    sim = Simulator(scenario, seed=1, frame_every_s=5.0)
    sim.run(ReferenceController())
    png = save_frame(tmp_path / "f.png", sim.world, sim.frames[1], scenario, dpi=50)
    with Image.open(png) as im:
        assert im.size == (450, 300)  # the map and, beside it, the legend (9 x 6 in)
    assert sim.frames[-1].completed == (True, True) and len(sim.frames[1].frontier_xy)


def test_the_plug_in_example_runs(capsys):
    import runpy

    example = runpy.run_path(str(SMALL.parent / "plug_in_a_controller.py"))
    assert example["main"]([str(SMALL), "--seed", "1"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert "nearest-frontier" in lines[1] and "reference" in lines[2] and " completed" in lines[2]


def test_a_robot_with_two_capabilities_fills_one_slot_and_the_task_gets_staffed():
    # the reference controller used to count such a robot for both slots, never commit anyone,
    # and leave every task undone
    from robotics_adapter.config import scenario_from_dict

    scenario = scenario_from_dict({
        "team": ["uav", "ugv"], "time_limit_s": 120.0, "comms": {"global": True},
        "robot_types": {"uav": {"capabilities": ["aerial", "ground"]}},
        "world": {"width_m": 20.0, "height_m": 20.0, "obstacles_min": 2, "obstacles_max": 4,
                  "obstacle_radius_m": [1.0, 2.5], "base_xy_m": [3.0, 3.0], "base_radius_m": 2.5},
        "tasks": {"count": 2, "min_base_distance_m": 6.0, "requirements": [{"aerial": 1, "ground": 1}]},
    })
    result = run_mission(scenario, ReferenceController(), seed=1)
    assert all(t.completed_at_s is not None for t in result.tasks) and result.completed
