"""Three cards: cards 0, 1, 2 dealt to agents a, b, c; each sees its own card. Actual deal: a=0, b=1,
c=2 (the "hexa" model of van Ditmarsch, van der Hoek and Kooi).

Atoms ``has(x, k)``; worlds are named by the deal, e.g. ``'012'``. :func:`model` is the explicit form,
:func:`structure` the same six deals as a knowledge structure.

>>> model().holds("K[a] has(a, 0) & ~K[a] has(b, 1) & K[a] (has(b, 1) | has(b, 2))")
True
>>> structure().holds("K[a] has(a, 0) & ~K[a] has(b, 1) & K[a] (has(b, 1) | has(b, 2))")
True
"""

from __future__ import annotations

import itertools

import numpy as np

from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import BlockRelation
from del_core.language.syntax import Atom
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["model", "structure"]


def model() -> KripkeModel:
    """The six deals as an explicit model; each agent's partition groups the deals of its own card."""
    deals = list(itertools.permutations(range(3)))
    agents = ["a", "b", "c"]
    valuation = {Atom("has", (agent, card)): np.array([d[i] == card for d in deals])
                 for i, agent in enumerate(agents) for card in range(3)}
    knowledge = {agent: BlockRelation(np.array([d[i] for d in deals])) for i, agent in enumerate(agents)}
    names = ["".join(map(str, d)) for d in deals]
    return KripkeModel(names, agents, valuation, knowledge, [names.index("012")])


def structure(*, backend: str | None = None) -> KnowledgeStructure:
    """The same deals as a knowledge structure (from :func:`model`: each agent observes its own card)."""
    return KnowledgeStructure.from_model(model(), backend=backend)
