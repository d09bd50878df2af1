"""The paper's "flock" baseline: the team never disconnects and moves at its slowest member's speed.

The slowest robot that can still move leads; it drives (A* and potential fields, as every method) to
the flock's goal: the task the plan does first, else the nearest frontier cell of the shared map
(weighted Voronoi utility with a single generator), else home. The others follow it, each to a fixed
place on a ring of ``spacing`` around it (moved in steps of ``spacing``, so that they re-plan
less often), or to the task itself when the plan sends them there. So the team moves at the leader's
pace: a follower is faster and catches up. Whenever the graph of members closer than ``comms range -
slack`` is not connected, the leader stops and the others, whose places on the ring are around it,
close in (after ``regroup_s`` the leader drives to the farthest member itself: one may be walled
in), until every member is within ``comms range - slack - hysteresis`` of some other. The three lengths
are fractions of the communication range (``spacing``, ``slack``, ``hysteresis``: 0.15, 0.3 and 0.1 of
it, so 1.5 m, 3 m and 1 m at the paper's 10 m, and under global communication; the lab's 0.5 m range has
a 0.075 m ring). On top of that rule a
guard (:meth:`FlockController._keep_connected`) keeps the communication graph *connected* on every
step by construction: it overrules, for the ends of every spanning-tree link that one step could
break, the commands with straight steps that cannot lengthen the link. (Complete would need every
pair within 10 m, which the ring and the task visits do not always keep, and the paper asks only
that robots "travel within a 10 m communication range of each other", which connectedness already
gives for relaying.)

A robot slowed below ``leave_below`` of its speed (the paper's 20 % particle; a stopped one too) leaves the
flock: it drives home on its own and the flock goes on at the pace of the others, without it in the
guard, the ring or the plans (a robot at 60 % keeps up: the flock slows to its pace). It rejoins when it
is in range of the flock and the flock cannot staff an open task without it (then the team is home:
the flock had nothing else left to do).

Tasks are allocated by the same allocator as the other methods (the scenario's ``allocator``: by
default ``allocate_auto``, exact when tiny, else the GA), on the true team (everyone is connected, so
there are no particles), whenever the set of open tasks changes; the flock visits them in the order of
the plan's start times.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import networkx as nx
import numpy as np

from robotics_adapter.allocation import AllocationProblem, PerformTask, Planner, Robot, Solver
from robotics_adapter.comms import components
from robotics_adapter.controller import Command, Controller, Group, MissionInfo, RobotView
from robotics_adapter.epistemic.travel import GridTravelTimes
from robotics_adapter.geometry import segment_clear
from robotics_adapter.navigation import NAV_UNREACHABLE, retire_goal
from robotics_adapter.plannable import plannable
from robotics_adapter.planning import inflate
from robotics_adapter.tasks import can_staff

__all__ = ["FlockController"]

PAPER_RANGE_M = 10.0  # the communication range the flock's lengths are scaled from when it is global
_GUARD_EPS_M = 0.05  # (the guard keeps tree links this far inside the range: motion noise bends a straight step)
_GUARD_COS_MARGIN = 0.05  # (and asks a little more than the least cosine, for the same reason)


class FlockController(Controller):
    """Constant connectivity (see the module docstring)."""

    name = "flock"

    def __init__(self, spacing: float = 0.15, slack: float = 0.3, hysteresis: float = 0.1, reassign_s: float = 2.0,
                 regroup_s: float = 5.0, leave_below: float = 0.5) -> None:
        self.spacing, self.slack, self.hysteresis = spacing, slack, hysteresis
        self.leave_below = leave_below
        self.reassign_s = reassign_s
        self.regroup_s = regroup_s

    def reset(self, info: MissionInfo) -> None:
        n = len(info.team)
        self.info = info
        self.capabilities = [info.robot_types[t].capabilities for t in info.team]
        self.planner = Planner(info.allocator)
        angles = 2 * np.pi * np.arange(n) / max(n, 1)
        scale = info.comms_range_m if np.isfinite(info.comms_range_m) else PAPER_RANGE_M
        self.spacing_m, self.slack_m, self.hysteresis_m = (scale * self.spacing, scale * self.slack,
                                                           scale * self.hysteresis)
        self.offsets = self.spacing_m * np.stack([np.cos(angles), np.sin(angles)], axis=1)
        self.order: list[str] = []          # open tasks in the plan's order of start times
        self.crews: dict[str, set[int]] = {}
        self.planned: tuple[frozenset[str], frozenset[int]] = (frozenset(), frozenset())
        self.goal: np.ndarray | None = None
        self.goal_time = -np.inf
        self.anchor: np.ndarray | None = None  # the leader's position the followers' ring is around
        self.ring: list[list[float]] = []  # the followers' places on it, by robot
        self.tight = False          # someone is near the edge of the range: the flock regroups
        self.tight_since = -np.inf
        self.dead = np.zeros(info.grid.shape, dtype=bool)
        self.slide_side: dict[int, float] = {}  # per robot: the side it last slid to when closing in
        self.follow_leader_until: dict[int, float] = {}  # per follower whose ring place was unreachable

    def decide(self, time_s: float, group: Group) -> Mapping[int, Command]:
        flock = self._members(group)
        commands: dict[int, Command] = {k: Command() if group[k].speed_factor <= 0 else _goal(group[k].home)
                                        for k in group if k not in flock}  # those who left: home, or stopped
        if not flock:
            return commands
        flock_group = {k: group[k] for k in flock}
        commands.update(self._lead(time_s, flock_group))
        return commands

    def _members(self, group: Group) -> list[int]:
        """Who flocks: the movable robots, less those slowed below ``leave_below``, unless the flock
        cannot staff an open task without them."""
        movable = [k for k in sorted(group) if group[k].speed_factor > 0]
        fast = [k for k in movable if group[k].speed_factor >= self.leave_below]
        if len(fast) == len(movable):
            return movable
        open_tasks = [t for k in movable for t in group[k].tasks.values() if not t.completed and t.name]
        if not fast or any(not can_staff(dict(t.requires), [self.capabilities[k] for k in fast])
                           and can_staff(dict(t.requires), [self.capabilities[k] for k in movable])
                           for t in open_tasks):
            return movable if fast or len(group) == len(self.info.team) else []
        return fast

    def _lead(self, time_s: float, group: Group) -> dict[int, Command]:
        """The flock's commands: the leader to the goal, the others on the ring (see the module docstring)."""
        movable = sorted(group)
        leader = min(movable, key=lambda k: (group[k].speed_mps * group[k].speed_factor, k))
        view = group[leader]
        open_tasks = {t.name: t for t in view.tasks.values() if not t.completed and t.name}
        if (frozenset(open_tasks), frozenset(movable)) != self.planned:
            self._plan(time_s, group, movable, open_tasks)
        task = next((open_tasks[t] for t in self.order if t in open_tasks), None)
        done = sum(t.completed for t in view.tasks.values())
        going_home = task is None and (self.info.all_tasks_done(done) or self._frontier_goal(time_s, view) is None)
        target = np.asarray(task.position) if task is not None else (
            view.home if going_home else self.goal)
        assert target is not None
        positions = np.array([group[k].position for k in movable])
        apart = _pairwise(positions)
        reach = self.info.comms_range_m - self.slack_m
        if not self.tight and not _connected(apart, reach):
            self.tight, self.tight_since = True, time_s
        elif self.tight and _connected(apart, reach - self.hysteresis_m):
            self.tight = False  # (hysteresis: no flicker at the edge)
        tight = self.tight
        if self.anchor is None or float(np.hypot(*(view.position - self.anchor))) > self.spacing_m:
            self.anchor = view.position.copy()  # the ring moves in steps: followers re-plan less often
            self.ring = (self.anchor + self.offsets).tolist()
        commands: dict[int, Command] = {}
        for k in group:
            member = group[k]
            if k == leader:
                wait = time_s - self.tight_since < self.regroup_s  # (then the leader fetches the straggler)
                commands[k] = _goal(target) if not tight else (
                    Command() if wait else _goal(_farthest(positions, view.position)))
            elif task is not None and k in self.crews.get(task.name, set()) and not tight:
                commands[k] = _goal(np.asarray(task.position))
            elif going_home and float(np.hypot(*(view.position - view.home))) <= self.info.base_radius_m:
                commands[k] = _goal(member.home)  # the leader is home: everyone to its own start
            else:
                if member.nav_status == NAV_UNREACHABLE:  # its place on the ring is walled off: for a
                    self.follow_leader_until[k] = time_s + self.regroup_s  # while, drive to the leader
                place = view.position if time_s < self.follow_leader_until.get(k, -np.inf) else self.ring[k]
                commands[k] = _goal(place)
        return self._keep_connected(group, commands, apart)

    def _keep_connected(self, group: Group, commands: dict[int, Command],
                        apart: np.ndarray | None = None) -> dict[int, Command]:
        """Overrule the commands on the links of a spanning tree that one step could break.

        A robot moves at most ``speed * dt`` per step, and a robot told to hold stays put (see
        :func:`~robotics_adapter.control.step_dynamics`). So a link of the minimum spanning tree shorter
        than ``range - (s_i + s_j) * dt`` survives any commands. On a longer one, each end takes a
        straight step that brings it no farther from the other end *whatever that one does*: within
        the angle ``theta`` of the line to it with ``cos(theta) >= (s_i + s_j) * dt / (2 d)`` (then the
        two steps together shorten the link, or keep it), for every such link it has at once, and clear
        on its map; a robot with no such step holds. Every tree link stays within range, so the graph
        stays connected. ``apart``: the members' distances (:func:`_pairwise`, in id order) if known.
        """
        members = sorted(group)
        if len(members) < 2:
            return commands
        positions = {k: group[k].position for k in members}
        speeds = {k: group[k].speed_mps * max(group[k].speed_factor, 0.0) for k in members}
        if apart is None:
            apart = _pairwise(np.array([positions[k] for k in members]))
        dt, limit = self.info.dt_s, self.info.comms_range_m - _GUARD_EPS_M
        if float(apart.max()) <= limit - 2 * max(speeds.values()) * dt:
            return commands  # (no link at all is long enough for one step to break it: the usual case)
        distance = {(i, j): float(apart[a, b]) for a, i in enumerate(members) for b, j in enumerate(members) if i < j}
        tree = nx.minimum_spanning_tree(nx.Graph([(i, j, {"weight": d}) for (i, j), d in distance.items()]))
        links: dict[int, list[tuple[np.ndarray, float]]] = {}  # robot -> (unit vector to the other end, least cos)
        for i, j in tree.edges:
            d = distance[min(i, j), max(i, j)]
            if d > limit - (speeds[i] + speeds[j]) * dt:
                least = (speeds[i] + speeds[j]) * dt / (2 * d) + _GUARD_COS_MARGIN
                links.setdefault(i, []).append(((positions[j] - positions[i]) / d, least))
                links.setdefault(j, []).append(((positions[i] - positions[j]) / d, least))
        for k, ends in links.items():
            commands[k] = self._close_in(group[k], ends, speeds[k], k) if speeds[k] > 0 else Command()
        return commands

    def _close_in(self, robot: RobotView, ends: list[tuple[np.ndarray, float]], speed: float, k: int) -> Command:
        """A straight step within every link's cone (see :meth:`_keep_connected`), clear on the robot's
        map: towards the other ends, else turned up to 80 degrees to one side (the side that worked last
        first), else hold."""
        total = np.sum([unit for unit, _ in ends], axis=0)
        norm = float(np.hypot(total[0], total[1]))
        aim = total / norm if norm > 1e-6 else ends[0][0]
        reach = speed * self.info.dt_s
        side = self.slide_side.get(k, 1.0)
        for angle in (0.0, *(a * sign for a in np.radians((30.0, 55.0, 80.0)) for sign in (side, -side))):
            c, s = np.cos(angle), np.sin(angle)
            move = np.array([c * aim[0] - s * aim[1], s * aim[0] + c * aim[1]])
            if any(float(move @ unit) < least for unit, least in ends):
                continue
            end = robot.position + move * reach
            if self.info.grid.contains(end) and segment_clear(robot.map.occupied, self.info.grid, robot.position, end):
                if angle:
                    self.slide_side[k] = float(np.sign(angle))
                velocity = move * speed
                return Command(velocity=(float(velocity[0]), float(velocity[1])))
        return Command()

    def plans_by_solver(self) -> Mapping[Solver, int]:
        return self.planner.counts

    def _plan(self, time_s: float, group: Group, movable: list[int], open_tasks: Mapping) -> None:
        self.planned = (frozenset(open_tasks), frozenset(movable))
        self.order, self.crews = [], {}
        if not open_tasks:
            return
        view = group[movable[0]]
        robots = [Robot(self.info.names[k], self.capabilities[k],
                        speed=float(group[k].speed_mps * group[k].speed_factor),
                        position=(float(group[k].position[0]), float(group[k].position[1]))) for k in movable]
        crew = [self.capabilities[k] for k in movable]  # (a task these robots cannot staff is left alone:
        staffable = [t for t in open_tasks.values() if can_staff(dict(t.requires), crew)]  # waiting never ends)
        tasks = plannable(staffable, view.tasks.values())
        if not tasks:
            return
        blocked = inflate(view.map.occupied, self.info.motion.inflation_m / self.info.grid.cell_m)
        problem = AllocationProblem(robots, tasks, travel_time=GridTravelTimes(self.info.grid, blocked),
                                    allocator=robots[0].id, base=tuple(float(x) for x in self.info.base_xy))
        plan = self.planner(problem, seed=int(round(time_s * 1000)))
        start: dict[str, float] = {}
        for robot_plan in plan.plans:
            k = self.info.names.index(robot_plan.robot)
            for step in robot_plan.steps:
                if isinstance(step.step, PerformTask):
                    self.crews.setdefault(step.step.task, set()).add(k)
                    start[step.step.task] = min(start.get(step.step.task, np.inf), step.start)
        self.order = sorted(start, key=lambda t: (start[t] if np.isfinite(start[t]) else np.inf, t))

    def _frontier_goal(self, time_s: float, view: RobotView) -> np.ndarray | None:
        """The leader's frontier goal on the shared map (kept until reached, dead or stale)."""
        grid = self.info.grid
        self.goal = retire_goal(grid, self.goal, view.nav_status, self.dead, nav_goal=view.nav_goal)
        if self.goal is not None and time_s - self.goal_time < self.reassign_s:
            cell = grid.to_cell(self.goal)
            if not self.dead[cell] and view.map.is_frontier(cell):
                return self.goal
        cells = np.argwhere(view.map.frontiers() & ~self.dead)
        if len(cells) == 0:
            self.goal = None
            return None
        points = grid.centers(cells[:, 0], cells[:, 1])
        self.goal = points[_nearest(points, view.position)]  # (a single generator's utility: the distance)
        self.goal_time = time_s
        return self.goal


