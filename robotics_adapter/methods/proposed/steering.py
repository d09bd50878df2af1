"""Statuses and commands: what a robot is doing (exploring, gossiping, tasking, meeting, returning,
failed), where it drives, whom it expects at the meeting place, and the frontier it explores."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from del_core.language.syntax import Formula
from robotics_adapter.allocation import Gossip, PerformTask
from robotics_adapter.controller import Command, Group, RobotView
from robotics_adapter.coverage import frontier_goal
from robotics_adapter.epistemic.atoms import Status
from robotics_adapter.epistemic.atoms import status as status_
from robotics_adapter.mapping import frontier_mask
from robotics_adapter.methods.proposed.mind import Mind, believes_in
from robotics_adapter.methods.proposed.plans import (
    assignment_text,
    goal_command,
)
from robotics_adapter.methods.proposed.search import task_site
from robotics_adapter.navigation import retire_goal
from robotics_adapter.tasks import can_staff

if TYPE_CHECKING:
    from robotics_adapter.methods.proposed.controller import EpistemicController

__all__ = ["wanted_status", "crew_coming", "update_statuses", "set_status", "command", "expected", "believed_gone",
           "frontier_cells", "unseen_frontier", "explore"]


def wanted_status(ctrl: EpistemicController, time_s: float, m: Mind, group: Group) -> Status:
    view = group[m.index]
    if m.factor <= 0:
        return Status.FAILED
    while m.plan:
        step = m.plan[0]
        if isinstance(step, Gossip):
            j = ctrl.info.names.index(step.robot)
            if j in group or m.search_index(j) is None:
                m.plan.pop(0)
                continue
            return Status.GOSSIPING
        if isinstance(step, PerformTask):
            if step.task in m.done:
                m.plan.pop(0)
                continue
            task = m.tasks[step.task]
            here = np.hypot(*(view.position - np.asarray(task.position))) <= ctrl.info.task_radius_m
            if here and (m.arrived_at is None or m.arrived_at[0] != step.task):
                m.arrived_at = (step.task, time_s)
            since = m.arrived_at[1] if m.arrived_at is not None and m.arrived_at[0] == step.task else time_s
            if time_s - since > ctrl.wait_limit_s and not crew_coming(ctrl, m, step.task, group) \
                    and not crew_here(ctrl, m, step.task, group):
                m.plan.pop(0)
                m.arrived_at = None
                continue
            return Status.TASKING
        return Status.RETURNING
    if ctrl.info.all_tasks_done(len(m.done)):  # every task there is is done: nothing left to look for
        return Status.RETURNING
    if len(group) == len(ctrl.minds):  # everyone here
        unfinished = frontier_cells(ctrl, m, view).any() or bool(m.open_tasks())
        if not unfinished:
            return Status.RETURNING
        home = all(np.hypot(*(v.position - v.home)) <= ctrl.info.base_radius_m for v in group.values())
        if m.status == Status.RETURNING and not home:
            return Status.RETURNING  # on the way home (the team meets there); once all are home, go on
        return Status.EXPLORING
    if m.status == Status.RETURNING:
        return Status.RETURNING
    epoch = m.epoch
    if epoch is not None and epoch.meeting is not None and not m.fallback:
        # a degraded robot does not trail its particle to the meeting place: it goes home, the one
        # place everybody ends at, where its slowness costs the mission least
        return Status.RETURNING if 0 < m.factor < 1 else Status.MEETING
    return Status.EXPLORING


def crew_here(ctrl: EpistemicController, m: Mind, task: str, group: Group) -> bool:
    """Whether the members of the group at ``task`` for it can staff it (then it is under way: the last
    of the crew may have just arrived as the first one's wait ran out)."""
    spot = np.asarray(m.tasks[task].position)
    here = [ctrl.capabilities[x.index] for x in (ctrl.minds[k] for k in group)
            if x.plan and isinstance(x.plan[0], PerformTask) and x.plan[0].task == task
            and float(np.hypot(*(group[x.index].position - spot))) <= ctrl.info.task_radius_m]
    return can_staff(dict(m.tasks[task].requires), here)


def crew_coming(ctrl: EpistemicController, m: Mind, task: str, group: Group) -> bool:
    """Whether a member of the group is still on its way to ``task`` (then there is no giving up)."""
    spot = np.asarray(m.tasks[task].position)
    return any(x is not m and x.plan and isinstance(x.plan[0], PerformTask) and x.plan[0].task == task
               and float(np.hypot(*(group[x.index].position - spot))) > ctrl.info.task_radius_m
               for x in (ctrl.minds[k] for k in group))


def update_statuses(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group,
                    log: bool = True) -> None:
    for m in minds:
        status = wanted_status(ctrl, time_s, m, group)
        if status == m.status:
            continue
        if log:
            set_status(ctrl, time_s, m, minds, status)
        else:  # the reset that follows announces it to everyone
            m.status = status


def set_status(ctrl: EpistemicController, time_s: float, m: Mind, minds: list[Mind], status: Status) -> None:
    """A new status, seen by the robot's connected group (they are in contact)."""
    m.status = status
    facts: list[Formula] = [status_(m.name, status)]
    names = [x.name for x in minds]
    ctrl.knowledge.assign(names, facts)
    for x in minds:
        if x is not m:
            x.heard[m.index] = (time_s, status)
    ctrl._event(time_s, minds, "assign", assignment_text(facts))


def command(ctrl: EpistemicController, time_s: float, m: Mind, group: Group) -> Command:
    view = group[m.index]
    home = (float(view.home[0]), float(view.home[1]))
    if m.status == Status.FAILED:
        return Command()
    if m.plan:
        step = m.plan[0]
        if isinstance(step, Gossip) and m.epoch is not None:
            j = ctrl.info.names.index(step.robot)
            away = task_site(ctrl, time_s, m, j)
            if away is not None:
                return goal_command(away)
            b = m.search_index(j)
            if b is not None:
                return goal_command(m.epoch.particle(j, b - 1))
        elif isinstance(step, PerformTask):
            return Command(goal=m.tasks[step.task].position)
        return Command(goal=home)
    if m.status == Status.RETURNING:
        return Command(goal=home)
    if len(group) == len(ctrl.minds) or m.epoch is None:
        m.steering = True  # connected to everyone, an explorer is where its particles start
        goal = explore(ctrl, time_s, m, group)
        return goal_command(goal) if goal is not None else Command(goal=home)
    epoch = m.epoch
    if epoch.meeting is not None and not m.fallback:
        distance = float(np.hypot(*(view.position - epoch.meeting)))
        speed = max(view.speed_mps * view.speed_factor, 1e-6)
        wait = ctrl.info.epistemic.meeting_wait_s
        if m.meeting_since is None:  # the wait: time to get there (twice the straight line), then wait_s
            m.meeting_since = time_s + 2.0 * distance / speed
        if distance <= max(2.0, ctrl.info.comms_range_m / 2):
            m.meeting_since = min(m.meeting_since, time_s)
        if time_s - m.meeting_since > wait or not expected(ctrl, m, group):  # (nobody to wait for)
            m.fallback = True
    if m.fallback:  # nobody more is coming: the group covers what nobody is believed to have seen,
        # then goes home; a robot alone goes straight home, where the whole team meets in the end and
        # shares its map (alone, it would cover what the others it never met have seen)
        goal = explore(ctrl, time_s, m, group, unseen_frontier(ctrl, m, view, group)) \
            if len(group) > 1 else None
        if goal is None:
            set_status(ctrl, time_s, m, [ctrl.minds[k] for k in sorted(group)], Status.RETURNING)
            return Command(goal=home)
        return goal_command(goal)
    if epoch.meeting is not None:  # straight there on its own map: its particle may be stuck on the way
        return goal_command(epoch.meeting)
    m.steering = True
    return goal_command(epoch.particle(m.index, (m.track or 1) - 1))


def expected(ctrl: EpistemicController, m: Mind, group: Group) -> list[str]:
    """The teammates outside the group that this robot believes will come to the meeting place:
    neither believed to be returning home or failed nor believed slowed (on a particle b > 1: a
    slowed robot goes home instead, see ``_wanted_status``). A lost teammate is expected: it was away
    from its particles (on a task or a gossip), and it comes to the meeting place the common belief
    names like everybody else."""
    out = []
    for j in range(m.n):
        name = ctrl.info.names[j]
        if j in group or believed_gone(ctrl, m, j):
            continue
        b = m.search_index(j)
        if b is not None and b > 1:
            continue
        out.append(name)
    return out


def believed_gone(ctrl: EpistemicController, m: Mind, j: int) -> bool:
    """Whether ``m`` believes teammate j has gone home or failed (so it neither waits for it nor
    plans with it)."""
    name = ctrl.info.names[j]
    return m.believes(believes_in(m.name, name, (Status.RETURNING, Status.FAILED)))


def frontier_cells(ctrl: EpistemicController, m: Mind, view: RobotView) -> np.ndarray:
    return view.map.frontiers() & ~m.dead


def unseen_frontier(ctrl: EpistemicController, m: Mind, view: RobotView, group: Group) -> np.ndarray:
    """The frontier of what the group has seen plus what ``m`` believes the teammates outside it have:
    the predicted scans along the route of each teammate believed to be exploring or meeting, up to the
    particle ``m`` believes it is on, its search index (robots on a task or a gossip, lost, gone home or
    failed are not where their particles are)."""
    epoch = m.epoch
    assert epoch is not None
    seen = np.zeros(ctrl.info.grid.shape, dtype=bool)
    for j in range(m.n):
        if j in group:
            continue
        name, b = ctrl.info.names[j], m.search_index(j)
        if b is None or not m.believes(believes_in(m.name, name, (Status.EXPLORING, Status.MEETING))):
            continue
        seen |= epoch.seen_by(j, b - 1)
    own = view.map
    return frontier_mask(own.free | (seen & epoch.map.free), own.unknown & ~seen) & ~m.dead


def explore(ctrl: EpistemicController, time_s: float, m: Mind, group: Group,
            frontier: np.ndarray | None = None) -> np.ndarray | None:
    """A frontier goal on the (group-merged) map among the group's explorers (weighted Voronoi);
    ``frontier`` replaces the map's own."""
    view = group[m.index]
    grid = ctrl.info.grid
    goal = retire_goal(grid, m.goal, view.nav_status, m.dead, nav_goal=view.nav_goal)
    frontier = frontier_cells(ctrl, m, view) if frontier is None else frontier
    if goal is not None and frontier[grid.to_cell(goal)] and \
            time_s - m.goal_time < ctrl.info.epistemic.reassign_s:
        return goal
    cells = np.argwhere(frontier)
    if len(cells) == 0:
        m.goal = None
        return None
    points = grid.centers(cells[:, 0], cells[:, 1])
    explorers = [k for k in sorted(group) if k == m.index or
                 (not ctrl.minds[k].plan and ctrl.minds[k].status == Status.EXPLORING)]
    positions = np.array([group[k].position for k in explorers])
    # psi_j by capability: the type's weight, over the speed the group sees (a slowed robot gets less)
    factors = np.array([max(group[k].speed_factor, 1e-3) for k in explorers])
    weights = ctrl.weights[explorers] / factors
    pick = frontier_goal(points, positions, weights, explorers.index(m.index), ctrl.delta)
    m.goal = points[pick] if pick is not None else None
    m.goal_time = time_s
    return m.goal
