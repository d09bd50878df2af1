"""The paper's proposed method: robots that reason with del_core while disconnected.

Each robot has a :class:`Mind`: its own epistemic state (a factored del_core model,
:class:`~robotics_adapter.epistemic.grounding.EpistemicState`), its search indices over its teammates'
particles, its plan, and the common-belief epoch it took part in. The controller hands a mind only the
views of its connected group, so nothing outside the group can leak into a decision.

One step for a connected group S:

* **Global link** (S is the whole team): the dispositions are announced to all (``reset``: every
  component rebuilt as common knowledge), search indices go back to 1, and the snapshot for the next
  epoch is kept. Exploration uses the merged map and true positions; with no frontier and no open task
  the robots go home.
* **Contact lost**: the epoch is built from the last global snapshot (:class:`CommonEpoch`) and every
  robot applies ``lose_contact`` (each teammate may now be on any of its particles).
* **Local meeting** (S changed): the members announce their statuses, tracks and tasks
  (``announce(S, Omega)``, relayed changes by group ``assign``), reset their search indices for the
  members, and re-run the allocator.
* **Perception**: a new task is ``perceive(i, present(tau))`` and triggers an allocation; a teammate
  not found at its particle (within ``comms.range_m - perception_margin_m`` of it, no link) is
  ``perceive(i, ~track(j, b))`` and the search moves to particle b + 1; after the last, j is lost.
* **Faults**: a robot whose speed factor drops to f tracks its most likely particle it can follow,
  ``min{b : f_b <= f}`` (``assign(i, track(i, b))``); at zero speed it is ``failed``.
* **Allocation**: the group's lowest-index member runs :func:`~robotics_adapter.allocation.allocate_auto` on
  what it believes: members at their positions, disconnected teammates as their remaining particles, in
  order, travel times from shortest paths on its own map. Every member follows the announced plan
  (gossip: intercept the sought robot's particles in order; task: go there and stay until done).
* **Otherwise** a disconnected robot tracks its empathy particle, which follows the common belief.
* **Meeting**: once the common map has no frontier, a robot drives straight to the meeting place (a
  slowed one goes home), waits for the teammates it expects there, and when none is left to come its
  group covers what nobody is believed to have seen and goes home; a robot alone goes home.

Decisions read the epistemic state by formulas (``K[i] ~track(j, b)``, ``B[i] track(j, b)``); the
search index is the least b that i does not know to be wrong.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotics_adapter.allocation import (
    Allocation,
    AllocationProblem,
    Gossip,
    PerformTask,
    ReturnToBase,
    Robot,
    Task,
    allocate_auto,
)
from robotics_adapter.controller import (
    Command,
    Controller,
    Event,
    Group,
    KnownTask,
    MissionInfo,
    MissionLog,
    Overlay,
    RobotView,
)
from robotics_adapter.coverage import frontier_goal
from robotics_adapter.epistemic.common import CommonEpoch, PlanLeg
from robotics_adapter.epistemic.readings import MissionKnowledge
from robotics_adapter.epistemic.travel import GridTravelTimes
from robotics_adapter.epistemic.truth import TruthRecord
from robotics_adapter.mapping import frontier_mask
from robotics_adapter.navigation import retire_goal
from robotics_adapter.planning import inflate
from robotics_adapter.tasks import can_staff

__all__ = ["EpistemicController", "Mind", "PlanStep"]


@dataclass(frozen=True, slots=True)
class PlanStep:
    """One step of a robot's plan: ``gossip`` a robot, do a ``task`` (by its name), or ``return`` home."""

    kind: str
    target: str = ""


