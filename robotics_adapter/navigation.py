"""Goal following for one robot: A* on its own map, smoothing, replanning, and APF path tracking.

A* runs on the map with inflated obstacles (the margin waived right around the start and the goal,
so a robot or goal next to a wall is not walled in), and falls back to the bare obstacles when the
margin closes every way (narrow gaps); a path is replanned when a newly known
obstacle comes within the margin of it (one that was already there when planning, e.g. next to a
goal by a wall, does not count).

``plan`` (global: A* when the goal changes or the path becomes blocked) and ``velocity`` (local:
the APF towards the current waypoint) are separate so their costs can be measured apart.

>>> from robotics_adapter.config import MappingConfig, MotionConfig
>>> from robotics_adapter.geometry import GridSpec
>>> from robotics_adapter.mapping import TeamMaps
>>> grid = GridSpec(20, 20, 0.5)
>>> omap = TeamMaps(grid, 1, MappingConfig()).view(0)
>>> nav = Navigator(grid, MotionConfig())
>>> nav.set_goal((8.0, 1.0))
>>> nav.plan(np.array([1.0, 1.0]), omap)
'moving'
>>> nav.velocity(np.array([1.0, 1.0]), omap, speed=2.0, dt=0.2).round(2).tolist()
[2.0, 0.0]
"""

from __future__ import annotations

import ctypes

import numpy as np

from robotics_adapter import native
from robotics_adapter.config import MotionConfig
from robotics_adapter.control import apf_velocity
from robotics_adapter.geometry import GridSpec, segment_clear
from robotics_adapter.mapping import OccupancyGrid
from robotics_adapter.planning import astar, inflate, inflation_offsets, smooth_path

__all__ = ["Navigator", "NAV_IDLE", "NAV_MOVING", "NAV_ARRIVED", "NAV_UNREACHABLE", "retire_goal"]

NAV_IDLE = "idle"
NAV_MOVING = "moving"
NAV_ARRIVED = "arrived"
NAV_UNREACHABLE = "unreachable"
STALL_CALLS = 10
"""Velocity calls without coming closer to the waypoint after which the robot leaves the potential
field and drives straight along the (clear) planned segment."""
GIVE_UP_CALLS = 50
"""... after which the goal is reported unreachable (tried again ``retry_calls`` later, from wherever
the robot then is); a controller exploring picks another frontier goal."""


