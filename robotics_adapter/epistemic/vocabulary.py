"""The grounding vocabulary of a robot team: which atoms exist, which component each belongs to, and
literals turned into one-hot assignments. Shared by both readings' states.

>>> from robotics_adapter.epistemic.atoms import done, track
>>> v = Vocabulary(["uav1", "ugv1"], n_particles=2)
>>> v.component_of(track("ugv1", 2)), v.component_of(done("tau3"))
('ugv1', 'tau3')
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

from del_core.errors import EpiplanError, UnknownAgentError
from del_core.language.parsing import as_formula
from del_core.language.syntax import BOTTOM, TOP, Atom, Formula, Not, agents_of, atoms_of
from robotics_adapter.epistemic.atoms import STATUSES, track

__all__ = ["Fact", "GroundingError", "UnknownAtomError", "Vocabulary", "is_task"]

_TASK = re.compile(r"tau[1-9][0-9]*\Z")
_KEYS_LIMIT = 20_000  # remembered formulas per vocabulary (then forgotten at once: memory stays flat)

Fact = str | Formula


def is_task(name: str) -> bool:
    """Whether ``name`` is a task's name (``tau1``, ``tau2``, ...)."""
    return bool(_TASK.match(name))


class UnknownAtomError(EpiplanError, KeyError):
    """An atom (or component key) outside the grounding vocabulary; the message says what is known."""

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0]) if self.args else ""


class GroundingError(EpiplanError, ValueError):
    """A fact that is not a literal, contradictory facts, an observation inconsistent with the state,
    a group without the owner, or a product too large to build."""


