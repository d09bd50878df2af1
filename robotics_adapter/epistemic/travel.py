"""Travel times for the allocator from shortest paths on a robot's own map.

One Dijkstra search per distinct target cell (scipy ``csgraph`` on the 8-connected grid of cells not
known to be obstacles; unknown cells count as free, as in A*), cached, so the thousands of
``travel_time`` calls the genetic allocator makes cost one lookup each. The grid path length equals
A*'s optimal path length on the same grid (both are exact shortest paths with costs 1 and sqrt 2).
A point with no path falls back to three times the straight-line distance.

>>> from robotics_adapter.geometry import GridSpec
>>> blocked = np.zeros((10, 10), dtype=bool); blocked[2:9, 5] = True
>>> times = GridTravelTimes(GridSpec(10, 10, 1.0), blocked)
>>> from robotics_adapter.allocation import Robot
>>> r = Robot("ugv1", ["ground"], speed=2.0, position=(0, 0))
>>> round(times(r, (4.5, 5.5), (6.5, 5.5)), 3) > 1.0   # around the wall, not through it
True
"""

from __future__ import annotations

import math

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from robotics_adapter.allocation import Robot
from robotics_adapter.geometry import GridSpec

__all__ = ["GridTravelTimes"]


class GridTravelTimes:
    """``travel_time(robot, a, b)`` in seconds: grid shortest path from ``a`` to ``b`` over ``robot.speed``."""

    def __init__(self, grid: GridSpec, blocked: np.ndarray) -> None:
        self.grid = grid
        self.blocked = np.asarray(blocked, dtype=bool)
        self._graph = _grid_graph(self.blocked)
        self._rows: dict[int, np.ndarray] = {}
        self._pairs: dict[tuple[tuple[float, ...], tuple[float, ...]], float] = {}
        self.searches = 0

    def _cell(self, xy: tuple[float, ...]) -> int:
        row, col = self.grid.to_cell(np.asarray(xy[:2], dtype=float))
        return row * self.grid.cols + col

    def distance_m(self, a: tuple[float, ...], b: tuple[float, ...]) -> float:
        """Shortest-path length in metres (straight line x 3 if there is no path)."""
        ca, cb = self._cell(a), self._cell(b)
        if ca == cb:
            return math.dist(a, b)
        row = self._rows.get(cb)
        if row is None:
            row = self._rows.get(ca)
            if row is not None:
                ca, cb = cb, ca
        if row is None:
            row = csgraph.dijkstra(self._graph, directed=False, indices=cb)
            self._rows[cb] = row
            self.searches += 1
        d = float(row[ca])
        if not math.isfinite(d):
            return 3.0 * math.dist(a, b)
        return d * self.grid.cell_m

    def __call__(self, robot: Robot, a: tuple[float, ...], b: tuple[float, ...]) -> float:
        d = self._pairs.get((a, b))
        if d is None:  # the allocator asks every pair once per robot: the length is the same for all
            d = self._pairs[(a, b)] = self.distance_m(a, b)
        return d / robot.speed


def _grid_graph(blocked: np.ndarray) -> sparse.csr_matrix:
    rows, cols = blocked.shape
    index = np.arange(rows * cols).reshape(rows, cols)
    free = ~blocked
    src: list[np.ndarray] = []
    dst: list[np.ndarray] = []
    weight: list[np.ndarray] = []
    for dr, dc, w in ((0, 1, 1.0), (1, 0, 1.0), (1, 1, math.sqrt(2.0)), (1, -1, math.sqrt(2.0))):
        r0, r1 = 0, rows - dr
        c0, c1 = max(0, -dc), cols - max(0, dc)
        a = index[r0:r1, c0:c1]
        b = index[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        ok = free[r0:r1, c0:c1] & free[r0 + dr:r1 + dr, c0 + dc:c1 + dc]
        if dr and dc:  # no corner cutting
            ok &= free[r0 + dr:r1 + dr, c0:c1] & free[r0:r1, c0 + dc:c1 + dc]
        src.append(a[ok])
        dst.append(b[ok])
        weight.append(np.full(int(ok.sum()), w))
    n = rows * cols
    return sparse.csr_matrix((np.concatenate(weight), (np.concatenate(src), np.concatenate(dst))), shape=(n, n))
