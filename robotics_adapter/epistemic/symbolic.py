"""The team's joint epistemic state on the symbolic backend: every component in one belief structure.

A :class:`~robotics_adapter.epistemic.team.TeamSnapshot` keeps one small pointed plausibility model per
component and answers a formula on the product of the components it mentions. :func:`team_structure`
multiplies *all* of them at once, symbolically (:func:`del_core.symbolic.factored.product_structure`:
laws and relations conjoined, ranks summed, as the explicit product does), into a
:class:`TeamStructure` whose actual state is the tuple of the components' actual worlds. Robot i's view
(every component with i's cell of the actual world designated) is i's cell of the actual state, so
"``f`` holds in i's view" is ``K[i] f`` at the actual state, which is how :meth:`TeamStructure.holds`
asks it.

The answers are the snapshot's: a component a formula does not mention changes nothing of ``K``, ``B``,
``B{c}``, ``C``, ``CB``, announcements or upgrades (each compares the most plausible worlds of a product
cell, which are the product of the factors' most plausible ones). Safe belief is the exception: it
compares a world's rank with the others', and a sum of ranks lets an unmentioned component's rank
shift that comparison. A formula with ``SB`` is therefore asked on the product of the components it
mentions, which is exactly what the snapshot multiplies.

>>> from robotics_adapter.epistemic.team import TeamModel
>>> team = TeamModel(["uav1", "ugv1", "ugv2"])
>>> team.lose_contact()
>>> team.assign(["ugv2"], ["~track(ugv2, 1)"])
>>> team.perceive("uav1", "~track(ugv2, 1)")
>>> joint = team_structure(team.snapshot())
>>> question = "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & B[uav1] B[ugv1] track(ugv2, 1)"
>>> joint.holds("uav1", question), team.holds("uav1", question), joint.view("uav1").count
(True, True, 40)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING

from del_core.errors import ConfigError
from del_core.explicit.models import KripkeModel
from del_core.language import syntax as s
from del_core.language.parsing import as_formula
from del_core.language.syntax import knowledge_as_belief
from del_core.symbolic.belief import BeliefStructure
from del_core.symbolic.factored import product_structure
from del_core.symbolic.structure import Extension
from robotics_adapter.epistemic.readings import History, Reading
from robotics_adapter.epistemic.team import TeamSnapshot
from robotics_adapter.epistemic.vocabulary import UnknownAtomError, Vocabulary, is_task

if TYPE_CHECKING:
    from robotics_adapter.results import MissionResult

__all__ = ["TeamStructure", "team_structure", "mission_structure"]


class TeamStructure:
    """A snapshot's components as one belief structure (module docstring), asked as the snapshot is.

    Parameters
    ----------
    vocabulary:
        The team's vocabulary (robots and particles), which checks a formula's agents and atoms.
    components:
        ``{component: pointed model}``, robots first: the factors, in this order.
    reading:
        How ``K`` in a question is read (``paper``: as belief, as :class:`Reading` says).
    backend:
        The BDD backend (see :mod:`del_core.symbolic.bdd`).
    """

    def __init__(self, vocabulary: Vocabulary, components: dict[str, KripkeModel],
                 reading: Reading = Reading.SOUND, *, backend: str | None = None) -> None:
        self._vocabulary = vocabulary
        self._models = dict(components)
        self.reading = reading
        self._backend = backend
        self.structure: BeliefStructure = product_structure(list(self._models.values()), backend=backend)
        self._parts: dict[tuple[str, ...], BeliefStructure] = {}  # products of fewer components (for SB)

    @property
    def components(self) -> tuple[str, ...]:
        """The components in the structure, in their order (robots, then tasks)."""
        return tuple(self._models)

    def holds(self, robot: str, formula: str | s.Formula) -> bool:
        """Whether ``formula`` holds throughout ``robot``'s view: ``K[robot] formula`` at the actual state."""
        if robot not in self._vocabulary.robots:
            raise UnknownAtomError(f"unknown robot {robot!r}")
        f = self._read(formula)
        return self._structure_for(f).holds(s.Knows(robot, f))

    def truth(self, formula: str | s.Formula) -> bool:
        """Whether ``formula`` holds at the actual state."""
        f = self._read(formula)
        return self._structure_for(f).holds(f)

    def view(self, robot: str) -> Extension:
        """``robot``'s view: its cell of the actual state (with its ``count`` of states)."""
        bs = self.structure
        m, frame = bs.manager, bs.parts.frame
        assert bs.parts.state is not None  # every component is pointed
        actual = m.cube({v: a in bs.parts.state for a, v in bs.parts.atoms.items()})
        reached = m.and_exists(actual, bs.relation(robot), frame.unprimed_variables)
        return Extension(bs, frame.unprime(reached) & bs.law)  # type: ignore[arg-type]

    def _read(self, formula: str | s.Formula) -> s.Formula:
        f = as_formula(formula)
        return knowledge_as_belief(f) if self.reading is Reading.PAPER else f

    def _structure_for(self, f: s.Formula) -> BeliefStructure:
        keys = self._vocabulary.components_of(f)
        missing = [k for k in keys if k not in self._models]
        if missing:
            raise UnknownAtomError(f"component(s) {', '.join(missing)} are not in this structure "
                                   f"(it has {', '.join(self._models)}): pass them as tasks=")
        if not keys or len(keys) == len(self._models) or not any(isinstance(n, s.SafeBelief) for n in s.walk(f)):
            return self.structure
        found = self._parts.get(keys)
        if found is None:
            found = self._parts[keys] = product_structure([self._models[k] for k in keys], backend=self._backend)
        return found


def team_structure(snapshot: TeamSnapshot, tasks: Iterable[str] = (), *, reading: Reading = Reading.SOUND,
                   backend: str | None = None) -> TeamStructure:
    """Every component of ``snapshot`` (each robot's, and each task's some event mentioned) and the
    priors of ``tasks`` not mentioned yet, as one :class:`TeamStructure`."""
    vocabulary = snapshot.vocabulary
    changed = snapshot.components()
    named = [k for k in changed if is_task(k)] + [t for t in tasks if t not in changed]
    keys: Sequence[str] = [*vocabulary.robots, *sorted(set(named), key=lambda t: int(t[3:]))]
    return TeamStructure(vocabulary, {k: snapshot.component(k) for k in keys}, reading, backend=backend)


def mission_structure(result: MissionResult, time_s: float, *, backend: str | None = None) -> TeamStructure:
    """The joint state of a mission's team after every event with time <= ``time_s``, read as the mission
    is (``result.ask(robot, time_s, f)`` is ``mission_structure(result, time_s).holds(robot, f)``), with
    every task of the mission."""
    beliefs = result.beliefs
    if not isinstance(beliefs, History):
        raise ConfigError(f"method {result.method or result.controller!r} keeps no epistemic states to ask")
    if not 0.0 <= float(time_s) <= result.mission_time_s + 1e-9:
        raise ConfigError(f"time {time_s:g} s lies outside the mission (0 to {result.mission_time_s:g} s)")
    snapshot = beliefs.knowledge.snapshot_at(float(time_s))
    tasks = [t.name for t in result.tasks if t.name]
    return team_structure(snapshot, tasks, reading=beliefs.reading, backend=backend)
