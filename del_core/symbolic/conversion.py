"""Explicit models and knowledge structures, both ways (van Benthem, van Eijck, Gattinger and Su, 2015,
sec. 4: every S5 model is equivalent to a knowledge structure and vice versa).

This module works on plain data, the states of a structure (sets of true atoms) and what each agent
observes; :meth:`KnowledgeStructure.to_model <del_core.symbolic.structure.KnowledgeStructure.to_model>`
and :meth:`~del_core.symbolic.structure.KnowledgeStructure.from_model` hand it over and take it back.

* :func:`explicit_model`: a world per state of the law, agent i's partition by the values of its
  observed atoms, the valuation read off the state.
* :func:`structure_data`: the vocabulary is the model's atoms; agent i observes, when its partition is the
  one "same values of some atoms" gives, those atoms (the atoms constant on each of its blocks); else
  fresh atoms ``_obs(i, k)`` numbering i's block (in binary) that only i observes. Worlds that the
  valuation and every agent's block still do not tell apart get fresh atoms ``_world(k)`` numbering
  them (in binary). The law holds exactly at the worlds' full valuations, and every world becomes
  exactly one state, so the structure's model is the given model up to renaming worlds (and the fresh
  atoms, which formulas about the model never mention).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from del_core.explicit.models import KripkeModel, partition_from_blocks
from del_core.language import syntax as s
from del_core.symbolic.errors import NonS5ActionError

__all__ = ["explicit_model", "structure_data", "StructureData", "world_name", "world_states"]


def world_name(state: frozenset[str] | set[str], order: dict[str, int] | None = None) -> str:
    """The world name of a state: ``{p,q}`` (atoms in vocabulary order), ``{}`` for no atom."""
    atoms = sorted(state, key=(lambda a: order[a]) if order else None)
    return "{" + ",".join(atoms) + "}"


def _blocks(labels: np.ndarray) -> list[list[int]]:
    order = np.argsort(labels, kind="stable")
    sorted_labels = labels[order]
    cuts = np.flatnonzero(np.diff(sorted_labels)) + 1
    return [part.tolist() for part in np.split(order, cuts)]


def explicit_model(vocabulary: Sequence[s.Atom], states: Sequence[frozenset[str]],
                   observables: Mapping[str, Sequence[s.Atom]], *, actual: frozenset[str] | None = None
                   ) -> KripkeModel:
    """The explicit S5 model of a structure's ``states`` (each the set of its true atoms' texts) over
    ``vocabulary``, agent i observing ``observables[i]``: a world per state, named by
    :func:`world_name`, the ``actual`` state designated (``None``: every state).

    >>> p, q = s.Atom("p"), s.Atom("q")
    >>> m = explicit_model([p, q], [frozenset({"p"}), frozenset({"q"})], {"a": [p]}, actual=frozenset({"q"}))
    >>> list(m.worlds), m.designated, m.holds("K[a] q")
    (['{p}', '{q}'], ('{q}',), True)
    """
    texts = [str(a) for a in vocabulary]
    order = {a: i for i, a in enumerate(texts)}
    table = np.zeros((len(states), len(texts)), dtype=bool)
    for row, state in enumerate(states):
        table[row, [order[a] for a in state]] = True
    names = [world_name(state, order) for state in states]
    valuation = {atom: table[:, i].copy() for i, atom in enumerate(vocabulary)}
    knowledge = {}
    for agent, seen in observables.items():
        columns = table[:, [order[str(a)] for a in seen]]
        if columns.shape[1] == 0:
            labels = np.zeros(len(states), dtype=np.int64)
        else:
            labels = np.unique(columns, axis=0, return_inverse=True)[1].reshape(-1)
        knowledge[agent] = partition_from_blocks(_blocks(labels), len(states))
    designated = list(range(len(states))) if actual is None else [list(states).index(actual)]
    return KripkeModel(names, list(observables), valuation, knowledge, designated)


def _labels(model: KripkeModel, agent: str) -> np.ndarray:
    """Block labels of an agent's knowledge relation, or an error if it is not an equivalence relation."""
    relation: Any = model.knowledge(agent)
    if model.plausibility(agent) is not None:
        raise NonS5ActionError(f"agent {agent!r} has plausibility ranks: belief is not knowledge, and a knowledge "
                               "structure has only knowledge")
    if model.explicit_belief(agent) is not None:
        raise NonS5ActionError(f"agent {agent!r} has a belief relation: a knowledge structure has only knowledge")
    props = relation.frame_properties()
    if props.logic != "S5":
        raise NonS5ActionError(f"the knowledge relation of {agent!r} is not an equivalence relation "
                               f"({props.logic}): only S5 models have knowledge structures")
    labels = getattr(relation, "labels", None)
    if labels is not None and getattr(relation, "targets", None) is None:
        return np.unique(np.asarray(labels), return_inverse=True)[1].reshape(-1)
    best = np.arange(model.size, dtype=np.int64)
    sources, targets = relation.pairs()
    np.minimum.at(best, sources, targets)
    return np.unique(best, return_inverse=True)[1].reshape(-1)


def _bits(labels: np.ndarray) -> int:
    return int(labels.max()).bit_length() if labels.size else 0


