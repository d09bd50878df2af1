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
import math
import threading
from dataclasses import dataclass

import numpy as np

from robotics_adapter import native
from robotics_adapter.geometry import GridSpec

__all__ = ["Scan", "Lidar", "cast_rays", "visible"]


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
    return Lidar(occupied, grid, max_range, n_rays, step_cells).scan(origins)


class Lidar:
    """:func:`cast_rays` over one occupancy grid (the world's, which never changes): the grid is kept inside a
    blocked border as wide as the range, so that no sample needs a bounds check."""

    def __init__(self, occupied: np.ndarray, grid: GridSpec, max_range: float, n_rays: int,
                 step_cells: float = 0.5) -> None:
        self.grid = grid
        self.max_range = float(max_range)
        self._dists, self._dx, self._dy = _ray_table(self.max_range, int(n_rays), float(grid.cell_m),
                                                     float(step_cells))
        self._reach = np.append(self._dists, self.max_range)  # a ray's range by its first blocked sample (or none)
        self._occupied = occupied
        self._border = math.ceil(self.max_range / grid.cell_m) + 2
        self._walled, self._on_grid = _bordered(occupied, self._border)
        self._tables = tuple(a.ctypes.data for a in (self._walled, self._on_grid, self._dx, self._dy))  # (for C)
        self._out: dict[int, tuple[tuple[np.ndarray, ...], tuple[int, ...]]] = {}
        self._lock = threading.Lock()
        self._compiled = native.LIBRARY is not None and native.fits(np.asarray(occupied, dtype=bool), grid) and \
            self._dx.shape[1] > 0  # (no samples at all: the numpy cast says so)

    def scan(self, origins: np.ndarray) -> Scan:
        """One scan from every origin ``(R, 2)`` (cast in C where the package's kernels were built: the same
        cells, :mod:`robotics_adapter.native`)."""
        origins = np.asarray(origins, dtype=float).reshape(-1, 2)
        if self._compiled and all(map(self.grid.contains, origins.tolist())):
            with self._lock:  # (the output arrays are the Lidar's own: one scan at a time)
                scan = self._cast_compiled(origins)
            if scan is not None:
                return scan
        return self._cast(origins)

    def _cast_compiled(self, origins: np.ndarray) -> Scan | None:
        """:meth:`_cast` in C (``_lidar.c``) for origins on the grid; ``None`` if C declined."""
        assert native.LIBRARY is not None
        grid, n = self.grid, len(origins)
        (rays, samples), (walled, on_grid, dx, dy) = self._dx.shape, self._tables
        if n not in self._out:  # (the output arrays for n origins, and their addresses, made once)
            arrays = (np.empty((n, 2)), np.empty((n, rays), dtype=np.int64),
                      np.empty(n * (rays * samples + 1), dtype=np.int64),  # (room for every sample and origin)
                      np.empty(n * rays, dtype=np.int64), np.zeros(2, dtype=np.int64))
            self._out[n] = arrays, tuple(a.ctypes.data for a in arrays)
        (at, first, free, hit, counts), pointers = self._out[n]
        at[:] = origins
        status = native.LIBRARY.lidar_cast(walled, on_grid, grid.rows, grid.cols, self._border, grid.cell_m, dx, dy,
                                           rays, samples, pointers[0], n, *pointers[1:])
        if status == -2:
            raise MemoryError("the C LiDAR could not allocate its marks")
        if status < 0:
            return None
        return Scan(free=free[:counts[0]].copy(), hit=hit[:counts[1]].copy(), ranges=self._reach[first])

    def _cast(self, origins: np.ndarray) -> Scan:
        """The scan in numpy (the C cast's statement, and the cast where it was not built)."""
        grid = self.grid
        border, walled, on_grid = self._border, self._walled, self._on_grid
        if not all(map(grid.contains, origins.tolist())):  # (an origin off the grid: a border reaching its samples)
            border += math.ceil(float(np.abs(origins).max()) / grid.cell_m)
            walled, on_grid = _bordered(self._occupied, border)
        n, samples = len(origins), len(self._dists)
        cells, wide = grid.rows * grid.cols, grid.cols + 2 * border
        ix = np.floor((origins[:, 0, None, None] + self._dx[None]) / grid.cell_m).astype(np.intp)
        iy = np.floor((origins[:, 1, None, None] + self._dy[None]) / grid.cell_m).astype(np.intp)
        flat = iy * grid.cols
        flat += ix  # (samples off the grid get wrong numbers here, but they are blocked: never marked free)
        inner = iy * (2 * border)
        inner += flat
        inner += border * wide + border  # the sample's cell in the bordered grid
        blocked = walled.reshape(-1)[inner]
        first = blocked.argmax(axis=2)  # (0 also when nothing blocks the ray: told apart next)
        stops = blocked.reshape(-1)[np.arange(0, blocked.size, samples).reshape(first.shape) + first]
        first[~stops] = samples
        flat += (np.arange(n) * cells)[:, None, None]
        seen = np.zeros(n * cells, dtype=np.int8)
        seen[flat[np.arange(samples) < first[:, :, None]]] = 1
        seen[[r * cells + iy * grid.cols + ix  # each origin's own cell (clipped to the grid)
              for r, (iy, ix) in enumerate(map(grid.to_cell, origins.tolist()))]] = 1
        at = (*stops.nonzero(), first[stops])  # each ray's stopping sample: a hit, unless off the grid
        seen[flat[at][on_grid.reshape(-1)[inner[at]]]] = 2
        marked = np.flatnonzero(seen != 0)
        kind = seen[marked]
        return Scan(free=marked[kind == 1], hit=marked[kind == 2], ranges=self._reach[first])


def _bordered(occupied: np.ndarray, border: int) -> tuple[np.ndarray, np.ndarray]:
    """``occupied`` inside a blocked border of ``border`` cells, and the mask of the grid's own cells in it."""
    walled = np.pad(np.asarray(occupied, dtype=bool), border, constant_values=True)
    on_grid = np.pad(np.ones(occupied.shape, dtype=bool), border, constant_values=False)
    return walled, on_grid


@functools.lru_cache(maxsize=16)
def _fractions(n: int) -> np.ndarray:
    """``linspace(0, 1, n + 1)``, read-only (the sample positions along a line of sight)."""
    s = np.linspace(0.0, 1.0, n + 1)
    s.flags.writeable = False
    return s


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
    sees = np.hypot(delta[..., 0], delta[..., 1]) <= max_range
    o, t = np.nonzero(sees)  # (only the pairs in range need a line of sight: usually few or none)
    if len(o):
        s = _fractions(max(math.ceil(max_range / (grid.cell_m * step_cells)), 1))
        gap = delta[o, t]
        rows, cols = grid.cells_of(origins[o, 0, None] + s * gap[:, 0, None], origins[o, 1, None] + s * gap[:, 1, None])
        sees[o, t] = ~occupied[rows, cols].any(axis=1)
    return sees
