"""The product ``M ⊗ A`` of a Kripke structure with an action structure, given the truth of the action's
conditions, vectorised over worlds.

Worlds are the pairs ``(w, e)`` with ``M, w |= pre(e)``; ``(w, e) R_a (v, f)`` iff ``w R_a v`` and
``e R_a f``; an atom assigned by ``e`` takes the value of its postcondition at ``w``, every other atom
keeps its value; designated pairs are the designated worlds with designated events. Plausibility ranks
follow Baltag and Smets' action-priority rule: the event's rank first, then the old world's. The work
is numpy over arrays of pairs (one pass per event or per event edge, never per world pair).

The truth of the pre- and postconditions comes from the caller (the checker, or
:func:`del_core.explicit.update.product_update`), so this module evaluates no formula and sits below the checker.

>>> import numpy as np
>>> from del_core.explicit.actions import public_announcement
>>> from del_core.examples import muddy_children
>>> m = muddy_children.model(3, [1, 2])
>>> action = public_announcement("m1 | m2 | m3")
>>> anyone = m.truth("m1") | m.truth("m2") | m.truth("m3")
>>> product, world_of, event_of = full_product(m, action, {action.precondition("e"): anyone})
>>> product.size, world_of.tolist(), event_of.tolist()
(7, [1, 2, 3, 4, 5, 6, 7], [0, 0, 0, 0, 0, 0, 0])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TypeVar

import numpy as np

from del_core.explicit.events import ActionStructure
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import Relation, dense_ranks, product_relation
from del_core.language.syntax import Formula

__all__ = ["full_product"]

M = TypeVar("M", bound=KripkeStructure)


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


def _dense(ranks: np.ndarray | None, size: int) -> np.ndarray:
    """Ranks renumbered 0, 1, 2... in the same order (so lexicographic products cannot overflow)."""
    return np.zeros(size, dtype=np.int64) if ranks is None else dense_ranks(ranks)


def _content(ranks: np.ndarray | None) -> bytes | None:
    """A rank vector's content (both models and actions keep ranks as int64)."""
    return None if ranks is None else ranks.tobytes()


def _event_belief(action: ActionStructure, agent: str) -> Relation:
    relation = action.relation(agent)
    ranks = action.plausibility(agent)
    return relation if ranks is None else relation.most_plausible(ranks)


def full_product(model: M, action: ActionStructure, truth: Mapping[Formula, np.ndarray]
                 ) -> tuple[M, np.ndarray, np.ndarray] | None:
    """The full product (every pair, reachable or not, of the class of ``model``) and, per new world, its
    old world and event; ``truth`` gives every pre- and postcondition's truth vector over ``model``.

    Returns ``None`` when no event can happen anywhere.
    """
    n, m = model.size, len(action.events)
    pre = np.stack([truth[action.precondition(e)] for e in range(m)], axis=1)  # n x m
    world_of, event_of = np.nonzero(pre)  # row-major: pairs sorted by world, then event
    if world_of.size == 0:
        return None
    pair_index = np.full((n, m), -1, dtype=np.int64)
    pair_index[world_of, event_of] = np.arange(world_of.size)

    valuation: dict = {atom: model.truth(atom)[world_of] for atom in set(model.atoms) | action.assigned_atoms()}
    for e in range(m):
        post = action.postcondition(e)
        if post:
            at_e = event_of == e
            rows = world_of[at_e]
            for atom, formula in post.items():
                valuation[atom][at_e] = truth[formula][rows]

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
    ranks_made: dict[tuple[bytes | None, bytes | None], np.ndarray] = {}  # by content: agents often agree
    densified: dict[tuple[bytes | None, int], np.ndarray] = {}

    def dense(ranks: np.ndarray | None, size: int) -> np.ndarray:
        key = (_content(ranks), size)
        found = densified.get(key)
        if found is None:
            found = densified[key] = _dense(ranks, size)
        return found

    for agent in model.agents:
        explicit = model.explicit_belief(agent)
        world_ranks = model.plausibility(agent)
        event_ranks = action.plausibility(agent)
        if explicit is not None:
            belief[agent] = product(explicit, _event_belief(action, agent))
        elif world_ranks is not None or event_ranks is not None:
            key = (_content(world_ranks), _content(event_ranks))
            made = ranks_made.get(key)
            if made is None:
                wr = dense(world_ranks, n)
                er = dense(event_ranks, m)
                made = ranks_made[key] = er[event_of] * (int(wr.max()) + 1) + wr[world_of]  # action priority
            plausibility[agent] = made

    designated_world = np.zeros(n, dtype=bool)
    designated_world[model.designated_indices] = True
    designated_event = np.zeros(m, dtype=bool)
    designated_event[action.designated_indices] = True
    designated = np.flatnonzero(designated_world[world_of] & designated_event[event_of])
    names = _PairNames(model.worlds, action.events, world_of, event_of, single_event=m == 1)
    result = type(model)(names, model.agents, valuation, knowledge, designated, plausibility, belief)
    return result, world_of, event_of
