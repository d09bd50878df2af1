"""Consecutive numbers: a and b are told numbers in ``0..limit`` that are consecutive, each only its own.

The dialogue "a: I don't know your number. b: I don't know yours. a: now I know yours. b: now I know
yours too" holds at (2, 3) when ``limit`` is large enough (>= 6) that the cut-off is not seen.
:func:`model` is the explicit form, :func:`structure` the same pairs as a knowledge structure.

>>> m = model(10)
>>> m.holds(~knows_number("a", "b") & ~knows_number("b", "a"))
True
>>> structure(10).holds(~knows_number("a", "b") & ~knows_number("b", "a"))
True
"""

from __future__ import annotations

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import BlockRelation
from del_core.language.syntax import Atom, Formula, Knows, disjunction
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["model", "structure", "knows_number"]


def model(limit: int = 10, actual: tuple[int, int] = (2, 3)) -> KripkeModel:
    """Worlds ``'x_y'`` with ``|x - y| = 1``; atoms ``num(a, x)`` and ``num(b, y)``; a cannot tell apart
    worlds with the same x, b those with the same y."""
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


def structure(limit: int = 10, actual: tuple[int, int] = (2, 3), *, backend: str | None = None
              ) -> KnowledgeStructure:
    """The same pairs as a knowledge structure (from :func:`model`: each agent observes its number)."""
    return KnowledgeStructure.from_model(model(limit, actual), backend=backend)


def knows_number(agent: str, other: str, limit: int = 10) -> Formula:
    """``agent`` knows ``other``'s number: ``K[agent] num(other, 0) | ... | K[agent] num(other, limit)``."""
    return disjunction([Knows(agent, Atom("num", (other, v))) for v in range(limit + 1)])
