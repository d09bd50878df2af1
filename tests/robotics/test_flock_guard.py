"""The flock's guard: whatever the robots it leaves alone do, one step never disconnects the team."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from robotics_adapter.comms import comm_adjacency, components
from robotics_adapter.controller import Command
from robotics_adapter.geometry import GridSpec
from robotics_adapter.methods.flock import FlockController

RANGE_M, DT_S = 10.0, 0.2
GRID = GridSpec(200, 200, 0.5)  # 100 m x 100 m, no obstacles


@st.composite
def connected_teams(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    """2-6 robots, each placed within range of an earlier one (often near the edge of the range)."""
    n = draw(st.integers(2, 6))
    points = [np.array([50.0, 50.0])]
    for _ in range(n - 1):
        anchor = points[draw(st.integers(0, len(points) - 1))]
        angle = draw(st.floats(0, 2 * np.pi))
        distance = draw(st.one_of(st.floats(8.0, RANGE_M), st.floats(0.5, RANGE_M)))
        points.append(anchor + distance * np.array([np.cos(angle), np.sin(angle)]))
    speeds = np.array([draw(st.sampled_from([0.4, 1.2, 2.0, 3.6, 6.0])) for _ in range(n)])
    return np.array(points), speeds


def _guard() -> FlockController:
    flock = FlockController()
    flock.info = SimpleNamespace(grid=GRID, dt_s=DT_S, comms_range_m=RANGE_M)
    flock.slide_side = {}
    return flock


@settings(max_examples=300, deadline=None)
@given(connected_teams(), st.integers(0, 2**16))
def test_one_step_never_disconnects_the_team_whatever_the_others_do(team, seed):
    positions, speeds = team
    if len(components(comm_adjacency(positions, RANGE_M))) > 1:
        return  # (a placement the construction can make only at the exact range, through rounding)
    free = np.zeros(GRID.shape, dtype=bool)
    group = {k: SimpleNamespace(position=positions[k].copy(), speed_mps=float(speeds[k]), speed_factor=1.0,
                                map=SimpleNamespace(occupied=free)) for k in range(len(positions))}
    rng = np.random.default_rng(seed)
    commands = _guard()._keep_connected(group, {k: Command(goal=(0.0, 0.0)) for k in group})
    for _ in range(20):  # the robots left alone move anywhere up to their speed: the worst is some direction
        moved = positions.copy()
        for k, command in commands.items():
            step = speeds[k] * DT_S
            if command.velocity is not None:
                velocity = np.array(command.velocity)
                moved[k] += velocity * DT_S * min(1.0, speeds[k] / max(float(np.hypot(*velocity)), 1e-12))
            elif command.goal is not None:
                angle = rng.uniform(0, 2 * np.pi)
                moved[k] += step * np.array([np.cos(angle), np.sin(angle)])
        assert len(components(comm_adjacency(moved, RANGE_M))) == 1


def test_two_robots_at_the_edge_of_the_range_close_in():
    positions = np.array([[40.0, 50.0], [49.9, 50.0]])
    free = np.zeros(GRID.shape, dtype=bool)
    group = {k: SimpleNamespace(position=positions[k], speed_mps=2.0, speed_factor=1.0,
                                map=SimpleNamespace(occupied=free)) for k in range(2)}
    commands = _guard()._keep_connected(group, {k: Command(goal=(0.0, 90.0)) for k in group})
    assert commands[0].velocity == (2.0, 0.0) and commands[1].velocity == (-2.0, 0.0)


def test_a_robot_walled_off_from_its_link_slides_along_the_wall_never_away():
    blocked = np.zeros(GRID.shape, dtype=bool)
    blocked[:, 99] = True  # a wall at x = 49.5..50 m, between the two
    positions = np.array([[49.3, 50.0], [50.4, 59.9]])  # 9.96 m apart, robot 0 against the wall
    group = {k: SimpleNamespace(position=positions[k], speed_mps=2.0, speed_factor=1.0,
                                map=SimpleNamespace(occupied=blocked)) for k in range(2)}
    guard = _guard()
    commands = guard._keep_connected(group, {k: Command(goal=(0.0, 0.0)) for k in group})
    assert commands[0].velocity is not None and commands[0].velocity[1] > 0  # along the wall, up
    for k, other in ((0, 1), (1, 0)):
        velocity = np.array(commands[k].velocity if commands[k].velocity is not None else (0.0, 0.0))
        end = positions[k] + velocity * DT_S
        assert np.hypot(*(end - positions[other])) <= np.hypot(*(positions[k] - positions[other])) + 1e-9
