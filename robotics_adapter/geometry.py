"""The grid: metres to cells and back, and sampled straight segments over a boolean grid.

Cells are indexed ``(row, col) = (iy, ix)``; cell ``(iy, ix)`` covers
``[ix*c, (ix+1)*c) x [iy*c, (iy+1)*c)`` metres for cell size ``c``.

>>> grid = GridSpec(rows=4, cols=6, cell_m=0.5)
>>> grid.to_cell((1.2, 0.3))
(0, 2)
>>> grid.center((0, 2))
(1.25, 0.25)
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

__all__ = ["GridSpec", "segment_clear", "disk"]


@dataclass(frozen=True, slots=True)
class GridSpec:
    """Shape and resolution of an occupancy grid."""

    rows: int
    cols: int
    cell_m: float

    @property
    def shape(self) -> tuple[int, int]:
        return (self.rows, self.cols)

    @property
    def size_m(self) -> tuple[float, float]:
        """``(width, height)`` in metres."""
        return (self.cols * self.cell_m, self.rows * self.cell_m)

    def to_cell(self, xy: tuple[float, float] | np.ndarray) -> tuple[int, int]:
        """The cell containing a point (clipped to the grid)."""
        ix, iy = math.floor(float(xy[0]) / self.cell_m), math.floor(float(xy[1]) / self.cell_m)
        rows, cols = self.rows, self.cols
        return (0 if iy < 0 else iy if iy < rows else rows - 1, 0 if ix < 0 else ix if ix < cols else cols - 1)

    def to_cells(self, xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows and columns of many points ``(..., 2)``, clipped to the grid."""
        return self.cells_of(xy[..., 0], xy[..., 1])

    def cells_of(self, x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rows and columns of many points given as their x and y arrays (:meth:`to_cells` of ``(x, y)``
        pairs; big samples are faster built as two contiguous arrays than as pairs)."""
        ix = np.minimum(np.maximum(np.floor(x / self.cell_m).astype(np.intp), 0), self.cols - 1)
        iy = np.minimum(np.maximum(np.floor(y / self.cell_m).astype(np.intp), 0), self.rows - 1)
        return iy, ix

    def center(self, cell: tuple[int, int]) -> tuple[float, float]:
        """The centre of a cell in metres."""
        return ((cell[1] + 0.5) * self.cell_m, (cell[0] + 0.5) * self.cell_m)

    def centers(self, rows: np.ndarray, cols: np.ndarray) -> np.ndarray:
        """Centres ``(n, 2)`` of many cells (``(index + 0.5) * cell_m``, filled in place: no stacking)."""
        out = np.empty((*np.shape(cols), 2))
        out[..., 0] = cols
        out[..., 1] = rows
        out += 0.5
        out *= self.cell_m
        return out

    def cells_within(self, point: tuple[float, float] | np.ndarray, radius_m: float) -> np.ndarray:
        """Boolean grid: the cells whose centre lies within ``radius_m`` of ``point``.

        >>> GridSpec(2, 3, 1.0).cells_within((0.5, 0.5), 1.0).astype(int).tolist()
        [[1, 1, 0], [1, 0, 0]]
        """
        xs = (np.arange(self.cols) + 0.5) * self.cell_m
        ys = (np.arange(self.rows) + 0.5) * self.cell_m
        return np.hypot(xs[None, :] - point[0], ys[:, None] - point[1]) <= radius_m

    def inside(self, xy: np.ndarray) -> np.ndarray:
        """Whether points ``(..., 2)`` lie inside the grid's area."""
        w, h = self.size_m
        return (xy[..., 0] >= 0) & (xy[..., 0] < w) & (xy[..., 1] >= 0) & (xy[..., 1] < h)

    def contains(self, xy: np.ndarray | tuple[float, float]) -> bool:
        """Whether one point lies inside the grid's area (:meth:`inside` for a single point, without numpy).

        >>> GridSpec(2, 2, 1.0).contains((1.5, 0.0)), GridSpec(2, 2, 1.0).contains((2.0, 1.0))
        (True, False)
        """
        x, y = float(xy[0]), float(xy[1])
        return 0 <= x < self.cols * self.cell_m and 0 <= y < self.rows * self.cell_m

    def box_inside(self, a: tuple[float, float], b: tuple[float, float], margin_m: float = 0.0) -> bool:
        """Whether the box with opposite corners ``a`` and ``b`` (metres) lies in the grid's area, at least
        ``margin_m`` from every edge (every point of it then falls in a cell without clipping).

        >>> g = GridSpec(4, 4, 1.0)
        >>> g.box_inside((0.5, 3.5), (2.0, 1.0)), g.box_inside((0.5, 0.5), (3.5, 3.5), margin_m=1.0)
        (True, False)
        """
        ax, ay, bx, by = float(a[0]), float(a[1]), float(b[0]), float(b[1])
        low_x, high_x = (ax, bx) if ax <= bx else (bx, ax)
        low_y, high_y = (ay, by) if ay <= by else (by, ay)
        return margin_m <= low_x and high_x < self.cols * self.cell_m - margin_m \
            and margin_m <= low_y and high_y < self.rows * self.cell_m - margin_m


def segment_clear(blocked: np.ndarray, grid: GridSpec, a: np.ndarray | tuple[float, float],
                  b: np.ndarray | tuple[float, float], step_cells: float = 0.25) -> bool:
    """Whether the segment from ``a`` to ``b`` (metres) crosses no blocked cell.

    The segment is sampled every ``step_cells`` cells, end points included (points are truncated to
    cells, so the segment should lie inside the grid's area).

    >>> blocked = np.zeros((4, 4), dtype=bool); blocked[:, 2] = True
    >>> g = GridSpec(4, 4, 1.0)
    >>> segment_clear(blocked, g, np.array([0.5, 0.5]), np.array([1.5, 3.5]))
    True
    >>> segment_clear(blocked, g, np.array([0.5, 0.5]), np.array([3.5, 0.5]))
    False
    """
    ax, ay = float(a[0]), float(a[1])
    dx, dy = float(b[0]) - ax, float(b[1]) - ay
    cell = grid.cell_m
    n = max(int(math.ceil(math.hypot(dx, dy) / (cell * step_cells))), 1)
    inv = 1.0 / n
    if n <= _SHORT_SAMPLES:  # a robot's step or a guard's try: a loop stops at the first blocked sample
        if grid.box_inside((ax, ay), (ax + dx, ay + dy), _EDGE_M):  # (every sample's cell is then in the grid)
            for k in range(n + 1):
                t = k * inv
                if blocked[int((ay + t * dy) / cell), int((ax + t * dx) / cell)]:
                    return False
            return True
        last_col, last_row = grid.cols - 1, grid.rows - 1  # (the same doubles, truncated as astype does)
        for k in range(n + 1):
            t = k * inv
            col = min(max(int((ax + t * dx) / cell), 0), last_col)
            if blocked[min(max(int((ay + t * dy) / cell), 0), last_row), col]:
                return False
        return True
    s = np.arange(n + 1) * inv
    cols = np.minimum(np.maximum(((ax + s * dx) / cell).astype(np.intp), 0), grid.cols - 1)
    rows = np.minimum(np.maximum(((ay + s * dy) / cell).astype(np.intp), 0), grid.rows - 1)
    return not bool(blocked[rows, cols].any())


_EDGE_M = 1e-6
"""How far inside the edges :func:`segment_clear` asks a short segment's ends to be for its walk without
clipping (rounding moves a sample by far less)."""

_SHORT_SAMPLES = 24
"""Segments of at most this many samples are walked in Python (faster than numpy's set-up for them)."""


@functools.lru_cache(maxsize=16)
def _disk(radius_cells: float) -> np.ndarray:
    r = int(np.floor(radius_cells))
    yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
    element = (xx * xx + yy * yy) <= radius_cells * radius_cells + 1e-9
    element.setflags(write=False)
    return element


def disk(radius_cells: float) -> np.ndarray:
    """A boolean disk structuring element of the given radius (in cells).

    >>> disk(1).astype(int).tolist()
    [[0, 1, 0], [1, 1, 1], [0, 1, 0]]
    """
    return _disk(float(radius_cells))
