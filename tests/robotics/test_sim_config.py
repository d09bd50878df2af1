"""Scenario configuration: the paper's defaults, TOML loading, and errors that name the key."""

import re
from pathlib import Path

import pytest

from del_core.cli import main
from del_core.errors import ConfigError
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
