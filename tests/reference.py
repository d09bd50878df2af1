"""A deliberately naive model checker written straight from the textbook definitions.

Per world, recursive, sets of pairs: slow and obviously right. The fast checker is tested against it.
(van Ditmarsch, van der Hoek and Kooi, *Dynamic Epistemic Logic*, ch. 2-4; Baltag and Smets for belief.)
"""

from __future__ import annotations

from dataclasses import dataclass

from del_core.language import syntax as s


@dataclass
class NaiveModel:
    worlds: list[int]
    true_atoms: dict[int, set[s.Atom]]
    knowledge: dict[str, set[tuple[int, int]]]
    ranks: dict[str, dict[int, int]]
    belief_relation: dict[str, set[tuple[int, int]]]

    @classmethod
    def of(cls, model) -> NaiveModel:
        worlds = list(range(model.size))
        true_atoms = {w: {a for a, vec in model.valuation.items() if vec[w]} for w in worlds}
        knowledge = {}
        for agent in model.agents:
            src, dst = model.knowledge(agent).pairs()
            knowledge[agent] = set(zip(src.tolist(), dst.tolist(), strict=False))
        ranks = {a: dict(enumerate(model.plausibility(a).tolist())) for a in model.agents
                 if model.plausibility(a) is not None}
        belief = {}
        for agent in model.agents:
            rel = model.explicit_belief(agent)
            if rel is not None:
                src, dst = rel.pairs()
                belief[agent] = set(zip(src.tolist(), dst.tolist(), strict=False))
        return cls(worlds, true_atoms, knowledge, ranks, belief)

    def successors(self, agent: str, w: int) -> list[int]:
        return [v for (x, v) in self.knowledge[agent] if x == w]

    def believed(self, agent: str, w: int) -> list[int]:
        if agent in self.belief_relation:
            return [v for (x, v) in self.belief_relation[agent] if x == w]
        possible = self.successors(agent, w)
        if agent in self.ranks and possible:
            best = min(self.ranks[agent][v] for v in possible)
            return [v for v in possible if self.ranks[agent][v] == best]
        return possible

    def restrict(self, keep: set[int]) -> NaiveModel:
        return NaiveModel(
            worlds=[w for w in self.worlds if w in keep],
            true_atoms={w: a for w, a in self.true_atoms.items() if w in keep},
            knowledge={a: {(x, y) for x, y in r if x in keep and y in keep} for a, r in self.knowledge.items()},
            ranks={a: {w: r for w, r in table.items() if w in keep} for a, table in self.ranks.items()},
            belief_relation={a: {(x, y) for x, y in r if x in keep and y in keep}
                             for a, r in self.belief_relation.items()},
        )


def reachable_in_one_or_more(step, w: int) -> set[int]:
    seen: set[int] = set()
    frontier = list(step(w))
    while frontier:
        v = frontier.pop()
        if v not in seen:
            seen.add(v)
            frontier.extend(step(v))
    return seen


def holds(m: NaiveModel, w: int, f: s.Formula, actions=None) -> bool:
    """Truth of f at world w of the naive model m, by the definitions."""
    match f:
        case s.Top():
            return True
        case s.Bottom():
            return False
        case s.Atom():
            return f in m.true_atoms[w]
        case s.Not(operand=g):
            return not holds(m, w, g, actions)
        case s.And(left=g, right=h):
            return holds(m, w, g, actions) and holds(m, w, h, actions)
        case s.Or(left=g, right=h):
            return holds(m, w, g, actions) or holds(m, w, h, actions)
        case s.Implies(left=g, right=h):
            return (not holds(m, w, g, actions)) or holds(m, w, h, actions)
        case s.Iff(left=g, right=h):
            return holds(m, w, g, actions) == holds(m, w, h, actions)
        case s.Knows(agent=a, operand=g):
            return all(holds(m, v, g, actions) for v in m.successors(a, w))
        case s.Possible(agent=a, operand=g):
            return any(holds(m, v, g, actions) for v in m.successors(a, w))
        case s.Believes(agent=a, operand=g):
            return all(holds(m, v, g, actions) for v in m.believed(a, w))
        case s.ConditionalBelief(agent=a, condition=c, operand=g):
            if a not in m.ranks:  # no plausibility: K[a] (c -> g)
                return all(holds(m, v, g, actions) for v in m.successors(a, w) if holds(m, v, c, actions))
            seen = [v for v in m.successors(a, w) if holds(m, v, c, actions)]
            if not seen:
                return True
            best = min(m.ranks[a][v] for v in seen)
            return all(holds(m, v, g, actions) for v in seen if m.ranks[a][v] == best)
        case s.SafeBelief(agent=a, operand=g):
            if a not in m.ranks:  # no plausibility: K[a] g
                return all(holds(m, v, g, actions) for v in m.successors(a, w))
            return all(holds(m, v, g, actions) for v in m.successors(a, w) if m.ranks[a][v] <= m.ranks[a][w])
        case s.BelievesPossible(agent=a, operand=g):
            return any(holds(m, v, g, actions) for v in m.believed(a, w))
        case s.KnowsWhether(agent=a, operand=g):
            return holds(m, w, s.Knows(a, g), actions) or holds(m, w, s.Knows(a, s.Not(g)), actions)
        case s.Everybody(group=group, operand=g):
            return all(holds(m, w, s.Knows(a, g), actions) for a in group)
        case s.Distributed(group=group, operand=g):
            common = [v for v in m.worlds if all((w, v) in m.knowledge[a] for a in group)]
            return all(holds(m, v, g, actions) for v in common)
        case s.Common(group=group, operand=g):
            def step(x):
                return {v for a in group for v in m.successors(a, x)}
            return all(holds(m, v, g, actions) for v in reachable_in_one_or_more(step, w))
        case s.CommonBelief(group=group, operand=g):
            def bstep(x):
                return {v for a in group for v in m.believed(a, x)}
            return all(holds(m, v, g, actions) for v in reachable_in_one_or_more(bstep, w))
        case s.Announce(announced=g, operand=h):
            if not holds(m, w, g, actions):
                return True
            sub = m.restrict({v for v in m.worlds if holds(m, v, g, actions)})
            return holds(sub, w, h, actions)
        case s.Upgrade(kind=kind, upgrade=g, operand=h):
            return holds(upgrade(m, {v for v in m.worlds if holds(m, v, g, actions)}, kind), w, h, actions)
        case s.AnnounceDual(announced=g, operand=h):
            if not holds(m, w, g, actions):
                return False
            sub = m.restrict({v for v in m.worlds if holds(m, v, g, actions)})
            return holds(sub, w, h, actions)
    if actions is not None:
        return actions(m, w, f)
    raise TypeError(f"the reference checker has no rule for {type(f).__name__}")


