"""Scenario configuration: the paper's defaults, TOML loading, and errors that name the key."""

import re
from pathlib import Path

import pytest

from del_core.errors import ConfigError
from epiplan.cli import main
from robotics_adapter.config import Scenario, load_scenario, scenario_from_dict

MISSIONS = sorted((Path(__file__).parents[2] / "examples" / "missions").glob("*.toml"))


def test_defaults_are_the_papers_values():
    s = Scenario()
    assert (s.world.width_m, s.world.height_m, s.world.cell_m) == (50.0, 50.0, 0.5)
    assert (s.world.obstacles_min, s.world.obstacles_max) == (5, 15)
    assert s.robot_types["uav"].speed_mps == 6.0 and s.robot_types["ugv"].speed_mps == 2.0
    assert s.sensing.lidar_range_m == 5.0 and s.comms.range_m == 10.0
    assert s.faults.speed_factors == (0.6, 0.2)


@pytest.mark.parametrize("path", MISSIONS, ids=lambda p: p.name)
def test_example_missions_load(path):
    scenario = load_scenario(path)
    assert scenario.team and scenario.name


def test_paper_default_file_equals_the_dataclass_defaults():
    loaded = load_scenario(next(p for p in MISSIONS if p.name == "paper_default.toml"))
    assert loaded == Scenario()


@pytest.mark.parametrize(
    ("data", "key"),
    [
        ({"world": {"cell": 1.0}}, "world.cell"),
        ({"world": {"cell_m": "half"}}, "world.cell_m"),
        ({"world": {"cell_m": -1.0}}, "world.cell_m"),
        ({"world": {"obstacle_radius_m": [1.0]}}, "world.obstacle_radius_m"),
        ({"team": ["uav", "tank"]}, "team"),
        ({"team": []}, "team"),
        ({"robot_types": {"ugv": {"speed_mps": True}}}, "robot_types.ugv.speed_mps"),
        ({"robot_types": {"boat": {"speed_mps": 1.0}}}, "robot_types.boat.capabilities"),
        ({"tasks": {"requirements": [{"ground": 0}]}}, "tasks.requirements[0]"),
        ({"faults": {"count": 3}}, "faults.count"),
        ({"comms": {"global": "yes"}}, "comms.global"),
        ({"seed": 1.5}, "seed"),
        ({"sensing": 5}, "sensing"),
        # inf and nan are valid TOML floats: none may reach the simulator
        ({"world": {"width_m": float("inf")}}, "world.width_m"),
        ({"time_limit_s": float("inf")}, "time_limit_s"),
        ({"dt_s": float("nan")}, "dt_s"),
        ({"faults": {"count": 1, "window_s": [5.0, float("inf")]}}, "faults.window_s"),
        ({"motion": {"noise_std_mps": float("inf")}}, "motion.noise_std_mps"),
        ({"comms": {"range_m": float("inf")}}, "comms.range_m"),
        ({"robot_types": {"uav": {"speed_mps": float("inf")}}}, "robot_types.uav.speed_mps"),
        # sizes that would exhaust memory or never finish
        ({"world": {"cell_m": 0.001}}, "world.cell_m"),
        ({"world": {"width_m": 0.2, "height_m": 0.2, "base_xy_m": [0.1, 0.1]}}, "world.cell_m"),
        ({"world": {"obstacles_max": 10**9}}, "world.obstacles_max"),
        ({"world": {"obstacle_radius_m": [0.0, 0.0]}}, "world.obstacle_radius_m"),
        ({"sensing": {"rays": 10**8}}, "sensing.rays"),
        ({"mapping": {"clamp_log_odds": 1e300}}, "mapping.clamp_log_odds"),
        # a ray with no sample crashed the ray caster; a cell that can never be known stalls the mission
        ({"sensing": {"lidar_range_m": 0.1}}, "sensing.lidar_range_m"),
        ({"sensing": {"lidar_range_m": 1.0, "sample_step_cells": 10.0}}, "sensing.lidar_range_m"),
        ({"mapping": {"p_known": 0.999}}, "mapping.p_known"),
    ],
)
def test_bad_keys_and_values_name_the_key(data, key):
    with pytest.raises(ConfigError, match=re.escape(f"key '{key}'")):
        scenario_from_dict(data)


