"""Epistemic coverage assignment: the weighted Voronoi partition of the frontier and frontier utility.

Every function takes the generator positions as plain input, so a caller may pass true robot
positions, last-known positions or belief particles alike (the paper's common belief set ``C_i``).

The partition is the generalised Dirichlet tessellation

``V_j = {f in F | psi_j ||f - c_j|| <= psi_k ||f - c_k|| for all k != j}``

and the utility of frontier point ``f_z`` for generator ``j`` is ``h(f_z, c_j)``, plus the penalty
``Delta`` if ``f_z`` lies outside ``V_j``; the goal is its minimiser.

>>> frontier = np.array([[0.0, 0.0], [4.0, 0.0], [10.0, 0.0]])
>>> positions = np.array([[0.0, 0.0], [10.0, 0.0]])
>>> weighted_voronoi(frontier, positions, np.array([1.0, 1.0])).tolist()
[0, 0, 1]
>>> weighted_voronoi(frontier, positions, np.array([3.0, 1.0])).tolist()  # a heavy generator shrinks
[0, 1, 1]
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = [
    "weighted_voronoi",
    "voronoi_membership",
    "voronoi_cells",
    "frontier_utility",
    "frontier_goal",
    "frontier_goals",
    "euclidean_cost",
    "meeting_point",
]

CostFunction = Callable[[np.ndarray, np.ndarray], np.ndarray]


def weighted_voronoi(points: np.ndarray, positions: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Owner index of each point ``(F, 2)`` among generators ``(N, 2)`` with weights ``psi`` ``(N,)``.

    A point on a boundary (belonging to several ``V_j``) goes to the lowest index.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return np.zeros(0, dtype=np.intp)
    dist = np.hypot(*(points[:, None, :] - positions[None, :, :]).transpose(2, 0, 1))
    return np.argmin(dist * np.asarray(weights, dtype=float)[None, :], axis=1)


def voronoi_membership(points: np.ndarray, positions: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """``(F, N)`` booleans: point ``z`` lies in ``V_j`` exactly as the set is defined, so a point on a
    boundary belongs to every cell meeting there (``weighted_voronoi`` picks one owner among them).

    >>> voronoi_membership(np.array([[5.0, 0.0], [1.0, 0.0]]), np.array([[0.0, 0.0], [10.0, 0.0]]),
    ...                    np.ones(2)).tolist()
    [[True, True], [True, False]]
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return np.zeros((0, len(positions)), dtype=bool)
    scaled = np.hypot(*(points[:, None, :] - positions[None, :, :]).transpose(2, 0, 1))
    scaled = scaled * np.asarray(weights, dtype=float)[None, :]
    return scaled <= scaled.min(axis=1, keepdims=True)


def voronoi_cells(labels: np.ndarray, n_generators: int) -> list[np.ndarray]:
    """Indices of the points in each cell ``V_0 .. V_{N-1}``.

    >>> [c.tolist() for c in voronoi_cells(np.array([1, 0, 1]), 3)]
    [[1], [0, 2], []]
    """
    return [np.flatnonzero(labels == j) for j in range(n_generators)]


def euclidean_cost(points: np.ndarray, position: np.ndarray) -> np.ndarray:
    """The default ``h``: straight-line distance from ``position`` to each point."""
    return np.hypot(*(np.asarray(points, dtype=float) - np.asarray(position, dtype=float)).T)


def frontier_utility(points: np.ndarray, labels: np.ndarray, generator: int, position: np.ndarray,
                     delta: float, cost: CostFunction = euclidean_cost) -> np.ndarray:
    """``upsilon_z = h(f_z, c_j) + Delta * [f_z not in V_j]`` for every frontier point ``f_z``.

    ``labels`` is either the owner index of each point (:func:`weighted_voronoi`: a boundary point
    counts only for its lowest-index owner) or a boolean mask of the points in ``V_j`` (column ``j`` of
    :func:`voronoi_membership`, the paper's definition).

    >>> pts = np.array([[1.0, 0.0], [3.0, 0.0]])
    >>> frontier_utility(pts, np.array([1, 0]), 0, np.zeros(2), delta=10.0).tolist()
    [11.0, 3.0]
    >>> frontier_utility(pts, np.array([False, True]), 0, np.zeros(2), delta=10.0).tolist()
    [11.0, 3.0]
    """
    labels = np.asarray(labels)
    outside = ~labels if labels.dtype == bool else labels != generator
    return cost(points, position) + delta * outside


def frontier_goal(points: np.ndarray, positions: np.ndarray, weights: np.ndarray, generator: int,
                  delta: float, cost: CostFunction = euclidean_cost) -> int | None:
    """Index ``z*`` of the frontier point minimising generator ``generator``'s utility (None if no points).

    >>> pts = np.array([[0.9, 0.0], [-5.0, 0.0]])  # the nearer point lies in the other cell
    >>> frontier_goal(pts, np.array([[0.0, 0.0], [1.0, 0.0]]), np.ones(2), 0, delta=50.0)
    1
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    if len(points) == 0:
        return None
    inside = voronoi_membership(points, positions, weights)[:, generator]  # boundary points are inside
    utility = frontier_utility(points, inside, generator, np.asarray(positions)[generator], delta, cost)
    return int(np.argmin(utility))


def frontier_goals(points: np.ndarray, positions: np.ndarray, weights: np.ndarray, delta: float) -> np.ndarray:
    """:func:`frontier_goal` of every generator at once, with the straight-line cost: ``(N,)`` indices into
    ``points`` (which must not be empty); the partition is computed once, not once per generator.

    >>> frontier_goals(np.array([[0.9, 0.0], [-5.0, 0.0]]), np.array([[0.0, 0.0], [1.0, 0.0]]), np.ones(2),
    ...                delta=50.0).tolist()
    [1, 0]
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    inside = voronoi_membership(points, positions, weights)
    dist = np.hypot(*(points[:, None, :] - positions[None, :, :]).transpose(2, 0, 1))
    return np.argmin(dist + delta * ~inside, axis=0)


def meeting_point(positions: np.ndarray) -> np.ndarray:
    """The common meeting place: the mean of the positions.

    >>> meeting_point(np.array([[0.0, 0.0], [2.0, 4.0]])).tolist()
    [1.0, 2.0]
    """
    return np.asarray(positions, dtype=float).reshape(-1, 2).mean(axis=0)
