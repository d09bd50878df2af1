"""A mission's knowledge: the team model, its history, and the two readings of ``K`` that asks use.

The controller tells :class:`MissionKnowledge` every event and decides on what the robots *believe*
(``B``), which is the same in both readings. A question asked of a robot's state (``result.ask``) is
read in the mission's reading:

* ``sound`` (default): ``K`` is the S5 knowledge of the team model (true, at every depth), ``B`` its
  KD45 belief (the most plausible worlds of the cell).
* ``paper``: ``K`` is read as belief (:func:`del_core.language.syntax.knowledge_as_belief`: ``K`` as ``B``,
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
from del_core.explicit.models import KripkeModel
from del_core.io.archive import ModelArchive
from del_core.language.parsing import as_formula
from del_core.language.syntax import knowledge_as_belief
from robotics_adapter.epistemic.team import TeamModel, TeamSnapshot

__all__ = ["Reading", "MissionKnowledge", "History"]

_REBUILT = 16  # snapshots rebuilt from the archive and kept for further questions (asks come in runs)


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
        self._entries: list[tuple[tuple[str, bytes], ...]] = []  # per recorded time: (component, digest)
        self._archive = ModelArchive()
        self._sizes: dict[bytes, int] = {}
        self._pool: dict[tuple[tuple[str, bytes], ...], tuple[tuple[str, bytes], ...]] = {}
        self._live: dict[str, tuple[KripkeModel, bytes]] = {}  # the components last archived, by key
        self._latest: TeamSnapshot | None = None
        self._rebuilt: dict[int, TeamSnapshot] = {}  # a few snapshots rebuilt from the archive
        self.history = History(self, self.reading)

    def record(self, time_s: float) -> None:
        """Keep the model as it is after the events at ``time_s``: each component in the archive (once per
        distinct content, compressed), so memory follows the distinct states, not the mission's length."""
        snapshot = self._latest = self.snapshot()
        entry = tuple((key, self._digest(key, model)) for key, model in snapshot.components().items())
        entry = self._pool.setdefault(entry, entry)  # states recur (a team that meets and parts again)
        if self._times and self._times[-1] == time_s:
            self._entries[-1] = entry
        else:
            self._times.append(time_s)
            self._entries.append(entry)

    def _digest(self, key: str, model: KripkeModel) -> bytes:
        live = self._live.get(key)
        if live is not None and live[0] is model:
            return live[1]
        digest = self._archive.put(model)
        self._sizes[digest] = model.size
        self._live[key] = (model, digest)
        return digest

    def snapshot_at(self, time_s: float) -> TeamSnapshot:
        """The model after every event with time <= ``time_s`` (the start, before any)."""
        if not self._entries:
            return self.snapshot()
        k = max(bisect.bisect_right(self._times, time_s + 1e-9) - 1, 0)
        if k == len(self._entries) - 1 and self._latest is not None:
            return self._latest
        found = self._rebuilt.get(k)
        if found is None:
            if len(self._rebuilt) >= _REBUILT:
                self._rebuilt.clear()
            components = {key: self._archive.get(digest) for key, digest in self._entries[k]}
            found = self._rebuilt[k] = TeamSnapshot(self, components, self._shared)
        return found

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
        for entry in self._entries:
            for key, digest in entry:
                out["robot" if key in self.robots else "task"].append(self._sizes[digest])
        return out

    def archive_size(self) -> tuple[int, int, int]:
        """The history's archive: distinct components, their compressed and their raw bytes."""
        return len(self._archive), self._archive.stored_bytes, self._archive.raw_bytes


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
