"""The reference controller: frontier exploration, then discovered tasks, then back to base.

Made for global communication (``comms.global = true``, the paper's "ideal" setting) and still
sound with limited range, because every choice uses only what a robot knows:

* **Tasks.** Within each connected component, open tasks are staffed greedily in id order by the
  nearest uncommitted members with the needed capabilities (members share maps, task lists and
  these commitments, so they all compute the same assignment). A committed robot drives to its task
  until it sees it done; it gives up after ``wait_limit_s`` at the task without the others.
* **Exploration.** An uncommitted robot takes the frontier cell minimising the utility
  ``h + Delta [outside own cell]`` over the weighted Voronoi partition of its map's frontier among
  the explorers' positions (current for the component, last known for the others); ``h`` is the
  distance to the cell, plus ``stickiness`` times its distance to the goal being replaced.
* **Home.** With no task and no frontier left, it returns to its start position.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from robotics_adapter.controller import Command, Controller, Group, MissionInfo, RobotView
from robotics_adapter.coverage import CostFunction, euclidean_cost, frontier_goal
from robotics_adapter.navigation import retire_goal
from robotics_adapter.tasks import can_staff, staffed_slots

__all__ = ["ReferenceController"]


class ReferenceController(Controller):
    """Frontier exploration (weighted Voronoi + penalty ``delta``), greedy task staffing, return home.

    Parameters
    ----------
    delta
        Utility penalty (metres) for a frontier cell outside the robot's own Voronoi cell.
    reassign_s
        How often an exploring robot reconsiders its frontier goal.
    wait_limit_s
        How long a robot waits at a task for the others before giving it up for a while.
    stickiness
        Weight of the distance to the previous goal in ``h`` when a goal is replaced, so successive
        goals stay on the same side instead of flipping between ends of the frontier.
    """

    name = "reference"

    def __init__(self, delta: float = 25.0, reassign_s: float = 2.0, wait_limit_s: float = 30.0,
                 stickiness: float = 0.5) -> None:
        self.delta = delta
        self.stickiness = stickiness
        self.reassign_s = reassign_s
        self.wait_limit_s = wait_limit_s

    def reset(self, info: MissionInfo) -> None:
        n = len(info.team)
        self.info = info
        self.weights = np.array([info.robot_types[t].coverage_weight for t in info.team], dtype=float)
        self.commit: list[int | None] = [None] * n
        self.arrived_at: list[float | None] = [None] * n
        self.skip_until: list[dict[int, float]] = [{} for _ in range(n)]
        self.goal: list[np.ndarray | None] = [None] * n
        self.goal_time = [-np.inf] * n
        self.dead = [np.zeros(info.grid.shape, dtype=bool) for _ in range(n)]

    def decide(self, time_s: float, group: Group) -> Mapping[int, Command]:
        for view in group.values():
            committed = self.commit[view.id]
            task = view.tasks.get(committed) if committed is not None else None
            if task is not None and task.completed:
                self._release(view.id)
        self._staff(time_s, [group[m] for m in sorted(group)])
        return {m: self._command(time_s, view, group) for m, view in group.items()}

    # -- tasks ------------------------------------------------------------------------------------
    def _release(self, robot: int) -> None:
        self.commit[robot] = None
        self.arrived_at[robot] = None

    def _staff(self, time_s: float, members: list[RobotView]) -> None:
        known = members[0].tasks
        for task in known.values():
            if task.completed:
                continue
            staff = [v for v in members if self.commit[v.id] == task.id]
            if can_staff(task.requires, [v.capabilities for v in staff]):
                continue
            free = [v for v in members if self.commit[v.id] is None
                    and self.skip_until[v.id].get(task.id, -np.inf) <= time_s]
            xy = np.asarray(task.position)
            free.sort(key=lambda v: (float(np.hypot(*(v.position - xy))), v.id))
            # nearest first, each robot taken only if it fills one more slot (a robot with several
            # capabilities fills one slot, as the task tracker counts it)
            chosen: list[RobotView] = []
            slots = sum(task.requires.values())
            filled = staffed_slots(task.requires, [v.capabilities for v in staff])
            for v in free:
                if filled >= slots:
                    break
                more = staffed_slots(task.requires, [u.capabilities for u in staff + chosen] + [v.capabilities])
                if more > filled:
                    chosen.append(v)
                    filled = more
            if filled >= slots:
                for v in chosen:
                    self.commit[v.id] = task.id
                    self.arrived_at[v.id] = None
                    self.goal[v.id] = None

    # -- per robot --------------------------------------------------------------------------------
    def _command(self, time_s: float, view: RobotView, views: Group) -> Command:
        r = view.id
        committed = self.commit[r]
        if committed is not None:
            task = view.tasks[committed]
            here = np.hypot(*(view.position - np.asarray(task.position))) <= self.info.task_radius_m
            if here and self.arrived_at[r] is None:
                self.arrived_at[r] = time_s
            arrived = self.arrived_at[r]
            if arrived is not None and time_s - arrived > self.wait_limit_s:
                self.skip_until[r][task.id] = time_s + self.wait_limit_s
                self._release(r)
            else:
                return Command(goal=task.position)
        done = sum(t.completed for t in view.tasks.values())
        goal = None if self.info.all_tasks_done(done) else self._frontier(time_s, view, views)
        if goal is not None:
            return Command(goal=(float(goal[0]), float(goal[1])))
        self.goal[r] = None
        return Command(goal=(float(view.home[0]), float(view.home[1])))

    def _frontier(self, time_s: float, view: RobotView, views: Group) -> np.ndarray | None:
        r = view.id
        grid = self.info.grid
        goal = retire_goal(grid, self.goal[r], view.nav_status, self.dead[r], nav_goal=view.nav_goal)
        frontier = view.map.frontiers() & ~self.dead[r]
        if goal is not None:
            if frontier[grid.to_cell(goal)] and time_s - self.goal_time[r] < self.reassign_s:
                return goal
        cells = np.argwhere(frontier)
        if len(cells) == 0:
            self.goal[r] = None
            return None
        points = grid.centers(cells[:, 0], cells[:, 1])
        explorers, positions = self._explorers(view, views)
        cost: CostFunction = euclidean_cost
        if goal is not None and self.stickiness > 0:
            def sticky_cost(pts: np.ndarray, position: np.ndarray, previous: np.ndarray = goal) -> np.ndarray:
                return euclidean_cost(pts, position) + self.stickiness * euclidean_cost(pts, previous)
            cost = sticky_cost
        pick = frontier_goal(points, positions, self.weights[explorers], explorers.index(r), self.delta, cost)
        self.goal[r] = points[pick]
        self.goal_time[r] = time_s
        return self.goal[r]

    def _explorers(self, view: RobotView, views: Group) -> tuple[list[int], np.ndarray]:
        ids: list[int] = []
        positions: list[np.ndarray] = []
        for j in range(len(self.info.team)):
            if j in view.component:
                if j != view.id and self.commit[j] is not None:
                    continue
                ids.append(j)
                positions.append(views[j].position)
            elif j in view.teammates:
                ids.append(j)
                positions.append(np.asarray(view.teammates[j].position))
        return ids, np.array(positions)