class Mind:
    """Robot ``index``'s own beliefs and intentions (see the module docstring)."""

    def __init__(self, index: int, info: MissionInfo, knowledge: MissionKnowledge) -> None:
        self.index = index
        self.info = info
        self.name = info.names[index]
        self.n = len(info.names)
        self.nb = info.epistemic.particles
        self.knowledge = knowledge
        self.status = "exploring"
        self.track: int | None = 1     # the particle this robot steers by when it explores apart
        self.on_track: int | None = 1  # the truth of track(self, b): steering by b and within the margin of it
        self.steering = True           # whether it explores by its own particle (or, all connected, explores)
        self.factor = 1.0
        self.plan: list[PlanStep] = []
        self.epoch: CommonEpoch | None = None
        self.group: tuple[int, ...] = ()
        self.tasks: dict[str, KnownTask] = {}   # tasks this robot has heard of, by name
        self.done: set[str] = set()
        self.heard: dict[int, tuple[float, str]] = {}  # teammate -> (time, status) learned at a meeting
        self.met_track: dict[int, int | None] = {}     # teammate -> the particle it announced at the meeting
        # teammate -> (until when, where): it left a meeting with a task to do there, so until then it is
        # looked for at the task, not at its particle (the plan overrides the particle)
        self.away: dict[int, tuple[float, np.ndarray]] = {}
        # task -> robot -> (when it was told, whether it was told to do the task): its latest word
        self.promises: dict[str, dict[str, tuple[float, bool]]] = {}
        self.arrived_at: tuple[str, float] | None = None  # (task, when this robot reached it)
        self.meeting_since: float | None = None
        self.fallback = False  # gave up waiting at the meeting place
        self.goal: np.ndarray | None = None
        self.goal_time = -np.inf
        self.dead = np.zeros(info.grid.shape, dtype=bool)

    # -- asking the epistemic state ---------------------------------------------------------------
    def believes(self, formula: Any) -> bool:
        """Whether ``formula`` holds in this robot's state now (decisions ask beliefs, ``B``, which
        both readings share)."""
        return self.knowledge.holds(self.name, formula)

    def search_index(self, j: int) -> int | None:
        """The most plausible particle (1-based) of teammate j that this robot does not believe to be
        wrong: the least b with ``~B[i] ~track(j, b)``; None when it believes j is on none (lost)."""
        me, other = self.name, self.info.names[j]
        for b in range(1, self.nb + 1):
            if not self.believes(f"B[{me}] ~track({other}, {b})"):
                return b
        return None

    def open_tasks(self) -> list[KnownTask]:
        return [t for name, t in sorted(self.tasks.items(), key=lambda kv: int(kv[0][3:]))
                if name not in self.done]


