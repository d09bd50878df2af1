"""The communication graph: who hears whom (range, optionally line of sight), and its components.

>>> positions = np.array([[0.0, 0.0], [8.0, 0.0], [30.0, 0.0]])
>>> adjacency = comm_adjacency(positions, range_m=10.0)
>>> components(adjacency)
[(0, 1), (2,)]
"""

from __future__ import annotations

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import connected_components

from robotics_adapter.geometry import GridSpec
from robotics_adapter.sensing import visible

__all__ = ["comm_adjacency", "components", "edges"]


def comm_adjacency(positions: np.ndarray, range_m: float, occupied: np.ndarray | None = None,
                   grid: GridSpec | None = None) -> np.ndarray:
    """Boolean ``(N, N)`` adjacency: within ``range_m`` (``inf`` = everyone), and in line of sight
    through ``occupied`` when a grid is given. The diagonal is False."""
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    delta = positions[:, None, :] - positions[None, :, :]
    adjacency = np.hypot(delta[..., 0], delta[..., 1]) <= range_m
    if occupied is not None and grid is not None:
        adjacency &= visible(occupied, grid, positions, positions, min(range_m, float(np.hypot(*grid.size_m))))
    np.fill_diagonal(adjacency, False)
    return adjacency


def components(adjacency: np.ndarray) -> list[tuple[int, ...]]:
    """Connected components, each a sorted tuple, ordered by their smallest member."""
    n = len(adjacency)
    if n == 0:
        return []
    _, labels = connected_components(csr_matrix(adjacency), directed=False)
    groups: dict[int, list[int]] = {}
    for robot, label in enumerate(labels.tolist()):
        groups.setdefault(label, []).append(robot)
    return sorted((tuple(g) for g in groups.values()), key=lambda g: g[0])


def edges(adjacency: np.ndarray) -> list[tuple[int, int]]:
    """The links ``(i, j)`` with ``i < j``.

    >>> edges(np.array([[0, 1], [1, 0]], dtype=bool))
    [(0, 1)]
    """
    rows, cols = np.nonzero(np.triu(adjacency, k=1))
    return list(zip(rows.tolist(), cols.tolist(), strict=True))