def _nearest(points: np.ndarray, position: np.ndarray) -> int:
    """The first of the points ``(k, 2)``, ``k >= 1``, nearest to ``position``.

    >>> _nearest(np.array([[5.0, 0.0], [0.0, 3.0], [3.0, 0.0]]), np.zeros(2))
    1
    """
    return int(np.argmin(np.hypot(points[:, 0] - position[0], points[:, 1] - position[1])))


def _pairwise(xy: np.ndarray) -> np.ndarray:
    """The distances ``(k, k)`` between all pairs of the points ``(k, 2)``."""
    return np.hypot(xy[:, None, 0] - xy[None, :, 0], xy[:, None, 1] - xy[None, :, 1])


def _connected(apart: np.ndarray, reach: float) -> bool:
    """Whether the graph linking the points at most ``reach`` apart (their distances ``apart``) is connected.

    >>> apart = _pairwise(np.array([[0.0, 0.0], [3.0, 0.0], [9.0, 0.0]]))
    >>> _connected(apart, 5.0), _connected(apart, 6.0)
    (False, True)
    """
    return len(components(apart <= reach)) == 1


def _farthest(positions: np.ndarray, origin: np.ndarray) -> np.ndarray:
    """The first of the positions ``(k, 2)`` farthest from ``origin`` (the straggler the leader fetches).

    >>> _farthest(np.array([[0.0, 0.0], [3.0, 4.0], [0.0, -5.0]]), np.zeros(2)).tolist()
    [3.0, 4.0]
    """
    return positions[int(np.argmax(np.hypot(positions[:, 0] - origin[0], positions[:, 1] - origin[1])))]


def _goal(xy: np.ndarray | Sequence[float]) -> Command:
    return Command(goal=(float(xy[0]), float(xy[1])))