class EpistemicController(Controller):
    """``--method proposed``: belief and empathy particles, perceive/announce, gossip, the GA in the loop.

    Parameters
    ----------
    delta
        The Voronoi penalty ``Delta`` (metres) for frontier points outside a robot's cell.
    wait_limit_s
        How long a robot waits at a task for its partners before it gives the step up.
    """

    name = "proposed"

    def __init__(self, delta: float = 25.0, wait_limit_s: float = 60.0) -> None:
        self.delta = delta
        self.wait_limit_s = wait_limit_s

    def reset(self, info: MissionInfo) -> None:
        self.info = info
        self.knowledge = MissionKnowledge(info.epistemic.knowledge, info.names, info.epistemic.particles)
        self.minds = [Mind(i, info, self.knowledge) for i in range(len(info.team))]
        self.truth = TruthRecord(info.names)
        self.events: list[Event] = []
        self._snapshot: tuple[float, np.ndarray, np.ndarray, np.ndarray, list[list[PlanLeg]]] | None = None
        self._epochs: dict[float, CommonEpoch] = {}
        self._orphans: frozenset[str] = frozenset()  # open tasks no plan held, last re-planned for
        self.weights = np.array([info.robot_types[t].coverage_weight for t in info.team], dtype=float)
        self.top_speeds = np.array([info.robot_types[t].speed_mps for t in info.team], dtype=float)
        self.capabilities = [frozenset(info.robot_types[t].capabilities) for t in info.team]
        self._perceive_radius = max(info.comms_range_m - info.epistemic.perception_margin_m, 0.0) \
            if np.isfinite(info.comms_range_m) else np.inf
        for m in self.minds:
            self.truth.note(0.0, m.name, m.status, m.on_track)

    def log(self) -> MissionLog:
        return MissionLog(events=self.events, beliefs=self.knowledge.history, truth=self.truth)

    def overlay(self) -> Overlay:
        epoch = next((m.epoch for m in self.minds if m.epoch is not None), None)
        lines = []
        for m in self.minds:
            if m.epoch is None:
                lines.append(f"{m.name} {m.status:<9} all connected")
                continue
            parts = []
            for j in range(m.n):
                if j == m.index:
                    continue
                b = m.search_index(j)
                parts.append(f"{self.info.names[j]} at p{b}" if b is not None else f"{self.info.names[j]} lost")
            own = f"on p{m.track}" if m.track is not None else "stopped"
            lines.append(f"{m.name} {m.status:<9} {own}; believes " + ", ".join(parts))
        return Overlay(particles=epoch.particles() if epoch is not None else None,
                       meeting=None if epoch is None or epoch.meeting is None else epoch.meeting.copy(),
                       statuses=tuple(m.status for m in self.minds), beliefs=tuple(lines))

    # -- bookkeeping ------------------------------------------------------------------------------
    def _event(self, time_s: float, minds: list[Mind], action: str, text: str = "") -> None:
        self.events.append(Event(time_s, tuple(m.name for m in minds), action, text))
        self.knowledge.record(time_s)

    # -- the step ---------------------------------------------------------------------------------
    def decide(self, time_s: float, group: Group) -> Mapping[int, Command]:
        members = tuple(sorted(group))
        minds = [self.minds[m] for m in members]
        for mind in minds:
            self._faults(time_s, mind, group[mind.index])
        if len(minds) > 1:  # the group shares which frontier goals proved unreachable or were visited
            dead = np.logical_or.reduce([m.dead for m in minds])
            for mind in minds:
                mind.dead = dead.copy()
        if len(members) == len(self.minds):
            self._global(time_s, minds, group)
        else:
            self._local(time_s, minds, group)
        for mind in minds:
            mind.group = members
        commands = {}
        for m in minds:
            m.steering = False
            commands[m.index] = self._command(time_s, m, group)
        for m in minds:
            self.truth.note(time_s, m.name, m.status, m.on_track)
        return commands

    def _faults(self, time_s: float, mind: Mind, view: RobotView) -> None:
        if view.speed_factor == mind.factor:
            return
        mind.factor = view.speed_factor
        factors = self.info.epistemic.speed_factors
        feasible = [b + 1 for b, f in enumerate(factors) if f <= mind.factor + 1e-9]
        mind.track = feasible[0] if feasible and mind.factor > 0 else None
        if mind.factor <= 0:
            mind.plan = []

    def _refresh_tracks(self, time_s: float, minds: list[Mind], group: Group) -> None:
        """The truth of ``track``: a robot is on particle b while it steers by b and is within the
        perception margin of it (connected to everyone, the particles are the robots themselves). The
        group sees a member's change."""
        epoch = minds[0].epoch
        margin = self.info.epistemic.perception_margin_m
        for m in minds:
            on = m.track
            if on is not None and epoch is not None:
                gap = float(np.hypot(*(group[m.index].position - epoch.particle(m.index, on - 1))))
                on = on if m.steering and gap <= margin else None
            if on != m.on_track:
                self._set_on_track(time_s, m, on, minds)

    def _set_on_track(self, time_s: float, m: Mind, on: int | None, witnesses: list[Mind]) -> None:
        m.on_track = on
        facts = [f"track({m.name}, {on})"] if on is not None else [f"~track({m.name}, {b})" for b in range(1, m.nb + 1)]
        self.knowledge.assign([x.name for x in witnesses], facts)
        self._event(time_s, witnesses, "assign", _assignment_text(facts))
        self.truth.note(time_s, m.name, m.status, m.on_track)

    # -- globally connected -----------------------------------------------------------------------
    def _global(self, time_s: float, minds: list[Mind], group: Group) -> None:
        views = [group[m.index] for m in minds]
        changed = any(m.epoch is not None or not m.group for m in minds)
        new_tasks = self._hear_tasks(minds, views)
        done = self._hear_done(minds, views)
        for m in minds:
            m.epoch = None
            m.meeting_since = None
            m.fallback = False
        self._refresh_tracks(time_s, minds, group)
        planned = {s.target for m in minds for s in m.plan if s.kind == "task"}
        orphans = frozenset(t.name for t in minds[0].open_tasks() if t.name not in planned)  # e.g. given up
        orphaned = bool(orphans) and orphans != self._orphans  # (once per set: some may be unstaffable)
        self._orphans = orphans
        if new_tasks or done or changed or orphaned:
            if self._open(minds[0]) and (new_tasks or changed or orphaned):
                self._allocate(time_s, minds, group)
            self._update_statuses(time_s, minds, group, log=False)
            self._reset(time_s, minds)
        else:
            before = [m.status for m in minds]
            self._update_statuses(time_s, minds, group, log=False)
            if [m.status for m in minds] != before:
                self._reset(time_s, minds)
        positions = np.array([v.position for v in views])
        speeds = np.array([v.speed_mps * v.speed_factor for v in views])
        plans = [self._legs(m, group[m.index]) for m in minds]
        self._snapshot = (time_s, positions, speeds, np.array(views[0].map.log_odds), plans)

    def _reset(self, time_s: float, minds: list[Mind]) -> None:
        statuses = {m.name: m.status for m in minds}
        tracks = {m.name: (1 if m.status != "failed" else None) for m in minds}
        for m in minds:
            m.track = m.on_track = tracks[m.name]
        present = sorted(minds[0].tasks)
        done = sorted(minds[0].done)
        self.knowledge.reset(statuses, tracks, present, done)
        omega = [f"status({n}, {s})" for n, s in statuses.items()]
        omega += [f"present({t})" for t in present] + [f"done({t})" for t in done]
        self._event(time_s, minds, "reset", " & ".join(omega))

    # -- disconnected from someone ----------------------------------------------------------------
    def _local(self, time_s: float, minds: list[Mind], group: Group) -> None:
        for m in minds:
            if m.epoch is None:
                self._lose_contact(time_s, m)
        epoch = minds[0].epoch
        assert epoch is not None
        epoch.advance_to(time_s)
        members = tuple(m.index for m in minds)
        views = [group[m.index] for m in minds]
        self._part(time_s, minds, members)
        self._refresh_tracks(time_s, minds, group)
        met = len(minds) > 1 and any(m.group != members for m in minds)
        news = met and self._news(minds)
        if met:
            self._meet(time_s, minds, group)
        new = self._hear_tasks(minds, views)
        done = self._hear_done(minds, views)
        lost_someone = False
        for m in minds:
            lost_someone |= self._search(time_s, m, group)
        if (new or news or lost_someone) and self._open(minds[0]):
            self._allocate(time_s, minds, group)
        elif done:
            for m in minds:
                m.plan = [s for s in m.plan if not (s.kind == "task" and s.target in m.done)]
        self._update_statuses(time_s, minds, group)

    def _lose_contact(self, time_s: float, m: Mind) -> None:
        assert self._snapshot is not None, "robots start connected: a global snapshot exists"
        t0, positions, speeds, log_odds, plans = self._snapshot
        epoch = self._epochs.get(t0)
        if epoch is None:
            epoch = CommonEpoch.from_snapshot(self.info, t0, positions, speeds, log_odds, plans)
            self._epochs = {t0: epoch}
        m.epoch = epoch
        m.fallback = False
        m.meeting_since = None
        m.heard = {}
        m.met_track = {}
        self.knowledge.lose_contact()
        self._event(time_s, [m], "lose_contact", f"~K[{m.name}] track(j, b) for every teammate j")

    def _news(self, minds: list[Mind]) -> bool:
        """Whether a meeting brings the group something to re-plan for: a task or a finished task that
        some member has not heard of, or a member that another member was sent to gossip."""
        tasks = set().union(*(m.tasks for m in minds))
        done = set().union(*(m.done for m in minds))
        names = {m.name for m in minds}
        return any(set(m.tasks) != tasks or m.done != done for m in minds) or any(
            s.kind == "gossip" and s.target in names for m in minds for s in m.plan)

    def _part(self, time_s: float, minds: list[Mind], members: tuple[int, ...]) -> None:
        """Teammates of the last local group that are out of reach now: the members who were with them
        lose sight of them, from the particle each steered by at the meeting (it may have changed since)."""
        watchers: dict[tuple[tuple[int, ...], tuple[tuple[str, int], ...]], list[Mind]] = {}
        for m in minds:
            gone = [j for j in m.group if j not in members and j != m.index and len(m.group) < m.n]
            first = {self.info.names[j]: m.met_track.get(j) for j in gone}
            known = tuple(sorted((name, b) for name, b in first.items() if b is not None))
            if known:
                watchers.setdefault((m.group, known), []).append(m)
        for (_, known), who in watchers.items():
            gone_first = dict(known)
            self.knowledge.part([w.name for w in who], gone_first)
            names = ",".join(w.name for w in who)
            self._event(time_s, who, "lose_contact", " & ".join(f"~K[{names}] track({n}, {b})"
                                                                 for n, b in known))

    def _meet(self, time_s: float, minds: list[Mind], group: Group) -> None:
        names = [m.name for m in minds]
        facts: list[str] = []
        for m in minds:
            facts.append(f"status({m.name}, {m.status})")
            facts += [f"track({m.name}, {m.on_track})"] if m.on_track is not None else \
                [f"~track({m.name}, {b})" for b in range(1, m.nb + 1)]
        tasks: dict[str, KnownTask] = {}
        done: set[str] = set()
        heard: dict[int, tuple[float, str]] = {}
        for m in minds:
            tasks.update(m.tasks)
            done |= m.done
            for j, (t, s) in m.heard.items():
                if j not in group and (j not in heard or t > heard[j][0]):
                    heard[j] = (t, s)
        facts += [f"present({t})" for t in sorted(tasks)] + [f"done({t})" for t in sorted(done)]
        rumours = [f"status({self.info.names[j]}, {s})" for j, (_, s) in sorted(heard.items())]
        rumours += self._misses(minds, group)
        promises = _merge_promises(minds)
        away: dict[int, tuple[float, np.ndarray]] = {}  # where absent teammates are working, relayed
        for m in minds:
            for j, (until, xy) in m.away.items():
                if j not in group and (j not in away or until > away[j][0]):
                    away[j] = (until, xy)
        for m in minds:
            m.away.update(away)
            m.promises = {tau: dict(who) for tau, who in promises.items()}
            m.tasks.update(tasks)
            m.done |= done
            m.heard.update(heard)
            for other in minds:
                if other is not m:
                    m.heard[other.index] = (time_s, other.status)
                    m.met_track[other.index] = other.track
        self.knowledge.meet(names, facts, rumours)
        self._event(time_s, minds, "announce", " & ".join(facts + rumours))

    def _misses(self, minds: list[Mind], group: Group) -> list[str]:
        """What the members know of where absent teammates are not, shared: every particle before the
        furthest search index of any member (``~track(j, b)``; all of them for a teammate one lost)."""
        facts = []
        for j in range(self.minds[0].n):
            if j in group:
                continue
            indices = [m.search_index(j) for m in minds]
            furthest = max(self.minds[0].nb + 1 if b is None else b for b in indices)
            if any(b != furthest for b in indices):
                facts += [f"~track({self.info.names[j]}, {b})" for b in range(1, furthest)]
        return facts

    def _search(self, time_s: float, m: Mind, group: Group) -> bool:
        """Look for teammates at their particles; return whether one turned out lost."""
        epoch = m.epoch
        view = group[m.index]
        if epoch is None or m.status == "failed":
            return False
        lost = False
        for j in range(m.n):
            if j in group:
                m.away.pop(j, None)
                continue
            b = m.search_index(j)
            if b is None:
                continue
            away = self._away(time_s, m, j)
            if away is not None:  # on its task: look there, and only there
                if float(np.hypot(*(view.position - away))) <= self._perceive_radius:
                    m.away.pop(j)  # not at its task: back to its particles
                    lost |= any(s.kind == "gossip" and s.target == self.info.names[j] for s in m.plan)
                continue
            p = epoch.particle(j, b - 1)
            if float(np.hypot(*(view.position - p))) <= self._perceive_radius:
                fact = f"~track({self.info.names[j]}, {b})"
                sought = self.minds[j]
                if sought.on_track == b:  # out of range of m, so more than the margin from its particle
                    self._set_on_track(time_s, sought, None, [sought])
                self.knowledge.perceive(m.name, fact)
                self._event(time_s, [m], "perceive", fact)
                if m.search_index(j) is None:
                    lost = True
                elif any(s.kind == "gossip" and s.target == self.info.names[j] for s in m.plan):
                    lost = True  # re-plan with the next particle
        return lost

    def _away(self, time_s: float, m: Mind, j: int) -> np.ndarray | None:
        """Where teammate j is believed to be because of the plan it left a meeting with (None: at its
        particles): until its task is known done or the time it needs has passed."""
        found = m.away.get(j)
        if found is None:
            return None
        until, xy = found
        if time_s > until:
            m.away.pop(j)
            return None
        return xy

    # -- tasks ------------------------------------------------------------------------------------
    def _hear_tasks(self, minds: list[Mind], views: list[RobotView]) -> bool:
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
        global_ = len(minds) == len(self.minds)
        facts = [f"present({name})" for name in sorted(fresh)]
        for m in minds:
            m.tasks.update(fresh)
        if not global_:
            self.knowledge.discover([x.name for x in minds], sorted(fresh))
            action = "perceive" if len(minds) == 1 else "announce"
            self._event(views[0].time_s, minds, action, " & ".join(facts))
        return True

    def _hear_done(self, minds: list[Mind], views: list[RobotView]) -> bool:
        done_now: set[str] = set()
        for m, view in zip(minds, views, strict=True):
            for task in view.tasks.values():
                if task.completed and task.name not in m.done:
                    done_now.add(task.name)
        if not done_now:
            return False
        if len(minds) < len(self.minds):
            facts = [f"done({t})" for t in sorted(done_now)]
            self.knowledge.assign([x.name for x in minds], facts)
            self._event(views[0].time_s, minds, "assign", _assignment_text(facts))
        for m in minds:
            m.done |= done_now
            m.plan = [s for s in m.plan if not (s.kind == "task" and s.target in m.done)]
            for tau in done_now:
                m.promises.pop(tau, None)
        return True

    def _open(self, m: Mind) -> bool:
        return bool(m.open_tasks())

    def _allocate(self, time_s: float, minds: list[Mind], group: Group) -> None:
        leader = minds[0]
        view = group[leader.index]
        robots = []
        for m in minds:
            v = group[m.index]
            speed = float(v.speed_mps * v.speed_factor)
            if speed <= 0:
                continue
            robots.append(Robot(m.name, self.capabilities[m.index], speed=speed,
                                position=(float(v.position[0]), float(v.position[1]))))
        epoch = leader.epoch
        first: dict[str, int] = {}
        if epoch is not None:
            for j in range(leader.n):
                if j in group:
                    continue
                b = leader.search_index(j)
                if b is None or self._believed_gone(leader, j):
                    continue
                factors = self.info.epistemic.speed_factors
                particles = [tuple(float(x) for x in epoch.particle(j, k - 1)) for k in range(b, leader.nb + 1)]
                first[self.info.names[j]] = b
                robots.append(Robot(self.info.names[j], self.capabilities[j],
                                    speed=float(self.top_speeds[j] * factors[b - 1]), particles=particles))
        if not robots or not any(r.connected for r in robots):
            return
        held = self._held(minds, group)
        kept = {m.name: [s for s in m.plan if s.kind == "task" and s.target in held] for m in minds}
        open_tasks = [t for t in leader.open_tasks() if t.name not in held]
        steps: dict[str, tuple[Any, ...]] = {}
        text = "keep: " + ", ".join(sorted(held)) if held else ""
        if open_tasks:
            tasks = [Task(t.name, t.position, dict(t.requires), duration=t.duration_s) for t in open_tasks]
            blocked = inflate(view.map.occupied, self.info.motion.inflation_m / self.info.grid.cell_m)
            problem = AllocationProblem(robots, tasks, travel_time=GridTravelTimes(self.info.grid, blocked),
                                        allocator=robots[0].id, base=tuple(float(x) for x in self.info.base_xy))
            plan = allocate_auto(problem, seed=int(round(time_s * 1000)) * 31 + leader.index)
            steps = _without_idle_gossip(plan.steps())
            text = _plan_text(plan, first, steps) + (f"; {text}" if text else "")
            # only the members hear the plan: each is now promised to its tasks and released from the others
            told = {t.name: {m.name: (time_s, any(isinstance(x, PerformTask) and x.task == t.name
                                                  for x in steps.get(m.name, ()))) for m in minds}
                    for t in open_tasks}
            for m in minds:
                for tau, word in told.items():
                    m.promises.setdefault(tau, {}).update(word)
        local = len(minds) < len(self.minds)
        for m in minds:
            m.plan = kept[m.name] + [_plan_step(s) for s in steps.get(m.name, ())]
            m.arrived_at = None
            if not m.plan and 0 < m.factor < 1 and local:
                m.plan = [PlanStep("return")]  # a degraded robot with no work leaves the search to the others
        if local:
            self._note_away(time_s, minds, group)
        self._event(time_s, minds, "allocate", text)

    def _note_away(self, time_s: float, minds: list[Mind], group: Group) -> None:
        """Each member remembers where the others go for their first task, and until when: the time to
        get there at their speed (twice the straight line), the task's duration and a margin."""
        for x in minds:
            task = next((m for m in x.plan if m.kind == "task" and m.target in x.tasks), None)
            if task is None:
                continue
            known = x.tasks[task.target]
            view = group[x.index]
            xy = np.asarray(known.position, dtype=float)
            speed = max(view.speed_mps * view.speed_factor, 1e-6)
            until = time_s + 2.0 * float(np.hypot(*(view.position - xy))) / speed + known.duration_s + 10.0
            for m in minds:
                if m is not x:
                    m.away[x.index] = (until, xy)

    def _held(self, minds: list[Mind], group: Group) -> set[str]:
        """Open tasks promised in an earlier plan to robots that are not all here: the group keeps those
        promises (the absent ones are on their way) instead of re-planning them without them."""
        leader = minds[0]
        names = {m.name for m in minds}
        promises = _merge_promises(minds)
        held = set()
        for task in leader.open_tasks():
            who = {r for r, (_, yes) in promises.get(task.name, {}).items() if yes}
            if not who or who <= names:
                continue
            absent = [self.info.names.index(r) for r in who if r not in names]
            if any(leader.search_index(j) is None or self._believed_gone(leader, j) for j in absent):
                continue  # a promised robot is lost or gone home: re-plan the task
            caps = [self.capabilities[self.info.names.index(r)] for r in who]
            if can_staff(dict(task.requires), caps):
                held.add(task.name)
        return held

    def _legs(self, m: Mind, view: RobotView) -> list[PlanLeg]:
        legs = []
        for step in m.plan:
            if step.kind == "task" and step.target in m.tasks:
                t = m.tasks[step.target]
                legs.append(PlanLeg(t.position, t.duration_s))
            elif step.kind == "return":
                legs.append(PlanLeg((float(view.home[0]), float(view.home[1])), 0.0, "return"))
        if m.status == "returning" and not legs:
            legs.append(PlanLeg((float(view.home[0]), float(view.home[1])), 0.0, "return"))
        return legs

    # -- statuses and commands --------------------------------------------------------------------
    def _wanted_status(self, time_s: float, m: Mind, group: Group) -> str:
        view = group[m.index]
        if m.factor <= 0:
            return "failed"
        while m.plan:
            step = m.plan[0]
            if step.kind == "gossip":
                j = self.info.names.index(step.target)
                if j in group or m.search_index(j) is None:
                    m.plan.pop(0)
                    continue
                return "gossiping"
            if step.kind == "task":
                if step.target in m.done:
                    m.plan.pop(0)
                    continue
                task = m.tasks[step.target]
                here = np.hypot(*(view.position - np.asarray(task.position))) <= self.info.task_radius_m
                if here and (m.arrived_at is None or m.arrived_at[0] != step.target):
                    m.arrived_at = (step.target, time_s)
                since = m.arrived_at[1] if m.arrived_at is not None and m.arrived_at[0] == step.target else time_s
                if time_s - since > self.wait_limit_s and not self._crew_coming(m, step.target, group):
                    m.plan.pop(0)
                    m.arrived_at = None
                    continue
                return "tasking"
            return "returning"
        if len(group) == len(self.minds):  # everyone here
            unfinished = self._frontier_cells(m, view).any() or bool(m.open_tasks())
            if not unfinished:
                return "returning"
            home = all(np.hypot(*(v.position - v.home)) <= self.info.base_radius_m for v in group.values())
            if m.status == "returning" and not home:
                return "returning"  # on the way home (the team meets there); once all are home, go on
            return "exploring"
        if m.status == "returning":
            return "returning"
        epoch = m.epoch
        if epoch is not None and epoch.meeting is not None and not m.fallback:
            # a degraded robot does not trail its particle to the meeting place: it goes home, the one
            # place everybody ends at, where its slowness costs the mission least
            return "returning" if 0 < m.factor < 1 else "meeting"
        return "exploring"

    def _crew_coming(self, m: Mind, task: str, group: Group) -> bool:
        """Whether a member of the group is still on its way to ``task`` (then there is no giving up)."""
        spot = np.asarray(m.tasks[task].position)
        return any(x is not m and x.plan and x.plan[0].kind == "task" and x.plan[0].target == task
                   and float(np.hypot(*(group[x.index].position - spot))) > self.info.task_radius_m
                   for x in (self.minds[k] for k in group))

    def _update_statuses(self, time_s: float, minds: list[Mind], group: Group, log: bool = True) -> None:
        for m in minds:
            status = self._wanted_status(time_s, m, group)
            if status == m.status:
                continue
            if log:
                self._set_status(time_s, m, minds, status)
            else:  # the reset that follows announces it to everyone
                m.status = status

    def _set_status(self, time_s: float, m: Mind, minds: list[Mind], status: str) -> None:
        """A new status, seen by the robot's connected group (they are in contact)."""
        m.status = status
        facts = [f"status({m.name}, {status})"]
        names = [x.name for x in minds]
        self.knowledge.assign(names, facts)
        for x in minds:
            if x is not m:
                x.heard[m.index] = (time_s, status)
        self._event(time_s, minds, "assign", _assignment_text(facts))

    def _command(self, time_s: float, m: Mind, group: Group) -> Command:
        view = group[m.index]
        home = (float(view.home[0]), float(view.home[1]))
        if m.status == "failed":
            return Command()
        if m.plan:
            step = m.plan[0]
            if step.kind == "gossip" and m.epoch is not None:
                j = self.info.names.index(step.target)
                away = self._away(time_s, m, j)
                if away is not None:
                    return _goal(away)
                b = m.search_index(j)
                if b is not None:
                    return _goal(m.epoch.particle(j, b - 1))
            elif step.kind == "task":
                return Command(goal=m.tasks[step.target].position)
            return Command(goal=home)
        if m.status == "returning":
            return Command(goal=home)
        if len(group) == len(self.minds) or m.epoch is None:
            m.steering = True  # connected to everyone, an explorer is where its particles start
            goal = self._explore(time_s, m, group)
            return _goal(goal) if goal is not None else Command(goal=home)
        epoch = m.epoch
        if epoch.meeting is not None and not m.fallback:
            distance = float(np.hypot(*(view.position - epoch.meeting)))
            speed = max(view.speed_mps * view.speed_factor, 1e-6)
            wait = self.info.epistemic.meeting_wait_s
            if m.meeting_since is None:  # the wait: time to get there (twice the straight line), then wait_s
                m.meeting_since = time_s + 2.0 * distance / speed
            if distance <= max(2.0, self.info.comms_range_m / 2):
                m.meeting_since = min(m.meeting_since, time_s)
            if time_s - m.meeting_since > wait or not self._expected(m, group):  # (nobody to wait for)
                m.fallback = True
        if m.fallback:  # nobody more is coming: the group covers what nobody is believed to have seen,
            # then goes home; a robot alone goes straight home, where the whole team meets in the end and
            # shares its map (alone, it would cover what the others it never met have seen)
            goal = self._explore(time_s, m, group, self._unseen_frontier(m, view, group)) \
                if len(group) > 1 else None
            if goal is None:
                self._set_status(time_s, m, [self.minds[k] for k in sorted(group)], "returning")
                return Command(goal=home)
            return _goal(goal)
        if epoch.meeting is not None:  # straight there on its own map: its particle may be stuck on the way
            return _goal(epoch.meeting)
        m.steering = True
        return _goal(epoch.particle(m.index, (m.track or 1) - 1))

    def _expected(self, m: Mind, group: Group) -> list[str]:
        """The teammates outside the group that this robot believes will come to the meeting place:
        neither believed to be returning home or failed nor believed slowed (on a particle b > 1: a
        slowed robot goes home instead, see ``_wanted_status``). A lost teammate is expected: it was away
        from its particles (on a task or a gossip), and it comes to the meeting place the common belief
        names like everybody else."""
        out = []
        for j in range(m.n):
            name = self.info.names[j]
            if j in group or self._believed_gone(m, j):
                continue
            b = m.search_index(j)
            if b is not None and b > 1:
                continue
            out.append(name)
        return out

    def _believed_gone(self, m: Mind, j: int) -> bool:
        """Whether ``m`` believes teammate j has gone home or failed (so it neither waits for it nor
        plans with it)."""
        name = self.info.names[j]
        return m.believes(f"B[{m.name}] (status({name}, returning) | status({name}, failed))")

    def _frontier_cells(self, m: Mind, view: RobotView) -> np.ndarray:
        return view.map.frontiers() & ~m.dead

    def _unseen_frontier(self, m: Mind, view: RobotView, group: Group) -> np.ndarray:
        """The frontier of what the group has seen plus what ``m`` believes the teammates outside it have:
        the predicted scans along the route of each teammate believed to be exploring or meeting, up to the
        particle ``m`` believes it is on, its search index (robots on a task or a gossip, lost, gone home or
        failed are not where their particles are)."""
        epoch = m.epoch
        assert epoch is not None
        seen = np.zeros(self.info.grid.shape, dtype=bool)
        for j in range(m.n):
            if j in group:
                continue
            name, b = self.info.names[j], m.search_index(j)
            if b is None or not m.believes(f"B[{m.name}] (status({name}, exploring) | status({name}, meeting))"):
                continue
            seen |= epoch.seen_by(j, b - 1)
        own = view.map
        return frontier_mask(own.free | (seen & epoch.map.free), own.unknown & ~seen) & ~m.dead

    def _explore(self, time_s: float, m: Mind, group: Group, frontier: np.ndarray | None = None) -> np.ndarray | None:
        """A frontier goal on the (group-merged) map among the group's explorers (weighted Voronoi);
        ``frontier`` replaces the map's own."""
        view = group[m.index]
        grid = self.info.grid
        goal = retire_goal(grid, m.goal, view.nav_status, m.dead, nav_goal=view.nav_goal)
        frontier = self._frontier_cells(m, view) if frontier is None else frontier
        if goal is not None and frontier[grid.to_cell(goal)] and \
                time_s - m.goal_time < self.info.epistemic.reassign_s:
            return goal
        cells = np.argwhere(frontier)
        if len(cells) == 0:
            m.goal = None
            return None
        points = grid.centers(cells[:, 0], cells[:, 1])
        explorers = [k for k in sorted(group) if k == m.index or not self.minds[k].plan]
        positions = np.array([group[k].position for k in explorers])
        pick = frontier_goal(points, positions, self.weights[explorers], explorers.index(m.index), self.delta)
        m.goal = points[pick] if pick is not None else None
        m.goal_time = time_s
        return m.goal


