"""The product update ``M ⊗ A`` of a Kripke model with an action model, vectorised over worlds.

Worlds are the pairs ``(w, e)`` with ``M, w |= pre(e)``; ``(w, e) R_a (v, f)`` iff ``w R_a v`` and
``e R_a f``; an atom assigned by ``e`` takes the value of its postcondition at ``w``, every other atom
keeps its value; designated pairs are the designated worlds with designated events. Plausibility ranks
follow Baltag and Smets' action-priority rule: the event's rank first, then the old world's. The work
is numpy over arrays of pairs (one pass per event or per event edge, never per world pair).

>>> from del_core.actions import public_announcement
>>> from del_core.puzzles import muddy_children
>>> m = product_update(muddy_children(3, [1, 2]), public_announcement("m1 | m2 | m3"))
>>> m.size, m.holds("K[c3] ~m3")
(7, False)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from del_core.actions import ActionModel
from del_core.errors import ActionError
from del_core.models import KripkeModel
from del_core.relations import BlockRelation, EdgeRelation, Relation
from del_core.syntax import Formula

__all__ = ["product_update", "product_update_with_origins"]


class _PairNames(Sequence[str]):
    """World names ``w:e`` of a product, made on demand."""

    def __init__(self, worlds: Sequence[str], events: Sequence[str], world_of: np.ndarray, event_of: np.ndarray,
                 single_event: bool) -> None:
        self._worlds, self._events = worlds, events
        self._world_of, self._event_of = world_of, event_of
        self._single = single_event

    def __len__(self) -> int:
        return int(self._world_of.size)

    def __getitem__(self, i: int) -> str:  # type: ignore[override]
        world = self._worlds[int(self._world_of[i])]
        return world if self._single else f"{world}:{self._events[int(self._event_of[i])]}"


def product_relation(relation: Relation, event_relation: Relation, world_of: np.ndarray, event_of: np.ndarray,
                     pair_index: np.ndarray) -> Relation:
    """``(w, e) R (v, f)`` iff ``w R v`` and ``e R' f``, over the listed pairs (``pair_index[w, e]`` is the
    index of pair ``(w, e)``, or -1). Also composes action models (pairs of events)."""
    size = world_of.size
    if relation.is_partition() and event_relation.is_partition():
        assert isinstance(relation, BlockRelation) and isinstance(event_relation, BlockRelation)
        labels = relation.labels[world_of] * event_relation.block_count + event_relation.labels[event_of]
        return BlockRelation(BlockRelation.compact(labels))
    # General case: every world edge (w, v) times every event edge (e, f), kept when both pairs exist.
    src_w, dst_w = relation.pairs()
    src_e, dst_e = event_relation.pairs()
    sources, targets = [], []
    for e, f in zip(src_e.tolist(), dst_e.tolist(), strict=True):  # per event edge, vectorised over worlds
        a = pair_index[src_w, e]
        b = pair_index[dst_w, f]
        keep = (a >= 0) & (b >= 0)
        sources.append(a[keep])
        targets.append(b[keep])
    if not sources:
        return EdgeRelation.from_pairs(np.zeros(0, np.int64), np.zeros(0, np.int64), size)
    return EdgeRelation.from_pairs(np.concatenate(sources), np.concatenate(targets), size)


def _dense(ranks: np.ndarray | None, size: int) -> np.ndarray:
    """Ranks renumbered 0, 1, 2... in the same order (so lexicographic products cannot overflow)."""
    if ranks is None:
        return np.zeros(size, dtype=np.int64)
    return np.unique(ranks, return_inverse=True)[1].reshape(-1).astype(np.int64)


def _event_belief(action: ActionModel, agent: str) -> Relation:
    relation = action.relation(agent)
    ranks = action.plausibility(agent)
    return relation if ranks is None else relation.most_plausible(ranks)


def product_update_with_origins(
    model: KripkeModel, action: ActionModel, truth: Mapping[Formula, np.ndarray] | None = None,
) -> tuple[KripkeModel, np.ndarray, np.ndarray] | None:
    """The full product (every pair, reachable or not) and, per new world, its old world and event.

    ``truth`` may give the pre/postconditions' truth vectors (the checker passes what it computed).
    Returns ``None`` when no event can happen anywhere.
    """
    if truth is None:
        from del_core.checking import evaluate

        truth = {f: evaluate(model, f, actions=action.requires) for f in action.formulas()}
    n, m = model.size, len(action.events)
    pre = np.stack([truth[action.precondition(e)] for e in range(m)], axis=1)  # n x m
    world_of, event_of = np.nonzero(pre)  # row-major: pairs sorted by world, then event
    if world_of.size == 0:
        return None
    pair_index = np.full((n, m), -1, dtype=np.int64)
    pair_index[world_of, event_of] = np.arange(world_of.size)

    valuation: dict = {}
    assigned = action.assigned_atoms()
    for atom in set(model.atoms) | assigned:
        vec = model.truth(atom)[world_of]
        for e in range(m):
            post = action.postcondition(e).get(atom)
            if post is not None:
                at_e = event_of == e
                vec[at_e] = truth[post][world_of[at_e]]
        valuation[atom] = vec

    # Agents that share their world relation and event relation (the "others" of a private event, say)
    # share the product too: it is computed once per distinct pair of objects.
    products: dict[tuple[int, int], Relation] = {}

    def product(relation: Relation, event_relation: Relation) -> Relation:
        key = (id(relation), id(event_relation))
        found = products.get(key)
        if found is None:
            found = products[key] = product_relation(relation, event_relation, world_of, event_of, pair_index)
        return found

    knowledge = {a: product(model.knowledge(a), action.relation(a)) for a in model.agents}
    belief = {}
    plausibility = {}
    ranks_made: dict[tuple[int, int], np.ndarray] = {}
    for agent in model.agents:
        explicit = model.explicit_belief(agent)
        world_ranks = model.plausibility(agent)
        event_ranks = action.plausibility(agent)
        if explicit is not None:
            belief[agent] = product(explicit, _event_belief(action, agent))
        elif world_ranks is not None or event_ranks is not None:
            key = (id(world_ranks), id(event_ranks))
            if key not in ranks_made:
                wr = _dense(world_ranks, n)
                er = _dense(event_ranks, m)
                ranks_made[key] = er[event_of] * (int(wr.max()) + 1) + wr[world_of]  # action priority
            plausibility[agent] = ranks_made[key]

    designated_world = np.zeros(n, dtype=bool)
    designated_world[model.designated_indices] = True
    designated_event = np.zeros(m, dtype=bool)
    designated_event[action.designated_indices] = True
    designated = np.flatnonzero(designated_world[world_of] & designated_event[event_of])
    names = _PairNames(model.worlds, action.events, world_of, event_of, single_event=m == 1)
    result = KripkeModel(names, model.agents, valuation, knowledge, designated, plausibility, belief)
    return result, world_of, event_of


def product_update(model: KripkeModel, action: ActionModel, *, contract: bool = False) -> KripkeModel:
    """``model ⊗ action``, restricted to what is reachable from the designated pairs.

    Raises :class:`ActionError` when no designated event can happen at a designated world.
    With ``contract=True`` the result is also reduced by bisimulation contraction.
    """
    missing = [a for a in model.agents if a not in action.agents and action.others is None]
    if missing:
        raise ActionError(f"action {action.name!r} has no relation for agent(s) {', '.join(missing)}")
    full = product_update_with_origins(model, action)
    if full is None or not full[0].designated_indices.size:
        raise ActionError(f"action {action.name!r} cannot happen: no designated event's precondition holds "
                          "at a designated world")
    result = full[0].generated_submodel()
    if contract:
        from del_core.bisimulation import bisimulation_contraction

        result = bisimulation_contraction(result)
    return result
