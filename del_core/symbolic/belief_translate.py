"""Formulas to BDDs on belief structures: every operator as a relational product over the double
vocabulary (:mod:`del_core.symbolic.doubling`).

In a context with law theta, agent relations R_i and belief relations B_i (an agent without one
believes along R_i, as the explicit checker reads ``B[a]`` on a model without ranks or a belief
relation):

* ``K[i] f`` is ``forall x' (theta(x') & R_i(x, x') -> ||f||(x'))``, ``M[i]`` its dual, ``Kw[i] f`` is
  ``K[i] f | K[i] ~f``; ``B``, ``Bd`` the same over B_i;
* ``E[G] f`` the conjunction of the ``K[i] f``; ``D[G] f`` is ``K`` over the intersection of the R_i;
* ``C[G] f`` (over the R_i) and ``CB[G] f`` (over the B_i) are the greatest fixed point of
  ``X = AND_i box_i (f & X)`` from ``true``: the states whose every path of one or more group steps
  (the transitive closure of the union of the relations) stays on f-states, as SMCDEL computes it;
  the closure as a relation would need a third copy of the vocabulary;
* an agent with a plausibility order (:mod:`del_core.symbolic.plausibility`) believes along its most
  plausible successors on the context's law: ``B[i] f``, ``Bd``, ``CB`` over that relation,
  ``B[i]{c} f`` over the most plausible successors on ``theta & ||c||``, ``SB[i] f`` over the
  successors at least as plausible as the state; without an order ``B[i]{c} f`` and ``SB[i] f`` read
  as the explicit checker reads them without ranks: ``K[i] (c -> f)`` and ``K[i] f``;
* ``[^^g] f`` and ``[^g] f`` evaluate f in the context whose every agent's order is upgraded by
  ``||g||`` (an agent without an order starts with one level; belief relations give way to the
  orders); every agent's relation must be known to be an equivalence, as the explicit upgrade needs
  information cells;
* ``[!g] f`` is ``||g|| -> ||f||`` in the context whose law is ``theta & ||g||`` (a relation is only
  followed to states of the law, so restricting the law restricts the relations);
* ``[act] f``, ``<act> f``, ``[act:e] f``: the product with the action model
  (:mod:`del_core.symbolic.belief_product`).

The walk uses an explicit stack and computes each distinct sub-formula once per context (values are
keyed by context and formula, formulas being hashable values).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from itertools import count

from del_core.errors import ActionError, UnknownAgentError
from del_core.explicit.events import ActionStructure
from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.belief_product import BeliefProduct, belief_product
from del_core.symbolic.doubling import DoubleFrame, box, diamond
from del_core.symbolic.errors import PlausibilityError, UnsupportedOperatorError, VocabularyError
from del_core.symbolic.plausibility import Order, at_least_as_plausible, conservative, most_plausible, radical

__all__ = ["BeliefContext", "BeliefEvaluator", "with_requirements"]

_KEYS = count(1)


class BeliefContext:
    """A belief structure in which sub-formulas are evaluated: its frame, law, relations, belief
    relations, plausibility orders, and the agents whose relation is known to be an equivalence."""

    __slots__ = ("key", "frame", "law", "relations", "beliefs", "orders", "partitions", "_believed")

    def __init__(self, frame: DoubleFrame, law: Node, relations: Mapping[str, Node],
                 beliefs: Mapping[str, Node], orders: Mapping[str, Order] | None = None,
                 partitions: frozenset[str] = frozenset()) -> None:
        self.key = next(_KEYS)
        self.frame = frame
        self.law = law
        self.relations = dict(relations)
        self.beliefs = dict(beliefs)
        self.orders = dict(orders or {})
        self.partitions = partitions
        self._believed: dict[str, Node] = {}

    def belief(self, agent: str) -> Node:
        """The relation ``B[agent]`` follows: the most plausible successors on the law (an agent with an
        order), the belief relation, or the agent's relation."""
        order = self.orders.get(agent)
        if order is None:
            found = self.beliefs.get(agent)
            return self.relations[agent] if found is None else found
        if agent not in self._believed:
            m = self.frame.manager
            self._believed[agent] = most_plausible(m, self.frame, self.relations[agent], self.law, order)
        return self._believed[agent]

    def restricted(self, law: Node) -> BeliefContext:
        """This context with a smaller law (after an announcement)."""
        return BeliefContext(self.frame, law, self.relations, self.beliefs, self.orders, self.partitions)

    def upgraded(self, kind: str, psi: Node) -> BeliefContext:
        """Every agent's order upgraded by ``psi`` (``kind``: ``"radical"`` or ``"conservative"``)."""
        m = self.frame.manager
        orders = {}
        for agent, relation in self.relations.items():
            if agent not in self.partitions:
                raise PlausibilityError(f"cannot upgrade agent {agent!r}: its relation is not known to be an "
                                        "equivalence, so it has no information cells")
            order = self.orders.get(agent, (m.true,))
            orders[agent] = radical(m, self.law, order, psi) if kind == "radical" else \
                conservative(m, self.frame, relation, self.law, order, psi)
        return BeliefContext(self.frame, self.law, self.relations, {}, orders, self.partitions)


