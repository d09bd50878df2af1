"""The artificial potential field never enters a known obstacle; dynamics respect speed and walls."""

import numpy as np
import pytest

from robotics_adapter.config import MappingConfig, MotionConfig
from robotics_adapter.control import apf_velocity, step_dynamics, step_team
from robotics_adapter.geometry import GridSpec, segment_clear
from robotics_adapter.mapping import TeamMaps
from robotics_adapter.navigation import NAV_ARRIVED, NAV_MOVING, Navigator

GRID = GridSpec(40, 40, 0.5)


def _random_obstacles(rng):
    occupied = np.zeros(GRID.shape, dtype=bool)
    for _ in range(rng.integers(3, 8)):
        r, c = rng.integers(4, 36, size=2)
        h, w = rng.integers(1, 6, size=2)
        occupied[r : r + h, c : c + w] = True
    occupied[:4, :4] = False
    occupied[-4:, -4:] = False
    return occupied


@pytest.mark.parametrize("seed", range(12))
def test_apf_never_enters_an_obstacle_cell(seed):
    rng = np.random.default_rng(seed)
    occupied = _random_obstacles(rng)
    maps = TeamMaps(GRID, 1, MappingConfig())
    maps.log_odds[0] = np.where(occupied, 3.0, -3.0)  # the robot knows the map
    nav = Navigator(GRID, MotionConfig())
    nav.set_goal((19.0, 19.0))
    pos = np.array([1.0, 1.0])
    nothing = np.zeros(GRID.shape, dtype=bool)  # no physical stop: only the APF keeps the robot out
    for _ in range(300):
        if nav.plan(pos, maps.view(0)) != NAV_MOVING:
            break
        u = nav.velocity(pos, maps.view(0), speed=6.0, dt=0.2)
        pos = step_dynamics(pos, u, 0.2, 6.0, 0.0, rng, nothing, GRID)
        assert not occupied[GRID.to_cell(pos)]
    assert nav.status == NAV_ARRIVED


def test_apf_pushes_away_from_a_close_obstacle():
    occupied = np.zeros(GRID.shape, dtype=bool)
    occupied[20, 10:30] = True  # a wall at y in [10, 10.5)
    v = apf_velocity(np.array([5.0, 9.6]), np.array([15.0, 9.6]), occupied, GRID, speed=2.0, dt=0.1)
    assert v[0] > 0 and v[1] < 0 and np.hypot(*v) <= 2.0 + 1e-9


def test_dynamics_cap_speed_and_stop_at_true_walls():
    rng = np.random.default_rng(0)
    occupied = np.zeros(GRID.shape, dtype=bool)
    occupied[:, 10] = True  # a wall at x in [5, 5.5)
    pos = np.array([4.0, 5.0])
    steps = []
    for _ in range(50):
        new = step_dynamics(pos, np.array([3.0, 0.0]), 0.2, 2.0, 0.3, rng, occupied, GRID)
        steps.append(np.hypot(*(new - pos)))
        pos = new
        assert not occupied[GRID.to_cell(pos)]
    assert max(steps) <= 2.0 * 0.2 + 1e-9
    assert pos[0] < 5.0


def test_dynamics_noise_is_zero_mean():
    rng = np.random.default_rng(1)
    nothing = np.zeros(GRID.shape, dtype=bool)
    moves = np.array([step_dynamics(np.array([10.0, 10.0]), np.array([1.0, 0.0]), 0.2, 5.0, 0.5, rng, nothing, GRID)
                      - (10.0, 10.0) for _ in range(4000)])
    assert np.allclose(moves.mean(axis=0), [0.2, 0.0], atol=0.01)
    assert np.allclose(moves.std(axis=0), [0.1, 0.1], atol=0.01)
    held = step_dynamics(np.array([10.0, 10.0]), np.zeros(2), 0.2, 5.0, 0.5, rng, nothing, GRID)
    assert held.tolist() == [10.0, 10.0]



def _one_step(position, u, dt, speed_limit, noise_std, rng, true_occupied, grid):
    """One robot's step, written out (the reference for the team's)."""
    if speed_limit <= 0 or not u.any():
        return position.copy()
    v = u + rng.normal(0.0, noise_std, size=2)
    norm = float(np.hypot(*v))
    if norm > speed_limit:
        v = v * (speed_limit / norm)
    end = position + v * dt
    if not grid.contains(end) or not segment_clear(true_occupied, grid, position, end):
        return position.copy()
    return end


@pytest.mark.parametrize("seed", range(6))
def test_team_dynamics_are_each_robots_step_in_turn(seed):
    rng = np.random.default_rng(seed)
    occupied = _random_obstacles(rng)
    positions = rng.uniform(0.5, 19.5, size=(7, 2))
    u = rng.normal(0.0, 3.0, size=(7, 2))
    u[2] = 0.0  # holds
    limits = rng.uniform(0.0, 3.0, size=7)
    limits[4] = 0.0  # stopped by a fault
    one, team = np.random.default_rng(seed), np.random.default_rng(seed)
    expected = [_one_step(p, v, 0.2, s, 0.3, one, occupied, GRID) for p, v, s in zip(positions, u, limits, strict=True)]
    assert step_team(positions, u, 0.2, limits, 0.3, team, occupied, GRID).tolist() == np.array(expected).tolist()
    assert one.normal() == team.normal()  # (the same draws were used up)
