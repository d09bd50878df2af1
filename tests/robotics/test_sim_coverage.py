"""Weighted Voronoi partition against its brute-force definition; frontier utility and goals."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robotics_adapter.config import MappingConfig
from robotics_adapter.coverage import (
    frontier_goal,
    frontier_utility,
    meeting_point,
    voronoi_cells,
    voronoi_membership,
    weighted_voronoi,
)
from robotics_adapter.epistemic.common import meeting_cells
from robotics_adapter.geometry import GridSpec
from robotics_adapter.mapping import OccupancyGrid
from robotics_adapter.planning import inflate, joined


@given(st.integers(0, 2**32 - 1), st.integers(1, 6), st.integers(0, 40))
def test_partition_matches_the_generalised_dirichlet_definition(seed, n, f):
    rng = np.random.default_rng(seed)
    points = rng.uniform(0, 50, size=(f, 2)).round(1)
    positions = rng.uniform(0, 50, size=(n, 2)).round(1)
    weights = rng.choice([0.5, 1.0, 1.5, 2.0], size=n)
    labels = weighted_voronoi(points, positions, weights)
    member = voronoi_membership(points, positions, weights)
    cells = voronoi_cells(labels, n)
    assert sorted(np.concatenate(cells).tolist()) == list(range(f))
    for z, point in enumerate(points):
        scaled = [weights[k] * np.hypot(*(point - positions[k])) for k in range(n)]
        owners = [j for j in range(n) if all(scaled[j] <= scaled[k] for k in range(n) if k != j)]
        assert labels[z] == min(owners)  # V_ij as in the paper; ties to the lowest index
        assert np.flatnonzero(member[z]).tolist() == owners  # membership: every V_ij holding the point


def test_utility_penalises_points_outside_the_cell_and_goal_is_its_argmin():
    points = np.array([[1.0, 0.0], [4.0, 0.0], [9.0, 0.0]])
    positions = np.array([[0.0, 0.0], [10.0, 0.0]])
    labels = weighted_voronoi(points, positions, np.ones(2))
    u = frontier_utility(points, labels, 1, positions[1], delta=100.0)
    assert u.tolist() == [109.0, 106.0, 1.0]
    assert frontier_goal(points, positions, np.ones(2), 1, delta=100.0) == 2
    assert frontier_goal(points[:2], positions, np.ones(2), 1, delta=100.0) == 1  # empty cell: nearest outside
    assert frontier_goal(np.zeros((0, 2)), positions, np.ones(2), 0, delta=1.0) is None


def test_goal_uses_any_cost_and_accepts_belief_positions():
    points = np.array([[0.0, 5.0], [5.0, 0.0]])
    particles = np.array([[0.0, 0.0], [0.0, 0.0]])  # two belief particles at the same place
    only_y = lambda pts, pos: np.abs(pts[:, 1] - pos[1])  # noqa: E731
    assert frontier_goal(points, particles, np.array([1.0, 2.0]), 0, delta=0.0, cost=only_y) == 1


def test_meeting_point_is_the_mean():
    assert meeting_point(np.array([[0.0, 0.0], [4.0, 0.0], [2.0, 6.0]])).tolist() == [2.0, 2.0]


def test_a_boundary_point_is_in_both_cells_and_penalised_in_neither():
    # robots at (5, 4) and (4, 5), equal weights: the diagonal is the boundary of both cells
    positions = np.array([[5.0, 4.0], [4.0, 5.0]])
    points = np.array([[6.25, 6.25], [5.5, 3.0]])  # on the boundary; inside cell 0 only
    member = voronoi_membership(points, positions, np.ones(2))
    assert member.tolist() == [[True, True], [True, False]]
    u1 = frontier_utility(points, member[:, 1], 1, positions[1], delta=100.0)
    assert u1[0] == np.hypot(2.25, 1.25) and u1[1] > 100  # the paper's V_ij: no Delta on the boundary
    assert frontier_goal(points, positions, np.ones(2), 1, delta=100.0) == 0


def test_the_meeting_place_is_outside_an_obstacle_whose_inside_was_never_seen():
    """Two robots either side of a walled block: their mean lies in its unseen inside, which no path
    reaches; the meeting place is the nearest free cell clear of the margin joined to both."""
    grid = GridSpec(20, 20, 0.5)
    log_odds = np.full(grid.shape, -3.0, dtype=np.float32)  # seen free
    log_odds[6:14, 6:14] = 3.0                              # the block's walls ...
    log_odds[7:13, 7:13] = 0.0                              # ... and its unseen inside
    omap = OccupancyGrid(grid, log_odds, MappingConfig())
    robots = np.array([[1.0, 5.0], [9.0, 5.0]])            # (x, y): the mean (5, 5) is inside the block
    margin = inflate(omap.occupied, 1.0)
    cells = meeting_cells(omap, grid.to_cells(robots), margin)
    assert not cells[7:13, 7:13].any() and not (cells & (margin | ~omap.free)).any()
    assert cells.sum() == (omap.free & ~margin).sum()       # everything else is joined to both robots
    for cell in map(tuple, np.argwhere(cells)[::37]):
        assert all(joined(omap.occupied, grid.to_cell(r), cell) for r in robots)
