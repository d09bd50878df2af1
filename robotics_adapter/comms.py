"""The communication graph: who hears whom (range, optionally line of sight), and its components.

>>> positions = np.array([[0.0, 0.0], [8.0, 0.0], [30.0, 0.0]])
>>> adjacency = comm_adjacency(positions, range_m=10.0)
>>> components(adjacency)
[(0, 1), (2,)]
"""

from __future__ import annotations

import numpy as np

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
    """Connected components, each a sorted tuple, ordered by their smallest member (depth-first search:
    teams are small, so this beats building a sparse graph every step)."""
    n = len(adjacency)
    neighbours = [[j for j, linked in enumerate(row) if linked] for row in np.asarray(adjacency).tolist()]
    label = [-1] * n
    groups: list[tuple[int, ...]] = []
    for root in range(n):
        if label[root] >= 0:
            continue
        label[root] = root
        stack, members = [root], [root]
        while stack:
            for j in neighbours[stack.pop()]:
                if label[j] < 0:
                    label[j] = root
                    stack.append(j)
                    members.append(j)
        groups.append(tuple(sorted(members)))
    return groups


def edges(adjacency: np.ndarray) -> list[tuple[int, int]]:
    """The links ``(i, j)`` with ``i < j``.

    >>> edges(np.array([[0, 1], [1, 0]], dtype=bool))
    [(0, 1)]
    """
    rows, cols = np.nonzero(np.triu(adjacency, k=1))
    return list(zip(rows.tolist(), cols.tolist(), strict=True))