class Navigator:
    """Keeps a robot's goal, its smoothed path, and the status ``idle|moving|arrived|unreachable``.

    An unreachable goal is tried again after ``retry_calls`` calls of :meth:`plan` (the map may
    have changed meanwhile).
    """

    def __init__(self, grid: GridSpec, motion: MotionConfig, retry_calls: int = 25) -> None:
        self.grid = grid
        self.retry_calls = retry_calls
        self.motion = motion
        self.radius_cells = motion.inflation_m / grid.cell_m + 0.5
        self._offsets = np.ascontiguousarray(inflation_offsets(self.radius_cells), dtype=np.int64)  # (C reads it)
        self._flat_offsets = self._offsets[:, 0] * grid.cols + self._offsets[:, 1]
        self._room = np.empty(4096, dtype=np.int64)  # the C margin's answer (addresses read once: microseconds each)
        self._addresses = (self._offsets.ctypes.data, self._room.ctypes.data)
        # a path this far from the border (the margin's reach and a cell to spare against rounding) needs no
        # clipping of its margin cells
        self._clear_m = (int(np.abs(self._offsets).max(initial=0)) + 1) * grid.cell_m
        self.goal: np.ndarray | None = None
        self.status = NAV_IDLE
        self.waypoints = np.zeros((0, 2))
        self._margin = np.zeros(0, dtype=np.intp)
        self._next = 0
        self._hits = 0
        self._wait = 0
        self._best_gap = np.inf  # closest the robot came to its current waypoint
        self._stalled = 0        # velocity calls since it last came closer
        self.plans = 0

    def set_goal(self, goal: tuple[float, float] | np.ndarray | None) -> None:
        """Follow a new goal (metres), or hold position with ``None``; an unchanged goal keeps the path."""
        if goal is None:
            self.goal, self.status = None, NAV_IDLE
            self.waypoints = np.zeros((0, 2))
            return
        goal = np.asarray(goal, dtype=float)
        if self.goal is not None and self.grid.to_cell(goal) == self.grid.to_cell(self.goal):
            self.goal = goal
            return
        self.goal = goal
        self.status = NAV_MOVING
        self.waypoints = np.zeros((0, 2))

    def _margin_hits(self, occupied: np.ndarray) -> int:
        """How many (path cell, margin offset) pairs fall on a known obstacle."""
        return int(np.count_nonzero(occupied.reshape(-1)[self._margin])) if len(self._margin) else 0

    def _set_cells(self, rows: np.ndarray, cols: np.ndarray, inside: bool = False) -> None:
        """The path's cells (rows and columns, each once, in any order), as the flat indices of every (cell,
        margin offset) pair (clipped to the grid), which :meth:`_margin_hits` counts every step.
        ``inside``: every cell is known to lie farther than the margin from the border (nothing to clip)."""
        if inside:
            self._margin = ((rows * self.grid.cols + cols)[:, None] + self._flat_offsets[None, :]).reshape(-1)
            return
        rows = np.minimum(np.maximum(rows[:, None] + self._offsets[None, :, 0], 0), self.grid.rows - 1)
        cols = np.minimum(np.maximum(cols[:, None] + self._offsets[None, :, 1], 0), self.grid.cols - 1)
        self._margin = (rows * self.grid.cols + cols).reshape(-1)

    def plan(self, position: np.ndarray, omap: OccupancyGrid) -> str:
        """(Re)plan if needed and return the status."""
        if self.status == NAV_UNREACHABLE:
            self._wait -= 1
            if self._wait > 0:
                return self.status
            self.status = NAV_MOVING
        if self.goal is None or self.status == NAV_IDLE:
            return self.status
        if np.hypot(*(self.goal - position)) <= self.motion.arrival_m:
            self.status = NAV_ARRIVED
            return self.status
        self.status = NAV_MOVING
        if len(self.waypoints) and self._margin_hits(omap.occupied) <= self._hits:
            return self.status
        occupied = omap.occupied
        self.plans += 1
        straight = np.array([position, self.goal], dtype=float)
        self._follow(straight, occupied)
        if self._hits == 0:  # the straight line keeps the margin: no search needed
            return self.status
        blocked = inflate(occupied, self.radius_cells)
        start, goal_cell = self.grid.to_cell(position), self.grid.to_cell(self.goal)
        for cell in (start, goal_cell):  # waive the margin around both ends
            rows = np.minimum(np.maximum(cell[0] + self._offsets[:, 0], 0), self.grid.rows - 1)
            cols = np.minimum(np.maximum(cell[1] + self._offsets[:, 1], 0), self.grid.cols - 1)
            blocked[rows, cols] = occupied[rows, cols]
        path = astar(blocked, start, goal_cell)
        if path is None:  # a gap narrower than the margin, or a goal hugging an obstacle
            blocked = occupied
            path = astar(blocked, start, goal_cell)
        if path is None:  # the robot slipped between two cells mapped as obstacles that touch at a corner:
            blocked = occupied.copy()  # it leaves the way it came in, through its own 3 x 3 block
            blocked[max(start[0] - 1, 0):start[0] + 2, max(start[1] - 1, 0):start[1] + 2] = False
            path = astar(blocked, start, goal_cell)
        if path is None:
            self.status = NAV_UNREACHABLE
            self._wait = self.retry_calls
            self.waypoints = np.zeros((0, 2))
            self._set_cells(np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp))
            return self.status
        waypoints = smooth_path(path, blocked, self.grid)
        if len(waypoints) < 2:
            waypoints = np.vstack([position, self.goal])
        waypoints[-1] = self.goal
        waypoints[0] = position
        self._follow(waypoints, occupied)
        return self.status

    def _follow(self, polyline: np.ndarray, occupied: np.ndarray) -> None:
        """Take ``polyline`` (starting at the robot) as the path; remember the cells it crosses (in C where the
        package's kernels were built, ``_margin.c``: the same cells, as a multiset; only their hits are read).
        A navigator belongs to one robot: it is not shared between threads."""
        self.waypoints = polyline[1:].copy()
        self._next = 0
        self._best_gap, self._stalled = np.inf, 0
        if native.LIBRARY is None or not native.fits(occupied, self.grid) or \
                not self._follow_compiled(np.ascontiguousarray(polyline, dtype=float), occupied):
            self._follow_python(polyline, occupied)

    def _follow_compiled(self, polyline: np.ndarray, occupied: np.ndarray) -> bool:
        """:meth:`_follow_python` in C; ``False`` if C declined (a segment too long or not finite)."""
        assert native.LIBRARY is not None
        hits = (ctypes.c_int64 * 1)()
        while True:
            written = native.LIBRARY.path_margin(
                polyline.ctypes.data, len(polyline), self.grid.rows, self.grid.cols, self.grid.cell_m,
                0.5 * self.grid.cell_m, self._addresses[0], len(self._offsets), occupied.ctypes.data,
                self._addresses[1], len(self._room), hits)
            if written >= 0:
                break
            self._room = np.empty(2 * -written, dtype=np.int64)  # (more room, once for a longer path)
            self._addresses = (self._addresses[0], self._room.ctypes.data)
        if hits[0] == -1:
            raise MemoryError("the C path margin could not allocate its cells")
        if hits[0] < 0:
            return False
        self._margin, self._hits = self._room[:written].copy(), int(hits[0])
        return True

    def _follow_python(self, polyline: np.ndarray, occupied: np.ndarray) -> None:
        """The path's margin cells and their hits in numpy (the C code's statement, and the code where it was
        not built)."""
        if len(polyline) == 2:  # a straight path's samples are monotone: each cell's form one run
            rows, cols = self.grid.cells_of(*_straight_samples(polyline[0], polyline[1], 0.5 * self.grid.cell_m))
            first = np.ones(len(rows), dtype=bool)
            first[1:] = (rows[1:] != rows[:-1]) | (cols[1:] != cols[:-1])
            a, z = polyline.tolist()
            self._set_cells(rows[first], cols[first], self.grid.box_inside(a, z, self._clear_m))
        else:
            rows, cols = self.grid.to_cells(_samples(polyline, 0.5 * self.grid.cell_m))
            flat = np.unique(rows * self.grid.cols + cols)
            inside = self.grid.box_inside(polyline.min(axis=0).tolist(), polyline.max(axis=0).tolist(), self._clear_m)
            self._set_cells(flat // self.grid.cols, flat % self.grid.cols, inside)
        self._hits = self._margin_hits(occupied)

    def route(self, position: np.ndarray) -> np.ndarray:
        """The remaining planned route ``(k, 2)`` from ``position`` (just the position unless moving)."""
        if self.status != NAV_MOVING or not len(self.waypoints):
            return np.asarray(position, dtype=float)[None].copy()
        return np.vstack([position, self.waypoints[self._next :]])

    def velocity(self, position: np.ndarray, omap: OccupancyGrid, speed: float, dt: float) -> np.ndarray:
        """The APF command towards the current waypoint (zero unless moving)."""
        if self.status != NAV_MOVING or not len(self.waypoints):
            return np.zeros(2)
        occupied = omap.occupied
        last = len(self.waypoints) - 1
        while self._next < last:
            gap = np.hypot(*(self.waypoints[self._next] - position))
            if gap <= self.motion.arrival_m or (
                gap <= self.motion.lookahead_m
                and segment_clear(occupied, self.grid, position, self.waypoints[self._next + 1])
            ):
                self._next += 1
                self._best_gap, self._stalled = np.inf, 0
            else:
                break
        target = self.waypoints[self._next]
        gap = float(np.hypot(*(target - position)))
        if gap < self._best_gap - 0.05:
            self._best_gap, self._stalled = gap, 0
        else:
            self._stalled += 1
        if self._stalled >= GIVE_UP_CALLS:  # stuck for good (e.g. pinned against an obstacle's corner)
            self.status, self._wait = NAV_UNREACHABLE, self.retry_calls
            self.waypoints = np.zeros((0, 2))
            return np.zeros(2)
        if self._stalled >= STALL_CALLS and segment_clear(occupied, self.grid, position, target):
            # caught between attraction and repulsion (the field's local minimum makes a fast robot
            # jump back and forth): drive straight along the planned, obstacle-free segment instead
            to_target = target - position
            return to_target / max(gap, 1e-9) * min(speed, gap / dt)
        return apf_velocity(position, target, occupied, self.grid, speed, dt,
                            repulsion=self.motion.apf_repulsion, influence_m=self.motion.apf_influence_m)


def _samples(polyline: np.ndarray, step_m: float) -> np.ndarray:
    """Points along ``polyline`` ``(k, 2)``: each segment from its start to its end in equal steps of
    at most ``step_m`` (both ends included, as ``np.linspace`` would place them).

    >>> _samples(np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.5]]), 0.5).tolist()
    [[0.0, 0.0], [0.5, 0.0], [1.0, 0.0], [1.0, 0.0], [1.0, 0.5]]
    """
    if len(polyline) == 2:  # a straight path (most plans): the same points without the bookkeeping
        return np.stack(_straight_samples(polyline[0], polyline[1], step_m), axis=-1)
    starts, delta = polyline[:-1], np.diff(polyline, axis=0)
    n = np.maximum(np.ceil(np.hypot(delta[:, 0], delta[:, 1]) / step_m).astype(np.intp), 1)
    segment = np.repeat(np.arange(len(n)), n + 1)
    first = np.cumsum(n + 1) - (n + 1)
    k = np.arange(len(segment)) - first[segment]
    t = k * (1.0 / n[segment])
    t[k == n[segment]] = 1.0
    return starts[segment] + t[:, None] * delta[segment]


def _straight_samples(a: np.ndarray, z: np.ndarray, step_m: float) -> tuple[np.ndarray, np.ndarray]:
    """The x and the y of :func:`_samples` of the segment from ``a`` to ``z`` (the same numbers).

    >>> [v.tolist() for v in _straight_samples(np.array([0.0, 0.0]), np.array([1.0, 0.5]), 0.5)]
    [[0.0, 0.3333333333333333, 0.6666666666666666, 1.0], [0.0, 0.16666666666666666, 0.3333333333333333, 0.5]]
    """
    dx, dy = z[0] - a[0], z[1] - a[1]
    steps = max(int(np.ceil(np.hypot(dx, dy) / step_m)), 1)
    t = np.arange(steps + 1) * (1.0 / steps)
    t[steps] = 1.0
    return a[0] + t * dx, a[1] + t * dy


def retire_goal(grid: GridSpec, goal: np.ndarray | None, status: str, dead: np.ndarray, *,
                nav_goal: np.ndarray | None) -> np.ndarray | None:
    """An exploring goal after a step: ``None`` once the robot reached it (the cells within 2 m of it
    are then marked in ``dead``, in place) or found it unreachable (within 1 m); else ``goal``.

    ``status`` is the navigator's, about ``nav_goal``: when the robot was sent elsewhere (a task, the
    base, a meeting place), its "arrived" says nothing of ``goal``, which is then kept.

    >>> grid = GridSpec(10, 10, 1.0)
    >>> dead = np.zeros((10, 10), dtype=bool)
    >>> goal = np.array([2.5, 2.5])
    >>> retire_goal(grid, goal, NAV_ARRIVED, dead, nav_goal=np.array([8.5, 8.5])) is goal, bool(dead.any())
    (True, False)
    >>> retire_goal(grid, goal, NAV_ARRIVED, dead, nav_goal=goal), bool(dead[2, 2])
    (None, True)
    """
    if goal is None or status not in (NAV_ARRIVED, NAV_UNREACHABLE) or nav_goal is None or \
            grid.to_cell(goal) != grid.to_cell(nav_goal):
        return goal
    dead |= grid.cells_within(goal, 2.0 if status == NAV_ARRIVED else 1.0)
    return None
