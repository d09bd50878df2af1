"""What is so: the robots' statuses and tracks over a mission, and the truth of atoms at a time.

The controller notes each robot's own status and track (the meaning of ``track`` is in
:mod:`robotics_adapter.epistemic.atoms`) whenever they change; tasks' ``present`` and ``done`` come from
the simulator's record (discovery and completion times). :func:`truth_at` evaluates a formula without
modalities against both, so what a robot knows can be compared with what is so.

>>> record = TruthRecord(["uav1"])
>>> record.note(0.0, "uav1", "exploring", 1); record.note(4.0, "uav1", "tasking", None)
>>> truth_at(record, {}, 5.0, "status(uav1, tasking) & ~track(uav1, 1)"), truth_at(record, {}, 1.0, "track(uav1, 1)")
(True, True)
"""

from __future__ import annotations

import bisect
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from del_core.errors import ConfigError
from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import BlockRelation
from del_core.language.parsing import as_formula
from del_core.language.syntax import Atom, atoms_of, modal_depth
from robotics_adapter.epistemic.vocabulary import UnknownAtomError

__all__ = ["TruthRecord", "truth_at"]


class TruthRecord:
    """Each robot's ``(time, status, track)`` whenever one of them changed."""

    def __init__(self, robots: Sequence[str]) -> None:
        self._times: dict[str, list[float]] = {r: [] for r in robots}
        self._values: dict[str, list[tuple[str, int | None]]] = {r: [] for r in robots}

    @property
    def robots(self) -> tuple[str, ...]:
        return tuple(self._times)

    def note(self, time_s: float, robot: str, status: str, track: int | None) -> None:
        """``robot``'s status and track from ``time_s`` on (no entry if nothing changed)."""
        values, times = self._values[robot], self._times[robot]
        if values and values[-1] == (status, track):
            return
        if times and times[-1] == time_s:
            values[-1] = (status, track)
            return
        times.append(time_s)
        values.append((status, track))

    def at(self, robot: str, time_s: float) -> tuple[str, int | None]:
        """``robot``'s ``(status, track)`` after every change at or before ``time_s``."""
        k = bisect.bisect_right(self._times[robot], time_s + 1e-9) - 1
        return self._values[robot][max(k, 0)] if self._values[robot] else ("exploring", 1)


def truth_at(record: TruthRecord, tasks: Mapping[str, tuple[float | None, float | None]], time_s: float,
             formula: Any) -> bool:
    """Whether a formula without modalities is true at ``time_s``: statuses and tracks from ``record``,
    ``present``/``done`` of ``tasks`` (name -> (discovered at, completed at), None for never)."""
    f = as_formula(formula)
    if modal_depth(f) > 0:
        raise ConfigError(f"the world's truth is asked of formulas without modalities, got {f}")
    valuation: dict[Atom, np.ndarray] = {}
    for atom in atoms_of(f):
        valuation[atom] = np.array([_atom_value(record, tasks, time_s, atom)])
    robots = record.robots
    one = BlockRelation(np.zeros(1, dtype=np.int64))
    return KripkeModel(["now"], robots, valuation, {r: one for r in robots}, [0]).holds(f)


def _atom_value(record: TruthRecord, tasks: Mapping[str, tuple[float | None, float | None]], time_s: float,
                atom: Atom) -> bool:
    args = atom.args
    if atom.name in ("status", "track") and len(args) == 2 and args[0] in record.robots:
        status, track = record.at(str(args[0]), time_s)
        return status == args[1] if atom.name == "status" else track == args[1]
    if atom.name in ("present", "done") and len(args) == 1 and isinstance(args[0], str):
        found, finished = tasks.get(args[0], (None, None))
        when = found if atom.name == "present" else finished
        return when is not None and when <= time_s + 1e-9
    raise UnknownAtomError(f"unknown atom {atom}: track(j, b), status(j, s), present(tauK), done(tauK)")