def test_file_errors_name_the_file_and_key(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[tasks]\nradius = 2\n")
    with pytest.raises(ConfigError, match=r"bad\.toml: key 'tasks\.radius': unknown key"):
        load_scenario(bad)
    broken = tmp_path / "broken.toml"
    broken.write_text("team = [\n")
    with pytest.raises(ConfigError, match=r"broken\.toml: not valid TOML"):
        load_scenario(broken)
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"\xff\xfe\x00team")  # was a UnicodeDecodeError traceback
    with pytest.raises(ConfigError, match=r"binary\.toml: not valid TOML: not UTF-8"):
        load_scenario(binary)


def test_a_partial_robot_type_keeps_the_other_defaults():
    s = scenario_from_dict({"robot_types": {"uav": {"speed_mps": 8.0}}})
    assert s.robot_types["uav"].speed_mps == 8.0 and s.robot_types["uav"].capabilities == ("aerial",)


def test_cli_reports_config_errors_in_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text("[world]\nwidth_m = 'wide'\n")
    assert main(["sim", "run", str(bad), "--no-progress"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "key 'world.width_m'" in err
    assert main(["sim", "run", "--team", "uav,submarine", "--no-progress"]) == 2
    assert "submarine" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("data", "key"),
    [
        # no place for an obstacle 2 m clear of the base: used to loop forever
        ({"world": {"width_m": 10.0, "height_m": 10.0, "base_xy_m": [5.0, 5.0]}}, "world.obstacle_radius_m"),
        # robots sent home would stop outside the base: the mission could never complete
        ({"world": {"base_radius_m": 0.5}}, "world.base_radius_m"),
        ({"team": ["ugv"] * 20, "world": {"base_radius_m": 2.5}}, "world.base_radius_m"),
    ],
)
def test_scenarios_the_world_generator_rejects_name_the_key(data, key):
    from robotics_adapter.simulator import Simulator

    with pytest.raises(ConfigError, match=re.escape(f"key '{key}'")):
        Simulator(scenario_from_dict(data))


def test_cli_rejects_bad_options_before_running(tmp_path, capsys):
    assert main(["sim", "run", "--team", "", "--no-progress"]) == 2
    assert main(["sim", "run", "--team", "uav,,ugv", "--no-progress"]) == 2
    assert capsys.readouterr().err.count("--team") == 2
    assert main(["sim", "run", "--json", str(tmp_path / "missing" / "r.json"), "--no-progress"]) == 2
    err, out = capsys.readouterr()[::-1]
    assert "does not exist" in err and out == ""  # failed before the mission ran
    (tmp_path / "d.gif").mkdir()
    assert main(["sim", "run", "--gif", str(tmp_path / "d.gif"), "--no-progress"]) == 2
    assert "is a directory" in capsys.readouterr().err
    tiny = tmp_path / "tiny.toml"
    tiny.write_text("[world]\nwidth_m = 10.0\nheight_m = 10.0\n")
    assert main(["sim", "run", str(tiny), "--no-progress"]) == 2
    assert "tiny.toml: key 'world.obstacle_radius_m'" in capsys.readouterr().err


@pytest.mark.parametrize("seed", [-1, 1.5, "3", True])
def test_simulator_rejects_bad_seeds(seed):
    from robotics_adapter.simulator import Simulator

    small = load_scenario(next(p for p in MISSIONS if p.name == "small.toml"))
    with pytest.raises(ConfigError, match="seed"):
        Simulator(small, seed=seed)
    sim = Simulator(small, seed=0)
    with pytest.raises(ConfigError, match="seed"):
        sim.reset(seed=seed)
