"""A robot's mind in the proposed method: its plan, search, tasks and promises, and what it believes
(read from its view of the mission's team model)."""

from __future__ import annotations

from functools import lru_cache
from typing import Any

import numpy as np

from del_core.language.syntax import Believes, Formula, Not
from robotics_adapter.allocation import Step
from robotics_adapter.controller import KnownTask, MissionInfo
from robotics_adapter.epistemic.atoms import Status, status, track
from robotics_adapter.epistemic.common import CommonEpoch
from robotics_adapter.epistemic.readings import MissionKnowledge
from robotics_adapter.epistemic.team import TeamSnapshot

__all__ = ["Mind", "believes_off_track", "believes_in"]


@lru_cache(maxsize=4096)
def believes_off_track(me: str, other: str, b: int) -> Formula:
    """``B[me] ~track(other, b)``, built once: the team model's answers are found by the formula's
    identity, and a controller asks these every step."""
    return Believes(me, Not(track(other, b)))


@lru_cache(maxsize=4096)
def believes_in(me: str, other: str, statuses: tuple[Status, ...]) -> Formula:
    """``B[me] (status(other, s1) | status(other, s2) | ...)``, built once (as above).

    >>> str(believes_in("uav1", "ugv1", (Status.RETURNING, Status.FAILED)))
    'B[uav1] (status(ugv1, returning) | status(ugv1, failed))'
    >>> believes_in("uav1", "ugv1", (Status.FAILED,)) is believes_in("uav1", "ugv1", (Status.FAILED,))
    True
    """
    first, *rest = (status(other, s) for s in statuses)
    either: Formula = first
    for f in rest:
        either = either | f
    return Believes(me, either)


class Mind:
    """Robot ``index``'s own beliefs and intentions (see the module docstring)."""

    def __init__(self, index: int, info: MissionInfo, knowledge: MissionKnowledge) -> None:
        self.index = index
        self.info = info
        self.name = info.names[index]
        self.n = len(info.names)
        self.nb = info.epistemic.particles
        self.knowledge = knowledge
        self.status: Status = Status.EXPLORING
        self.track: int | None = 1     # the particle this robot steers by when it explores apart
        self.on_track: int | None = 1  # the truth of track(self, b): steering by b and within the margin of it
        self.steering = True           # whether it explores by its own particle (or, all connected, explores)
        self.factor = 1.0
        self.plan: list[Step] = []  # the allocator's steps: gossip a robot, do a task, go home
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
        # search indices by teammate, for one snapshot of the team model (asked many times between events)
        self._indices: tuple[TeamSnapshot | None, dict[int, int | None]] = (None, {})

    # -- asking the epistemic state ---------------------------------------------------------------
    def believes(self, formula: Any) -> bool:
        """Whether ``formula`` holds in this robot's state now (decisions ask beliefs, ``B``, which
        both readings share)."""
        return self.knowledge.holds(self.name, formula)

    def search_index(self, j: int) -> int | None:
        """The most plausible particle (1-based) of teammate j that this robot does not believe to be
        wrong: the least b with ``~B[i] ~track(j, b)``; None when it believes j is on none (lost)."""
        snapshot = self.knowledge.snapshot()
        if self._indices[0] is not snapshot:
            self._indices = (snapshot, {})
        known = self._indices[1]
        if j not in known:
            me, other = self.name, self.info.names[j]
            known[j] = next((b for b in range(1, self.nb + 1)
                             if not snapshot.holds(me, believes_off_track(me, other, b))), None)
        return known[j]

    def open_tasks(self) -> list[KnownTask]:
        return [t for name, t in sorted(self.tasks.items(), key=lambda kv: int(kv[0][3:]))
                if name not in self.done]
