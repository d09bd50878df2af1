"""Frames and contexts: where the formulas of a knowledge structure are evaluated.

A :class:`Frame` says which BDD variable holds each atom, which variables make up the states, what
each agent observes and how many pool variables are taken; a :class:`Context` is a frame with a state
law (a structure, or one reached by announcements and actions). Both are plain data over BDD
variable names: the evaluator (:mod:`del_core.symbolic.translate`) and the product with an action
(:mod:`del_core.symbolic.product`) build and read them.

>>> frame = Frame({}, frozenset({"v0", "v1"}), {"a": frozenset({"v0"}), "b": frozenset()})
>>> frame.agents, sorted(frame.unobserved(["a"])), sorted(frame.unobserved(["a", "b"]))
(('a', 'b'), ['v1'], ['v1'])
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Mapping

from del_core.language import syntax as s
from del_core.symbolic.bdd import Node

__all__ = ["Frame", "Context", "next_key"]

_KEYS = itertools.count(1)


def next_key() -> int:
    """A fresh key, never given before (for atom maps and contexts)."""
    return next(_KEYS)


class Frame:
    """The variables of a context: which BDD variable holds each atom, every variable of the states,
    what each agent observes, and how many pool variables are taken.

    ``atoms_key`` names the atom-to-variable map: frames with the same map (a structure, its
    announcements, its products with actions) give every boolean formula the same BDD, so boolean
    sub-formulas are translated once for all of them.
    """

    __slots__ = ("atoms", "variables", "observed", "pool", "atoms_key", "_unobserved")

    def __init__(self, atoms: Mapping[s.Atom, str], variables: frozenset[str],
                 observed: Mapping[str, frozenset[str]], pool: int = 0, atoms_key: int | None = None) -> None:
        self.atoms = dict(atoms)
        self.variables = variables
        self.observed = dict(observed)
        self.pool = pool
        self.atoms_key = next_key() if atoms_key is None else atoms_key
        self._unobserved: dict[frozenset[str], frozenset[str]] = {}

    @property
    def agents(self) -> tuple[str, ...]:
        return tuple(self.observed)

    def unobserved(self, group: Iterable[str]) -> frozenset[str]:
        """The variables no member of the group observes (one agent: what it cannot see)."""
        key = frozenset(group)
        found = self._unobserved.get(key)
        if found is None:
            seen: set[str] = set()
            for agent in key:
                seen |= self.observed[agent]
            found = self._unobserved[key] = self.variables - seen
        return found


class Context:
    """A structure in which sub-formulas are evaluated: a frame and a law (and which agents' belief is
    no longer knowledge because a ranked action happened)."""

    __slots__ = ("key", "frame", "law", "ranked")

    def __init__(self, key: int, frame: Frame, law: Node, ranked: Mapping[str, str] | None = None) -> None:
        self.key = key
        self.frame = frame
        self.law = law
        self.ranked: dict[str, str] = dict(ranked or {})  # agent -> the ranked action that made B differ
