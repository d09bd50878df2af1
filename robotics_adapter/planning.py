"""Global planning on a robot's own map: obstacle inflation, 8-connected A*, line-of-sight smoothing.

Unknown cells count as free (the robots start assuming an empty world); only known obstacles,
inflated, block. Diagonal moves may not cut the corner of a blocked cell.

>>> blocked = np.zeros((5, 5), dtype=bool); blocked[1:4, 2] = True
>>> path = astar(blocked, (2, 0), (2, 4))
>>> path[0], path[-1], round(path_length(path), 3)
((2, 0), (2, 4), 6.828)
"""

from __future__ import annotations

import heapq
import math
from functools import lru_cache

import numpy as np
from scipy import ndimage

from robotics_adapter import native
from robotics_adapter.geometry import GridSpec, disk

__all__ = ["inflate", "inflation_offsets", "astar", "joined", "path_length", "smooth_path", "segments_clear"]

_SQRT2 = math.sqrt(2.0)


def inflation_offsets(radius_cells: float) -> np.ndarray:
    """``(k, 2)`` row/column offsets of the inflation disk.

    >>> len(inflation_offsets(1.5))
    9
    """
    return np.argwhere(disk(radius_cells)) - int(np.floor(radius_cells))


def inflate(occupied: np.ndarray, radius_cells: float) -> np.ndarray:
    """Grow obstacles by a disk of ``radius_cells`` cells.

    >>> inflate(np.eye(3, dtype=bool)[::-1] & np.eye(3, dtype=bool), 1.0).astype(int).tolist()
    [[0, 1, 0], [1, 1, 1], [0, 1, 0]]
    """
    if radius_cells < 1:
        return occupied.copy()
    return _inflated(occupied.shape, np.ascontiguousarray(occupied, dtype=bool).tobytes(), radius_cells).copy()


@lru_cache(maxsize=32)  # a mission inflates few distinct maps many times (about 75 in 450 calls)
def _inflated(shape: tuple[int, ...], occupied: bytes, radius_cells: float) -> np.ndarray:
    grown = ndimage.binary_dilation(np.frombuffer(occupied, dtype=bool).reshape(shape), structure=disk(radius_cells))
    grown.flags.writeable = False
    return grown


def path_length(path: list[tuple[int, int]]) -> float:
    """Length of a cell path in cells."""
    return float(sum(math.hypot(b[0] - a[0], b[1] - a[1]) for a, b in zip(path, path[1:], strict=False)))