class Vocabulary:
    """The atoms of a team of ``robots`` with ``n_particles`` belief particles each: one component per
    robot (its ``track`` and ``status``) and one per task (``present``, ``done``)."""

    def __init__(self, robots: Sequence[str], n_particles: int = 3) -> None:
        names = tuple(robots)
        if not names or len(set(names)) != len(names):
            raise GroundingError(f"robots must be distinct and non-empty, got {list(names)}")
        for name in names:
            if not isinstance(name, str) or not name.isidentifier() or _TASK.match(name):
                raise GroundingError(f"a robot name must be an identifier and not a task name, got {name!r}")
        if isinstance(n_particles, bool) or not isinstance(n_particles, int) or n_particles < 1:
            raise GroundingError(f"n_particles must be a positive integer, got {n_particles!r}")
        self.robots: tuple[str, ...] = names
        self.n_particles = n_particles
        self._keys_of: dict[Formula, tuple[str, ...]] = {}  # formula -> the components it mentions
        self._atoms: dict[tuple[str, str, object, type], Atom] = {}  # one node per robot atom: equal atoms met
        # in models and actions are then one object (dict lookups stop at identity; no node built again)

    def component_of(self, atom: Atom) -> str:
        """The component ``atom`` belongs to: a robot's or a task's name."""
        return self._key_of(atom)

    def _members(self, group: Iterable[str]) -> tuple[str, ...]:
        members = tuple(dict.fromkeys([group] if isinstance(group, str) else group))
        unknown = [a for a in members if a not in self.robots]
        if unknown:
            raise UnknownAgentError(f"unknown robot(s) {', '.join(map(repr, unknown))} in a group; "
                                    f"the robots are {', '.join(self.robots)}")
        return members

    def _vocabulary(self) -> str:
        return (f"known atoms: track(j, b) for j in {{{', '.join(self.robots)}}} and 1 <= b <= {self.n_particles}; "
                f"status(j, s) for s in {{{', '.join(STATUSES)}}}; present(tauK), done(tauK) for K >= 1")

    def _key_of(self, atom: Atom) -> str:
        """The component an atom belongs to (a robot or a task name), or :class:`UnknownAtomError`."""
        args = atom.args
        if atom.name == "track" and len(args) == 2 and args[0] in self.robots and isinstance(args[1], int) \
                and 1 <= args[1] <= self.n_particles:
            return str(args[0])
        if atom.name == "status" and len(args) == 2 and args[0] in self.robots and args[1] in STATUSES:
            return str(args[0])
        if atom.name in ("present", "done") and len(args) == 1 and isinstance(args[0], str) and _TASK.match(args[0]):
            return args[0]
        raise UnknownAtomError(f"unknown atom {atom}: {self._vocabulary()}")

    def _track(self, robot: str, b: int) -> Atom:
        key = ("track", robot, b, type(b))
        found = self._atoms.get(key)
        if found is None:
            found = self._atoms[key] = track(robot, b)
        return found

    def _status(self, robot: str, status: str) -> Atom:
        key = ("status", robot, status, type(status))
        found = self._atoms.get(key)
        if found is None:
            found = self._atoms[key] = Atom("status", (robot, status))
        return found

    def _literal(self, fact: Fact) -> tuple[str, Atom, bool]:
        """``(component, atom, positive)`` of a literal ``atom`` or ``~atom``."""
        formula = as_formula(fact)
        positive = True
        if isinstance(formula, Not):
            formula, positive = formula.operand, False
        if not isinstance(formula, Atom):
            raise GroundingError(f"a fact must be a literal (an atom or its negation), got {as_formula(fact)}")
        return self._key_of(formula), formula, positive

    def _by_component(self, facts: Iterable[Fact]) -> dict[str, list[tuple[Atom, bool]]]:
        items = [facts] if isinstance(facts, str | Formula) else list(facts)
        if not items:
            raise GroundingError("no facts given")
        grouped: dict[str, list[tuple[Atom, bool]]] = {}
        for fact in items:
            key, atom, positive = self._literal(fact)
            grouped.setdefault(key, []).append((atom, positive))
        return grouped

    def _completion(self, key: str, literals: list[tuple[Atom, bool]]) -> dict[Atom, Formula]:
        """The assignment for literals of one component: status and track are one-hot (a positive
        literal sets its siblings false); any other literal sets just its atom (so "on no particle" is
        every ``~track(j, b)``)."""
        explicit: dict[Atom, bool] = {}
        for atom, positive in literals:
            if explicit.get(atom, positive) != positive:
                raise GroundingError(f"contradictory facts about {atom}")
            explicit[atom] = positive
        values: dict[Atom, bool] = {}
        if key in self.robots:
            statuses = [a for a, v in explicit.items() if a.name == "status" and v]
            tracks = [a for a, v in explicit.items() if a.name == "track" and v]
            if len(statuses) > 1 or len(tracks) > 1:
                raise GroundingError(f"contradictory facts about {key}: {', '.join(map(str, statuses + tracks))} "
                                     "(status and track are one-hot)")
            if statuses:
                values.update({self._status(key, s): self._status(key, s) == statuses[0] for s in STATUSES})
            if tracks:
                values.update({self._track(key, b): self._track(key, b) in tracks
                               for b in range(1, self.n_particles + 1)})
        for atom, value in explicit.items():
            if values.setdefault(atom, value) != value:
                raise GroundingError(f"contradictory facts about {key}: {atom} is both true and false")
        return {atom: TOP if value else BOTTOM for atom, value in values.items()}


    def components_of(self, formula: Fact) -> tuple[str, ...]:
        """The components ``formula`` mentions; :class:`UnknownAgentError` or :class:`UnknownAtomError`
        for an agent or an atom outside the vocabulary (to check a question before a mission runs).

        >>> Vocabulary(["uav1", "ugv1"]).components_of("K[uav1] (done(tau2) | track(ugv1, 3))")
        ('ugv1', 'tau2')
        """
        return self._formula_keys(as_formula(formula))

    def _formula_keys(self, f: Formula) -> tuple[str, ...]:
        """The components ``f`` mentions: robots in team order, then tasks by number (remembered:
        controllers ask the same formulas every step)."""
        found = self._keys_of.get(f)
        if found is None:
            if len(self._keys_of) > _KEYS_LIMIT:
                self._keys_of.clear()
            found = self._keys_of[f] = self._mentioned(f)
        return found

    def _mentioned(self, f: Formula) -> tuple[str, ...]:
        unknown = sorted(agents_of(f) - set(self.robots))
        if unknown:
            raise UnknownAgentError(f"formula mentions unknown agent(s) {', '.join(map(repr, unknown))}; "
                                    f"the robots are {', '.join(self.robots)}")
        keys = {self._key_of(a) for a in atoms_of(f)}
        robots = [r for r in self.robots if r in keys]
        return (*robots, *sorted(keys - set(robots), key=lambda t: int(t[3:])))

