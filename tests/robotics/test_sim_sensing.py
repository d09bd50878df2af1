"""LiDAR ray casting against hand-made grids, occlusion, and line-of-sight visibility."""

import numpy as np
import pytest

from robotics_adapter.geometry import GridSpec
from robotics_adapter.sensing import Lidar, cast_rays, visible

GRID = GridSpec(10, 10, 1.0)


def _cells(flat, robot=0):
    per = GRID.rows * GRID.cols
    flat = flat[(flat // per) == robot] % per
    return {divmod(int(k), GRID.cols) for k in flat}


def test_four_rays_against_a_hand_made_wall():
    occupied = np.zeros(GRID.shape, dtype=bool)
    occupied[:, 6] = True  # a wall at x in [6, 7)
    scan = cast_rays(occupied, GRID, np.array([[2.5, 4.5]]), max_range=8.0, n_rays=4, step_cells=0.5)
    free, hit = _cells(scan.free), _cells(scan.hit)
    east = {(4, c) for c in range(2, 6)}
    north = {(r, 2) for r in range(4, 10)}
    west = {(4, c) for c in range(0, 3)}
    south = {(r, 2) for r in range(0, 5)}
    assert free == east | north | west | south
    assert hit == {(4, 6)}  # the edge of the world is a wall but not a cell
    assert np.allclose(scan.ranges, [[3.5, 5.5, 3.0, 5.0]])


def test_cells_behind_an_obstacle_are_never_observed():
    occupied = np.zeros(GRID.shape, dtype=bool)
    occupied[3:7, 5] = True
    scan = cast_rays(occupied, GRID, np.array([[2.5, 4.5]]), max_range=9.0, n_rays=360, step_cells=0.25)
    seen = _cells(scan.free) | _cells(scan.hit)
    shadow = {(r, c) for r in range(4, 6) for c in range(6, 10)}
    assert not (seen & shadow)
    assert (4, 5) in _cells(scan.hit)


@pytest.mark.parametrize("seed", range(8))
def test_observations_agree_with_the_truth_on_random_grids(seed):
    rng = np.random.default_rng(seed)
    occupied = rng.random(GRID.shape) < 0.2
    origins = np.array([[rng.uniform(0, 10), rng.uniform(0, 10)] for _ in range(3)])
    per = GRID.rows * GRID.cols
    for iy, ix in zip(*GRID.to_cells(origins), strict=True):
        occupied[iy, ix] = False
    scan = cast_rays(occupied, GRID, origins, max_range=4.0, n_rays=64)
    assert not occupied.reshape(-1)[scan.free % per].any()
    assert occupied.reshape(-1)[scan.hit % per].all()
    assert not np.intersect1d(scan.free, scan.hit).size
    for flat in (scan.free, scan.hit):
        robot, cell = np.divmod(flat, per)
        centres = GRID.centers(*np.divmod(cell, GRID.cols))
        assert (np.hypot(*(centres - origins[robot]).T) <= 4.0 + np.sqrt(0.5) + 1e-9).all()


def test_visibility_needs_range_and_line_of_sight():
    occupied = np.zeros(GRID.shape, dtype=bool)
    occupied[2:8, 5] = True
    origins = np.array([[2.5, 5.0]])
    targets = np.array([[8.5, 5.0], [2.5, 9.5], [2.5, 1.0], [4.5, 5.0]])
    assert visible(occupied, GRID, origins, targets, max_range=5.0).tolist() == [[False, True, True, True]]
    assert visible(occupied, GRID, origins, targets, max_range=3.0).tolist() == [[False, False, False, True]]


def _reference_scan(occupied, grid, origins, max_range, n_rays, step_cells=0.5):
    """The scan written out with a bounds check per sample (the reference for the bordered grid's)."""
    step = grid.cell_m * step_cells
    dists = np.arange(step, max_range + 1e-9, step)
    angles = np.linspace(0.0, 2 * np.pi, n_rays, endpoint=False)
    dx, dy = dists[None, :] * np.cos(angles)[:, None], dists[None, :] * np.sin(angles)[:, None]
    cells = grid.rows * grid.cols
    ix = np.floor((origins[:, 0, None, None] + dx[None]) / grid.cell_m).astype(np.intp)
    iy = np.floor((origins[:, 1, None, None] + dy[None]) / grid.cell_m).astype(np.intp)
    inside = (ix >= 0) & (ix < grid.cols) & (iy >= 0) & (iy < grid.rows)
    flat = np.where(inside, iy * grid.cols + ix, 0)
    blocked = occupied.reshape(-1)[flat] | ~inside
    first = np.where(blocked.any(axis=2), blocked.argmax(axis=2), len(dists))
    flat += (np.arange(len(origins)) * cells)[:, None, None]
    samples = np.arange(len(dists))
    seen = np.zeros(len(origins) * cells, dtype=np.int8)
    seen[flat[samples < first[:, :, None]]] = 1
    rows, cols = grid.to_cells(origins)
    seen[np.arange(len(origins)) * cells + rows * grid.cols + cols] = 1
    seen[flat[(samples == first[:, :, None]) & inside]] = 2
    ranges = np.where(first < len(dists), dists[np.minimum(first, len(dists) - 1)], max_range)
    return np.flatnonzero(seen == 1), np.flatnonzero(seen == 2), ranges


@pytest.mark.parametrize("seed", range(6))
def test_the_bordered_grid_scans_as_bounds_checks_would(seed):
    """Samples off the grid block the ray and are never marked, also from origins near or off the edges."""
    rng = np.random.default_rng(seed)
    occupied = rng.random(GRID.shape) < 0.1
    origins = np.vstack([rng.uniform(0, 10, size=(4, 2)), [[0.0, 9.99], [9.999, 0.0]],
                         rng.uniform(-3, 13, size=(2, 2)) if seed % 2 else np.zeros((0, 2))])
    lidar = Lidar(occupied, GRID, max_range=4.0, n_rays=48)
    for batch in (origins, origins[::-1]):
        scan = lidar.scan(batch)
        free, hit, ranges = _reference_scan(occupied, GRID, batch, 4.0, 48)
        assert scan.free.tolist() == free.tolist() and scan.hit.tolist() == hit.tolist()
        assert scan.ranges.tolist() == ranges.tolist()


@pytest.mark.parametrize("seed", range(4))
def test_visibility_is_range_and_every_sample_of_the_line_clear(seed):
    """Only the pairs in range are sampled: the answer is that of sampling every pair."""
    rng = np.random.default_rng(seed)
    occupied = rng.random(GRID.shape) < 0.15
    origins, targets = rng.uniform(0, 10, size=(6, 2)), rng.uniform(0, 10, size=(5, 2))
    delta = targets[None] - origins[:, None]
    s = np.linspace(0.0, 1.0, int(np.ceil(4.0 / 0.5)) + 1)
    rows, cols = GRID.cells_of(origins[:, None, None, 0] + s * delta[:, :, None, 0],
                               origins[:, None, None, 1] + s * delta[:, :, None, 1])
    expected = (np.hypot(delta[..., 0], delta[..., 1]) <= 4.0) & ~occupied[rows, cols].any(axis=2)
    assert visible(occupied, GRID, origins, targets, 4.0).tolist() == expected.tolist()
