"""Tasks: hearing of new and finished tasks, and allocating them with the GA on the believed team
(members at their positions, absent teammates as their remaining particles)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from robotics_adapter.allocation import (
    AllocationProblem,
    PerformTask,
    ReturnToBase,
    Robot,
)
from robotics_adapter.controller import Group, KnownTask, RobotView
from robotics_adapter.epistemic.atoms import Status, done, present
from robotics_adapter.epistemic.common import PlanLeg
from robotics_adapter.epistemic.travel import GridTravelTimes
from robotics_adapter.methods.proposed.mind import Mind
from robotics_adapter.methods.proposed.plans import (
    assignment_text,
    merge_promises,
    plan_text,
    without_idle_gossip,
)
from robotics_adapter.methods.proposed.steering import believed_gone
from robotics_adapter.plannable import plannable
from robotics_adapter.planning import inflate
from robotics_adapter.tasks import can_staff

if TYPE_CHECKING:
    from robotics_adapter.methods.proposed.controller import EpistemicController

__all__ = ["hear_tasks", "hear_done", "has_open_tasks", "allocate", "note_away", "held_tasks", "plan_legs"]


def hear_tasks(ctrl: EpistemicController, minds: list[Mind], views: list[RobotView]) -> bool:
    """Tasks in the members' views that no member has heard of. A robot alone perceives them
    (``perceive(i, present(tau))``); a connected group shares them at once (``announce``); the whole
    team announces them with everything else (``reset``)."""
    fresh: dict[str, KnownTask] = {}
    for m, view in zip(minds, views, strict=True):
        for task in view.tasks.values():
            if task.name and task.name not in m.tasks:
                fresh[task.name] = task
    if not fresh:
        return False
    global_ = len(minds) == len(ctrl.minds)
    facts = [present(name) for name in sorted(fresh)]
    for m in minds:
        m.tasks.update(fresh)
    if not global_:
        ctrl.knowledge.discover([x.name for x in minds], sorted(fresh))
        action = "perceive" if len(minds) == 1 else "announce"
        ctrl._event(views[0].time_s, minds, action, " & ".join(map(str, facts)))
    return True


def hear_done(ctrl: EpistemicController, minds: list[Mind], views: list[RobotView]) -> bool:
    done_now: set[str] = set()
    for m, view in zip(minds, views, strict=True):
        for task in view.tasks.values():
            if task.completed and task.name not in m.done:
                done_now.add(task.name)
    if not done_now:
        return False
    if len(minds) < len(ctrl.minds):
        facts = [done(t) for t in sorted(done_now)]
        ctrl.knowledge.assign([x.name for x in minds], facts)
        ctrl._event(views[0].time_s, minds, "assign", assignment_text(facts))
    for m in minds:
        m.done |= done_now
        m.plan = [s for s in m.plan if not (isinstance(s, PerformTask) and s.task in m.done)]
        for tau in done_now:
            m.promises.pop(tau, None)
    return True


def has_open_tasks(ctrl: EpistemicController, m: Mind) -> bool:
    return bool(m.open_tasks())


def allocate(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group) -> None:
    leader = minds[0]
    view = group[leader.index]
    robots = []
    for m in minds:
        v = group[m.index]
        speed = float(v.speed_mps * v.speed_factor)
        if speed <= 0:
            continue
        robots.append(Robot(m.name, ctrl.capabilities[m.index], speed=speed,
                            position=(float(v.position[0]), float(v.position[1]))))
    epoch = leader.epoch
    first: dict[str, int] = {}
    if epoch is not None:
        for j in range(leader.n):
            if j in group:
                continue
            b = leader.search_index(j)
            if b is None or believed_gone(ctrl, leader, j):
                continue
            factors = ctrl.info.epistemic.speed_factors
            particles = [tuple(float(x) for x in epoch.particle(j, k - 1)) for k in range(b, leader.nb + 1)]
            first[ctrl.info.names[j]] = b
            robots.append(Robot(ctrl.info.names[j], ctrl.capabilities[j],
                                speed=float(ctrl.top_speeds[j] * factors[b - 1]), particles=particles))
    if not robots or not any(r.connected for r in robots):
        return
    held = held_tasks(ctrl, minds, group)
    kept = {m.name: [s for s in m.plan if isinstance(s, PerformTask) and s.task in held] for m in minds}
    open_tasks = [t for t in leader.open_tasks() if t.name not in held]
    steps: dict[str, tuple[Any, ...]] = {}
    text = "keep: " + ", ".join(sorted(held)) if held else ""
    tasks = plannable(open_tasks, leader.tasks.values())
    open_tasks = [t for t in open_tasks if any(x.id == t.name for x in tasks)]
    if open_tasks:
        blocked = inflate(view.map.occupied, ctrl.info.motion.inflation_m / ctrl.info.grid.cell_m)
        problem = AllocationProblem(robots, tasks, travel_time=GridTravelTimes(ctrl.info.grid, blocked),
                                    allocator=robots[0].id, base=tuple(float(x) for x in ctrl.info.base_xy))
        plan = ctrl.planner(problem, seed=int(round(time_s * 1000)) * 31 + leader.index)
        steps = without_idle_gossip(plan.steps())
        text = plan_text(plan, first, steps) + (f"; {text}" if text else "")
        # only the members hear the plan: each is now promised to its tasks and released from the others
        told = {t.name: {m.name: (time_s, any(isinstance(x, PerformTask) and x.task == t.name
                                              for x in steps.get(m.name, ()))) for m in minds}
                for t in open_tasks}
        for m in minds:
            for tau, word in told.items():
                m.promises.setdefault(tau, {}).update(word)
    local = len(minds) < len(ctrl.minds)
    for m in minds:
        m.plan = kept[m.name] + list(steps.get(m.name, ()))
        m.arrived_at = None
        if not m.plan and 0 < m.factor < 1 and local:
            m.plan = [ReturnToBase()]  # a degraded robot with no work leaves the search to the others
    if local:
        note_away(ctrl, time_s, minds, group)
    ctrl._event(time_s, minds, "allocate", text)


def note_away(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group) -> None:
    """Each member remembers where the others go for their first task, and until when: the time to
    get there at their speed (twice the straight line), the task's duration and a margin."""
    for x in minds:
        task = next((m for m in x.plan if isinstance(m, PerformTask) and m.task in x.tasks), None)
        if task is None:
            continue
        known = x.tasks[task.task]
        view = group[x.index]
        xy = np.asarray(known.position, dtype=float)
        speed = max(view.speed_mps * view.speed_factor, 1e-6)
        until = time_s + 2.0 * float(np.hypot(*(view.position - xy))) / speed + known.duration_s + 10.0
        for m in minds:
            if m is not x:
                m.away[x.index] = (until, xy)