def _goal(xy: np.ndarray) -> Command:
    return Command(goal=(float(xy[0]), float(xy[1])))


def _plan_step(step: Any) -> PlanStep:
    if isinstance(step, PerformTask):
        return PlanStep("task", step.task)
    if isinstance(step, Gossip):
        return PlanStep("gossip", step.robot)
    assert isinstance(step, ReturnToBase)
    return PlanStep("return")


def _merge_promises(minds: list[Mind]) -> dict[str, dict[str, tuple[float, bool]]]:
    """The members' knowledge of who was told what: per task and robot, the latest word."""
    merged: dict[str, dict[str, tuple[float, bool]]] = {}
    for m in minds:
        for tau, words in m.promises.items():
            into = merged.setdefault(tau, {})
            for robot, word in words.items():
                if robot not in into or word[0] > into[robot][0]:
                    into[robot] = word
    return merged


def _without_idle_gossip(steps: Mapping[str, tuple[Any, ...]]) -> dict[str, tuple[Any, ...]]:
    """Drop gossip steps to robots that get no task in the plan (nothing to tell them)."""
    busy = {robot for robot, items in steps.items() if any(isinstance(x, PerformTask) for x in items)}
    return {robot: tuple(x for x in items if not (isinstance(x, Gossip) and x.robot not in busy))
            for robot, items in steps.items()}


def _plan_text(plan: Allocation, first: Mapping[str, int], steps: Mapping[str, tuple[Any, ...]]) -> str:
    """The plan in words, particles numbered as in formulas (1 = most likely):
    ``uav1: gossip ugv2 (particles 1-2), task tau1; ugv2: task tau1``."""
    parts = []
    for p in plan.plans:
        words = []
        for s in steps.get(p.robot, ()):
            if isinstance(s, Gossip):
                b = first.get(s.robot, 1)
                last = b + s.particle
                span = f"particle {b}" if last == b else f"particles {b}-{last}"
                words.append(f"gossip {s.robot} ({span})")
            else:
                words.append(str(s))
        parts.append(f"{p.robot}: {', '.join(words) or 'explore'}")
    return "; ".join(parts)


def _assignment_text(facts: list[str]) -> str:
    """Literals as the event text of an assignment: ``status(uav1, gossiping) := true, ...``."""
    return ", ".join(f"{f[1:]} := false" if f.startswith("~") else f"{f} := true" for f in facts)
