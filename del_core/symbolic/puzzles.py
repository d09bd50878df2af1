"""Classic puzzles as knowledge structures, with the formulas that tell them (after SMCDEL's examples).

* :func:`muddy_children` -- n children, child i observes every forehead but its own; the father's
  "at least one of you is muddy", then rounds of "nobody knows whether they are muddy" (the same
  formulas as :mod:`del_core.puzzles`, so both engines answer the same story);
* :func:`dining_cryptographers` -- Chaum's protocol: the NSA or exactly one of n cryptographers paid;
  every pair shares a coin (or neighbours on a ring); each announces the XOR of its coins and whether it
  paid;
* :func:`drinking_logicians` -- "Does everyone want a beer?" "I don't know." ... "Yes!";
* :func:`sum_and_product` -- Freudenthal's puzzle, 1 < x < y, x + y <= 100: S knows the sum, P the
  product; "S: I knew you didn't know. P: now I know. S: now I know too." The answer is (4, 13).

>>> ks = muddy_children(3, muddy=[1, 2])
>>> ks.holds(muddy_story(3, [1, 2]), ks.state), muddy_rounds(5, [1, 2, 4])
(True, 2)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from del_core import syntax as s
from del_core.errors import ModelError
from del_core.symbolic.structure import KnowledgeStructure

__all__ = [
    "muddy_children", "muddy_atom", "child", "father_announcement", "nobody_knows", "muddy_children_know",
    "muddy_story", "muddy_rounds",
    "dining_cryptographers", "cryptographer", "paid", "exactly_one", "coin", "dc_reveal", "dc_reveals",
    "announce_whether", "dc_check_formula", "dc_protocol_formula", "xor",
    "drinking_logicians", "logician", "wants_beer", "drinking_formula",
    "sum_and_product", "sap_pairs", "sap_number", "sap_knows_pair", "sap_protocol", "sap_solutions",
]


# -- muddy children -------------------------------------------------------------------------------------


def child(i: int) -> str:
    """The agent name of child ``i`` (1-based): ``c1``, ``c2``..."""
    return f"c{i}"


def muddy_atom(i: int) -> s.Atom:
    """"Child i is muddy": ``m1``, ``m2``..."""
    return s.Atom(f"m{i}")


def muddy_children(n: int, muddy: Iterable[int] = (), *, backend: str | None = None) -> KnowledgeStructure:
    """The muddy children structure: atoms ``m1..mn`` (in that order), law ``true``, child ``ci``
    observing every ``mj`` but ``mi``; the actual state has the ``muddy`` children (1-based) muddy."""
    if n < 1:
        raise ModelError("muddy children: n must be at least 1")
    muddy = sorted(set(muddy))
    if any(not 1 <= i <= n for i in muddy):
        raise ModelError(f"muddy children: children are numbered 1..{n}")
    atoms = [muddy_atom(i) for i in range(1, n + 1)]
    observables = {child(i): [a for j, a in enumerate(atoms, 1) if j != i] for i in range(1, n + 1)}
    return KnowledgeStructure(atoms, s.TOP, observables, state=[muddy_atom(i) for i in muddy], backend=backend)


def father_announcement(n: int) -> s.Formula:
    """"At least one of you is muddy": ``m1 | ... | mn``."""
    return s.disjunction([muddy_atom(i) for i in range(1, n + 1)])


def nobody_knows(n: int) -> s.Formula:
    """"Nobody knows whether they are muddy": ``~Kw[c1] m1 & ... & ~Kw[cn] mn``."""
    return s.conjunction([s.Not(s.KnowsWhether(child(i), muddy_atom(i))) for i in range(1, n + 1)])


def muddy_children_know(muddy: Iterable[int]) -> s.Formula:
    """Every muddy child knows that it is muddy."""
    return s.conjunction([s.Knows(child(i), muddy_atom(i)) for i in sorted(set(muddy))])


def muddy_story(n: int, muddy: Iterable[int]) -> s.Formula:
    """The whole story: after the father and k-2 rounds of "nobody knows", the k muddy children do not
    know yet, and after one more round they all know (as :func:`del_core.puzzles.muddy_story`)."""
    muddy = sorted(set(muddy))
    k = len(muddy)
    know = muddy_children_know(muddy)
    story: s.Formula = know if k < 2 else s.Not(know) & s.Announce(nobody_knows(n), know)
    for _ in range(k - 2):
        story = s.Announce(nobody_knows(n), story)
    return s.Announce(father_announcement(n), story)


def muddy_rounds(n: int, muddy: Iterable[int], *, backend: str | None = None) -> int:
    """How many rounds of "nobody knows" it takes, after the father, until every muddy child knows
    (k - 1 for k muddy children), by announcing on the structure round after round."""
    muddy = sorted(set(muddy))
    if not muddy:
        raise ModelError("muddy children: with no muddy child the father's announcement is false")
    ks = muddy_children(n, muddy, backend=backend).announce(father_announcement(n))
    know = muddy_children_know(muddy)
    rounds = 0
    while not ks.holds(know, ks.state):
        ks = ks.announce(nobody_knows(n))
        rounds += 1
        if ks.state is None:  # pragma: no cover - "nobody knows" is true until they know
            raise ModelError("muddy children: the story broke off")
    return rounds


# -- dining cryptographers --------------------------------------------------------------------------------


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


def dining_cryptographers(n: int, payer: int = 1, coins: Iterable[tuple[int, int]] = (), *, shared: str = "all",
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


def dc_reveal(n: int, i: int, *, shared: str = "all") -> s.Formula:
    """What cryptographer i announces: the XOR of whether it paid and its coins."""
    return xor([paid(i), *_coins_of(n, shared)[i]])


def dc_reveals(n: int, *, shared: str = "all") -> s.Formula:
    """The XOR of every announcement (each coin counted twice: whether a cryptographer paid)."""
    owned = _coins_of(n, shared)
    return xor([xor([paid(i), *owned[i]]) for i in range(1, n + 1)])


def announce_whether(announced: s.Formula, then: s.Formula) -> s.Formula:
    """SMCDEL's ``[?! f] g``, the public announcement of whether f: ``[!f] g & [!~f] g``."""
    return s.And(s.Announce(announced, then), s.Announce(s.Not(announced), then))