def extension(model, f: s.Formula) -> set[int]:
    m = NaiveModel.of(model)
    return {w for w in m.worlds if holds(m, w, f)}


def naive_product(m: NaiveModel, action) -> tuple[NaiveModel, dict[tuple[int, int], int]]:
    """The product update by the textbook definition (all pairs, no reachability pruning)."""
    import numpy as np

    pairs = [(w, e) for w in m.worlds for e in range(len(action.events))
             if holds(m, w, action.precondition(e), action_rule(action))]
    index = {pair: i for i, pair in enumerate(pairs)}
    true_atoms = {}
    atoms = {a for w in m.worlds for a in m.true_atoms[w]} | set(action.assigned_atoms())
    for (w, e), i in index.items():
        post = action.postcondition(e)
        true_atoms[i] = {a for a in atoms
                         if (holds(m, w, post[a]) if a in post else a in m.true_atoms[w])}
    knowledge = {}
    for agent, rel in m.knowledge.items():
        src, dst = action.relation(agent).pairs()
        event_edges = set(zip(src.tolist(), dst.tolist(), strict=True))
        knowledge[agent] = {(index[(w, e)], index[(v, f)]) for (w, e) in pairs for (v, f) in pairs
                            if (w, v) in rel and (e, f) in event_edges}
    ranks = {}
    for agent in m.knowledge:
        wr = m.ranks.get(agent)
        er = action.plausibility(agent)
        if agent in m.belief_relation or (wr is None and er is None):
            continue
        top = max(wr.values()) - min(wr.values()) + 1 if wr else 1
        low_w = min(wr.values()) if wr else 0
        low_e = int(np.min(er)) if er is not None else 0
        ranks[agent] = {index[(w, e)]: ((int(er[e]) - low_e) if er is not None else 0) * top
                        + ((wr[w] - low_w) if wr else 0) for (w, e) in pairs}
    belief = {}
    for agent, rel in m.belief_relation.items():
        er = action.plausibility(agent)
        src, dst = action.relation(agent).pairs()
        edges = set(zip(src.tolist(), dst.tolist(), strict=True))
        if er is not None:  # the agent believes the most plausible events it considers possible
            best = {}
            for e, f in edges:
                best[e] = min(best.get(e, 10**9), int(er[f]))
            edges = {(e, f) for e, f in edges if int(er[f]) == best[e]}
        belief[agent] = {(index[(w, e)], index[(v, f)]) for (w, e) in pairs for (v, f) in pairs
                         if (w, v) in rel and (e, f) in edges}
    product = NaiveModel(list(range(len(pairs))), true_atoms, knowledge, ranks, belief)
    return product, index


def action_rule(action_or_map):
    """A rule for ``holds`` that evaluates [act]/<act> by naive product update."""
    actions = action_or_map if isinstance(action_or_map, dict) else {action_or_map.name: action_or_map}

    def rule(m: NaiveModel, w: int, f: s.Formula) -> bool:
        if not isinstance(f, s.ActionBox | s.ActionDiamond):
            raise TypeError(type(f).__name__)
        action = actions[f.action]
        product, index = naive_product(m, action)
        events = [action.event_index(f.event)] if f.event is not None else list(action.designated_indices)
        outcomes = [holds(product, index[(w, e)], f.operand, rule) for e in events if (w, e) in index]
        return all(outcomes) if isinstance(f, s.ActionBox) else any(outcomes)

    return rule


def upgrade(m: NaiveModel, good: set[int], kind: str) -> NaiveModel:
    """Every agent's order upgraded by the worlds in ``good``, per information cell, by the definitions:
    radical puts every good world before every other (each group in its old order); conservative puts
    the most plausible good worlds first and keeps the rest in its old order. Ranks start all equal."""
    ranks: dict[str, dict[int, int]] = {}
    for agent in m.knowledge:
        old = m.ranks.get(agent, {w: 0 for w in m.worlds})
        new: dict[int, int] = {}
        for w in m.worlds:
            cell = set(m.successors(agent, w))
            best = min((old[v] for v in cell if v in good), default=None)
            keys = {v: ((0 if v in good else 1, old[v]) if kind == "radical"
                        else (0, 0) if v in good and old[v] == best else (1, old[v])) for v in cell | {w}}
            new[w] = sorted(set(keys[v] for v in cell)).index(keys[w])
        ranks[agent] = new
    return NaiveModel(m.worlds, m.true_atoms, m.knowledge, ranks, {})