def _fresh(name: str, args: tuple[s.Arg, ...], taken: set[s.Atom]) -> s.Atom:
    atom = s.Atom(name, args)
    while atom in taken:
        name = "_" + name
        atom = s.Atom(name, args)
    taken.add(atom)
    return atom


@dataclass(frozen=True)
class StructureData:
    """A knowledge structure as data: its vocabulary, its states (each the list of its true atoms), what
    each agent observes and the actual state (or ``None``)."""

    vocabulary: list[s.Atom]
    states: list[list[s.Atom]]
    observables: dict[str, list[s.Atom]]
    state: list[s.Atom] | None


def structure_data(model: KripkeModel) -> StructureData:
    """The knowledge structure of an S5 model, as data (see the module docstring): its states are the
    worlds' states, in world index order; the designated world, if there is exactly one, gives the
    actual state.

    >>> from del_core.examples import muddy_children
    >>> data = structure_data(muddy_children.model(3, [1, 2]))
    >>> [str(a) for a in data.vocabulary], [str(a) for a in data.observables["c1"]], len(data.states)
    (['m1', 'm2', 'm3'], ['m2', 'm3'], 8)
    """
    n = model.size
    atoms = sorted(model.atoms, key=str)
    taken = set(atoms)
    table = np.stack([model.truth(a) for a in atoms], axis=1) if atoms else np.zeros((n, 0), dtype=bool)
    vocabulary: list[s.Atom] = list(atoms)
    columns: list[np.ndarray] = [table[:, i] for i in range(len(atoms))]
    observed: dict[str, list[s.Atom]] = {}
    labels_of = {agent: _labels(model, agent) for agent in model.agents}
    for agent, labels in labels_of.items():
        constant = [i for i in range(len(atoms))
                    if _constant_on_blocks(table[:, i], labels)]
        sub = table[:, constant]
        induced = np.unique(sub, axis=0, return_inverse=True)[1].reshape(-1) if constant else np.zeros(n, np.int64)
        if np.unique(induced).size == int(labels.max()) + 1:  # (coarser than the blocks, so equal)
            observed[agent] = [atoms[i] for i in constant]
            continue
        bits = [_fresh("_obs", (agent, k), taken) for k in range(_bits(labels))]
        for k, atom in enumerate(bits):
            vocabulary.append(atom)
            columns.append((labels >> k & 1).astype(bool))
        observed[agent] = bits
    rows = _distinct_rows(vocabulary, columns, taken, n)
    designated = model.designated_indices
    state = rows[int(designated[0])] if designated.size == 1 else None
    return StructureData(vocabulary, rows, observed, state)


def _distinct_rows(vocabulary: list[s.Atom], columns: list[np.ndarray], taken: set[s.Atom], n: int
                   ) -> list[list[s.Atom]]:
    """Each world's true atoms, after adding fresh atoms ``_world(k)`` (to ``vocabulary`` and
    ``columns``) that number, in binary, the worlds no column tells apart."""
    full = np.stack(columns, axis=1) if columns else np.zeros((n, 0), dtype=bool)
    _, group, multiplicity = np.unique(full, axis=0, return_inverse=True, return_counts=True)
    group = group.reshape(-1)
    if multiplicity.max() > 1:  # worlds nothing tells apart: number them within their group
        rank = np.zeros(n, dtype=np.int64)
        seen: dict[int, int] = {}
        for w in range(n):
            rank[w] = seen.get(int(group[w]), 0)
            seen[int(group[w])] = int(rank[w]) + 1
        for k in range(_bits(rank)):
            vocabulary.append(_fresh("_world", (k,), taken))
            columns.append((rank >> k & 1).astype(bool))
        full = np.stack(columns, axis=1)
    return [[a for a, v in zip(vocabulary, row, strict=True) if v] for row in full.tolist()]


def world_states(model: KripkeModel) -> tuple[list[s.Atom], list[list[s.Atom]]]:
    """A state per world of any model: the vocabulary is the model's atoms (sorted) and, where the
    valuation gives two worlds the same atoms, fresh atoms ``_world(k)`` numbering them (SMCDEL's
    translation of Kripke models to belief structures does the same); the true atoms of each world.

    >>> from del_core.explicit.models import ModelBuilder
    >>> m = ModelBuilder(["a"]).world("u", "p").world("v", "p").world("w").edges("a", []).build()
    >>> vocabulary, rows = world_states(m)
    >>> [str(a) for a in vocabulary], [[str(a) for a in row] for row in rows]
    (['p', '_world(0)'], [['p'], ['p', '_world(0)'], []])
    """
    atoms = sorted(model.atoms, key=str)
    vocabulary = list(atoms)
    columns = [model.truth(a) for a in atoms]
    return vocabulary, _distinct_rows(vocabulary, columns, set(atoms), model.size)


def _constant_on_blocks(column: np.ndarray, labels: np.ndarray) -> bool:
    blocks = int(labels.max()) + 1
    ones = np.bincount(labels, weights=column.astype(np.float64), minlength=blocks)
    sizes = np.bincount(labels, minlength=blocks)
    return bool(np.all((ones == 0) | (ones == sizes)))
