"""Seeded world generation (obstacles, free base, reachable tasks) and the communication graph."""

import dataclasses

import numpy as np
import pytest
from scipy import ndimage

from del_core.errors import ConfigError
from robotics_adapter.comms import comm_adjacency, components, edges
from robotics_adapter.config import Scenario
from robotics_adapter.geometry import GridSpec
from robotics_adapter.tasks import can_staff
from robotics_adapter.world import generate_world


def _world(seed, scenario=None):
    streams = np.random.SeedSequence(seed).spawn(2)
    return generate_world(scenario or Scenario(), *(np.random.default_rng(s) for s in streams))


@pytest.mark.parametrize("seed", range(6))
def test_generated_worlds_follow_the_scenario(seed):
    scenario = Scenario(team=("uav", "ugv", "ugv", "ugv"))
    world = _world(seed, scenario)
    assert 5 <= len(world.obstacles) <= 15
    grid = world.grid
    centres = grid.centers(*np.indices(grid.shape))
    near_base = np.hypot(*(centres - world.base_xy).transpose(2, 0, 1)) <= world.base_radius_m + 1.0
    assert not world.occupied[near_base].any()
    assert not world.occupied[grid.to_cells(world.starts)].any()
    delta = world.starts[:, None] - world.starts[None]
    assert np.hypot(delta[..., 0], delta[..., 1]).max() <= scenario.comms.range_m
    free_labels, _ = ndimage.label(~world.occupied, structure=np.ones((3, 3), dtype=bool))
    base_label = free_labels[grid.to_cell(world.base_xy)]
    caps = [set(scenario.robot_types[t].capabilities) for t in scenario.team]
    for task in world.tasks:
        assert free_labels[grid.to_cell(task.position)] == base_label  # reachable from the base
        assert np.hypot(*(np.asarray(task.position) - world.base_xy)) >= scenario.tasks.min_base_distance_m
        assert can_staff(task.requires, caps)
        assert scenario.tasks.duration_s[0] <= task.duration_s <= scenario.tasks.duration_s[1]


def test_the_seed_fixes_the_world():
    a, b, c = _world(3), _world(3), _world(4)
    assert np.array_equal(a.occupied, b.occupied) and a.tasks == b.tasks
    assert not np.array_equal(a.occupied, c.occupied)


def test_requirements_the_team_cannot_staff_are_never_drawn():
    scenario = Scenario(team=("uav", "ugv"))
    for seed in range(5):
        assert all(t.requires != {"ground": 2} for t in _world(seed, scenario).tasks)
    with pytest.raises(ConfigError, match="tasks.requirements"):
        _world(0, dataclasses.replace(scenario, team=("uav", "uav")))


def test_components_and_line_of_sight():
    grid = GridSpec(20, 40, 0.5)
    occupied = np.zeros(grid.shape, dtype=bool)
    occupied[:, 20] = True  # a wall at x = 10
    positions = np.array([[2.0, 5.0], [8.0, 5.0], [12.0, 5.0], [30.0, 5.0]])
    open_air = comm_adjacency(positions, 10.0)
    assert components(open_air) == [(0, 1, 2), (3,)] and edges(open_air) == [(0, 1), (0, 2), (1, 2)]
    walled = comm_adjacency(positions, 10.0, occupied, grid)
    assert components(walled) == [(0, 1), (2,), (3,)]
    assert components(comm_adjacency(positions, float("inf"))) == [(0, 1, 2, 3)]