def dc_check_formula(n: int, *, shared: str = "all") -> s.Formula:
    """SMCDEL's benchmark formula, valid on :func:`dining_cryptographers`: if cryptographer 1 did not
    pay, then after the XOR of the announcements is announced it knows that nobody paid, or that one
    of the others paid without knowing which one."""
    others = range(2, n + 1)
    nobody = s.Knows(cryptographer(1), s.conjunction([s.Not(paid(k)) for k in range(1, n + 1)]))
    someone = s.Knows(cryptographer(1), s.disjunction([paid(k) for k in others]))
    not_who = s.conjunction([s.Not(s.Knows(cryptographer(1), paid(k))) for k in others])
    return s.Implies(s.Not(paid(1)), announce_whether(dc_reveals(n, shared=shared), nobody | (someone & not_who)))


def dc_protocol_formula(n: int, *, shared: str = "all") -> s.Formula:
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


# -- drinking logicians --------------------------------------------------------------------------------------


def logician(i: int) -> str:
    """The agent name of logician i (1-based): ``l1``, ``l2``..."""
    return f"l{i}"


def wants_beer(i: int) -> s.Atom:
    return s.Atom("beer", (i,))


def drinking_logicians(n: int, *, backend: str | None = None) -> KnowledgeStructure:
    """n logicians, each knowing only whether it wants a beer (``beer(i)``); all of them do."""
    atoms = [wants_beer(i) for i in range(1, n + 1)]
    return KnowledgeStructure(atoms, s.TOP, {logician(i): [a] for i, a in enumerate(atoms, 1)}, state=atoms,
                              backend=backend)


def drinking_formula(n: int) -> s.Formula:
    """Nobody knows whether everyone wants a beer; after logicians 1..n-1 say "I don't know", the last
    knows that everyone does (SMCDEL's ``thirstyF``)."""
    everyone = s.conjunction([wants_beer(i) for i in range(1, n + 1)])
    doesnt_know: list[s.Formula] = [s.Not(s.KnowsWhether(logician(i), everyone)) for i in range(1, n + 1)]
    last: s.Formula = s.Knows(logician(n), everyone)
    for i in range(n - 1, 0, -1):
        last = s.Announce(doesnt_know[i - 1], last)
    return s.conjunction(doesnt_know) & last


