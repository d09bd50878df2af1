"""``--method proposed``: the controller, which hands each step to the modules of its concerns."""

from __future__ import annotations

import sys
from collections.abc import Mapping

import numpy as np

from robotics_adapter.allocation import Planner, Solver
from robotics_adapter.controller import (
    Command,
    Controller,
    Event,
    Group,
    MissionInfo,
    MissionLog,
    Overlay,
    ParticleView,
)
from robotics_adapter.epistemic.common import CommonEpoch, PlanLeg
from robotics_adapter.epistemic.readings import MissionKnowledge
from robotics_adapter.epistemic.truth import TruthRecord
from robotics_adapter.methods.proposed.contact import step_apart, step_connected
from robotics_adapter.methods.proposed.mind import Mind
from robotics_adapter.methods.proposed.steering import command
from robotics_adapter.methods.proposed.tracks import note_faults

__all__ = ["EpistemicController"]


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
        self._groups: dict[tuple[str, ...], tuple[str, ...]] = {}
        self._epochs: dict[float, CommonEpoch] = {}
        self._orphans: frozenset[str] = frozenset()  # open tasks no plan held, last re-planned for
        self.weights = np.array([info.robot_types[t].coverage_weight for t in info.team], dtype=float)
        self.top_speeds = np.array([info.robot_types[t].speed_mps for t in info.team], dtype=float)
        self.capabilities = [frozenset(info.robot_types[t].capabilities) for t in info.team]
        self.planner = Planner(info.allocator)
        # the last global snapshot; before the first, the briefing (every start and top speed, an unknown
        # map, no plan), so a team that starts out of each other's range has a common belief too
        self._snapshot: tuple[float, np.ndarray, np.ndarray, np.ndarray, list[list[PlanLeg]]] = (
            0.0, np.asarray(info.starts, dtype=float), self.top_speeds.copy(),
            np.zeros(info.grid.shape, dtype=np.float32), [[] for _ in info.team])
        self._perceive_radius = max(info.comms_range_m - info.epistemic.perception_margin_m, 0.0) \
            if np.isfinite(info.comms_range_m) else np.inf
        for m in self.minds:
            self.truth.note(0.0, m.name, m.status, m.on_track)

    def log(self) -> MissionLog:
        return MissionLog(events=self.events, beliefs=self.knowledge.history, truth=self.truth)

    def plans_by_solver(self) -> Mapping[Solver, int]:
        return self.planner.counts

    def overlay(self) -> Overlay:
        epoch = next((m.epoch for m in self.minds if m.epoch is not None), None)
        lines = []
        views: list[ParticleView | None] = []
        for m in self.minds:
            if m.epoch is None:
                lines.append(f"{m.name} {m.status:<9} all connected")
                views.append(None)
                continue
            follows = tuple(m.track if j == m.index else m.search_index(j) for j in range(m.n))
            parts = [f"{self.info.names[j]} at p{b}" if b is not None else f"{self.info.names[j]} lost"
                     for j, b in enumerate(follows) if j != m.index]
            own = f"on p{m.track}" if m.track is not None else "stopped"
            lines.append(f"{m.name} {m.status:<9} {own}; believes " + ", ".join(parts))
            views.append(ParticleView(m.epoch.particles(), follows))
        return Overlay(particles=epoch.particles() if epoch is not None else None,
                       meeting=None if epoch is None or epoch.meeting is None else epoch.meeting.copy(),
                       statuses=tuple(m.status for m in self.minds), beliefs=tuple(lines), views=tuple(views))

    def _event(self, time_s: float, minds: list[Mind], action: str, text: str = "") -> None:
        robots = tuple(m.name for m in minds)  # the same groups and texts recur: each kept once
        self.events.append(Event(time_s, self._groups.setdefault(robots, robots), action, sys.intern(text)))
        self.knowledge.record(time_s)

    def decide(self, time_s: float, group: Group) -> Mapping[int, Command]:
        members = tuple(sorted(group))
        minds = [self.minds[m] for m in members]
        slowed = [note_faults(self, time_s, mind, group[mind.index]) for mind in minds]
        if len(minds) > 1:  # the group shares which frontier goals proved unreachable or were visited
            dead = np.logical_or.reduce([m.dead for m in minds])
            for mind in minds:
                mind.dead = dead.copy()
        if len(members) == len(self.minds):
            step_connected(self, time_s, minds, group, slowed=any(slowed))
        else:
            step_apart(self, time_s, minds, group)
        for mind in minds:
            mind.group = members
        commands = {}
        for m in minds:
            m.steering = False
            commands[m.index] = command(self, time_s, m, group)
        for m in minds:
            self.truth.note(time_s, m.name, m.status, m.on_track)
        return commands
