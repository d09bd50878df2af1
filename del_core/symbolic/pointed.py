"""Formulas at one state: the boolean structure is read off the state, BDDs are built only for modalities.

``KnowledgeStructure.holds(f, state)`` used to build ``||f||`` and look the state up in it. The BDD of a
boolean combination of modal formulas can be exponentially larger than its parts (the conjunction of
``~K[ck] (paid(1) <-> coin(1, k))`` over k has 2^k nodes when the coins sit far from the payers), while
the value at one state is the same combination of the parts' values there. So the walk here evaluates
``~``, ``&``, ``|``, ``->``, ``<->``, ``true``, ``false`` and atoms at the state, stopping a conjunction
at its first false conjunct and a disjunction at its first true disjunct, and asks the evaluator for
the BDD of every other sub-formula (``K``, ``M``, ``Kw``, ``E``, ``D``, ``C``, actions...), read at the
state; the evaluator memoises those BDDs per structure.

Announcements are exact pointwise: ``[!g] f`` at s is true when g is false at s, else it is f at s in
the structure after g; ``<!g> f`` is g at s and f at s after g. The law after g needs ``||g||``, so
g itself is read off its BDD (walking it pointwise first made muddy children at n = 60, where every
announcement holds, 1.4 times as slow). Actions stay whole BDDs: the state after an action is not
one state of the structure.
"""

from __future__ import annotations

from collections.abc import Generator

from del_core.language import syntax as s
from del_core.symbolic.frames import Context
from del_core.symbolic.translate import Evaluator

__all__ = ["PointedEvaluation"]

Request = tuple[s.Formula, Context]
Task = Generator[Request, bool, bool]


class PointedEvaluation:
    """The truth values of formulas at one state (given as its true BDD variables), in any context whose
    law the state satisfies; each (context, node) is answered once."""

    def __init__(self, evaluator: Evaluator, state: frozenset[str]) -> None:
        self._evaluator = evaluator
        self._state = state
        self._known: dict[tuple[int, int], bool] = {}

    def holds(self, formula: s.Formula, ctx: Context) -> bool:
        """Whether ``formula`` holds at the state in ``ctx`` (an explicit stack of connective tasks,
        so depth is no problem)."""
        tasks: list[tuple[tuple[int, int], Task]] = []
        answer = self._visit(formula, ctx, tasks)
        while tasks:
            key, task = tasks[-1]
            try:
                node, c = task.send(answer)  # type: ignore[arg-type]  # None starts a fresh task
            except StopIteration as done:
                tasks.pop()
                answer = self._known[key] = done.value
                continue
            answer = self._visit(node, c, tasks)
        assert answer is not None
        return answer

    def _visit(self, node: s.Formula, ctx: Context, tasks: list[tuple[tuple[int, int], Task]]) -> bool | None:
        """The value of ``node`` if it is known or a leaf; else push its task and return ``None``."""
        key = (ctx.key, id(node))
        known = self._known.get(key)
        if known is not None:
            return known
        task = self._task(node, ctx)
        if task is None:
            value = self._known[key] = self._leaf(node, ctx)
            return value
        tasks.append((key, task))
        return None

    def _leaf(self, node: s.Formula, ctx: Context) -> bool:
        """An atom, a constant, or a modal formula (its BDD, read at the state)."""
        match node:
            case s.Atom():
                return ctx.frame.atoms[node] in self._state
            case s.Top() | s.Bottom():
                return isinstance(node, s.Top)
        return self._evaluator.manager.value_at(self._evaluator.truth(node, ctx), self._state)

    def _task(self, node: s.Formula, ctx: Context) -> Task | None:
        """The generator that asks for the parts of a connective or announcement (``None``: a leaf)."""
        match node:
            case s.Not():
                return _negation(node, ctx)
            case s.And():
                return _conjunction(node, ctx)
            case s.Or():
                return _disjunction(node, ctx)
            case s.Implies():
                return _implication(node, ctx)
            case s.Iff():
                return _equivalence(node, ctx)
            case s.Announce():
                return self._announcement(node, ctx)
            case s.AnnounceDual():
                return self._announcement_dual(node, ctx)
        return None

    def _announcement(self, node: s.Announce, ctx: Context) -> Task:
        """``[!g] f``: true where g is false, else f after g."""
        if not self._said(node.announced, ctx):
            return True
        return (yield node.operand, self._evaluator.after(node.announced, ctx))

    def _announcement_dual(self, node: s.AnnounceDual, ctx: Context) -> Task:
        """``<!g> f``: g, and f after g."""
        if not self._said(node.announced, ctx):
            return False
        return (yield node.operand, self._evaluator.after(node.announced, ctx))

    def _said(self, announced: s.Formula, ctx: Context) -> bool:
        """An announced formula at the state, from its BDD: the law after it needs that BDD whenever
        it holds (the usual case), so it is built at once rather than after a pointwise walk."""
        return self._evaluator.manager.value_at(self._evaluator.truth(announced, ctx), self._state)


def _negation(node: s.Not, ctx: Context) -> Task:
    return not (yield node.operand, ctx)


def _conjunction(node: s.And, ctx: Context) -> Task:
    return (yield node.left, ctx) and (yield node.right, ctx)


def _disjunction(node: s.Or, ctx: Context) -> Task:
    return (yield node.left, ctx) or (yield node.right, ctx)


def _implication(node: s.Implies, ctx: Context) -> Task:
    return (not (yield node.left, ctx)) or (yield node.right, ctx)


def _equivalence(node: s.Iff, ctx: Context) -> Task:
    return (yield node.left, ctx) == (yield node.right, ctx)
