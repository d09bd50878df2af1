"""A mission's knowledge: the team model, its history, and the two readings of ``K`` that asks use.

The controller tells :class:`MissionKnowledge` every event and decides on what the robots *believe*
(``B``), which is the same in both readings. A question asked of a robot's state (``result.ask``) is
read in the mission's reading:

* ``sound`` (default): ``K`` is the S5 knowledge of the team model (true, at every depth), ``B`` its
  KD45 belief (the most plausible worlds of the cell).
* ``paper``: ``K`` is read as belief (:func:`del_core.syntax.knowledge_as_belief`: ``K`` as ``B``,
  ``C`` as ``CB``), which is what the paper's private actions, whose outsiders believe nothing happened,
  make of it: after contact is lost ``K[i] B[k] track(j, 1)`` holds as the paper writes it, and may be
  false.

>>> k = MissionKnowledge("sound", ["uav1", "ugv1"], 3)
>>> k.lose_contact()
>>> k.record(1.0)
>>> k.holds_at("uav1", 1.0, "B[uav1] track(ugv1, 1) & ~K[uav1] track(ugv1, 1)")
True
>>> MissionKnowledge("paper", ["uav1", "ugv1"], 3).history is not None
True
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from enum import StrEnum
from typing import Any

from del_core.errors import ConfigError
from del_core.parsing import as_formula
from del_core.syntax import knowledge_as_belief
from robotics_adapter.epistemic.team import TeamModel, TeamSnapshot

__all__ = ["Reading", "MissionKnowledge", "History"]


class Reading(StrEnum):
    """Which logic ``K`` obeys when a robot's state is asked."""

    SOUND = "sound"
    PAPER = "paper"

    @classmethod
    def parse(cls, value: str | Reading) -> Reading:
        try:
            return cls(value)
        except ValueError:
            raise ConfigError(f"unknown knowledge reading {value!r}: 'sound' or 'paper'") from None


class MissionKnowledge(TeamModel):
    """The team model of one mission (its events are :class:`TeamModel`'s), with one snapshot per event
    time for later questions."""

    def __init__(self, reading: str | Reading, robots: Sequence[str], n_particles: int) -> None:
        super().__init__(robots, n_particles)
        self.reading = Reading.parse(reading)
        self._times: list[float] = []
        self._snapshots: list[TeamSnapshot] = []
        self.history = History(self, self.reading)

    def record(self, time_s: float) -> None:
        """Keep the model as it is after the events at ``time_s``."""
        snapshot = self.snapshot()
        if self._times and self._times[-1] == time_s:
            self._snapshots[-1] = snapshot
            return
        self._times.append(time_s)
        self._snapshots.append(snapshot)

    def snapshot_at(self, time_s: float) -> TeamSnapshot:
        """The model after every event with time <= ``time_s`` (the start, before any)."""
        k = bisect.bisect_right(self._times, time_s + 1e-9) - 1
        return self._snapshots[k] if k >= 0 else self._snapshots[0] if self._snapshots else self.snapshot()

    def holds_at(self, robot: str, time_s: float, formula: Any, reading: Reading | None = None) -> bool:
        """Whether ``formula``, read in ``reading`` (default: the mission's), holds in ``robot``'s state at
        ``time_s``."""
        f = as_formula(formula)
        if (reading or self.reading) is Reading.PAPER:
            f = knowledge_as_belief(f)
        return self.snapshot_at(time_s).holds(robot, f)

    def sizes_over_time(self) -> dict[str, list[int]]:
        """Worlds per component in every snapshot, for robots' and for tasks' components."""
        out: dict[str, list[int]] = {"robot": [], "task": []}
        for snap in self._snapshots:
            for key, size in snap.sizes().items():
                out["robot" if key in self.robots else "task"].append(size)
        return out


class History:
    """A mission's knowledge over time, as :class:`~robotics_adapter.controller.BeliefTimeline` asks it,
    in one reading of ``K``."""

    def __init__(self, knowledge: MissionKnowledge, reading: Reading) -> None:
        self.knowledge = knowledge
        self.reading = reading

    def holds(self, robot: str, time_s: float, formula: Any) -> bool:
        """Whether ``formula`` holds in ``robot``'s state after every event with time <= ``time_s``."""
        return self.knowledge.holds_at(robot, time_s, formula, self.reading)

    def in_reading(self, reading: str | Reading) -> History:
        """The same history asked in another reading (the mission is the same in both)."""
        return History(self.knowledge, Reading.parse(reading))