# -- sum and product ---------------------------------------------------------------------------------------


def sap_pairs(limit: int = 100) -> list[tuple[int, int]]:
    """The possible pairs: 1 < x < y, x + y <= limit."""
    return [(x, y) for x in range(2, limit) for y in range(x + 1, limit) if x + y <= limit]


def _width(value: int) -> int:
    return max(1, value.bit_length())


def _sap_layout(limit: int) -> dict[str, list[s.Atom]]:
    pairs = sap_pairs(limit)
    widths = {"x": _width(max(x for x, _ in pairs)), "y": _width(max(y for _, y in pairs)),
              "s": _width(max(x + y for x, y in pairs)), "p": _width(max(x * y for x, y in pairs))}
    return {name: [s.Atom(name, (k,)) for k in range(width)] for name, width in widths.items()}


def sap_number(state: Iterable[str], name: str) -> int:
    """The number ``x``, ``y``, ``s`` or ``p`` written in a state (bit k is the atom ``name(k)``)."""
    value = 0
    for text in state:
        if text.startswith(name + "(") and text.endswith(")"):
            value |= 1 << int(text[len(name) + 1:-1])
    return value


def sum_and_product(limit: int = 100, *, backend: str | None = None) -> KnowledgeStructure:
    """Sum and Product: atoms ``x(k)``, ``y(k)``, ``s(k)``, ``p(k)`` (bit k of x, y, x + y, x * y);
    the states are the possible pairs with their sum and product; agent ``S`` observes the sum bits,
    ``P`` the product bits.

    Variable order: the sum bits, then the bits of x and y interleaved, then the product bits, each
    number most significant bit first. The sum splits the states into its classes, x and y follow
    bit by bit, and the product, a function of them, comes last: the law has 12,532 nodes, against
    21,000-23,000 for x, y, s, p one after the other (SMCDEL's order, either bit order) or with the
    product first.
    """
    layout = _sap_layout(limit)
    xs, ys = layout["x"], layout["y"]
    vocabulary: list[s.Atom] = layout["s"][::-1]
    for k in range(max(len(xs), len(ys)) - 1, -1, -1):
        vocabulary += ([xs[k]] if k < len(xs) else []) + ([ys[k]] if k < len(ys) else [])
    vocabulary += layout["p"][::-1]

    def bits(name: str, value: int) -> list[s.Atom]:
        return [a for k, a in enumerate(layout[name]) if value >> k & 1]

    states = [bits("x", x) + bits("y", y) + bits("s", x + y) + bits("p", x * y) for x, y in sap_pairs(limit)]
    return KnowledgeStructure.from_states(vocabulary, states, {"S": layout["s"], "P": layout["p"]}, backend=backend)


def sap_knows_pair(agent: str, limit: int = 100) -> s.Formula:
    """``agent`` knows the pair: it knows whether each bit of x and of y is set.

    This is SMCDEL's ``OR over pairs (K[agent] (x, y) = pair)`` in a smaller form: at a state, knowing
    some pair's value is knowing the values of x and y, i.e. knowing whether each of their bits holds
    (S5: what an agent knows is true). Tested equal on small limits.
    """
    layout = _sap_layout(limit)
    return s.conjunction([s.KnowsWhether(agent, a) for a in layout["x"] + layout["y"]])


def sap_protocol(limit: int = 100) -> s.Formula:
    """``f1 & [!f1] f2 & [!f1][!f2] f3``: S knows that P does not know the pair; then P knows it; then
    S knows it too."""
    first = s.Knows("S", s.Not(sap_knows_pair("P", limit)))
    second = sap_knows_pair("P", limit)
    third = sap_knows_pair("S", limit)
    return s.conjunction([first, s.Announce(first, second), s.Announce(first, s.Announce(second, third))])


def sap_solutions(limit: int = 100, *, backend: str | None = None) -> list[tuple[int, int]]:
    """The pairs at which the dialogue holds: ``[(4, 13)]`` for limit 100."""
    ks = sum_and_product(limit, backend=backend)
    return [(sap_number(state, "x"), sap_number(state, "y")) for state in ks.states(sap_protocol(limit))]
