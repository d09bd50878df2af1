"""Occupancy grids by recursive Bayesian (log-odds) estimation, map merging, and frontier cells.

Each cell holds ``L = log(p / (1 - p))``, 0 (p = 0.5, unknown) at start. An observation adds the
inverse sensor model's log-odds (``logit(p_hit)`` for a hit, ``logit(p_miss)`` for a pass-through),
which is exactly Bayes' rule for independent observations; values are clamped so the map stays
revisable. A cell is *known* once ``|L| >= logit(p_known)``.

>>> from robotics_adapter.config import MappingConfig
>>> from robotics_adapter.geometry import GridSpec
>>> maps = TeamMaps(GridSpec(3, 3, 1.0), 1, MappingConfig())
>>> maps.update(free=np.array([0, 1]), hit=np.array([2]))
>>> maps.view(0).occupied.astype(int).tolist()[0], maps.view(0).free.astype(int).tolist()[0]
([0, 0, 1], [1, 1, 0])
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from robotics_adapter.config import MappingConfig
from robotics_adapter.geometry import GridSpec

__all__ = ["OccupancyGrid", "TeamMaps", "logit", "merge_log_odds", "frontier_mask"]


def logit(p: float) -> float:
    """``log(p / (1 - p))``.

    >>> round(logit(0.7), 4)
    0.8473
    """
    return float(np.log(p / (1.0 - p)))


class OccupancyGrid:
    """One robot's map: a view on its log-odds array with the known/free/occupied/unknown masks."""

    def __init__(self, grid: GridSpec, log_odds: np.ndarray, config: MappingConfig) -> None:
        self.grid = grid
        self.log_odds = log_odds
        self.known_threshold = logit(config.p_known)

    @property
    def probability(self) -> np.ndarray:
        """Occupancy probability of every cell."""
        return 1.0 / (1.0 + np.exp(-self.log_odds))

    @property
    def occupied(self) -> np.ndarray:
        return self.log_odds >= self.known_threshold

    @property
    def free(self) -> np.ndarray:
        return self.log_odds <= -self.known_threshold

    @property
    def known(self) -> np.ndarray:
        return np.abs(self.log_odds) >= self.known_threshold

    @property
    def unknown(self) -> np.ndarray:
        return np.abs(self.log_odds) < self.known_threshold

    def frontiers(self) -> np.ndarray:
        """Boolean mask of frontier cells (known free, next to an unknown cell)."""
        return frontier_mask(self.free, self.unknown)

    def is_frontier(self, cell: tuple[int, int]) -> bool:
        """Whether ``cell`` is a frontier cell (:meth:`frontiers` at one cell, without the whole grid)."""
        iy, ix = cell
        odds, known = self.log_odds, self.known_threshold
        if not odds[iy, ix] <= -known:
            return False
        rows, cols = odds.shape
        return any(abs(odds[y, x]) < known for y, x in ((iy - 1, ix), (iy + 1, ix), (iy, ix - 1), (iy, ix + 1))
                   if 0 <= y < rows and 0 <= x < cols)


def merge_log_odds(stack: np.ndarray) -> np.ndarray:
    """Merge maps ``(k, rows, cols)`` cell-wise, keeping the most confident estimate.

    Idempotent and order-free (ties go to the larger value), so merging the same maps at every
    contact never double-counts evidence, unlike adding log-odds.

    >>> merge_log_odds(np.array([[0.0, -2.0, 1.0], [0.5, 1.0, -1.0]])).tolist()
    [0.5, -2.0, 1.0]
    """
    high, low = stack.max(axis=0), stack.min(axis=0)  # (the most confident is one of the two)
    return np.where(high >= -low, high, low)


def frontier_mask(free: np.ndarray, unknown: np.ndarray) -> np.ndarray:
    """Known free cells with an unknown 4-neighbour (cells outside the grid are not unknown).

    >>> free = np.array([[1, 1, 0], [1, 1, 0], [0, 0, 0]], dtype=bool)
    >>> unknown = np.array([[0, 0, 1], [0, 0, 1], [1, 1, 1]], dtype=bool)
    >>> frontier_mask(free, unknown).astype(int).tolist()
    [[0, 1, 0], [1, 1, 0], [0, 0, 0]]
    """
    near = np.zeros_like(unknown)
    near[1:, :] |= unknown[:-1, :]
    near[:-1, :] |= unknown[1:, :]
    near[:, 1:] |= unknown[:, :-1]
    near[:, :-1] |= unknown[:, 1:]
    return free & near


class TeamMaps:
    """Every robot's log-odds map in one ``(robots, rows, cols)`` array, updated in one vectorised call."""

    def __init__(self, grid: GridSpec, n_robots: int, config: MappingConfig) -> None:
        self.grid = grid
        self.config = config
        self.log_odds = np.zeros((n_robots, grid.rows, grid.cols), dtype=np.float32)
        self._hit = logit(config.p_hit)
        self._miss = logit(config.p_miss)
        self._views = [OccupancyGrid(grid, self.log_odds[r], config) for r in range(n_robots)]

    def view(self, robot: int) -> OccupancyGrid:
        """Robot ``robot``'s map (a live view)."""
        return self._views[robot]

    def update(self, free: np.ndarray, hit: np.ndarray) -> None:
        """Bayesian update with flat indices (as in :class:`~robotics_adapter.sensing.Scan`), each unique."""
        flat = self.log_odds.reshape(-1)
        limit = self.config.clamp_log_odds
        flat[free] = np.maximum(flat[free] + self._miss, -limit)
        flat[hit] = np.minimum(flat[hit] + self._hit, limit)

    def merge(self, members: Sequence[int]) -> None:
        """Give every member of a connected group the merged map of the group."""
        if len(members) < 2:
            return
        idx = list(members)
        rows = slice(idx[0], idx[-1] + 1) if idx == list(range(idx[0], idx[-1] + 1)) else idx  # (a run: no copy)
        self.log_odds[rows] = merge_log_odds(self.log_odds[rows])[None]
