"""Formulas to BDDs on knowledge structures (van Benthem, van Eijck, Gattinger and Su, *Symbolic model
checking for Dynamic Epistemic Logic*, 2015): the boolean translation ``||f||_F`` of every formula.

For a structure ``F = (V, theta, O_1..O_n)`` (vocabulary, state law, observed atoms), with
``U_i = V - O_i`` the atoms agent i does not observe:

* atoms, ``true``/``false`` and the connectives translate to themselves;
* ``K[i] f`` is ``forall U_i (theta -> ||f||)``; ``M[i] f`` is ``exists U_i (theta & ||f||)``;
  ``B`` and ``Bd`` are ``K`` and ``M`` (S5: belief is knowledge); ``Kw[i] f`` is ``K[i] f | K[i] ~f``;
* ``E[G] f`` is the conjunction of the ``K[i] f``; ``D[G] f`` is ``K`` for the union of the
  group's observables;
* ``C[G] f`` (and ``CB[G] f``) is the greatest fixed point of ``X = AND_i K[i] (f & X)``, starting from
  ``true``: the states from which every path of one or more group steps reaches only f-states;
* ``[!g] f`` is ``||g|| -> ||f||_(F^g)`` and ``<!g> f`` is ``||g|| & ||f||_(F^g)``, with ``F^g`` the
  structure whose law is ``theta & ||g||``;
* ``[act] f``, ``<act> f``, ``[act:e] f``: the action as a knowledge transformer ``X``
  (:mod:`del_core.symbolic.transformers`) with event variables ``H``: ``forall H ((theta+ & D) ->
  ||f||_(F x X))`` and ``exists H (theta+ & D & ||f||_(F x X))``, ``D`` the designated event states;
  the evaluator reads the event law and the changes, :mod:`del_core.symbolic.product` takes the
  product of those BDDs.

The translation walks the formula with an explicit stack, never recursing in Python, and computes each
distinct sub-formula once per context (a context is a structure reached through announcements and
actions). Values are only meaningful on the states of the context's law, so a connective over modal
values is kept to them (``& law``): a conjunction of many knowledge formulas can be exponentially
larger off the law than on it.
"""

from __future__ import annotations

from collections.abc import Container, Iterable, Mapping
from typing import Any

from del_core.errors import ActionError, UnknownAgentError
from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.errors import NonS5ActionError, UnsupportedOperatorError, VocabularyError
from del_core.symbolic.frames import Context, Frame, next_key
from del_core.symbolic.product import Product, action_value, event_cube, event_frame, knowledge_product
from del_core.symbolic.transformers import KnowledgeTransformer

__all__ = ["Evaluator", "check_formula", "nodes", "UNSUPPORTED"]

UNSUPPORTED: dict[type, str] = {
    s.ConditionalBelief: "conditional belief B[a]{c} f (a knowledge structure has no plausibility order; "
                         "on S5 it is K[a] (c -> f))",
    s.SafeBelief: "safe belief SB[a] f (a knowledge structure has no plausibility order; on S5 it is K[a] f)",
    s.Upgrade: "belief upgrades [^^f] g / [^f] g (a knowledge structure has no plausibility order)",
}


_BOOLEAN_TYPES = (s.Atom, s.Top, s.Bottom, s.Not, s.And, s.Or, s.Implies, s.Iff)