def with_requirements(actions: Mapping[str, ActionStructure] | None) -> dict[str, ActionStructure]:
    """The named actions and every action their conditions refer to (a composed action's first part)."""
    found: dict[str, ActionStructure] = {}
    stack = list((actions or {}).items())
    while stack:
        name, action = stack.pop()
        if name not in found:
            found[name] = action
            stack.extend(action.requires.items())
    return found


class BeliefEvaluator:
    """Translates formulas to BDDs in the contexts of one belief structure, memoising
    ``(context, sub-formula)``; ``atoms`` maps each vocabulary atom to its (unprimed) variable."""

    def __init__(self, manager: Manager, atoms: Mapping[s.Atom, str], agents: Iterable[str],
                 actions: Mapping[str, ActionStructure] | None = None) -> None:
        self.manager = manager
        self.atoms = dict(atoms)
        self.agents = tuple(agents)
        self.actions = with_requirements(actions)
        self.values: dict[tuple[int, s.Formula], Node] = {}
        self._announced: dict[tuple[int, s.Formula], BeliefContext] = {}
        self._upgraded: dict[tuple[int, str, s.Formula], BeliefContext] = {}
        self._safe: dict[tuple[int, str], Node] = {}
        self._products: dict[tuple[int, str], tuple[BeliefProduct, BeliefContext]] = {}
        self._distributed: dict[tuple[int, frozenset[str]], Node] = {}

    # -- checks ------------------------------------------------------------------------------------
    def check(self, formula: s.Formula, where: str = "formula") -> None:
        """Refuse, before any work, an unknown agent, atom, action or event."""
        formulas = [(formula, where)]
        formulas += [(f, f"action {name!r}") for name, a in self.actions.items() for f in a.formulas()]
        known = set(self.agents)
        for f, place in formulas:
            for node in s.walk(f):
                named = {node.agent} if isinstance(node, s.AgentOperator) else \
                    set(node.group) if isinstance(node, s.GroupOperator) else set()
                unknown = sorted(named - known)
                if unknown:
                    raise UnknownAgentError(f"{place} mentions unknown agent(s) {', '.join(map(repr, unknown))}; "
                                            f"the structure's agents are {', '.join(self.agents) or '(none)'}")
                if isinstance(node, s.Atom) and node not in self.atoms:
                    raise VocabularyError(f"{place} mentions atom {str(node)!r}, which is not in the vocabulary")
                if isinstance(node, s.ActionBox | s.ActionDiamond):
                    action = self.actions.get(node.action)
                    if action is None:
                        listed = f" (known: {', '.join(sorted(self.actions))})" if self.actions else ""
                        raise ActionError(f"{place} uses action {node.action!r} but no such action was given{listed}")
                    if node.event is not None:
                        action.event_index(node.event)  # raises naming the events
                    for agent in self.agents:
                        action.relation(agent)  # raises if the action says nothing of an agent

    # -- the walk ----------------------------------------------------------------------------------
    def truth(self, formula: s.Formula, ctx: BeliefContext) -> Node:
        """``||formula||`` in ``ctx`` (meaningful on the states of ``ctx.law``)."""
        values = self.values
        stack = [(formula, ctx)]
        while stack:
            node, c = stack[-1]
            key = (c.key, node)
            if key in values:
                stack.pop()
                continue
            needed = [(f, fc) for f, fc in self._requirements(node, c) if (fc.key, f) not in values]
            if needed:
                stack.extend(needed)
                continue
            values[key] = self._compute(node, c)
            stack.pop()
        return values[(ctx.key, formula)]

    def _requirements(self, node: s.Formula, ctx: BeliefContext) -> list[tuple[s.Formula, BeliefContext]]:
        if isinstance(node, s.Announce | s.AnnounceDual):
            if (ctx.key, node.announced) not in self.values:
                return [(node.announced, ctx)]
            return [(node.operand, self._announcement(node.announced, ctx))]
        if isinstance(node, s.Upgrade):
            if (ctx.key, node.upgrade) not in self.values:
                return [(node.upgrade, ctx)]
            return [(node.operand, self._upgrade(node, ctx))]
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            local = [(f, ctx) for f in self.actions[node.action].formulas()]
            if any((ctx.key, f) not in self.values for f, _ in local):
                return local
            return [(node.operand, self.product(node.action, ctx)[1])]
        return [(child, ctx) for child in node.children()]

    def _announcement(self, announced: s.Formula, ctx: BeliefContext) -> BeliefContext:
        key = (ctx.key, announced)
        sub = self._announced.get(key)
        if sub is None:
            law = ctx.law & self.values[(ctx.key, announced)]
            sub = self._announced[key] = ctx.restricted(law)
        return sub

    def _upgrade(self, node: s.Upgrade, ctx: BeliefContext) -> BeliefContext:
        key = (ctx.key, node.kind, node.upgrade)
        sub = self._upgraded.get(key)
        if sub is None:
            sub = self._upgraded[key] = ctx.upgraded(node.kind, self.values[(ctx.key, node.upgrade)])
        return sub

    def product(self, name: str, ctx: BeliefContext) -> tuple[BeliefProduct, BeliefContext]:
        """The product of ``ctx`` with action ``name``, and its context (the action's conditions must
        have been evaluated in ``ctx``: :meth:`conditions` or the walk does it)."""
        key = (ctx.key, name)
        found = self._products.get(key)
        if found is None:
            action = self.actions[name]
            pre, post = self.conditions(action, ctx)
            prod = belief_product(ctx.frame, self.atoms, ctx.law, ctx.relations, ctx.beliefs, action, pre, post,
                                  ctx.orders, ctx.partitions)
            found = self._products[key] = (prod, BeliefContext(prod.frame, prod.law, prod.relations, prod.beliefs,
                                                               prod.orders, prod.partitions))
        return found

    def conditions(self, action: ActionStructure, ctx: BeliefContext
                   ) -> tuple[list[Node], dict[s.Atom, list[Node]]]:
        """The BDDs of each event's precondition and of each assigned atom's value after each event."""
        value = self.truth
        pre = [value(action.precondition(e), ctx) for e in range(len(action.events))]
        post = {atom: [value(action.postcondition(e).get(atom, atom), ctx) for e in range(len(action.events))]
                for atom in action.assigned_atoms()}
        return pre, post

    # -- operators ---------------------------------------------------------------------------------
    def _box(self, ctx: BeliefContext, relation: Node, truth: Node) -> Node:
        return box(self.manager, ctx.frame, relation, ctx.law, truth)

    def _common(self, ctx: BeliefContext, relations: list[Node], truth: Node) -> Node:
        """Greatest fixed point of ``X = AND_i box_i (truth & X)``, from ``true``."""
        current = self.manager.true
        while True:
            target = truth & current
            following = self.manager.true
            for relation in relations:
                following &= self._box(ctx, relation, target)
            if following == current:
                return current
            current = following

    def _safe_relation(self, ctx: BeliefContext, agent: str) -> Node:
        key = (ctx.key, agent)
        found = self._safe.get(key)
        if found is None:
            found = self._safe[key] = at_least_as_plausible(self.manager, ctx.frame, ctx.relations[agent],
                                                            ctx.orders[agent])
        return found

    def _conditional(self, ctx: BeliefContext, agent: str, condition: Node, truth: Node) -> Node:
        order = ctx.orders.get(agent)
        if order is None:  # without an order: K[a] (condition -> f)
            return self._box(ctx, ctx.relations[agent], ~condition | truth)
        law = ctx.law & condition
        best = most_plausible(self.manager, ctx.frame, ctx.relations[agent], law, order)
        return box(self.manager, ctx.frame, best, law, truth)

    def _intersection(self, ctx: BeliefContext, group: tuple[str, ...]) -> Node:
        key = (ctx.key, frozenset(group))
        found = self._distributed.get(key)
        if found is None:
            found = self.manager.true
            for agent in dict.fromkeys(group):
                found &= ctx.relations[agent]
            self._distributed[key] = found
        return found

    def _act(self, node: s.ActionBox | s.ActionDiamond, ctx: BeliefContext) -> Node:
        prod, after_ctx = self.product(node.action, ctx)
        after = self.values[(after_ctx.key, node.operand)]
        if node.event is None:
            chosen = prod.designated
        else:
            chosen = prod.codes[self.actions[node.action].event_index(node.event)]
        return prod.value(self.manager, after, chosen, box=isinstance(node, s.ActionBox))

    def _compute(self, node: s.Formula, ctx: BeliefContext) -> Node:
        m = self.manager
        if isinstance(node, s.Announce | s.AnnounceDual):
            announced = self.values[(ctx.key, node.announced)]
            after = self.values[(self._announcement(node.announced, ctx).key, node.operand)]
            return (~announced | after) if isinstance(node, s.Announce) else (announced & after)
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            return self._act(node, ctx)
        if isinstance(node, s.Upgrade):  # the same states: the operand's value there is the answer
            return self.values[(self._upgrade(node, ctx).key, node.operand)]
        kids = [self.values[(ctx.key, child)] for child in node.children()]
        match node:
            case s.Atom():
                return m.var(self.atoms[node])
            case s.Top():
                return m.true
            case s.Bottom():
                return m.false
            case s.Not():
                return ~kids[0]
            case s.And():
                return kids[0] & kids[1]
            case s.Or():
                return kids[0] | kids[1]
            case s.Implies():
                return ~kids[0] | kids[1]
            case s.Iff():
                return kids[0].equiv(kids[1])
            case s.Knows(agent=a):
                return self._box(ctx, ctx.relations[a], kids[0])
            case s.Possible(agent=a):
                return diamond(m, ctx.frame, ctx.relations[a], ctx.law, kids[0])
            case s.Believes(agent=a):
                return self._box(ctx, ctx.belief(a), kids[0])
            case s.BelievesPossible(agent=a):
                return diamond(m, ctx.frame, ctx.belief(a), ctx.law, kids[0])
            case s.ConditionalBelief(agent=a):
                return self._conditional(ctx, a, kids[0], kids[1])
            case s.SafeBelief(agent=a):  # without an order: K[a] f
                relation = self._safe_relation(ctx, a) if a in ctx.orders else ctx.relations[a]
                return self._box(ctx, relation, kids[0])
            case s.KnowsWhether(agent=a):
                return self._box(ctx, ctx.relations[a], kids[0]) | self._box(ctx, ctx.relations[a], ~kids[0])
            case s.Everybody(group=g):
                result = m.true
                for agent in dict.fromkeys(g):
                    result &= self._box(ctx, ctx.relations[agent], kids[0])
                return result
            case s.Distributed(group=g):
                return self._box(ctx, self._intersection(ctx, g), kids[0])
            case s.Common(group=g):
                return self._common(ctx, [ctx.relations[a] for a in dict.fromkeys(g)], kids[0])
            case s.CommonBelief(group=g):
                return self._common(ctx, [ctx.belief(a) for a in dict.fromkeys(g)], kids[0])
        raise UnsupportedOperatorError(  # pragma: no cover - check() refuses the rest first
            f"{type(node).__name__} is not supported on belief structures")
