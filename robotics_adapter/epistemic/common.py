"""The common belief: particles propagated from the last global announcement, on a map all robots share.

At a global connection every robot announces its disposition (position, current top speed, capabilities,
Voronoi weight, announced plan) and the maps are merged. From that snapshot every robot computes the same
deterministic prediction, a :class:`CommonEpoch`:

* the common-belief particle ``c_j`` (particle 1) of every robot j moves at j's announced top speed: first
  through its announced plan (go to a task, stay its duration, or go home), then to its frontier goal
  ``g^c_j``: the minimiser of ``h + Delta [outside V_j]`` over the weighted Voronoi partition of the common
  map's frontier among the ``c`` positions (``h`` the straight-line distance, ``Delta`` a penalty);
* the common map starts as the merged map and gains the scans predicted at the ``c`` positions, ray-cast
  against the obstacles known at the snapshot (particles never see later obstacles, and never read truth);
* particle ``b`` of robot j follows the route of ``c_j`` at ``f_b`` times j's speed (``f_1 = 1``), so it
  trails ``c_j``: its arc length is ``min(s_j(t), f_b v_j (t - t0))``;
* once the common map has no frontier left, every ``c_j`` heads to the meeting place, the mean of the
  ``c`` positions at that moment (snapped to a free cell), the same for all robots.

The epoch depends only on the snapshot, so robot i's particles of robot j equal robot j's own empathy
particles exactly (``p_ij,b = p_jj,b``): that is what lets a robot find a disconnected teammate.

>>> from robotics_adapter.config import Scenario, WorldConfig
>>> from robotics_adapter.simulator import Simulator
>>> sim = Simulator(Scenario(world=WorldConfig(width_m=20, height_m=20, obstacles_min=0, obstacles_max=0)))
>>> epoch = CommonEpoch.from_snapshot(sim.info, 0.0, sim.positions, sim.speeds, sim.maps.log_odds[0])
>>> epoch.advance_to(2.0)
>>> bool(np.allclose(epoch.particle(1, 0), epoch.c[1])), epoch.particles().shape
(True, (3, 3, 2))
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from robotics_adapter.controller import MissionInfo
from robotics_adapter.coverage import frontier_goals, meeting_point
from robotics_adapter.mapping import OccupancyGrid, frontier_mask, logit
from robotics_adapter.navigation import NAV_ARRIVED, NAV_UNREACHABLE, Navigator
from robotics_adapter.planning import inflate
from robotics_adapter.sensing import Lidar

__all__ = ["PlanLeg", "CommonEpoch"]

_RAYS = 36


@dataclass(frozen=True, slots=True)
class PlanLeg:
    """One announced plan step of a robot as the common belief replays it: go to ``xy``, stay ``stay_s``."""

    xy: tuple[float, float]
    stay_s: float
    kind: str = "task"


class CommonEpoch:
    """The deterministic common-belief prediction of one epoch (see the module docstring).

    Parameters
    ----------
    info
        The mission's shared facts (grid, team, rules, epistemic parameters).
    t0
        Time of the global announcement.
    positions, speeds
        The announced positions ``(N, 2)`` and current top speeds ``(N,)``.
    log_odds
        The merged map at ``t0`` (copied).
    plans
        Each robot's announced plan legs (replayed before it explores again).
    """

    def __init__(self, info: MissionInfo, t0: float, positions: np.ndarray, speeds: np.ndarray,
                 log_odds: np.ndarray, plans: Sequence[Sequence[PlanLeg]] | None = None,
                 delta_m: float = 25.0) -> None:
        n = len(info.team)
        self.info = info
        self.t0 = float(t0)
        self.time_s = float(t0)
        self.factors = np.asarray(info.epistemic.speed_factors, dtype=float)
        self.speeds = np.asarray(speeds, dtype=float).copy()
        self.weights = np.array([info.robot_types[t].coverage_weight for t in info.team], dtype=float)
        self.delta_m = delta_m
        self.c = np.asarray(positions, dtype=float).copy()
        self.log_odds = np.asarray(log_odds, dtype=np.float32).copy()
        self.map = OccupancyGrid(info.grid, self.log_odds, info.mapping)
        self._miss = logit(info.mapping.p_miss)
        self._clamp = info.mapping.clamp_log_odds
        self.travelled = np.zeros(n)
        # per robot and cell: how far along its route c_j was when its predicted scans first covered the cell
        self.seen_at = np.full((n, info.grid.rows * info.grid.cols), np.inf)
        self._trail_xy: list[list[np.ndarray]] = [[p.copy()] for p in self.c]
        self._trail_s: list[list[float]] = [[0.0] for _ in range(n)]
        self._trail_s_array: dict[int, np.ndarray] = {}  # arc lengths as arrays, rebuilt after a step
        self.navigators = [Navigator(info.grid, info.motion) for _ in range(n)]
        self.plans = [list(p) for p in (plans or [[] for _ in range(n)])]
        self._stay_until: list[float | None] = [None] * n
        self.goals: list[np.ndarray | None] = [None] * n
        self._goal_time = np.full(n, -np.inf)
        self.dead = np.zeros(info.grid.shape, dtype=bool)
        self._frontier: np.ndarray | None = None  # the frontier until the map or the dead cells change
        self.meeting: np.ndarray | None = None
        self.meeting_since_s: float | None = None
        self._progress = [(self.t0, p.copy()) for p in self.c]
        rows, cols = np.indices(info.grid.shape)
        self._centres = info.grid.centers(rows, cols)
        self._lidar: Lidar | None = None  # the scans' LiDAR, built on the map's obstacles it was given
        self._lidar_occupied = np.zeros(0, dtype=bool)
        self._scan()

    @classmethod
    def from_snapshot(cls, info: MissionInfo, t0: float, positions: np.ndarray, speeds: np.ndarray,
                      log_odds: np.ndarray, plans: Sequence[Sequence[PlanLeg]] | None = None) -> CommonEpoch:
        """The epoch every robot computes from the same global announcement."""
        return cls(info, t0, positions, speeds, log_odds, plans)

    # -- prediction -------------------------------------------------------------------------------
    def advance_to(self, time_s: float) -> None:
        """Propagate the common belief up to ``time_s`` in steps of the mission's ``dt``."""
        dt = self.info.dt_s
        while self.time_s < time_s - 1e-9:
            self._step(dt)
            self.time_s = round(self.time_s + dt, 9)

    def _step(self, dt: float) -> None:
        grid = self.info.grid
        for j in range(len(self.c)):
            goal = self._goal(j)
            nav = self.navigators[j]
            if goal is None:
                continue
            nav.set_goal(goal)
            nav.plan(self.c[j], self.map)
            v = nav.velocity(self.c[j], self.map, float(self.speeds[j]), dt)
            step = v * dt
            new = self.c[j] + step
            if not grid.contains(new):
                continue
            length = float(np.hypot(*step))
            if length > 0:
                self.c[j] = new
                self.travelled[j] += length
                self._trail_xy[j].append(new.copy())
                self._trail_s[j].append(float(self.travelled[j]))
                self._trail_s_array.pop(j, None)
        self._scan()

    def _scan(self) -> None:
        info = self.info
        occupied = self.map.occupied  # (scans stop at obstacles, so this rarely changes within an epoch)
        if self._lidar is None or not np.array_equal(occupied, self._lidar_occupied):
            self._lidar, self._lidar_occupied = Lidar(occupied, info.grid, info.lidar_range_m, _RAYS, 0.5), occupied
        scan = self._lidar.scan(self.c)
        cells = info.grid.rows * info.grid.cols
        free = scan.free % cells  # (a cell seen by several robots: each copy assigns the same value)
        flat = self.log_odds.reshape(-1)
        flat[free] = np.maximum(flat[free] + self._miss, -self._clamp)
        self._frontier = None
        seen = self.seen_at.reshape(-1)  # (a cell repeated for one robot carries one value: no .at needed)
        seen[scan.free] = np.minimum(seen[scan.free], self.travelled[scan.free // cells])

    def _goal(self, j: int) -> np.ndarray | None:
        """Where ``c_j`` heads now: its plan, its frontier goal, or the meeting place."""
        plans = self.plans[j]
        while plans:
            leg = plans[0]
            xy = np.asarray(leg.xy, dtype=float)
            if np.hypot(*(self.c[j] - xy)) <= self.info.task_radius_m * 0.8 or \
                    self.navigators[j].status == NAV_UNREACHABLE:
                until = self._stay_until[j]
                if until is None:
                    self._stay_until[j] = self.time_s + leg.stay_s
                    return None if leg.stay_s > 0 else xy
                if self.time_s + 1e-9 < until:
                    return None
                self._stay_until[j] = None
                plans.pop(0)
                if leg.kind == "return":
                    return None
                continue
            return xy
        if self.meeting is not None:
            return self.meeting
        goal = self.goals[j]
        nav = self.navigators[j]
        lidar = self.info.lidar_range_m
        if goal is not None and nav.goal is not None and nav.status in (NAV_ARRIVED, NAV_UNREACHABLE):
            self._kill(goal, 0.4 * lidar if nav.status == NAV_ARRIVED else 0.2 * lidar)
            goal = None
        if goal is not None and self._stuck(j):  # e.g. a goal in an obstacle's margin: give it up
            self._kill(goal, 0.2 * lidar)
            goal = None
        frontier = self.frontier()
        if goal is not None and frontier[self.info.grid.to_cell(goal)] and \
                self.time_s - self._goal_time[j] < self.info.epistemic.reassign_s:
            return goal
        self._assign_goals(frontier)
        return self.goals[j] if self.meeting is None else self.meeting

    def _stuck(self, j: int, window_s: float = 2.0) -> bool:
        """Whether ``c_j`` has moved less than a tenth of its speed over the last ``window_s``."""
        t_ref, xy_ref = self._progress[j]
        if self.time_s - t_ref < window_s:
            return False
        moved = float(np.hypot(*(self.c[j] - xy_ref)))
        self._progress[j] = (self.time_s, self.c[j].copy())
        return moved < 0.1 * float(self.speeds[j]) * window_s

    def frontier(self) -> np.ndarray:
        """The common map's frontier (minus cells already visited and given up); read-only."""
        if self._frontier is None:
            self._frontier = frontier_mask(self.map.free, self.map.unknown) & ~self.dead
            self._frontier.flags.writeable = False
        return self._frontier

    def _assign_goals(self, frontier: np.ndarray) -> None:
        cells = np.argwhere(frontier)
        if len(cells) == 0:
            self._meet()
            return
        points = self.info.grid.centers(cells[:, 0], cells[:, 1])
        for j, pick in enumerate(frontier_goals(points, self.c, self.weights, self.delta_m)):
            self.goals[j] = points[pick]
            self._goal_time[j] = self.time_s

    def _meet(self) -> None:
        if self.meeting is not None:
            return
        margin = inflate(self.map.occupied, self.navigators[0].radius_cells)
        cells = meeting_cells(self.map, self.info.grid.to_cells(self.c), margin)
        mean = meeting_point(self.c)
        d = np.hypot(self._centres[..., 0] - mean[0], self._centres[..., 1] - mean[1])
        d[~cells] = np.inf
        row, col = np.unravel_index(int(np.argmin(d)), d.shape)
        self.meeting = self._centres[row, col].copy()
        self.meeting_since_s = self.time_s

    def _kill(self, goal: np.ndarray, radius_m: float) -> None:
        self.dead |= self.info.grid.cells_within(goal, radius_m)
        self._frontier = None

    # -- particles --------------------------------------------------------------------------------
    def particle(self, robot: int, b: int) -> np.ndarray:
        """Position of particle ``b`` (0-based; 0 is the common belief ``c``) of ``robot`` now."""
        if b == 0:
            return self.c[robot].copy()
        budget = self.factors[b] * self.speeds[robot] * (self.time_s - self.t0)
        s = self._trail_s_array.get(robot)
        if s is None:  # particles are asked many times per step (search, plans, pictures): convert once
            s = self._trail_s_array[robot] = np.asarray(self._trail_s[robot])
        if budget >= s[-1]:
            return self.c[robot].copy()
        k = int(np.searchsorted(s, budget, side="right")) - 1
        a, z = self._trail_xy[robot][k], self._trail_xy[robot][k + 1]
        span = s[k + 1] - s[k]
        w = 0.0 if span <= 0 else (budget - s[k]) / span
        return a + w * (z - a)

    def seen_by(self, robot: int, b: int | None = None) -> np.ndarray:
        """Boolean grid: the cells the predicted scans have covered along ``robot``'s route up to its
        particle ``b`` (0-based; default the slowest, which every particle has passed).

        Each particle trails the same route, so what particle b has seen is what ``c`` saw up to b's arc
        length.
        """
        factor = self.factors[-1 if b is None else b]
        reach = min(float(self.travelled[robot]), float(factor * self.speeds[robot] * (self.time_s - self.t0)))
        return (self.seen_at[robot] <= reach + 1e-9).reshape(self.info.grid.shape)

    def particles(self) -> np.ndarray:
        """All particles ``(N robots, N_b, 2)`` now."""
        n, nb = len(self.c), len(self.factors)
        return np.array([[self.particle(j, b) for b in range(nb)] for j in range(n)]).reshape(n, nb, 2)


def meeting_cells(omap: OccupancyGrid, at: tuple[np.ndarray, np.ndarray], margin: np.ndarray) -> np.ndarray:
    """Where the robots at cells ``at`` (rows, cols) can meet on ``omap``: the known-free cells clear of
    the obstacle ``margin`` that a path avoiding known obstacles joins to every one of them (4-connected,
    as the planner's diagonal steps need both sides open), else the best of those conditions that holds.

    The mean of the positions can lie inside an obstacle whose inside was never seen: free on no map,
    and unreachable for every robot.

    >>> from robotics_adapter.config import MappingConfig
    >>> from robotics_adapter.geometry import GridSpec
    >>> grid = GridSpec(rows=3, cols=3, cell_m=1.0)
    >>> walls = np.zeros((3, 3)); walls[:, 1] = 10.0  # an obstacle column splits the map
    >>> omap = OccupancyGrid(grid, walls - 5.0 * (walls == 0), MappingConfig())
    >>> meeting_cells(omap, (np.array([0, 2]), np.array([0, 0])), np.zeros((3, 3), bool)).astype(int).tolist()
    [[1, 0, 0], [1, 0, 0], [1, 0, 0]]
    """
    labels, _ = ndimage.label(~omap.occupied)
    mine = labels[at]
    mine = mine[mine > 0]
    if len(mine) == 0:
        return ~omap.occupied
    values, counts = np.unique(mine, return_counts=True)
    joined = labels == values[np.argmax(counts)]  # the component of every robot, or of most of them
    for option in (joined & omap.free & ~margin, joined & omap.free, joined):
        if option.any():
            return option
    return ~omap.occupied
