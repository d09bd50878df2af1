"""Dining cryptographers (Chaum): the NSA or exactly one of n cryptographers paid; every pair shares a
coin (or neighbours on a ring); each announces the XOR of its coins and whether it paid. The XOR of
the announcements says whether a cryptographer paid, and no one learns which (SMCDEL's
``DiningCrypto``).

:func:`structure` is the natural form (SMCDEL's benchmark runs it at n = 40: 781 coins);
:func:`model` is the explicit model of a small one.

>>> structure(3, payer=1).holds(protocol_formula(3)), model(3, payer=1).holds(protocol_formula(3))
(True, True)
>>> structure(40, payer=0).valid(check_formula(40))
True
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from del_core.errors import ModelError
from del_core.explicit.models import KripkeModel
from del_core.language import syntax as s
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["structure", "model", "cryptographer", "paid", "coin", "xor", "exactly_one", "reveal", "reveals",
           "announce_whether", "check_formula", "protocol_formula"]


def cryptographer(i: int) -> str:
    """The agent name of cryptographer i (1-based): ``c1``, ``c2``..."""
    return f"c{i}"


def paid(i: int) -> s.Atom:
    """``paid(0)``: the NSA paid; ``paid(i)``: cryptographer i paid (1-based)."""
    return s.Atom("paid", (i,))


def coin(i: int, j: int) -> s.Atom:
    """The coin shared by cryptographers i < j."""
    return s.Atom("coin", (min(i, j), max(i, j)))


def _pairs(n: int, shared: str) -> list[tuple[int, int]]:
    if shared == "all":
        return [(i, j) for i in range(1, n + 1) for j in range(i + 1, n + 1)]
    if shared == "ring":
        return sorted({(min(i, i % n + 1), max(i, i % n + 1)) for i in range(1, n + 1) if n > 1})
    raise ModelError(f"dining cryptographers: shared must be 'all' or 'ring', got {shared!r}")


def xor(formulas: Sequence[s.Formula]) -> s.Formula:
    """Exclusive or of any number of formulas (``false`` for none), as a balanced tree of
    ``~(f <-> g)``: a parity's BDD is linear in its atoms, and pairing halves keeps every intermediate
    parity small (a left chain over the n^2 coins of the dining cryptographers rebuilt a long parity
    at every step)."""
    layer = list(formulas)
    if not layer:
        return s.BOTTOM
    while len(layer) > 1:
        paired = [s.Not(s.Iff(layer[i], layer[i + 1])) for i in range(0, len(layer) - 1, 2)]
        layer = paired + ([layer[-1]] if len(layer) % 2 else [])
    return layer[0]


def _coins_of(n: int, shared: str) -> dict[int, list[s.Atom]]:
    """Each cryptographer's coins, in vocabulary order (one atom object per coin)."""
    coins: dict[int, list[s.Atom]] = {i: [] for i in range(1, n + 1)}
    for a, b in _pairs(n, shared):
        atom = coin(a, b)
        coins[a].append(atom)
        coins[b].append(atom)
    for i in coins:
        coins[i].sort(key=lambda c: c.args)
    return coins


def exactly_one(atoms: Sequence[s.Atom]) -> s.Formula:
    """Exactly one of the atoms is true: ``S_0 & AND_k (a_k -> ~S_(k+1))`` with the suffix
    disjunctions ``S_k = a_k | S_(k+1)`` shared, so the formula has O(n) nodes (O(n^2) as text)."""
    suffix: list[s.Formula] = [s.BOTTOM] * (len(atoms) + 1)
    for k in range(len(atoms) - 1, -1, -1):
        suffix[k] = atoms[k] if k == len(atoms) - 1 else s.Or(atoms[k], suffix[k + 1])
    parts = [suffix[0]] + [s.Implies(atoms[k], s.Not(suffix[k + 1])) for k in range(len(atoms) - 1)]
    return s.conjunction(parts)


