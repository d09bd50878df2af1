"""Pointed models (one actual world): an agent's view of one, and its first-order normal form.

In a pointed S5 plausibility model ``(M, w)`` every agent's state is its *view*: the same model with
the agent's cell of ``w`` designated (:func:`agent_view`). Knowledge read there is true, and
``K[a] K[b] phi`` read in ``a``'s view implies ``K[b] phi`` in ``b``'s view, because every cell holds
``w`` and S5 cells are equal along the relation.

:func:`first_order_form` bounds a pointed model that private events keep growing (every agent who
does not witness an event keeps a copy of the model where nothing happened). It keeps exactly what
each agent knows and believes about the atoms at the actual world (its cell's valuations, ordered by
plausibility): its worlds are the valuations some agent considers possible, each agent's cell of the
actual world is one block and everything else another. It is again a pointed S5 model, so knowledge
in it is still true at every depth; but it forgets how the agents picture one another, and in its
place every agent sees, at a world it considers possible, the others as they really are there:
higher-order knowledge after it is true, and may be better informed than the agent's observations.
Updates commute with it on first-order states: an agent's first-order state after a product update
depends only on its first-order state before and the action, when pre- and postconditions are boolean.

>>> from del_core import ModelBuilder
>>> m = (ModelBuilder(["a", "b"]).world("w1", "p").world("w1b", "p").world("w0")
...      .partition("a", [["w1"], ["w1b", "w0"]]).partition("b", [["w1", "w1b"], ["w0"]])
...      .ranks("b", {"w1": 1, "w1b": 0, "w0": 0}).designate("w1").build())
>>> agent_view(m, "b").holds("K[b] p & ~K[b] K[a] p & B[b] ~K[a] p")
True
>>> flat = first_order_form(m)
>>> flat.size, agent_view(flat, "a").holds("p & K[a] p"), agent_view(flat, "b").holds("K[b] p & B[b] p")
(1, True, True)
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import BlockRelation, dense_ranks

__all__ = ["agent_view", "first_order_form", "actual_world"]

M = TypeVar("M", bound=KripkeStructure)


def actual_world(model: KripkeStructure) -> int:
    """The index of a pointed model's one designated world."""
    designated = model.designated_indices
    if designated.size != 1:
        raise ModelError(f"a pointed model has one designated world, this one has {designated.size}")
    return int(designated[0])


def _cell(model: KripkeStructure, agent: str, world: int) -> np.ndarray:
    relation = model.knowledge(agent)
    if not (isinstance(relation, BlockRelation) and relation.is_partition()):
        raise ModelError(f"views are of S5 models: agent {agent!r}'s knowledge is not a partition")
    return np.flatnonzero(relation.labels == relation.labels[world])


def agent_view(model: M, agent: str) -> M:
    """``model`` with ``agent``'s cell of the actual world designated (what ``agent``'s state is)."""
    return model.designate(_cell(model, agent, actual_world(model)))


def first_order_form(model: M) -> M:
    """The first-order normal form of a pointed S5 model (module docstring); ``model`` itself when it has
    no two worlds with one valuation that some agent's cell of the actual world could merge."""
    actual = actual_world(model)
    atoms = sorted(model.atoms, key=str)
    first, kind = _valuation_kinds(model, atoms)
    cells = {a: _cell(model, a, actual) for a in model.agents}
    seen = np.zeros(first.size, dtype=bool)
    for cell in cells.values():
        seen[kind[cell]] = True
    used = np.flatnonzero(seen)
    if used.size == model.size:
        return model
    new_of = np.full(first.size, -1, dtype=np.int64)
    new_of[used] = np.arange(used.size)
    knowledge: dict[str, BlockRelation] = {}
    plausibility: dict[str, np.ndarray] = {}
    shared: dict[bytes, BlockRelation] = {}
    made: dict[tuple[int, int], tuple[BlockRelation, np.ndarray | None]] = {}  # agents sharing relation and ranks
    for agent, cell in cells.items():
        ranks = model.plausibility(agent)
        key = (id(model.knowledge(agent)), id(ranks))
        if key not in made:
            inside = np.zeros(used.size, dtype=bool)
            inside[new_of[kind[cell]]] = True
            labels = (~inside).astype(np.int64)
            dense = None
            if ranks is not None:
                best = np.full(used.size, np.iinfo(np.int64).max, dtype=np.int64)
                np.minimum.at(best, new_of[kind[cell]], ranks[cell])
                dense = np.zeros(used.size, dtype=np.int64)
                dense[inside] = dense_ranks(best[inside])
            made[key] = (shared.setdefault(labels.tobytes(), BlockRelation(labels)), dense)
        knowledge[agent], dense = made[key]
        if dense is not None:
            plausibility[agent] = dense
    representatives = first[used]
    valuation = {a: model.truth(a)[representatives] for a in atoms}
    names = [model.worlds[int(i)] for i in representatives]
    return type(model)(names, model.agents, valuation, knowledge, [int(new_of[kind[actual]])], plausibility)


def _valuation_kinds(model: KripkeStructure, atoms: list) -> tuple[np.ndarray, np.ndarray]:
    """The distinct valuations over ``atoms``, sorted as bool rows: each one's first world, and each world's
    valuation (``np.unique(rows, axis=0)``'s index and inverse, through one integer per row when they fit)."""
    if 0 < len(atoms) <= 62:  # first atom the most significant bit: the rows' order
        weights = np.left_shift(1, np.arange(len(atoms) - 1, -1, -1, dtype=np.int64))
        keys = np.zeros(model.size, dtype=np.int64)
        for atom, weight in zip(atoms, weights.tolist(), strict=True):
            keys[model.truth(atom)] += weight
        _, first, kind = np.unique(keys, return_index=True, return_inverse=True)
        return first, kind.reshape(-1)
    table = np.stack([model.truth(a) for a in atoms], axis=1) if atoms else np.zeros((model.size, 0), dtype=bool)
    _, first, kind = np.unique(table, axis=0, return_index=True, return_inverse=True)
    return first, kind.reshape(-1)
