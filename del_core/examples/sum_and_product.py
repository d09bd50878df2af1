"""Sum and Product (Freudenthal): 1 < x < y, x + y <= 100; S knows the sum, P the product. "S: I knew
you didn't know. P: now I know. S: now I know too." The answer is (4, 13) (SMCDEL's ``SumAndProduct``).

>>> solutions(100)
[(4, 13)]
>>> m = model(65)  # the explicit form, a world per pair: 961 worlds; (4, 13) is the answer from 65 on
>>> [(number(w[1:-1].split(","), "x"), number(w[1:-1].split(","), "y")) for w in m.extension(protocol(65))]
[(4, 13)]
"""

from __future__ import annotations

from collections.abc import Iterable

from del_core.explicit.models import KripkeModel
from del_core.language import syntax as s
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["structure", "model", "pairs", "number", "knows_pair", "protocol", "solutions"]


def pairs(limit: int = 100) -> list[tuple[int, int]]:
    """The possible pairs: 1 < x < y, x + y <= limit."""
    return [(x, y) for x in range(2, limit) for y in range(x + 1, limit) if x + y <= limit]


def _width(value: int) -> int:
    return max(1, value.bit_length())


def _layout(limit: int) -> dict[str, list[s.Atom]]:
    possible = pairs(limit)
    widths = {"x": _width(max(x for x, _ in possible)), "y": _width(max(y for _, y in possible)),
              "s": _width(max(x + y for x, y in possible)), "p": _width(max(x * y for x, y in possible))}
    return {name: [s.Atom(name, (k,)) for k in range(width)] for name, width in widths.items()}


def number(state: Iterable[str], name: str) -> int:
    """The number ``x``, ``y``, ``s`` or ``p`` written in a state (bit k is the atom ``name(k)``)."""
    value = 0
    for text in state:
        if text.startswith(name + "(") and text.endswith(")"):
            value |= 1 << int(text[len(name) + 1:-1])
    return value


def structure(limit: int = 100, *, backend: str | None = None) -> KnowledgeStructure:
    """Sum and Product: atoms ``x(k)``, ``y(k)``, ``s(k)``, ``p(k)`` (bit k of x, y, x + y, x * y);
    the states are the possible pairs with their sum and product; agent ``S`` observes the sum bits,
    ``P`` the product bits.

    Variable order: the sum bits, then the bits of x and y interleaved, then the product bits, each
    number most significant bit first. The sum splits the states into its classes, x and y follow
    bit by bit, and the product, a function of them, comes last: the law has 12,532 nodes, against
    21,000-23,000 for x, y, s, p one after the other (SMCDEL's order, either bit order) or with the
    product first.
    """
    layout = _layout(limit)
    xs, ys = layout["x"], layout["y"]
    vocabulary: list[s.Atom] = layout["s"][::-1]
    for k in range(max(len(xs), len(ys)) - 1, -1, -1):
        vocabulary += ([xs[k]] if k < len(xs) else []) + ([ys[k]] if k < len(ys) else [])
    vocabulary += layout["p"][::-1]

    def bits(name: str, value: int) -> list[s.Atom]:
        return [a for k, a in enumerate(layout[name]) if value >> k & 1]

    states = [bits("x", x) + bits("y", y) + bits("s", x + y) + bits("p", x * y) for x, y in pairs(limit)]
    return KnowledgeStructure.from_states(vocabulary, states, {"S": layout["s"], "P": layout["p"]}, backend=backend)


def model(limit: int = 100) -> KripkeModel:
    """The explicit model of :func:`structure`: a world per pair (limit 100: 2,352 worlds)."""
    return structure(limit).to_model()


def knows_pair(agent: str, limit: int = 100) -> s.Formula:
    """``agent`` knows the pair: it knows whether each bit of x and of y is set.

    This is SMCDEL's ``OR over pairs (K[agent] (x, y) = pair)`` in a smaller form: at a state, knowing
    some pair's value is knowing the values of x and y, i.e. knowing whether each of their bits holds
    (S5: what an agent knows is true). Tested equal on small limits.
    """
    layout = _layout(limit)
    return s.conjunction([s.KnowsWhether(agent, a) for a in layout["x"] + layout["y"]])


def protocol(limit: int = 100) -> s.Formula:
    """``f1 & [!f1] f2 & [!f1][!f2] f3``: S knows that P does not know the pair; then P knows it; then
    S knows it too."""
    first = s.Knows("S", s.Not(knows_pair("P", limit)))
    second = knows_pair("P", limit)
    third = knows_pair("S", limit)
    return s.conjunction([first, s.Announce(first, second), s.Announce(first, s.Announce(second, third))])


def solutions(limit: int = 100, *, backend: str | None = None) -> list[tuple[int, int]]:
    """The pairs at which the dialogue holds: ``[(4, 13)]`` for limit 100."""
    ks = structure(limit, backend=backend)
    return [(number(state, "x"), number(state, "y")) for state in ks.states(protocol(limit))]
