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
    """Connected components, each a sorted tuple, ordered by their smallest member (a search from each
    smallest robot not yet reached, along links to robots not yet reached; sets of robots as integer
    bitsets: teams are small, so this beats building a sparse graph every step).

    >>> components(np.array([[0, 0, 1], [0, 0, 0], [1, 0, 0]], dtype=bool))
    [(0, 2), (1,)]
    """
    masks = _row_masks(np.asarray(adjacency, dtype=bool))
    unseen = (1 << len(masks)) - 1
    groups: list[tuple[int, ...]] = []
    while unseen:
        root = unseen & -unseen  # (the lowest robot not yet reached)
        group = frontier = root
        unseen ^= root
        while frontier:
            low = frontier & -frontier
            frontier ^= low
            new = masks[low.bit_length() - 1] & unseen
            unseen ^= new
            group |= new
            frontier |= new
        groups.append(_members(group))
    return groups


def _row_masks(adjacency: np.ndarray) -> list[int]:
    """Each row of a boolean ``(N, N)`` matrix as an integer, bit ``j`` for column ``j``."""
    packed = np.packbits(adjacency, axis=1, bitorder="little")
    if packed.shape[1] == 1:  # (up to 8 robots: one byte a row)
        return packed.ravel().tolist()
    return [int.from_bytes(row, "little") for row in packed.tolist()]


def _members(bits: int) -> tuple[int, ...]:
    """The set bits of ``bits``, in increasing order."""
    if not bits & (bits - 1):
        return (bits.bit_length() - 1,)
    return tuple(i for i in range(bits.bit_length()) if bits >> i & 1)


def edges(adjacency: np.ndarray) -> list[tuple[int, int]]:
    """The links ``(i, j)`` with ``i < j``.

    >>> edges(np.array([[0, 1], [1, 0]], dtype=bool))
    [(0, 1)]
    """
    rows, cols = np.nonzero(np.triu(adjacency, k=1))
    return list(zip(rows.tolist(), cols.tolist(), strict=True))
