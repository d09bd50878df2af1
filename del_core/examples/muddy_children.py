"""Muddy children: n children, child ``ci`` sees every forehead but its own; the father says "at least
one of you is muddy", then, round after round, "nobody knows whether they are muddy" is true until the
muddy ones know (van Ditmarsch, van der Hoek and Kooi, ch. 4; SMCDEL's ``MuddyChildren``).

Both forms over the atoms ``m1..mn`` and the agents ``c1..cn``: :func:`model` has the 2^n worlds as
arrays (up to n = 26), :func:`structure` is a knowledge structure on BDDs for any n.

>>> model(3, muddy=[1, 2]).holds(story(3, [1, 2]))
True
>>> rounds(5, [1, 2, 4])
2
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import BlockRelation
from del_core.language import syntax as s
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["child", "muddy_atom", "model", "structure", "father_announcement", "nobody_knows", "children_know",
           "story", "rounds"]


class _BitNames(Sequence[str]):
    """World names of muddy children, computed on demand: ``'101'`` = children 1 and 3 muddy."""

    def __init__(self, n: int) -> None:
        self._n = n

    def __len__(self) -> int:
        return 1 << self._n

    def __getitem__(self, index: int) -> str:  # type: ignore[override]
        if not 0 <= index < len(self):
            raise IndexError(index)
        return "".join("1" if index >> i & 1 else "0" for i in range(self._n))


def child(i: int) -> str:
    """The agent name of child ``i`` (1-based): ``c1``, ``c2``..."""
    return f"c{i}"


def muddy_atom(i: int) -> s.Atom:
    """The atom "child i is muddy": ``m1``, ``m2``..."""
    return s.Atom(f"m{i}")


def _muddy(n: int, muddy: Iterable[int]) -> list[int]:
    chosen = sorted(set(muddy))
    if any(not 1 <= i <= n for i in chosen):
        raise ModelError(f"muddy children: children are numbered 1..{n}")
    return chosen


def model(n: int, muddy: Iterable[int]) -> KripkeModel:
    """The explicit model: 2^n worlds, child ``ci`` sees everyone's forehead but its own.

    World index bit ``i-1`` says whether child i is muddy; the partition of child i pairs the worlds
    that differ only in that bit. ``muddy`` lists the muddy children (1-based) of the actual world.
    """
    if not 1 <= n <= 26:
        raise ModelError("muddy children: n must be between 1 and 26")
    chosen = _muddy(n, muddy)
    worlds = np.arange(1 << n, dtype=np.int64)
    valuation = {muddy_atom(i + 1): (worlds >> i & 1).astype(bool) for i in range(n)}
    knowledge = {child(i + 1): BlockRelation(worlds & ~(1 << i)) for i in range(n)}
    actual = sum(1 << (i - 1) for i in chosen)
    return KripkeModel(_BitNames(n), [child(i + 1) for i in range(n)], valuation, knowledge, [actual])


def structure(n: int, muddy: Iterable[int] = (), *, backend: str | None = None) -> KnowledgeStructure:
    """The knowledge structure: atoms ``m1..mn`` (in that order), law ``true``, child ``ci`` observing
    every ``mj`` but ``mi``; the actual state has the ``muddy`` children (1-based) muddy."""
    if n < 1:
        raise ModelError("muddy children: n must be at least 1")
    chosen = _muddy(n, muddy)
    atoms = [muddy_atom(i) for i in range(1, n + 1)]
    observables = {child(i): [a for j, a in enumerate(atoms, 1) if j != i] for i in range(1, n + 1)}
    return KnowledgeStructure(atoms, s.TOP, observables, state=[muddy_atom(i) for i in chosen], backend=backend)


def father_announcement(n: int) -> s.Formula:
    """"At least one of you is muddy": ``m1 | m2 | ... | mn``."""
    return s.disjunction([muddy_atom(i + 1) for i in range(n)])


def nobody_knows(n: int) -> s.Formula:
    """"Nobody knows whether they are muddy": ``~Kw[c1] m1 & ... & ~Kw[cn] mn``."""
    return s.conjunction([s.Not(s.KnowsWhether(child(i + 1), muddy_atom(i + 1))) for i in range(n)])


def children_know(muddy: Iterable[int]) -> s.Formula:
    """Every muddy child knows that it is muddy."""
    return s.conjunction([s.Knows(child(i), muddy_atom(i)) for i in sorted(set(muddy))])


def story(n: int, muddy: Iterable[int]) -> s.Formula:
    """The whole story as one formula: after the father and k-2 rounds of "nobody knows", the k muddy
    children do not know yet, and after one more round they all know.

    ``[!father] [!nobody]^(k-2) (~know & [!nobody] know)`` for k >= 2, ``[!father] know`` for k = 1.
    """
    chosen = sorted(set(muddy))
    k = len(chosen)
    know = children_know(chosen)
    told: s.Formula = know if k < 2 else s.Not(know) & s.Announce(nobody_knows(n), know)
    for _ in range(k - 2):
        told = s.Announce(nobody_knows(n), told)
    return s.Announce(father_announcement(n), told)


def rounds(n: int, muddy: Iterable[int], *, backend: str | None = None) -> int:
    """How many rounds of "nobody knows" it takes, after the father, until every muddy child knows
    (k - 1 for k muddy children), by announcing on the structure round after round."""
    chosen = sorted(set(muddy))
    if not chosen:
        raise ModelError("muddy children: with no muddy child the father's announcement is false")
    ks = structure(n, chosen, backend=backend).announce(father_announcement(n))
    know = children_know(chosen)
    count = 0
    while not ks.holds(know, ks.state):
        ks = ks.announce(nobody_knows(n))
        count += 1
        if ks.state is None:  # pragma: no cover - "nobody knows" is true until they know
            raise ModelError("muddy children: the story broke off")
    return count
