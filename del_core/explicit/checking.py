"""Model checking by labelling: each distinct sub-formula is evaluated once, over all worlds at once.

The evaluator walks the formula with an explicit stack (no recursion, so any depth is safe) and
computes one boolean vector per (sub-formula, context). A context is the model a sub-formula is
evaluated in: the input model, or a model reached through dynamic modalities. ``[!phi] psi``
evaluates ``psi`` in the submodel of phi's worlds *without building it*: the context keeps the same
model and an ``alive`` mask, and every operator ignores dead worlds (values at dead worlds are
meaningless). ``[act] psi`` evaluates ``psi`` in the product update, a new model.

>>> from del_core import parse
>>> from del_core.examples import muddy_children
>>> m = muddy_children.model(3, muddy=[1, 2])
>>> bool(evaluate(m, parse("K[c1] m1")).any())
False
>>> bool(evaluate(m, parse("[!m1 | m2 | m3] C[c1,c2] (m1 | m2 | m3)")).all())
True
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import lru_cache
from graphlib import CycleError, TopologicalSorter
from typing import Any

import numpy as np

from del_core.errors import ActionError, UnknownAgentError
from del_core.explicit.events import ActionStructure
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.product import full_product
from del_core.explicit.relations import Relation, union_reachability
from del_core.explicit.shallow import shallow_value
from del_core.explicit.upgrades import upgraded
from del_core.language import syntax as s

__all__ = ["evaluate"]

Vector = np.ndarray


class _Context:
    """A model (and its alive worlds) in which sub-formulas are evaluated."""

    __slots__ = ("key", "model_key", "model", "alive", "kind", "event_of", "world_of", "event_count", "live",
                 "cache_key")

    def __init__(self, key: int, model: KripkeStructure | None, kind: str, alive: np.ndarray | None = None,
                 **links: Any) -> None:
        self.key = key  # a number unique within one evaluation
        self.model_key = links.get("model_key", key)  # contexts sharing one model share this
        self.live = 0  # values currently stored for this context
        self.cache_key: tuple[int, s.Formula] | None = None
        self.model = model  # None: an action could not happen anywhere (empty product)
        self.alive = alive  # None: every world of the model; else the worlds surviving announcements
        self.kind = kind
        self.world_of = links.get("world_of")  # actions: parent world of each new world
        self.event_of = links.get("event_of")  # actions: event index of each new world
        self.event_count = links.get("event_count", 0)


def _check_vocabulary(model: KripkeStructure, formula: s.Formula, actions: Mapping[str, ActionStructure]) -> None:
    """Unknown agents, actions and events are errors before any work is done."""
    used = _used_actions(formula, actions)
    formulas = [formula] + [f for name in used for f in actions[name].formulas()]
    agents: set[str] = set()
    for f in formulas:
        agents |= s.agents_of(f)
    unknown = sorted(agents - set(model.agents))
    if unknown:
        raise UnknownAgentError(f"formula mentions unknown agent(s) {', '.join(map(repr, unknown))}; "
                                f"the model's agents are {', '.join(model.agents)}")
    _check_well_founded({name: actions[name] for name in used})
    for f in formulas:
        missing = sorted(s.actions_of(f) - set(actions))
        if missing:
            raise ActionError(f"formula uses action(s) {', '.join(map(repr, missing))} but no such action was "
                              "given" + (f" (known: {', '.join(sorted(actions))})" if actions else ""))
        for node in s.walk(f) if actions else ():  # without actions, actions_of above already refused them
            if isinstance(node, s.ActionBox | s.ActionDiamond):
                action = actions[node.action]
                if node.event is not None:
                    action.event_index(node.event)  # raises ActionError naming the events
                for agent in model.agents:
                    action.relation(agent)  # raises ActionError if the action says nothing of an agent


def _used_actions(formula: s.Formula, actions: Mapping[str, ActionStructure]) -> list[str]:
    """The actions the formula uses, directly or through their pre/postconditions (unknown names skipped)."""
    seen: dict[str, None] = {}
    stack = sorted(s.actions_of(formula))
    while stack:
        name = stack.pop()
        if name in seen or name not in actions:
            continue
        seen[name] = None
        stack.extend(sorted(a for f in actions[name].formulas() for a in s.actions_of(f)))
    return list(seen)


def _check_well_founded(actions: Mapping[str, ActionStructure]) -> None:
    """An action whose pre/postconditions mention itself (directly or through others) has no meaning."""
    graph = {name: {used for f in action.formulas() for used in s.actions_of(f) if used in actions}
             for name, action in actions.items()}
    try:
        tuple(TopologicalSorter(graph).static_order())
    except CycleError as exc:
        cycle = " -> ".join(exc.args[1])
        raise ActionError(f"actions refer to themselves through their pre/postconditions: {cycle}") from None


def _with_requirements(actions: Mapping[str, ActionStructure]) -> dict[str, ActionStructure]:
    found: dict[str, ActionStructure] = dict(actions)
    stack = [item for action in actions.values() for item in action.requires.items()]
    while stack:
        name, action = stack.pop()
        if name in found:
            if found[name] is not action:
                raise ActionError(f"two different actions are named {name!r} (one is needed by a composed action)")
            continue
        found[name] = action
        stack.extend(action.requires.items())
    return found


def evaluate(model: KripkeStructure, formula: s.Formula,
             actions: Mapping[str, ActionStructure] | None = None) -> Vector:
    """The truth value of ``formula`` at every world of ``model``, as a boolean vector.

    ``actions`` names the action models that ``[name] phi`` refers to; actions that a given action
    needs (a composed action refers to its first part) are added automatically. Small static formulas
    take the fast path of :mod:`del_core.explicit.shallow` (same answers, without the labelling's set-up).
    """
    if not actions:
        value = shallow_value(model, formula)
        if value is not None:
            return value
    actions = _with_requirements(actions or {})
    _check_vocabulary(model, formula, actions)
    return _Evaluator(model, actions).run(formula)


@lru_cache(maxsize=2048)
def _prepared(formula: s.Formula) -> tuple[s.Formula, Mapping[s.Formula, int]]:
    """``formula`` hash-consed, and how many parents each of its sub-formulas has in that DAG
    (remembered: programs ask the same formulas of many models)."""
    shared = s.share(formula)
    parents: dict[s.Formula, int] = {}
    for node in s.walk(shared):
        for child in set(node.children()):
            parents[child] = parents.get(child, 0) + 1
    return shared, parents


class _Evaluator:
    """Labelling with an explicit stack.

    Memory: a sub-formula's vector is dropped once every parent of it (in the formula DAG) has been
    computed in that context, and a derived context (restricted or updated model) is dropped when it
    holds no more vectors. Anything dropped and asked for again is simply recomputed.
    """

    def __init__(self, model: KripkeStructure, actions: Mapping[str, ActionStructure]) -> None:
        self.actions = actions
        self.next_key = 0
        self.root = self._new_context(model, "root")
        self.values: dict[tuple[int, s.Formula], Vector] = {}
        self.waiting: dict[tuple[int, s.Formula], int] = {}
        self.children: dict[tuple[int, s.Formula], _Context] = {}
        self.contexts: dict[int, _Context] = {self.root.key: self.root}
        self.relation_cache: dict[tuple[int, str, Any], Relation] = {}
        self.parents: Mapping[s.Formula, int] = {}

    def _new_context(self, model: KripkeStructure | None, kind: str, **links: Any) -> _Context:
        self.next_key += 1
        return _Context(self.next_key, model, kind, **links)

    def run(self, formula: s.Formula) -> Vector:
        formula, self.parents = _prepared(formula)
        values = self.values
        stack: list[tuple[s.Formula, _Context]] = [(formula, self.root)]
        while stack:
            node, ctx = stack[-1]
            key = (ctx.key, node)
            if key in values:
                stack.pop()
                continue
            needed = [(c, cx) for c, cx in self._requirements(node, ctx) if (cx.key, c) not in values]
            if needed:
                stack.extend(needed)
                continue
            consumed = self._consumed(node, ctx)
            self._store(key, ctx, self._compute(node, ctx))
            for child_key, child_ctx in consumed:
                self._release(child_key, child_ctx)
            stack.pop()
        return values[(self.root.key, formula)]

    def _store(self, key: tuple[int, s.Formula], ctx: _Context, value: Vector) -> None:
        self.values[key] = value
        self.waiting[key] = self.parents.get(key[1], 0)
        ctx.live += 1

    def _consumed(self, node: s.Formula, ctx: _Context) -> list[tuple[tuple[int, s.Formula], _Context]]:
        """The values a node's computation uses that belong to its formula children."""
        if ctx.model is None:
            return []
        if isinstance(node, s.Announce | s.AnnounceDual):
            sub = self._announcement_context(node.announced, ctx)
            return [((ctx.key, node.announced), ctx), ((sub.key, node.operand), sub)]
        if isinstance(node, s.Upgrade):
            sub = self._upgrade_context(node, ctx)
            return [((ctx.key, node.upgrade), ctx), ((sub.key, node.operand), sub)]
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            sub = self._action_context(node.action, ctx)
            return [((sub.key, node.operand), sub)]
        return [((ctx.key, child), ctx) for child in set(node.children())]

    def _release(self, key: tuple[int, s.Formula], ctx: _Context) -> None:
        if key not in self.values:
            return
        left = self.waiting[key] - 1
        if left > 0:
            self.waiting[key] = left
            return
        del self.values[key], self.waiting[key]
        ctx.live -= 1
        if ctx.live == 0 and ctx.cache_key is not None:  # a derived model nobody needs now
            self.children.pop(ctx.cache_key, None)
            self.contexts.pop(ctx.key, None)

    # -- dependencies ---------------------------------------------------------------------------
    def _value(self, node: s.Formula, ctx: _Context) -> Vector:
        return self.values[(ctx.key, node)]

    def _requirements(self, node: s.Formula, ctx: _Context) -> list[tuple[s.Formula, _Context]]:
        if ctx.model is None:
            return []
        if isinstance(node, s.Announce | s.AnnounceDual):
            if (ctx.key, node.announced) not in self.values:
                return [(node.announced, ctx)]
            sub = self._announcement_context(node.announced, ctx)
            return [(node.operand, sub)]
        if isinstance(node, s.Upgrade):
            if (ctx.key, node.upgrade) not in self.values:
                return [(node.upgrade, ctx)]
            return [(node.operand, self._upgrade_context(node, ctx))]
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            action = self.actions[node.action]
            local = [(f, ctx) for f in action.formulas()]
            if any((ctx.key, f) not in self.values for f, _ in local):
                return local
            return [(node.operand, self._action_context(node.action, ctx))]
        return [(child, ctx) for child in node.children()]

    def _announcement_context(self, announced: s.Formula, ctx: _Context) -> _Context:
        key = (ctx.key, s.Announce(announced, s.TOP))
        sub = self.children.get(key)
        if sub is None:
            truth = self._value(announced, ctx)
            alive = truth.copy() if ctx.alive is None else truth & ctx.alive
            sub = self._new_context(ctx.model, "announcement", alive=alive, model_key=ctx.model_key)
            sub.cache_key = key
            self.children[key] = sub
            self.contexts[sub.key] = sub
        return sub

    def _upgrade_context(self, node: s.Upgrade, ctx: _Context) -> _Context:
        """The same worlds (and alive ones), every agent's ranks upgraded by the upgrade formula."""
        key = (ctx.key, s.Upgrade(node.kind, node.upgrade, s.TOP))
        sub = self.children.get(key)
        if sub is None:
            assert ctx.model is not None
            model = upgraded(ctx.model, self._value(node.upgrade, ctx), node.kind, ctx.alive)
            sub = self._new_context(model, "upgrade", alive=ctx.alive)
            sub.cache_key = key
            self.children[key] = sub
            self.contexts[sub.key] = sub
        return sub

    def _action_context(self, name: str, ctx: _Context) -> _Context:
        key = (ctx.key, s.ActionBox(name, None, s.TOP))
        sub = self.children.get(key)
        if sub is None:
            action = self.actions[name]
            truth = {f: self._value(f, ctx) for f in action.formulas()}
            assert ctx.model is not None
            model: KripkeStructure | None = ctx.model
            alive = ctx.alive
            if alive is not None:  # materialise the announcements' submodel before updating it
                kept = np.flatnonzero(alive)
                model = ctx.model.restrict(alive) if kept.size else None
                truth = {f: v[kept] for f, v in truth.items()}
            result = None if model is None else full_product(model, action, truth)
            if result is not None and alive is not None:
                result = (result[0], kept[result[1]], result[2])
            if result is None:
                sub = self._new_context(None, "action", event_count=len(action.events))
            else:
                model, world_of, event_of = result
                sub = self._new_context(model, "action", world_of=world_of, event_of=event_of,
                                        event_count=len(action.events))
            sub.cache_key = key
            self.children[key] = sub
            self.contexts[sub.key] = sub
        return sub

    # -- operators ------------------------------------------------------------------------------
    def _compute(self, node: s.Formula, ctx: _Context) -> Vector:
        model = ctx.model
        if model is None:  # an empty model: nothing to label
            return np.zeros(0, dtype=bool)
        n = model.size
        if isinstance(node, s.Atom):
            return model.truth(node)
        if isinstance(node, s.Top):
            return np.ones(n, dtype=bool)
        if isinstance(node, s.Bottom):
            return np.zeros(n, dtype=bool)
        if isinstance(node, s.Announce | s.AnnounceDual):
            return self._announce(node, ctx)
        if isinstance(node, s.Upgrade):  # same worlds: the operand's value there is the answer
            return self._value(node.operand, self._upgrade_context(node, ctx))
        if isinstance(node, s.ActionBox | s.ActionDiamond):
            return self._act(node, ctx)
        kids = [self._value(c, ctx) for c in node.children()]
        alive = ctx.alive
        match node:
            case s.Not():
                return ~kids[0]
            case s.And():
                return kids[0] & kids[1]
            case s.Or():
                return kids[0] | kids[1]
            case s.Implies():
                return ~kids[0] | kids[1]
            case s.Iff():
                return kids[0] == kids[1]
            case s.Knows(agent=a):
                return model.knowledge(a).box(kids[0], alive)
            case s.Possible(agent=a):
                return model.knowledge(a).diamond(kids[0], alive)
            case s.Believes(agent=a):
                return self._belief(ctx, a).box(kids[0], alive)
            case s.ConditionalBelief(agent=a):
                return self._conditional_belief(ctx, a, kids[0], kids[1])
            case s.SafeBelief(agent=a):
                return self._safe_belief(ctx, a, kids[0])
            case s.BelievesPossible(agent=a):
                return self._belief(ctx, a).diamond(kids[0], alive)
            case s.KnowsWhether(agent=a):
                return model.knowledge(a).box_either(kids[0], alive)
            case s.Everybody(group=g):
                result = np.ones(n, dtype=bool)
                for agent in dict.fromkeys(g):
                    result &= model.knowledge(agent).box(kids[0], alive)
                return result
            case s.Distributed(group=g):
                return self._distributed(ctx, g).box(kids[0], alive)
            case s.Common(group=g):
                relations = [model.knowledge(a) for a in dict.fromkeys(g)]
                return ~union_reachability(relations, ~kids[0], alive)
            case s.CommonBelief(group=g):
                relations = [self._belief(ctx, a) for a in dict.fromkeys(g)]
                return ~union_reachability(relations, ~kids[0], alive)
        raise TypeError(f"cannot evaluate {type(node).__name__}")  # pragma: no cover

    def _belief(self, ctx: _Context, agent: str) -> Relation:
        """The relation B[agent] quantifies over in this context (most plausible *alive* worlds)."""
        model = ctx.model
        assert model is not None
        ranks = model.plausibility(agent)
        if ctx.alive is None or ranks is None:
            return model.belief(agent)
        key = (ctx.key, "B", agent)
        relation = self.relation_cache.get(key)
        if relation is None:
            relation = self.relation_cache[key] = model.knowledge(agent).most_plausible(ranks, ctx.alive)
        return relation

    def _conditional_belief(self, ctx: _Context, agent: str, condition: Vector, operand: Vector) -> Vector:
        """``B[a]{c} f``: f at every most plausible world among the alive c-worlds a considers possible
        (vacuously true without one): belief with the c-worlds as the alive ones. Without ranks:
        ``K[a] (c -> f)``."""
        model = ctx.model
        assert model is not None
        ranks = model.plausibility(agent)
        if ranks is None:
            return model.knowledge(agent).box(~condition | operand, ctx.alive)
        alive = condition if ctx.alive is None else condition & ctx.alive
        return model.knowledge(agent).most_plausible(ranks, alive).box(operand)  # (only alive targets)

    def _safe_belief(self, ctx: _Context, agent: str, operand: Vector) -> Vector:
        """``SB[a] f``: f at every alive world a considers possible with rank <= the actual one's.
        Without ranks: ``K[a] f``."""
        model = ctx.model
        assert model is not None
        ranks = model.plausibility(agent)
        if ranks is None:
            return model.knowledge(agent).box(operand, ctx.alive)
        return model.knowledge(agent).box_at_least_as_plausible(ranks, operand, ctx.alive)

    def _distributed(self, ctx: _Context, group: tuple[str, ...]) -> Relation:
        model = ctx.model
        assert model is not None
        key = (ctx.model_key, "D", frozenset(group))  # independent of announcements
        relation = self.relation_cache.get(key)
        if relation is None:
            members = list(dict.fromkeys(group))
            relation = model.knowledge(members[0])
            for agent in members[1:]:
                relation = relation.intersect(model.knowledge(agent))
            self.relation_cache[key] = relation
        return relation

    def _announce(self, node: s.Announce | s.AnnounceDual, ctx: _Context) -> Vector:
        announced = self._value(node.announced, ctx)
        after = self._value(node.operand, self._announcement_context(node.announced, ctx))
        if isinstance(node, s.Announce):
            return ~announced | after
        return announced & after

    def _act(self, node: s.ActionBox | s.ActionDiamond, ctx: _Context) -> Vector:
        assert ctx.model is not None
        action = self.actions[node.action]
        sub = self._action_context(node.action, ctx)
        n = ctx.model.size
        events = ([action.event_index(node.event)] if node.event is not None
                  else list(action.designated_indices))
        # table[w, e]: the event e happened at w (pre true) and the operand holds afterwards
        happened = np.zeros((n, sub.event_count), dtype=bool)
        holds_after = np.zeros((n, sub.event_count), dtype=bool)
        if sub.model is not None:
            operand = self._value(node.operand, sub)
            happened[sub.world_of, sub.event_of] = True
            holds_after[sub.world_of, sub.event_of] = operand
        happened, holds_after = happened[:, events], holds_after[:, events]
        if isinstance(node, s.ActionBox):
            return np.all(~happened | holds_after, axis=1)
        return np.any(happened & holds_after, axis=1)
