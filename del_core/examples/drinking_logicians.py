"""Drinking logicians: n logicians walk into a bar. "Does everyone want a beer?" The first n - 1 say "I
don't know", the last "Yes!" (SMCDEL's ``DrinkingLogicians``).

>>> structure(3).holds(story(3)), model(3).holds(story(3))
(True, True)
"""

from __future__ import annotations

from del_core.explicit.models import KripkeModel
from del_core.language import syntax as s
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["structure", "model", "logician", "wants_beer", "story"]


def logician(i: int) -> str:
    """The agent name of logician i (1-based): ``l1``, ``l2``..."""
    return f"l{i}"


def wants_beer(i: int) -> s.Atom:
    """Logician i wants a beer: ``beer(i)``."""
    return s.Atom("beer", (i,))


def structure(n: int, *, backend: str | None = None) -> KnowledgeStructure:
    """n logicians, each knowing only whether it wants a beer (``beer(i)``); all of them do."""
    atoms = [wants_beer(i) for i in range(1, n + 1)]
    return KnowledgeStructure(atoms, s.TOP, {logician(i): [a] for i, a in enumerate(atoms, 1)}, state=atoms,
                              backend=backend)


def model(n: int) -> KripkeModel:
    """The explicit model of :func:`structure`: 2^n worlds, each logician sees its own wish."""
    return structure(n).to_model()


def story(n: int) -> s.Formula:
    """Nobody knows whether everyone wants a beer; after logicians 1..n-1 say "I don't know", the last
    knows that everyone does (SMCDEL's ``thirstyF``)."""
    everyone = s.conjunction([wants_beer(i) for i in range(1, n + 1)])
    doesnt_know: list[s.Formula] = [s.Not(s.KnowsWhether(logician(i), everyone)) for i in range(1, n + 1)]
    last: s.Formula = s.Knows(logician(n), everyone)
    for i in range(n - 1, 0, -1):
        last = s.Announce(doesnt_know[i - 1], last)
    return s.conjunction(doesnt_know) & last