def structure(n: int, payer: int = 1, coins: Iterable[tuple[int, int]] = (), *, shared: str = "all",
              backend: str | None = None) -> KnowledgeStructure:
    """n cryptographers; the NSA (``payer=0``) or exactly one of them paid; every pair shares a coin
    (``shared="all"``, SMCDEL's benchmark: n(n-1)/2 coins) or only neighbours (``"ring"``).

    Variable order: ``paid(0)``, then for each cryptographer j its ``paid(j)`` followed by the coins it
    shares with the earlier ones, ``coin(1, j) .. coin(j-1, j)``. The law (exactly one payer) mentions
    only the payers, each reveal is a parity of atoms: both are linear in any order. What cryptographer
    k knows about a coin it shares with cryptographer 1 hangs on ``paid(k)`` (``K[ck] (paid(1) <->
    coin(1, k))`` is ``paid(k) & ~coin(1, k)``), so the coin sits next to it: the conjunction of the
    negations over k stays linear (39 conjuncts at n = 40: 121 nodes with the law), where the coins
    in cryptographer 1's block (each cryptographer followed by its coins with the later ones) made it
    2^k nodes.
    ``coins`` lists the coins that came up heads in the actual state.
    """
    if n < 2:
        raise ModelError("dining cryptographers: n must be at least 2")
    if not 0 <= payer <= n:
        raise ModelError(f"dining cryptographers: the payer is 0 (the NSA) or 1..{n}")
    owned = _coins_of(n, shared)
    payers = [paid(i) for i in range(n + 1)]
    vocabulary: list[s.Atom] = [payers[0]]
    for j in range(1, n + 1):
        vocabulary.append(payers[j])
        vocabulary.extend(c for c in owned[j] if c.args[1] == j)
    observables = {cryptographer(i): [payers[i], *owned[i]] for i in range(1, n + 1)}
    heads = [coin(a, b) for a, b in coins]
    return KnowledgeStructure(vocabulary, exactly_one(payers), observables, state=[payers[payer], *heads],
                              backend=backend)


def model(n: int, payer: int = 1, coins: Iterable[tuple[int, int]] = (), *, shared: str = "all") -> KripkeModel:
    """The explicit model of :func:`structure` (a world per state: (n + 1) x 2^coins; small n only)."""
    return structure(n, payer, coins, shared=shared).to_model()


def reveal(n: int, i: int, *, shared: str = "all") -> s.Formula:
    """What cryptographer i announces: the XOR of whether it paid and its coins."""
    return xor([paid(i), *_coins_of(n, shared)[i]])


def reveals(n: int, *, shared: str = "all") -> s.Formula:
    """The XOR of every announcement (each coin counted twice: whether a cryptographer paid)."""
    owned = _coins_of(n, shared)
    return xor([xor([paid(i), *owned[i]]) for i in range(1, n + 1)])


def announce_whether(announced: s.Formula, then: s.Formula) -> s.Formula:
    """SMCDEL's ``[?! f] g``, the public announcement of whether f: ``[!f] g & [!~f] g``."""
    return s.And(s.Announce(announced, then), s.Announce(s.Not(announced), then))


def check_formula(n: int, *, shared: str = "all") -> s.Formula:
    """SMCDEL's benchmark formula, valid on :func:`structure`: if cryptographer 1 did not
    pay, then after the XOR of the announcements is announced it knows that nobody paid, or that one
    of the others paid without knowing which one."""
    others = range(2, n + 1)
    nobody = s.Knows(cryptographer(1), s.conjunction([s.Not(paid(k)) for k in range(1, n + 1)]))
    someone = s.Knows(cryptographer(1), s.disjunction([paid(k) for k in others]))
    not_who = s.conjunction([s.Not(s.Knows(cryptographer(1), paid(k))) for k in others])
    return s.Implies(s.Not(paid(1)), announce_whether(reveals(n, shared=shared), nobody | (someone & not_who)))


def protocol_formula(n: int, *, shared: str = "all") -> s.Formula:
    """After every cryptographer announces (whether) its reveal, everyone knows whether the NSA paid,
    and if cryptographer i paid, no other one knows it (SMCDEL's ``genDcCheckForm``)."""
    everyone = s.conjunction([s.KnowsWhether(cryptographer(i), paid(0)) for i in range(1, n + 1)])
    others_do_not_know: list[s.Formula] = [
        s.Implies(paid(i), s.conjunction([s.Not(s.Knows(cryptographer(k), paid(i))) for k in range(1, n + 1)
                                          if k != i]))
        for i in range(1, n + 1)]
    nobody_knows_who = s.conjunction(others_do_not_know)
    result: s.Formula = everyone & nobody_knows_who
    owned = _coins_of(n, shared)
    for i in range(n, 0, -1):
        result = announce_whether(xor([paid(i), *owned[i]]), result)
    return result
