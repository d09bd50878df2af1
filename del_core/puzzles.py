"""Classic epistemic models with the formulas that tell their stories.

* :func:`muddy_children` -- n children, some muddy; the father's announcement and the rounds of
  "nobody knows whether they are muddy" (van Ditmarsch, van der Hoek and Kooi, ch. 4);
* :func:`three_cards` -- the "hexa" model: cards 0, 1, 2 dealt to a, b, c;
* :func:`consecutive_numbers` -- a and b are told consecutive natural numbers, each only its own.

Their symbolic versions, as knowledge structures on BDDs for sizes no explicit model reaches (muddy
children, dining cryptographers, drinking logicians, Sum and Product), are :mod:`symbolic`
(:mod:`del_core.symbolic.puzzles`).

>>> m = muddy_children(3, muddy=[1, 2])
>>> m.holds(muddy_story(3, [1, 2]))
True
>>> kids = symbolic.muddy_children(30, muddy=range(1, 31))  # 2^30 states
>>> kids.holds(symbolic.muddy_story(30, range(1, 31)), kids.state)
True
"""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.models import KripkeModel
from del_core.relations import BlockRelation
from del_core.symbolic import puzzles as symbolic
from del_core.syntax import Announce, Atom, Formula, Knows, KnowsWhether, Not, conjunction, disjunction

__all__ = [
    "muddy_children", "muddy_atom", "child", "father_announcement", "nobody_knows", "muddy_children_know",
    "muddy_story", "three_cards", "consecutive_numbers", "knows_number", "symbolic",
]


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


def muddy_atom(i: int) -> Atom:
    """The atom "child i is muddy": ``m1``, ``m2``..."""
    return Atom(f"m{i}")


def muddy_children(n: int, muddy: Iterable[int]) -> KripkeModel:
    """The muddy children model: 2^n worlds, child ``ci`` sees everyone's forehead but its own.

    World index bit ``i-1`` says whether child i is muddy; the partition of child i pairs the worlds
    that differ only in that bit. ``muddy`` lists the muddy children (1-based) of the actual world.
    """
    if not 1 <= n <= 26:
        raise ModelError("muddy children: n must be between 1 and 26")
    muddy = sorted(set(muddy))
    if any(not 1 <= i <= n for i in muddy):
        raise ModelError(f"muddy children: children are numbered 1..{n}")
    worlds = np.arange(1 << n, dtype=np.int64)
    valuation = {muddy_atom(i + 1): (worlds >> i & 1).astype(bool) for i in range(n)}
    knowledge = {child(i + 1): BlockRelation(worlds & ~(1 << i)) for i in range(n)}
    actual = sum(1 << (i - 1) for i in muddy)
    return KripkeModel(_BitNames(n), [child(i + 1) for i in range(n)], valuation, knowledge, [actual])


def father_announcement(n: int) -> Formula:
    """"At least one of you is muddy": ``m1 | m2 | ... | mn``."""
    return disjunction([muddy_atom(i + 1) for i in range(n)])


def nobody_knows(n: int) -> Formula:
    """"Nobody knows whether they are muddy": ``~Kw[c1] m1 & ... & ~Kw[cn] mn``."""
    return conjunction([Not(KnowsWhether(child(i + 1), muddy_atom(i + 1))) for i in range(n)])


def muddy_children_know(muddy: Iterable[int]) -> Formula:
    """Every muddy child knows that it is muddy."""
    return conjunction([Knows(child(i), muddy_atom(i)) for i in sorted(set(muddy))])


def muddy_story(n: int, muddy: Iterable[int]) -> Formula:
    """The whole story as one formula: after the father and k-2 rounds of "nobody knows", the k muddy
    children do not know yet, and after one more round they all know.

    ``[!father] [!nobody]^(k-2) (~know & [!nobody] know)`` for k >= 2, ``[!father] know`` for k = 1.
    """
    muddy = sorted(set(muddy))
    k = len(muddy)
    know = muddy_children_know(muddy)
    story: Formula = know if k < 2 else Not(know) & Announce(nobody_knows(n), know)
    for _ in range(k - 2):
        story = Announce(nobody_knows(n), story)
    return Announce(father_announcement(n), story)


def three_cards() -> KripkeModel:
    """Cards 0, 1, 2 dealt to agents a, b, c; each sees its own card. Actual deal: a=0, b=1, c=2.

    Atoms ``has(x, k)``; worlds are named by the deal, e.g. ``'012'``.

    >>> m = three_cards()
    >>> m.holds("K[a] has(a, 0) & ~K[a] has(b, 1) & K[a] (has(b, 1) | has(b, 2))")
    True
    """
    deals = list(itertools.permutations(range(3)))
    agents = ["a", "b", "c"]
    valuation = {Atom("has", (agent, card)): np.array([d[i] == card for d in deals])
                 for i, agent in enumerate(agents) for card in range(3)}
    knowledge = {agent: BlockRelation(np.array([d[i] for d in deals])) for i, agent in enumerate(agents)}
    names = ["".join(map(str, d)) for d in deals]
    return KripkeModel(names, agents, valuation, knowledge, [names.index("012")])


def consecutive_numbers(limit: int = 10, actual: tuple[int, int] = (2, 3)) -> KripkeModel:
    """a and b are told numbers in ``0..limit`` that are consecutive; each is told only its own.

    The dialogue "a: I don't know your number. b: I don't know yours. a: now I know yours. b: now I
    know yours too" holds at (2, 3) when ``limit`` is large enough (>= 6) that the cut-off is not seen.

    Worlds ``'x,y'`` with ``|x - y| = 1``; atoms ``num(a, x)`` and ``num(b, y)``; a cannot tell apart
    worlds with the same x, b those with the same y.
    """
    pairs = [(x, y) for x in range(limit + 1) for y in range(limit + 1) if abs(x - y) == 1]
    if actual not in pairs:
        raise ModelError(f"consecutive numbers: {actual} is not a pair of consecutive numbers up to {limit}")
    xs = np.array([x for x, _ in pairs])
    ys = np.array([y for _, y in pairs])
    valuation = {Atom("num", ("a", v)): xs == v for v in range(limit + 1)}
    valuation |= {Atom("num", ("b", v)): ys == v for v in range(limit + 1)}
    knowledge = {"a": BlockRelation(xs), "b": BlockRelation(ys)}
    names = [f"{x}_{y}" for x, y in pairs]
    return KripkeModel(names, ["a", "b"], valuation, knowledge, [pairs.index(actual)])


def knows_number(agent: str, other: str, limit: int = 10) -> Formula:
    """``agent`` knows ``other``'s number: ``K[agent] num(other, 0) | ... | K[agent] num(other, limit)``."""
    return disjunction([Knows(agent, Atom("num", (other, v))) for v in range(limit + 1)])