def held_tasks(ctrl: EpistemicController, minds: list[Mind], group: Group) -> set[str]:
    """Open tasks promised in an earlier plan to robots that are not all here: the group keeps those
    promises (the absent ones are on their way) instead of re-planning them without them."""
    leader = minds[0]
    names = {m.name for m in minds}
    promises = merge_promises(minds)
    held = set()
    for task in leader.open_tasks():
        who = {r for r, (_, yes) in promises.get(task.name, {}).items() if yes}
        if not who or who <= names:
            continue
        absent = [ctrl.info.names.index(r) for r in who if r not in names]
        if any(leader.search_index(j) is None or believed_gone(ctrl, leader, j) for j in absent):
            continue  # a promised robot is lost or gone home: re-plan the task
        caps = [ctrl.capabilities[ctrl.info.names.index(r)] for r in who]
        if can_staff(dict(task.requires), caps):
            held.add(task.name)
    return held


def plan_legs(ctrl: EpistemicController, m: Mind, view: RobotView) -> list[PlanLeg]:
    legs = []
    for step in m.plan:
        if isinstance(step, PerformTask) and step.task in m.tasks:
            t = m.tasks[step.task]
            legs.append(PlanLeg(t.position, t.duration_s))
        elif isinstance(step, ReturnToBase):
            legs.append(PlanLeg((float(view.home[0]), float(view.home[1])), 0.0, "return"))
    if m.status == Status.RETURNING and not legs:
        legs.append(PlanLeg((float(view.home[0]), float(view.home[1])), 0.0, "return"))
    return legs
