"""Products of models over disjoint atoms: a state kept as small factors, asked as their product.

The product of models over disjoint atoms has the pairs of worlds as worlds, each agent's relation the
product of its relations (a partition when both are), the designated pairs of designated worlds, and as
plausibility the **sum** of the factors' ranks (an agent without ranks in a factor counts 0 there).
Under the sum, the most plausible part of a product cell is the product of the factors' most plausible
parts, so ``B`` is exact; ``K`` and ``C`` are exact when every agent's relation in every factor is serial.
"""

from __future__ import annotations

from collections.abc import Sequence
from math import prod
from typing import TypeVar

import numpy as np
from scipy import sparse

from del_core.errors import ModelError
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import BlockRelation, EdgeRelation, Relation

__all__ = ["MAX_PRODUCT_WORLDS", "product_model"]

MAX_PRODUCT_WORLDS = 2_000_000

M = TypeVar("M", bound=KripkeStructure)


class _ProductNames(Sequence[str]):
    """World names ``a|b`` of a product, made on demand."""

    def __init__(self, first: Sequence[str], second: Sequence[str]) -> None:
        self._first, self._second = first, second
        self._width = len(second)

    def __len__(self) -> int:
        return len(self._first) * self._width

    def __getitem__(self, i: int) -> str:  # type: ignore[override]
        i = int(i)
        if not 0 <= i < len(self):
            raise IndexError(i)
        return f"{self._first[i // self._width]}|{self._second[i % self._width]}"


def _relation_product(first: Relation, second: Relation, left: np.ndarray, right: np.ndarray) -> Relation:
    """``(w1, w2) R (v1, v2)`` iff ``w1 R1 v1`` and ``w2 R2 v2`` (world ``(i, j)`` is ``i * n2 + j``)."""
    if isinstance(first, BlockRelation) and isinstance(second, BlockRelation) \
            and first.is_partition() and second.is_partition():
        labels = first.labels[left] * second.block_count + second.labels[right]
        return BlockRelation(BlockRelation.compact(labels))
    return EdgeRelation.from_sparse(sparse.csr_array(sparse.kron(first.to_sparse(), second.to_sparse(),
                                                                 format="csr")))


def _product2(first: M, second: M) -> M:
    if set(first.agents) != set(second.agents):
        raise ModelError(f"a product needs the same agents, got {list(first.agents)} and {list(second.agents)}")
    shared = first.atoms & second.atoms
    if shared:
        raise ModelError(f"a product needs disjoint atoms, both factors have {', '.join(sorted(map(str, shared)))}")
    n1, n2 = first.size, second.size
    left = np.repeat(np.arange(n1, dtype=np.int64), n2)
    right = np.tile(np.arange(n2, dtype=np.int64), n1)
    valuation = {a: first.truth(a)[left] for a in first.atoms}
    valuation.update({a: second.truth(a)[right] for a in second.atoms})
    knowledge: dict[str, Relation] = {}
    plausibility: dict[str, np.ndarray] = {}
    for agent in first.agents:
        if first.explicit_belief(agent) is not None or second.explicit_belief(agent) is not None:
            raise ModelError(f"products of explicit belief relations are not supported (agent {agent!r})")
        knowledge[agent] = _relation_product(first.knowledge(agent), second.knowledge(agent), left, right)
        r1, r2 = first.plausibility(agent), second.plausibility(agent)
        if r1 is not None or r2 is not None:
            ranks = np.zeros(n1 * n2, dtype=np.int64)
            if r1 is not None:
                ranks += r1[left]
            if r2 is not None:
                ranks += r2[right]
            plausibility[agent] = ranks
    designated = (first.designated_indices[:, None] * n2 + second.designated_indices[None, :]).reshape(-1)
    return type(first)(_ProductNames(first.worlds, second.worlds), first.agents, valuation, knowledge,
                       designated, plausibility)


def product_model(models: Sequence[M], *, limit: int = MAX_PRODUCT_WORLDS) -> M:
    """The product of models over disjoint atoms (module docstring: relations multiply, ranks add).

    Raises :class:`~del_core.errors.ModelError` when it would have more than ``limit`` worlds.

    >>> from del_core import ModelBuilder
    >>> a = ModelBuilder(["x"]).world("p1", "p").world("p0").partition("x", [["p1", "p0"]]).designate("p1").build()
    >>> b = ModelBuilder(["x"]).world("q1", "q").partition("x", [["q1"]]).designate("q1").build()
    >>> m = product_model([a, b])
    >>> m.size, m.holds("q & K[x] q & ~K[x] p")
    (2, True)
    """
    if not models:
        raise ModelError("a product needs at least one model")
    total = prod(m.size for m in models)
    if total > limit:
        raise ModelError(f"the product of {len(models)} components would have {total:,} worlds, more than the "
                         f"limit of {limit:,}: ask about fewer components at once")
    result = models[0]
    for model in models[1:]:
        result = _product2(result, model)
    return result
