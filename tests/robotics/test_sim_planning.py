"""A* against networkx on random grids, smoothing, and replanning when the path becomes blocked."""

import math

import networkx as nx
import numpy as np
import pytest

from robotics_adapter.config import MappingConfig, MotionConfig
from robotics_adapter.geometry import GridSpec, segment_clear
from robotics_adapter.mapping import TeamMaps
from robotics_adapter.navigation import NAV_ARRIVED, NAV_MOVING, NAV_UNREACHABLE, Navigator
from robotics_adapter.planning import astar, inflate, joined, path_length, smooth_path


def _graph(blocked: np.ndarray) -> nx.Graph:
    """The same grid graph, built independently: 8-connected, no cutting of blocked corners."""
    rows, cols = blocked.shape
    g = nx.Graph()
    free = [(r, c) for r in range(rows) for c in range(cols) if not blocked[r, c]]
    g.add_nodes_from(free)
    for r, c in free:
        for dr, dc in ((0, 1), (1, 0), (1, 1), (1, -1)):
            nr, nc = r + dr, c + dc
            if not (0 <= nr < rows and 0 <= nc < cols) or blocked[nr, nc]:
                continue
            if dr and dc and (blocked[r, nc] or blocked[nr, c]):
                continue
            g.add_edge((r, c), (nr, nc), weight=math.hypot(dr, dc))
    return g


@pytest.mark.parametrize("seed", range(40))
def test_astar_is_optimal_against_networkx(seed):
    rng = np.random.default_rng(seed)
    shape = tuple(rng.integers(6, 25, size=2))
    blocked = rng.random(shape) < rng.uniform(0.1, 0.4)
    free = np.argwhere(~blocked)
    start, goal = (tuple(int(v) for v in free[k]) for k in rng.choice(len(free), size=2))
    path = astar(blocked, start, goal)
    g = _graph(blocked)
    if not nx.has_path(g, start, goal):
        assert path is None
        return
    best = nx.shortest_path_length(g, start, goal, weight="weight")
    assert path is not None and path[0] == start and path[-1] == goal
    assert math.isclose(path_length(path), best, rel_tol=1e-9, abs_tol=1e-9)
    for a, b in zip(path, path[1:], strict=False):
        assert g.has_edge(a, b)


def test_a_repeated_search_gives_the_same_path_as_a_fresh_list():
    blocked = np.zeros((12, 12), dtype=bool)
    blocked[2:10, 6] = True
    first = astar(blocked, (5, 1), (5, 10))
    first.append((0, 0))  # the caller's list is its own
    again = astar(blocked.copy(), (5, 1), (5, 10))
    assert again == first[:-1] and again[0] == (5, 1) and again[-1] == (5, 10)
    blocked[:, 6] = True  # another map: searched afresh
    assert astar(blocked, (5, 1), (5, 10)) is None


def test_smoothing_keeps_line_of_sight_and_shortens():
    grid = GridSpec(30, 30, 0.5)
    blocked = np.zeros(grid.shape, dtype=bool)
    blocked[5:25, 14:16] = True
    path = astar(blocked, (15, 2), (15, 27))
    waypoints = smooth_path(path, blocked, grid)
    assert np.allclose(waypoints[0], grid.center((15, 2))) and np.allclose(waypoints[-1], grid.center((15, 27)))
    assert len(waypoints) < len(path)
    for a, b in zip(waypoints, waypoints[1:], strict=False):
        assert segment_clear(blocked, grid, a, b)
    length = np.hypot(*np.diff(waypoints, axis=0).T).sum()
    assert length <= path_length(path) * grid.cell_m + 1e-9


def test_inflation_grows_obstacles_by_the_margin():
    occupied = np.zeros((7, 7), dtype=bool)
    occupied[3, 3] = True
    assert inflate(occupied, 1.5).sum() == 9 and inflate(occupied, 0.5).sum() == 1


def _follow(nav, omap, start, steps=200, dt=0.2):
    pos = np.array(start, dtype=float)
    for _ in range(steps):
        if nav.plan(pos, omap) != NAV_MOVING:
            break
        pos = pos + nav.velocity(pos, omap, speed=2.0, dt=dt) * dt
    return pos


def test_navigator_replans_when_a_new_obstacle_blocks_the_path():
    grid = GridSpec(40, 40, 0.5)
    maps = TeamMaps(grid, 1, MappingConfig())
    omap = maps.view(0)
    nav = Navigator(grid, MotionConfig())
    nav.set_goal((18.0, 10.0))
    assert nav.plan(np.array([2.0, 10.0]), omap) == NAV_MOVING and nav.plans == 1
    wall = [r * grid.cols + 20 for r in range(8, 33)]  # a wall across the straight line, now observed
    maps.update(free=np.array([], dtype=int), hit=np.array(wall))
    nav.plan(np.array([2.0, 10.0]), omap)
    assert nav.plans == 2
    end = _follow(nav, omap, (2.0, 10.0), steps=400)
    assert nav.status == NAV_ARRIVED and np.hypot(*(end - (18.0, 10.0))) <= MotionConfig().arrival_m