def nodes(formula: s.Formula, known: Container[int] = frozenset()) -> list[s.Formula]:
    """The distinct node *objects* of a formula, children first (iterative; identity, not equality,
    so no tree is compared), leaving out the nodes whose id is ``known`` and everything under them."""
    seen: set[int] = set()
    order: list[s.Formula] = []
    stack: list[tuple[s.Formula, bool]] = [] if id(formula) in known else [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            order.append(node)
            continue
        if id(node) in seen:
            continue
        seen.add(id(node))
        stack.append((node, True))
        stack.extend((child, False) for child in node.children() if id(child) not in seen and id(child) not in known)
    return order


def _describe(node: s.Formula) -> str:
    text = str(node)
    return text if len(text) <= 60 else text[:57] + "..."


def check_formula(formula: s.Formula, frame: Frame, transformers: Mapping[str, KnowledgeTransformer],
                  *, where: str = "formula", order: list[s.Formula] | None = None) -> None:
    """Refuse, before any work, what the structure cannot answer: an unsupported operator, an unknown
    agent, atom or action (the explicit checker raises the same kinds of errors)."""
    agents = set(frame.agents)
    for node in nodes(formula) if order is None else order:
        reason = UNSUPPORTED.get(type(node))
        if reason is not None:
            raise UnsupportedOperatorError(f"{where}: {reason} is not supported on knowledge structures: "
                                           f"{_describe(node)}")
        if isinstance(node, s.AgentOperator) and node.agent not in agents:
            raise UnknownAgentError(f"{where} mentions unknown agent {node.agent!r}; the structure's agents are "
                                    f"{', '.join(frame.agents) or '(none)'}")
        if isinstance(node, s.GroupOperator):
            unknown = sorted(set(node.group) - agents)
            if unknown:
                raise UnknownAgentError(f"{where} mentions unknown agent(s) {', '.join(map(repr, unknown))}; the "
                                        f"structure's agents are {', '.join(frame.agents) or '(none)'}")
        if isinstance(node, s.Atom) and node not in frame.atoms:
            raise VocabularyError(f"{where} mentions atom {str(node)!r}, which is not in the vocabulary")
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            if node.action not in transformers:
                known = f" (known: {', '.join(sorted(transformers))})" if transformers else ""
                raise ActionError(f"{where} uses action {node.action!r} but no such action was given{known}")
            if node.event is not None:
                transformers[node.action].event_state(node.event)  # raises naming the events


class Evaluator:
    """Translates formulas to BDDs in contexts, memoising ``(context, sub-formula object)``; boolean
    sub-formulas are memoised per atom map instead of per context."""

    def __init__(self, manager: Manager, transformers: Mapping[str, KnowledgeTransformer] | None = None) -> None:
        self.manager = manager
        self.transformers = dict(transformers or {})
        self.values: dict[tuple[int, int], Node] = {}
        self._boolean: dict[int, bool] = {}
        self._roots: list[s.Formula] = []  # keeps every evaluated node alive, so its id stays its own
        self._announced: dict[tuple[int, int], Context] = {}
        self._event_contexts: dict[tuple[int, str], Context] = {}
        self._products: dict[tuple[int, str], tuple[Product, Context]] = {}
        self._by_law: dict[tuple[int, Node, tuple[tuple[str, str], ...]], Context] = {}
        self._frames: list[Frame] = []  # (keeps every frame of a context alive: its id is part of the key)
        self._keep(*(f for t in self.transformers.values() for f in t.formulas()))

    def context(self, frame: Frame, law: Node, ranked: Mapping[str, str] | None = None) -> Context:
        """The context of a frame and a law (one object per distinct pair, so equal laws share values)."""
        ranked = dict(ranked or {})
        key = (id(frame), law, tuple(sorted(ranked.items())))
        found = self._by_law.get(key)
        if found is None:
            found = self._by_law[key] = Context(next_key(), frame, law, ranked)
            self._frames.append(frame)
        return found

    @property
    def size(self) -> int:
        return len(self.values)

    def forget(self) -> None:
        """Drop every stored value and formula (contexts stay valid)."""
        self.values.clear()
        self._boolean.clear()
        self._roots.clear()
        self._announced.clear()
        self._event_contexts.clear()
        self._products.clear()
        self._keep(*(f for t in self.transformers.values() for f in t.formulas()))

    def _keep(self, *formulas: s.Formula, order: list[s.Formula] | None = None) -> list[s.Formula]:
        """Remember formulas (their ids are memo keys) and classify their nodes; the new nodes of the
        last formula, children first (``order``: that formula's :func:`nodes`, if known)."""
        boolean = self._boolean
        fresh: list[s.Formula] = []
        for formula in formulas:
            if id(formula) in boolean:
                fresh = []
                continue
            self._roots.append(formula)
            listed = nodes(formula, boolean) if order is None or formula is not formulas[-1] else order
            fresh = [node for node in listed if id(node) not in boolean]
            for node in fresh:
                boolean[id(node)] = isinstance(node, _BOOLEAN_TYPES) and all(boolean[id(c)] for c in node.children())
        return fresh

    def _boolean_pass(self, order: list[s.Formula], frame: Frame) -> None:
        """Translate the boolean nodes of ``order`` (children first) in one tight loop: no stack, no
        requirement lists. Nodes over atoms the frame lacks (event atoms) are left to the main walk."""
        values = self.values
        boolean = self._boolean
        atoms = frame.atoms
        scope = -frame.atoms_key
        var = self.manager.var
        true, false = self.manager.true, self.manager.false
        for node in order:
            if not boolean[id(node)]:
                continue
            key = (scope, id(node))
            if key in values:
                continue
            kind = type(node)
            try:
                if kind is s.Atom:
                    values[key] = var(atoms[node])  # type: ignore[index]
                elif kind is s.Not:
                    values[key] = ~values[(scope, id(node.operand))]  # type: ignore[attr-defined]
                elif kind is s.Top:
                    values[key] = true
                elif kind is s.Bottom:
                    values[key] = false
                else:
                    left = values[(scope, id(node.left))]  # type: ignore[attr-defined]
                    right = values[(scope, id(node.right))]  # type: ignore[attr-defined]
                    if kind is s.And:
                        values[key] = left & right
                    elif kind is s.Or:
                        values[key] = left | right
                    elif kind is s.Implies:
                        values[key] = ~left | right
                    else:
                        values[key] = left.equiv(right)
            except KeyError:  # an atom outside this frame below: the main walk will say so or skip it
                continue

    def _key(self, node: s.Formula, ctx: Context) -> tuple[int, int]:
        return (-ctx.frame.atoms_key if self._boolean[id(node)] else ctx.key, id(node))

    def value(self, node: s.Formula, ctx: Context) -> Node:
        """A value already computed (by :meth:`truth` or as a requirement)."""
        return self.values[self._key(node, ctx)]

    # -- the walk ----------------------------------------------------------------------------------
    def truth(self, formula: s.Formula, ctx: Context, order: list[s.Formula] | None = None) -> Node:
        """``||formula||`` in ``ctx`` (meaningful on the states of ``ctx.law``); ``order``: the
        formula's :func:`nodes`, when the caller has them."""
        self._boolean_pass(self._keep(formula, order=order), ctx.frame)
        values = self.values
        boolean = self._boolean
        m = self.manager
        stack: list[tuple[s.Formula, Context]] = [(formula, ctx)]
        while stack:
            node, c = stack[-1]
            key = (-c.frame.atoms_key if boolean[id(node)] else c.key, id(node))
            if key in values:
                stack.pop()
                continue
            kind = type(node)
            if kind is s.Atom:  # the common cases first, without building requirement lists
                values[key] = m.var(c.frame.atoms[node])  # type: ignore[index]
                stack.pop()
                continue
            needed = [(f, fc) for f, fc in self._requirements(node, c) if self._key(f, fc) not in values]
            if needed:
                stack.extend(needed)
                continue
            values[key] = self._compute(node, c)
            stack.pop()
        return values[self._key(formula, ctx)]

    def _requirements(self, node: s.Formula, ctx: Context) -> list[tuple[s.Formula, Context]]:
        if isinstance(node, s.Announce | s.AnnounceDual):
            if self._key(node.announced, ctx) not in self.values:
                return [(node.announced, ctx)]
            return [(node.operand, self._announcement(node.announced, ctx))]
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            transformer = self.transformers[node.action]
            event_ctx = self.event_context(node.action, ctx)
            local = [(f, event_ctx) for f in transformer.formulas()]
            if any(self._key(f, event_ctx) not in self.values for f, _ in local):
                return local
            return [(node.operand, self.product(node.action, ctx)[1])]
        return [(child, ctx) for child in node.children()]

    def after(self, announced: s.Formula, ctx: Context) -> Context:
        """The context of ``ctx`` after the public announcement of ``announced`` (its BDD built first)."""
        self.truth(announced, ctx)
        return self._announcement(announced, ctx)

    def _announcement(self, announced: s.Formula, ctx: Context) -> Context:
        key = (ctx.key, id(announced))
        sub = self._announced.get(key)
        if sub is None:
            law = ctx.law & self.value(announced, ctx)
            sub = self._announced[key] = self.context(ctx.frame, law, ctx.ranked)
        return sub

    def event_context(self, name: str, ctx: Context) -> Context:
        """The context in which action ``name``'s event law and changes are read from ``ctx``: its
        :func:`~del_core.symbolic.product.event_frame`, with ``ctx``'s law."""
        key = (ctx.key, name)
        found = self._event_contexts.get(key)
        if found is None:
            frame = event_frame(self.manager, self.transformers[name], ctx.frame)
            found = self._event_contexts[key] = self.context(frame, ctx.law, ctx.ranked)
        return found

    def product(self, name: str, ctx: Context) -> tuple[Product, Context]:
        """The product of ``ctx`` with action ``name``, and its context. The event law and the changes
        must have been evaluated in :meth:`event_context` (the walk does it first)."""
        key = (ctx.key, name)
        found = self._products.get(key)
        if found is None:
            t = self.transformers[name]
            event_ctx = self.event_context(name, ctx)
            changes = {atom: self.value(f, event_ctx) for atom, f in t.changes.items()}
            prod = knowledge_product(self.manager, t, ctx.frame, ctx.law, ctx.ranked, event_ctx.frame,
                                     self.value(t.event_law, event_ctx), changes)
            found = self._products[key] = (prod, self.context(prod.frame, prod.law, prod.ranked))
        return found

    # -- operators ---------------------------------------------------------------------------------
    def _on_law(self, node: s.Formula, value: Node, ctx: Context) -> Node:
        """A binary connective over modal values, kept to the law's states (the only ones where values
        mean anything): ``AND_k (~paid(k) | coin(k, n))`` has 2^k nodes, on exactly-one-payer states
        k. Boolean nodes are shared by contexts with other laws; a negation is free and the connective
        above it restricts (restricting it too made muddy children at n = 60 15% slower)."""
        if self._boolean[id(node)] or not isinstance(node, s.BinaryOperator):
            return value
        return value & ctx.law

    def _knows(self, ctx: Context, group: Iterable[str], truth: Node) -> Node:
        return self.manager.box(ctx.law, truth, ctx.frame.unobserved(group))

    def _possible(self, ctx: Context, agent: str, truth: Node) -> Node:
        return self.manager.and_exists(ctx.law, truth, ctx.frame.unobserved([agent]))

    def _common(self, ctx: Context, group: tuple[str, ...], truth: Node) -> Node:
        """Greatest fixed point of ``X = AND_i K_i (truth & X)``."""
        members = list(dict.fromkeys(group))
        current = self.manager.true
        while True:
            target = truth & current
            following = self.manager.true
            for agent in members:
                following &= self._knows(ctx, [agent], target)
            if following == current:
                return current
            current = following

    def _belief_check(self, ctx: Context, agents: Iterable[str], node: s.Formula) -> None:
        for agent in agents:
            action = ctx.ranked.get(agent)
            if action is not None:
                raise NonS5ActionError(
                    f"{_describe(node)}: after action {action!r}, which gives {agent!r} plausibility ranks, belief "
                    "is not knowledge, and a knowledge structure has only knowledge; ask with K, or use the "
                    "action without plausibility")

    def _act(self, node: s.ActionBox | s.ActionDiamond, ctx: Context) -> Node:
        """``[act] f`` / ``<act> f`` (and ``[act:e]``) in ``ctx``, from ``f`` in the product."""
        prod, after_ctx = self.product(node.action, ctx)
        after = self.value(node.operand, after_ctx)
        if node.event is None:
            chosen = prod.designated
        else:
            events = self.event_context(node.action, ctx).frame
            chosen = event_cube(self.manager, self.transformers[node.action], events, node.event)
        return action_value(self.manager, prod, after, chosen, box=isinstance(node, s.ActionBox))

    def _compute(self, node: s.Formula, ctx: Context) -> Node:
        m = self.manager
        kind = type(node)
        if kind in _DYNAMIC:
            if kind is s.Announce or kind is s.AnnounceDual:
                said, then = node.children()
                after = self.value(then, self._announcement(said, ctx))
                announced = self.value(said, ctx)
                return (~announced | after) if kind is s.Announce else (announced & after)
            return self._act(node, ctx)  # type: ignore[arg-type]
        kids = [self.value(c, ctx) for c in node.children()]
        operator = _OPERATORS.get(kind)
        if operator is not None:
            return self._on_law(node, operator(m, kids), ctx)
        match node:
            case s.Knows(agent=a):
                return self._knows(ctx, [a], kids[0])
            case s.Believes(agent=a):
                self._belief_check(ctx, [a], node)
                return self._knows(ctx, [a], kids[0])
            case s.Possible(agent=a):
                return self._possible(ctx, a, kids[0])
            case s.BelievesPossible(agent=a):
                self._belief_check(ctx, [a], node)
                return self._possible(ctx, a, kids[0])
            case s.KnowsWhether(agent=a):
                return self._knows(ctx, [a], kids[0]) | self._knows(ctx, [a], ~kids[0])
            case s.Everybody(group=g):
                result = m.true
                for agent in dict.fromkeys(g):
                    result &= self._knows(ctx, [agent], kids[0])
                return result
            case s.Distributed(group=g):
                return self._knows(ctx, g, kids[0])
            case s.Common(group=g):
                return self._common(ctx, g, kids[0])
            case s.CommonBelief(group=g):
                self._belief_check(ctx, g, node)
                return self._common(ctx, g, kids[0])
        reason = UNSUPPORTED.get(type(node), type(node).__name__)  # check_formula refuses these first
        raise UnsupportedOperatorError(f"{reason} is not supported on knowledge structures: {_describe(node)}")


_DYNAMIC = frozenset({s.Announce, s.AnnounceDual, s.ActionBox, s.ActionDiamond})
_OPERATORS: dict[type, Any] = {
    s.Top: lambda m, kids: m.true,
    s.Bottom: lambda m, kids: m.false,
    s.Not: lambda m, kids: ~kids[0],
    s.And: lambda m, kids: kids[0] & kids[1],
    s.Or: lambda m, kids: kids[0] | kids[1],
    s.Implies: lambda m, kids: ~kids[0] | kids[1],
    s.Iff: lambda m, kids: kids[0].equiv(kids[1]),
}