def astar(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    """Shortest 8-connected cell path from ``start`` to ``goal`` avoiding ``blocked`` (None if none).

    Costs 1 straight and sqrt(2) diagonal, octile heuristic (consistent, so the path is optimal).
    The start cell may be blocked (a robot inside the inflation margin can still leave it), and so
    may the goal. The last searches are remembered: asked again, the same path comes back at once.
    """
    found = _remembered(blocked.shape, np.ascontiguousarray(blocked, dtype=bool).tobytes(),
                        (int(start[0]), int(start[1])), (int(goal[0]), int(goal[1])))
    return None if found is None else list(found)


@lru_cache(maxsize=128)  # a mission repeats about a fifth of its searches exactly (map, start and goal)
def _remembered(shape: tuple[int, ...], blocked: bytes, start: tuple[int, int],
                goal: tuple[int, int]) -> tuple[tuple[int, int], ...] | None:
    rows, cols = shape
    inside = 0 <= start[0] < rows and 0 <= start[1] < cols and 0 <= goal[0] < rows and 0 <= goal[1] < cols
    if native.LIBRARY is not None and inside:
        try:
            found = _compiled_search(blocked, shape, start, goal)
        except MemoryError:  # (the Python search below needs less at once)
            pass
        else:
            return None if found is None else tuple(found)
    grid = np.frombuffer(blocked, dtype=bool).reshape(shape)
    if not joined(grid, start, goal):  # settled by scipy: a failing search would visit the whole component
        return None
    path = _search(grid, start, goal)
    return None if path is None else tuple(path)


def compiled_search_available() -> bool:
    """Whether :func:`astar` runs the C search (the same paths as the Python one, about 9x faster on a
    mission's searches)."""
    return native.LIBRARY is not None


def _compiled_search(blocked: bytes, shape: tuple[int, ...], start: tuple[int, int],
                     goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    """:func:`joined` and :func:`_search` in C, for ``start`` and ``goal`` on the grid: the path, or ``None``
    if there is none (:class:`MemoryError` if C could not allocate its arrays)."""
    assert native.LIBRARY is not None
    rows, cols = shape
    path = np.empty(rows * cols, dtype=np.int64)
    length = native.LIBRARY.astar_search(blocked, rows, cols, start[0], start[1], goal[0], goal[1],
                                         path.ctypes.data)
    if length == -2:
        raise MemoryError("the C grid search could not allocate its arrays")
    if length < 0:
        return None
    found = path[:length]
    return list(zip((found // cols).tolist(), (found % cols).tolist(), strict=True))


def _search(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    """:func:`astar` itself in Python (the C search's statement, and the search where it was not built),
    for ``start`` and ``goal`` that :func:`joined` says are joined, on flat indices of the grid padded with
    a blocked border."""
    rows, cols = blocked.shape
    width = cols + 2
    padded = np.ones((rows + 2, width), dtype=bool)
    padded[1:-1, 1:-1] = blocked
    s = (start[0] + 1) * width + start[1] + 1
    g = (goal[0] + 1) * width + goal[1] + 1
    padded.flat[g] = False
    blk = bytearray(padded.ravel())  # (indexed as fast as a list of bools, built hundreds of times faster)
    shut = bytearray(blk)  # blocked or closed: a neighbour is skipped on one lookup
    row_of, col_of = _coordinates(rows + 2, width)
    gr, gc = divmod(g, width)
    # (offset, cost, the two cells a diagonal step must not cut: 0 for a straight step)
    moves = ((1, 1.0, 0, 0), (-1, 1.0, 0, 0), (width, 1.0, 0, 0), (-width, 1.0, 0, 0),
             (width + 1, _SQRT2, 1, width), (width - 1, _SQRT2, -1, width),
             (-width + 1, _SQRT2, 1, -width), (-width - 1, _SQRT2, -1, -width))
    n = len(blk)
    cost = [math.inf] * n
    came = [-1] * n
    cost[s] = 0.0
    shut[s] = 0
    heap = [(0.0, 0.0, s)]
    pop, push, k = heapq.heappop, heapq.heappush, _SQRT2 - 2.0
    while heap:
        _, _, cur = pop(heap)
        if cur == g:
            path = [cur]
            while path[-1] != s:
                path.append(came[path[-1]])
            return [(q // width - 1, q % width - 1) for q in reversed(path)]
        if shut[cur]:
            continue
        shut[cur] = 1
        base = cost[cur]
        for move, step, side_a, side_b in moves:
            nxt = cur + move
            if shut[nxt] or (side_a and (blk[cur + side_a] or blk[cur + side_b])):
                continue
            new = base + step
            if new >= cost[nxt]:
                continue
            cost[nxt] = new
            came[nxt] = cur
            dy = row_of[nxt] - gr
            if dy < 0:
                dy = -dy
            dx = col_of[nxt] - gc
            if dx < 0:
                dx = -dx
            h = dx + dy + k * (dx if dx < dy else dy)  # octile distance (the same sum as always)
            push(heap, (new + h, h, nxt))
    return None


@lru_cache(maxsize=4)
def _coordinates(rows: int, cols: int) -> tuple[list[int], list[int]]:
    """The row and the column of every flat index of a ``rows x cols`` grid, as lists (read per push)."""
    row, col = np.divmod(np.arange(rows * cols), cols)
    return row.tolist(), col.tolist()


def joined(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> bool:
    """Whether :func:`astar` finds a path: ``start`` and ``goal`` (both treated as open) in one
    4-connected component of the open cells (a diagonal step needs both its sides open, so it never
    joins what straight steps do not).

    >>> wall = np.zeros((3, 3), dtype=bool); wall[:, 1] = True
    >>> joined(wall, (0, 0), (2, 0)), joined(wall, (0, 0), (0, 2)), joined(wall, (0, 0), (1, 1))
    (True, False, True)
    """
    open_cells = ~blocked
    open_cells[start] = open_cells[goal] = True
    labels, _ = ndimage.label(open_cells)
    return bool(labels[start] == labels[goal])


def smooth_path(path: list[tuple[int, int]], blocked: np.ndarray, grid: GridSpec, horizon: int = 60) -> np.ndarray:
    """Waypoints ``(k, 2)`` in metres: from each anchor, jump to the farthest of the next ``horizon``
    path cells still in line of sight (all candidates are checked at once; in C where the package's kernels
    were built, ``_smooth.c``: the same samples, so the same waypoints).

    >>> g = GridSpec(5, 5, 1.0)
    >>> smooth_path([(0, 0), (1, 1), (2, 2), (2, 3)], np.zeros((5, 5), dtype=bool), g).tolist()
    [[0.5, 0.5], [3.5, 2.5]]
    """
    cells = np.array(path).reshape(-1, 2)
    centres = grid.centers(cells[:, 0], cells[:, 1])
    if native.LIBRARY is not None and native.fits(blocked, grid) and len(cells) and horizon >= 1 and \
            cells.dtype.kind in "iu":  # (in C: _smooth.c)
        cells = np.ascontiguousarray(cells, dtype=np.int64)
        kept = np.empty(len(cells), dtype=np.int64)
        count = native.LIBRARY.smooth_path(cells.ctypes.data, len(cells), blocked.ctypes.data, grid.rows, grid.cols,
                                           grid.cell_m, min(horizon, len(cells)), kept.ctypes.data)
        return centres[kept[:count]]
    return _smooth_python(centres, blocked, grid, horizon)


def _smooth_python(centres: np.ndarray, blocked: np.ndarray, grid: GridSpec, horizon: int) -> np.ndarray:
    """:func:`smooth_path` of the path cells' centres in numpy (the C code's statement, and the code where it
    was not built)."""
    out = [centres[0]]
    i = 0
    while i < len(centres) - 1:
        ahead = centres[i + 1 : i + 1 + horizon]
        clear = segments_clear(blocked, grid, centres[i], ahead)
        clear[0] = True  # neighbouring cells of a path are always joined
        i += int(np.flatnonzero(clear)[-1]) + 1
        out.append(centres[i])
    return np.array(out)


def segments_clear(blocked: np.ndarray, grid: GridSpec, a: np.ndarray, ends: np.ndarray,
                   step_cells: float = 0.25) -> np.ndarray:
    """For each end point ``(J, 2)``: whether the segment from ``a`` crosses no blocked cell.

    >>> g = GridSpec(3, 3, 1.0); b = np.zeros((3, 3), dtype=bool); b[1, 1] = True
    >>> segments_clear(b, g, np.array([0.5, 0.5]), np.array([[2.5, 0.5], [2.5, 2.5]])).tolist()
    [True, False]
    """
    delta = np.asarray(ends, dtype=float) - a
    longest = float(np.hypot(delta[:, 0], delta[:, 1]).max()) if len(delta) else 0.0
    n = max(int(np.ceil(longest / (grid.cell_m * step_cells))), 1)
    s = np.linspace(0.0, 1.0, n + 1)
    rows, cols = grid.cells_of(a[0] + s[None, :] * delta[:, 0, None], a[1] + s[None, :] * delta[:, 1, None])
    return ~blocked[rows, cols].any(axis=1)
