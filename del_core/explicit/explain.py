"""Why a formula holds or fails at a world: a short tree, down to atoms, from the checker's own answers.

* ``~f``, ``&``, ``|``, ``->``, ``<->``: the sub-formulas that decide (a false conjunct, a true disjunct...);
* ``K[a] f`` (and ``B``, ``B[a]{c}``, ``SB``, ``M``, ``Bd``, ``Kw``, ``E``, ``D``): when it fails, the world the
  agent considers possible (most plausible, at least as plausible...) where ``f`` fails; when it holds,
  the worlds it looked at;
* ``C[G] f``, ``CB[G] f``: the path of the group's arrows to a world where ``f`` fails;
* ``[!a] f``, ``<!a> f``, ``[^^a] f``, ``[^a] f``: the submodel (or upgraded model) ``f`` was checked in.

Every node's ``holds`` is the checker's answer for its formula at its world in its model.

>>> from del_core import ModelBuilder
>>> m = (ModelBuilder(["a"]).world("w", "p").world("v").partition("a", [["w", "v"]]).designate("w").build())
>>> print(explain(m, "K[a] p", "w"))
K[a] p is false at w: a considers v possible
  p is false at v
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from del_core.explicit.checking import evaluate
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import Relation
from del_core.explicit.upgrades import upgraded
from del_core.language import syntax as s
from del_core.language.parsing import as_formula

__all__ = ["Explanation", "explain"]

MAX_DEPTH = 40


@dataclass(frozen=True)
class Explanation:
    """One node: the formula, the world, the checker's answer, why (a note), and the sub-explanations."""

    formula: s.Formula
    world: str
    holds: bool
    note: str = ""
    because: tuple[Explanation, ...] = ()
    model: KripkeStructure | None = field(default=None, compare=False, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """``{"formula", "world", "holds", "note", "because": [...]}`` (JSON-ready)."""
        return {"formula": str(self.formula), "world": self.world, "holds": self.holds, "note": self.note,
                "because": [b.to_dict() for b in self.because]}

    def nodes(self) -> Iterator[Explanation]:
        """This node and every node below it."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.because))

    def __str__(self) -> str:
        lines: list[str] = []
        stack: list[tuple[Explanation, int]] = [(self, 0)]
        while stack:
            node, depth = stack.pop()
            head = f"{node.formula} is {'true' if node.holds else 'false'} at {node.world}"
            lines.append("  " * depth + head + (f": {node.note}" if node.note else ""))
            stack.extend((child, depth + 1) for child in reversed(node.because))
        return "\n".join(lines)


class _Explainer:
    def __init__(self) -> None:
        self.truth: dict[tuple[int, s.Formula], np.ndarray] = {}

    def value(self, model: KripkeStructure, formula: s.Formula, w: int) -> bool:
        key = (id(model), formula)
        vector = self.truth.get(key)
        if vector is None:
            vector = self.truth[key] = evaluate(model, formula)
        return bool(vector[w])

    def node(self, model: KripkeStructure, f: s.Formula, w: int, depth: int) -> Explanation:
        holds = self.value(model, f, w)
        name = model.worlds[w]
        if depth >= MAX_DEPTH:
            return Explanation(f, name, holds, "(deeper explanation omitted)", model=model)
        note, because = self._why(model, f, w, holds, depth + 1)
        return Explanation(f, name, holds, note, tuple(because), model)

    def _why(self, model: KripkeStructure, f: s.Formula, w: int, holds: bool, d: int
             ) -> tuple[str, list[Explanation]]:
        sub = lambda g, v=w, m=model: self.node(m, g, v, d)  # noqa: E731
        match f:
            case s.Atom() | s.Top() | s.Bottom():
                return "", []
            case s.Not(operand=g):
                return "", [sub(g)]
            case s.And(left=g, right=h) | s.Or(left=g, right=h):
                deciding = [x for x in (g, h) if self.value(model, x, w) == holds]
                return "", [sub(deciding[0])] if deciding and (holds != isinstance(f, s.And)) else \
                    [sub(g), sub(h)]
            case s.Implies(left=g, right=h):
                if not holds:
                    return "", [sub(g), sub(h)]
                return "", [sub(g)] if not self.value(model, g, w) else [sub(h)]
            case s.Iff(left=g, right=h):
                return "", [sub(g), sub(h)]
            case s.Knows(agent=a, operand=g) | s.Possible(agent=a, operand=g):
                return self._modal(model, f, model.knowledge(a), g, w, holds, isinstance(f, s.Knows), d,
                                   f"{a} considers")
            case s.Believes(agent=a, operand=g) | s.BelievesPossible(agent=a, operand=g):
                return self._modal(model, f, model.belief(a), g, w, holds, isinstance(f, s.Believes), d,
                                   f"{a} finds most plausible")
            case s.KnowsWhether(agent=a, operand=g):
                return "", [sub(s.Knows(a, g)), sub(s.Knows(a, s.Not(g)))]
            case s.Everybody(group=group, operand=g):
                return "", [sub(s.Knows(a, g)) for a in dict.fromkeys(group)
                            if self.value(model, s.Knows(a, g), w) == holds][:1 if not holds else None]
            case s.ConditionalBelief() | s.SafeBelief():
                return self._ranked(model, f, w, holds, d)
            case s.Common(group=group, operand=g) | s.CommonBelief(group=group, operand=g):
                knowledge = isinstance(f, s.Common)
                relations = [model.knowledge(a) if knowledge else model.belief(a) for a in dict.fromkeys(group)]
                return self._path(model, relations, g, w, holds, d)
            case s.Distributed(group=group, operand=g):
                seen = self._successors(model.knowledge(group[0]), w)
                for a in group[1:]:
                    seen &= self._successors(model.knowledge(a), w)
                return self._over(model, g, w, seen, holds, d, f"together {','.join(group)} consider")
            case s.Announce(announced=g, operand=h) | s.AnnounceDual(announced=g, operand=h):
                if not self.value(model, g, w):
                    return "the announcement cannot be made here", [sub(g)]
                after = model.restrict(evaluate(model, g))
                v = list(after.worlds).index(model.worlds[w])
                return f"after it, the worlds are {', '.join(after.worlds)}", [sub(g), self.node(after, h, v, d)]
            case s.Upgrade(kind=kind, upgrade=g, operand=h):
                after = upgraded(model, evaluate(model, g), kind)
                return f"after the {kind} upgrade with {g}", [self.node(after, h, w, d)]
        return "(not explained further)", []

    @staticmethod
    def _successors(relation: Relation, w: int) -> set[int]:
        src, dst = relation.pairs()
        return set(dst[src == w].tolist())

    def _modal(self, model: KripkeStructure, f: s.Formula, relation: Relation, g: s.Formula, w: int, holds: bool,
               box: bool, d: int, verb: str) -> tuple[str, list[Explanation]]:
        return self._over(model, g, w, self._successors(relation, w), holds if box else not holds, d, verb,
                          box=box)

    def _over(self, model: KripkeStructure, g: s.Formula, w: int, worlds: set[int], all_hold: bool, d: int,
              verb: str, box: bool = True, suffix: str = " possible") -> tuple[str, list[Explanation]]:
        """A box over ``worlds`` (or a diamond, ``box=False``): a refuting (or witnessing) world, or all."""
        ordered = sorted(worlds)
        names = ", ".join(model.worlds[v] for v in ordered) or "no world"
        wanted = not box  # a diamond is explained by a world where g holds, a box by one where it fails
        if all_hold:
            note = f"{verb} {names}{suffix}" + ("" if box else f"; {g} fails at all of them")
            return note, [self.node(model, g, v, d) for v in ordered[:3]]
        witness = next(v for v in ordered if self.value(model, g, v) == wanted) if ordered else None
        if witness is None:
            return f"{verb} no world{suffix}", []
        return f"{verb} {model.worlds[witness]}{suffix}", [self.node(model, g, witness, d)]

    def _ranked(self, model: KripkeStructure, f: s.Formula, w: int, holds: bool, d: int
                ) -> tuple[str, list[Explanation]]:
        assert isinstance(f, s.ConditionalBelief | s.SafeBelief)
        ranks = model.plausibility(f.agent)
        seen = self._successors(model.knowledge(f.agent), w)
        if isinstance(f, s.ConditionalBelief):
            seen = {v for v in seen if self.value(model, f.condition, v)}
            if ranks is not None and seen:
                best = min(int(ranks[v]) for v in seen)
                seen = {v for v in seen if ranks[v] == best}
            verb = f"{f.agent}'s most plausible {f.condition}-worlds:"
        else:
            if ranks is not None:
                seen = {v for v in seen if ranks[v] <= ranks[w]}
            verb = f"{f.agent} finds at least as plausible:"
        return self._over(model, f.operand, w, seen, holds, d, verb, suffix="")

    def _path(self, model: KripkeStructure, relations: list[Relation], g: s.Formula, w: int, holds: bool, d: int
              ) -> tuple[str, list[Explanation]]:
        if holds:
            return "it holds wherever the group's arrows lead", []
        steps = [relation.pairs() for relation in relations]
        parent: dict[int, int] = {}
        queue = deque([w])
        found = None
        while queue and found is None:
            x = queue.popleft()
            for src, dst in steps:
                for v in dst[src == x].tolist():
                    if v not in parent:
                        parent[v] = x
                        if not self.value(model, g, v):
                            found = v
                            break
                        queue.append(v)
                if found is not None:
                    break
        assert found is not None  # the checker said it fails: some reachable world refutes g
        path = [found]
        while path[-1] != w or len(path) == 1:
            path.append(parent[path[-1]])
            if path[-1] == w:
                break
        names = " -> ".join(model.worlds[v] for v in reversed(path))
        return f"the path {names}", [self.node(model, g, found, d)]


def explain(model: KripkeStructure, formula: s.Formula | str, world: str) -> Explanation:
    """Why ``formula`` holds or fails at ``world`` of ``model`` (see the module docstring)."""
    return _Explainer().node(model, as_formula(formula), model.index(world), 0)