def test_navigator_reports_an_enclosed_goal_unreachable():
    grid = GridSpec(20, 20, 0.5)
    maps = TeamMaps(grid, 1, MappingConfig())
    ring = [r * 20 + c for r in range(8, 13) for c in range(8, 13) if r in (8, 12) or c in (8, 12)]
    maps.update(free=np.array([], dtype=int), hit=np.array(ring))
    nav = Navigator(grid, MotionConfig())
    nav.set_goal(grid.center((10, 10)))
    assert nav.plan(np.array([1.0, 1.0]), maps.view(0)) == NAV_UNREACHABLE


@pytest.mark.parametrize("seed", range(30))
def test_joined_is_reachability_with_open_ends_against_networkx(seed):
    rng = np.random.default_rng(1000 + seed)
    shape = tuple(rng.integers(4, 20, size=2))
    blocked = rng.random(shape) < rng.uniform(0.2, 0.6)
    start, goal = (tuple(int(v) for v in rng.integers(0, shape)) for _ in range(2))
    opened = blocked.copy()
    opened[start] = opened[goal] = False
    before = blocked.copy()
    assert joined(blocked, start, goal) == nx.has_path(_graph(opened), start, goal)
    assert np.array_equal(blocked, before)  # (its input is left alone)


def _mapped(grid: GridSpec, cells: list[tuple[int, int]]) -> TeamMaps:
    maps = TeamMaps(grid, 1, MappingConfig())
    maps.update(free=np.array([], dtype=int), hit=np.array([r * grid.cols + c for r, c in cells]))
    return maps


def test_navigator_leaves_a_cell_sealed_only_by_its_four_neighbours():
    """A robot can end up in a cell whose four neighbours are mapped as obstacles that touch at corners
    (it came in diagonally): it gets out through its own 3 x 3 block, and only through it."""
    grid = GridSpec(20, 20, 0.5)
    start = (10, 10)
    sealed = _mapped(grid, [(9, 10), (11, 10), (10, 9), (10, 11)])
    nav = Navigator(grid, MotionConfig())
    nav.set_goal(grid.center((2, 2)))
    end = _follow(nav, sealed.view(0), grid.center(start))
    assert nav.status == NAV_ARRIVED and np.hypot(*(end - grid.center((2, 2)))) <= MotionConfig().arrival_m
    ring = [(r, c) for r in range(8, 13) for c in range(8, 13) if max(abs(r - 10), abs(c - 10)) == 2]
    walled = _mapped(grid, ring)  # a wall around its block, not inside it: no way out
    nav = Navigator(grid, MotionConfig())
    nav.set_goal(grid.center((2, 2)))
    assert nav.plan(grid.center(start), walled.view(0)) == NAV_UNREACHABLE


def _sampled_clear(blocked, grid, a, b, step_cells=0.25):
    """segment_clear by its definition: every sample, end points included, as one numpy pass."""
    n = max(int(math.ceil(math.hypot(b[0] - a[0], b[1] - a[1]) / (grid.cell_m * step_cells))), 1)
    s = np.arange(n + 1) * (1.0 / n)
    cols = np.minimum(np.maximum(((a[0] + s * (b[0] - a[0])) / grid.cell_m).astype(np.intp), 0), grid.cols - 1)
    rows = np.minimum(np.maximum(((a[1] + s * (b[1] - a[1])) / grid.cell_m).astype(np.intp), 0), grid.rows - 1)
    return not blocked[rows, cols].any()


def test_short_and_long_segments_are_sampled_alike():
    """Short segments are walked in Python, long ones in numpy: the same samples, the same answer (also
    for end points outside the grid, which are clipped)."""
    rng = np.random.default_rng(5)
    grid = GridSpec(40, 60, 0.5)
    blocked = rng.random(grid.shape) < 0.15
    for _ in range(3000):
        a = rng.uniform(-1.0, 31.0, 2)
        b = a + rng.normal(0.0, rng.choice([0.3, 1.5, 6.0]), 2)
        assert segment_clear(blocked, grid, a, b) == _sampled_clear(blocked, grid, a, b)


def test_a_straight_path_is_sampled_as_the_first_leg_of_a_longer_one():
    """The two-point shortcut of the navigator's sampling gives the points the general code gives."""
    from robotics_adapter.navigation import _samples

    rng = np.random.default_rng(3)
    for _ in range(2000):
        a, b, c = rng.uniform(0.0, 50.0, (3, 2))
        if rng.random() < 0.1:
            b = a.copy()  # a zero-length leg
        straight = _samples(np.vstack([a, b]), 0.25)
        assert np.array_equal(_samples(np.vstack([a, b, c]), 0.25)[: len(straight)], straight)
