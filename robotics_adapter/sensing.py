"""LiDAR by vectorised ray casting with occlusion, and line-of-sight visibility of points.

All robots are cast at once: rays are sampled every ``step_cells`` cells up to the range; a ray stops
at its first occupied sample (the world's edge counts as a wall). Samples before the stop are observed
free, the stopping cell is observed occupied.

>>> import numpy as np
>>> from robotics_adapter.geometry import GridSpec
>>> grid = GridSpec(10, 10, 1.0)
>>> occupied = np.zeros(grid.shape, dtype=bool); occupied[:, 7] = True
>>> scan = cast_rays(occupied, grid, np.array([[2.5, 5.5]]), max_range=8.0, n_rays=4)
>>> np.round(scan.ranges, 2).tolist()  # the first blocked sample: wall east, edges
[[4.5, 4.5, 3.0, 6.0]]
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from robotics_adapter.geometry import GridSpec

__all__ = ["Scan", "cast_rays", "visible"]


@dataclass(frozen=True, slots=True)
class Scan:
    """One scan of every robot.

    ``free`` and ``hit`` are flat indices ``robot * rows * cols + row * cols + col`` of the cells
    observed free and occupied (each at most once per scan; a hit wins over a pass-through);
    ``ranges[r, k]`` is the distance of ray ``k``'s first blocked sample (``max_range`` if none).
    """

    free: np.ndarray
    hit: np.ndarray
    ranges: np.ndarray


@functools.lru_cache(maxsize=16)
def _ray_table(max_range: float, n_rays: int, cell_m: float, step_cells: float
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The sample distances ``(S,)`` and the x and the y offsets ``(n_rays, S)`` of every ray's samples
    (read-only; x and y apart, as contiguous planes: numpy adds those several times faster than pairs)."""
    step = cell_m * step_cells
    dists = np.arange(step, max_range + 1e-9, step)
    angles = np.linspace(0.0, 2 * np.pi, n_rays, endpoint=False)
    dx, dy = dists[None, :] * np.cos(angles)[:, None], dists[None, :] * np.sin(angles)[:, None]
    dists.flags.writeable = dx.flags.writeable = dy.flags.writeable = False
    return dists, dx, dy


def cast_rays(occupied: np.ndarray, grid: GridSpec, origins: np.ndarray, max_range: float, n_rays: int,
              step_cells: float = 0.5) -> Scan:
    """Cast ``n_rays`` evenly spaced rays (angle 0 = +x, counter-clockwise) from each origin ``(R, 2)``."""
    origins = np.asarray(origins, dtype=float).reshape(-1, 2)
    dists, dx, dy = _ray_table(float(max_range), int(n_rays), float(grid.cell_m), float(step_cells))
    cells = grid.rows * grid.cols
    ix = np.floor((origins[:, 0, None, None] + dx[None]) / grid.cell_m).astype(np.intp)
    iy = np.floor((origins[:, 1, None, None] + dy[None]) / grid.cell_m).astype(np.intp)
    inside = (ix.astype(np.uintp) < grid.cols) & (iy.astype(np.uintp) < grid.rows)  # negatives wrap round
    flat = np.where(inside, iy * grid.cols + ix, 0)  # samples outside are blocked, never marked
    blocked = occupied.reshape(-1)[flat]
    blocked |= ~inside
    any_hit = blocked.any(axis=2)
    first = np.where(any_hit, blocked.argmax(axis=2), len(dists))
    flat += (np.arange(len(origins)) * cells)[:, None, None]
    samples = np.arange(len(dists))
    before = samples < first[:, :, None]
    at_hit = (samples == first[:, :, None]) & inside
    rows, cols = grid.to_cells(origins)  # (clipped to the grid)
    own = np.arange(len(origins)) * cells + rows * grid.cols + cols
    seen = np.zeros(len(origins) * cells, dtype=np.int8)
    seen[flat[before]] = 1
    seen[own] = 1
    seen[flat[at_hit]] = 2
    free = np.flatnonzero(seen == 1)
    hit = np.flatnonzero(seen == 2)
    ranges = np.where(any_hit, dists[np.minimum(first, len(dists) - 1)], max_range)
    return Scan(free=free, hit=hit, ranges=ranges)


def visible(occupied: np.ndarray, grid: GridSpec, origins: np.ndarray, targets: np.ndarray, max_range: float,
            step_cells: float = 0.5) -> np.ndarray:
    """``(R, T)``: target ``t`` is within ``max_range`` of origin ``r`` and no occupied cell lies between.

    >>> from robotics_adapter.geometry import GridSpec
    >>> grid = GridSpec(10, 10, 1.0)
    >>> occupied = np.zeros(grid.shape, dtype=bool); occupied[5, 3:7] = True
    >>> visible(occupied, grid, np.array([[5.0, 2.0]]), np.array([[5.0, 8.0], [1.0, 2.0]]), 7.0).tolist()
    [[False, True]]
    """
    origins = np.asarray(origins, dtype=float).reshape(-1, 2)
    targets = np.asarray(targets, dtype=float).reshape(-1, 2)
    if len(targets) == 0 or len(origins) == 0:
        return np.zeros((len(origins), len(targets)), dtype=bool)
    delta = targets[None, :, :] - origins[:, None, :]
    dist = np.hypot(delta[..., 0], delta[..., 1])
    n = max(int(np.ceil(max_range / (grid.cell_m * step_cells))), 1)
    s = np.linspace(0.0, 1.0, n + 1)
    rows, cols = grid.cells_of(origins[:, None, None, 0] + s * delta[:, :, None, 0],
                               origins[:, None, None, 1] + s * delta[:, :, None, 1])
    clear = ~occupied[rows, cols].any(axis=2)
    return (dist <= max_range) & clear
