"""A direct evaluator for small static formulas, the checker's fast path.

Most questions programs ask are shallow: a literal, a conjunction of literals (an action's
precondition), a knowledge or belief operator applied to one (``B[a] ~track(b, 1)``). For those the
labelling of :mod:`del_core.explicit.checking` spends more on its set-up (vocabulary checks, hash-consing,
parent counts, a stack of contexts) than on the answer. :func:`shallow_value` computes such a formula
by plain recursion in the input model, with the same vector operations as the labelling (so the same
answer, bit for bit), and declines -- returns ``None`` -- whatever it does not cover: a dynamic or group
modality, conditional or safe belief, an agent the model does not have, more than :data:`SHALLOW_LIMIT`
nodes. The checker then takes its general path, which also words the errors.

>>> from del_core.examples import muddy_children
>>> from del_core.language.parsing import parse
>>> m = muddy_children.model(3, muddy=[1, 2])
>>> bool(shallow_value(m, parse("K[c1] m1")).any()), shallow_value(m, parse("C[c1,c2] m1")) is None
(False, True)
"""

from __future__ import annotations

import numpy as np

from del_core.explicit.kripke import KripkeStructure
from del_core.language import syntax as s

__all__ = ["SHALLOW_LIMIT", "shallow_value"]

SHALLOW_LIMIT = 16
"""The most formula nodes (counted along the tree) the fast path evaluates."""


class _Declined(Exception):
    """The formula leaves the fast path."""


def shallow_value(model: KripkeStructure, formula: s.Formula) -> np.ndarray | None:
    """``formula``'s truth vector over ``model``'s worlds, or ``None`` outside the fast path (module docstring)."""
    try:
        return _Direct(model).value(formula)
    except _Declined:
        return None


class _Direct:
    """One recursive evaluation, with a budget of nodes."""

    __slots__ = ("model", "left")

    def __init__(self, model: KripkeStructure) -> None:
        self.model = model
        self.left = SHALLOW_LIMIT

    def value(self, node: s.Formula) -> np.ndarray:
        self.left -= 1
        if self.left < 0:
            raise _Declined
        model = self.model
        kind = type(node)
        if kind is s.Atom:
            return model.truth(node)  # type: ignore[arg-type]
        if kind is s.Not:
            return ~self.value(node.operand)  # type: ignore[attr-defined]
        if kind in _BINARY:
            left = self.value(node.left)  # type: ignore[attr-defined]
            right = self.value(node.right)  # type: ignore[attr-defined]
            if kind is s.And:
                return left & right
            if kind is s.Or:
                return left | right
            return ~left | right if kind is s.Implies else left == right
        if kind in _MODAL:
            agent = node.agent  # type: ignore[attr-defined]
            if agent not in model.agents:
                raise _Declined
            operand = self.value(node.operand)  # type: ignore[attr-defined]
            if kind is s.Knows:
                return model.knowledge(agent).box(operand)
            if kind is s.Believes:
                return model.belief(agent).box(operand)
            if kind is s.Possible:
                return model.knowledge(agent).diamond(operand)
            if kind is s.BelievesPossible:
                return model.belief(agent).diamond(operand)
            return model.knowledge(agent).box_either(operand)
        if kind is s.Top:
            return np.ones(model.size, dtype=bool)
        if kind is s.Bottom:
            return np.zeros(model.size, dtype=bool)
        raise _Declined


_BINARY = frozenset({s.And, s.Or, s.Implies, s.Iff})
_MODAL = frozenset({s.Knows, s.Believes, s.Possible, s.BelievesPossible, s.KnowsWhether})
