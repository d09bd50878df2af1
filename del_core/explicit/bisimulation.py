"""Bisimulation: contraction by partition refinement, bisimilarity of pointed models, distinguishing formulas.

The coarsest bisimulation is found by signature refinement: worlds start grouped by valuation, then a
block splits while its worlds differ in the set of blocks they reach through some relation. The
relations respected are every agent's knowledge relation, its explicit belief relation, and -- for
plausibility ranks -- the order "at least as plausible, within the same knowledge cell" (the
plausibility bisimulation of Baltag and Smets, which preserves conditional belief, hence ``[!f] B[a] g``).
For an agent whose knowledge is not a partition, what is respected is each world's successors together
with their order (the dense rank of their ranks among that world's successors); contraction also asks
bisimilar worlds to have the same dense rank, so the quotient can carry one rank per class.
A signature is a 128-bit sum of random block weights; after convergence the partition is checked to
be exactly stable and refined again (new weights) in the astronomically unlikely case it is not.

>>> from del_core.examples import muddy_children
>>> from del_core.explicit.actions import public_announcement
>>> m = muddy_children.model(3, [1, 2]).update(public_announcement("true"))
>>> bisimulation_contraction(m).size
8
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.kripke import KripkeStructure, SubsetNames
from del_core.explicit.relations import DENSE_LIMIT, BlockRelation, EdgeRelation, Relation
from del_core.language.syntax import TOP, BelievesPossible, Formula, Not, Possible, conjunction

__all__ = ["bisimulation_classes", "bisimulation_contraction", "bisimilar", "distinguishing_formula",
           "disjoint_union"]

M = TypeVar("M", bound=KripkeStructure)


@dataclass(frozen=True)
class _Edges:
    """One relation as edge arrays, or as a partition (``labels``) for linear signatures."""

    kind: str  # "knowledge", "belief" or "plausibility"
    agent: str
    src: np.ndarray | None = None
    dst: np.ndarray | None = None
    labels: np.ndarray | None = None
    levels: np.ndarray | None = None  # per edge: the target's plausibility level among the source's successors

    def reached(self, ids: np.ndarray) -> np.ndarray:
        """Per edge, what the source reaches: the target's block (and level)."""
        assert self.dst is not None
        if self.levels is None:
            return ids[self.dst]
        return ids[self.dst] * (int(self.levels.max(initial=0)) + 1) + self.levels


def _levels(src: np.ndarray, dst: np.ndarray, ranks: np.ndarray) -> np.ndarray:
    """For each edge, the dense rank of ``ranks[dst]`` among the ranks of its source's successors."""
    if not src.size:
        return np.zeros(0, dtype=np.int64)
    order = np.lexsort((ranks[dst], src))
    s, r = src[order], ranks[dst][order]
    new_source = np.r_[True, s[1:] != s[:-1]]
    distinct = np.cumsum(np.r_[True, new_source[1:] | (r[1:] != r[:-1])]) - 1
    first = distinct[np.flatnonzero(new_source)]
    levels = np.empty_like(distinct)
    levels[order] = distinct - np.repeat(first, np.diff(np.r_[np.flatnonzero(new_source), s.size]))
    return levels.astype(np.int64)


def _structure(model: KripkeStructure, *, plausibility_order: bool = True) -> list[_Edges]:
    found: list[_Edges] = []
    seen: set[tuple[int, int, int]] = set()  # agents with the very same relations add nothing new
    for agent in model.agents:
        k = model.knowledge(agent)
        ranks_ = model.plausibility(agent)
        explicit_ = model.explicit_belief(agent)
        key = (id(k), id(ranks_), id(explicit_))
        if key in seen:
            continue
        seen.add(key)
        if isinstance(k, BlockRelation) and k.is_partition():
            found.append(_Edges("knowledge", agent, labels=k.labels))
        else:
            src, dst = k.pairs()
            found.append(_Edges("knowledge", agent, src, dst))
        explicit = model.explicit_belief(agent)
        ranks = model.plausibility(agent)
        if explicit is not None:
            src, dst = explicit.pairs()
            found.append(_Edges("belief", agent, src, dst))
        elif ranks is not None:
            if plausibility_order and k.is_partition():
                src, dst = k.pairs()
                keep = ranks[dst] <= ranks[src]
                found.append(_Edges("plausibility", agent, src[keep], dst[keep]))
            elif plausibility_order:
                src, dst = k.pairs()
                found.append(_Edges("plausibility", agent, src, dst, levels=_levels(src, dst, ranks)))
            else:
                src, dst = model.belief(agent).pairs()
                found.append(_Edges("belief", agent, src, dst))
    return found


def _pair_keys(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """One int64 per (first, second) pair of non-negative ints, ordered like the pairs."""
    return first.astype(np.int64) * (int(second.max(initial=0)) + 1) + second


def _unique_pairs(first: np.ndarray, second: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The distinct (first, second) pairs, sorted (1-D sorting, much faster than ``unique(axis=0)``)."""
    width = int(second.max(initial=0)) + 1
    keys = np.unique(_pair_keys(first, second))
    return keys // width, keys % width


def _ranked_off_partition(model: KripkeStructure) -> list[str]:
    """Agents with plausibility ranks whose knowledge is not a partition (their ranks must match)."""
    return [a for a in model.agents if model.plausibility(a) is not None and not model.knowledge(a).is_partition()]


def _valuation_classes(model: KripkeStructure, *, equal_ranks: bool = False) -> np.ndarray:
    """Initial classes: same valuation (and, with ``equal_ranks``, same dense rank for the agents of
    :func:`_ranked_off_partition`, so that a quotient can carry one rank per class)."""
    atoms = sorted(model.atoms, key=str)
    ids = np.zeros(model.size, dtype=np.int64)
    if atoms:
        packed = np.packbits(np.stack([model.truth(a) for a in atoms], axis=1), axis=1)
        rows = np.ascontiguousarray(packed).view(np.dtype((np.void, packed.shape[1]))).reshape(-1)
        ids = np.unique(rows, return_inverse=True)[1].reshape(-1).astype(np.int64)
    for agent in _ranked_off_partition(model) if equal_ranks else []:
        ranks = model.plausibility(agent)
        assert ranks is not None
        dense = np.unique(ranks, return_inverse=True)[1].reshape(-1)
        ids = np.unique(_pair_keys(ids, dense), return_inverse=True)[1].reshape(-1).astype(np.int64)
    return ids


def _signature(edges: _Edges, ids: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Per world: the (wrapping) sum of the weights of the distinct blocks it reaches."""
    n = ids.size
    if edges.labels is not None:
        cells, blocks = _unique_pairs(edges.labels, ids)
        per_label = np.zeros(int(edges.labels.max()) + 1, dtype=np.uint64)
        np.add.at(per_label, cells, weights[blocks])
        return per_label[edges.labels]
    assert edges.src is not None and edges.dst is not None
    result = np.zeros(n, dtype=np.uint64)
    if edges.src.size:
        sources, reached = _unique_pairs(edges.src, edges.reached(ids))
        np.add.at(result, sources, weights[reached])
    return result


def _expand(keys: np.ndarray, values: np.ndarray, lookup: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each ``lookup[i]``, every ``values[j]`` with ``keys[j] == lookup[i]`` (keys sorted):
    returns (row index i repeated, matching values), vectorised."""
    starts = np.searchsorted(keys, lookup, side="left")
    counts = np.searchsorted(keys, lookup, side="right") - starts
    rows = np.repeat(np.arange(lookup.size), counts)
    offsets = np.arange(rows.size) - np.repeat(np.cumsum(counts) - counts, counts)
    return rows, values[np.repeat(starts, counts) + offsets]


def _stable(structure: list[_Edges], ids: np.ndarray) -> bool:
    """Exact check: within each block, every world reaches the same set of blocks through each relation.

    Equivalently, for every block B and block C, the number of B's worlds reaching C is 0 or |B|.
    """
    sizes = np.bincount(ids)
    for edges in structure:
        if edges.labels is not None:
            # worlds of B in cell L, and the blocks present in each cell L
            width = int(edges.labels.max()) + 1
            keys, count = np.unique(_pair_keys(ids, edges.labels), return_counts=True)
            block_of, cell_of = keys // width, keys % width
            cells, blocks = _unique_pairs(edges.labels, ids)  # sorted by cell
            rows, reached = _expand(cells, blocks, cell_of)
            pair_first, pair_second = block_of[rows], reached
            weights = count[rows]
        else:
            assert edges.src is not None and edges.dst is not None
            if not edges.src.size:
                continue
            # distinct (source world, reached block) pairs, then counted per (source block, reached block)
            sources, reached = _unique_pairs(edges.src, edges.reached(ids))
            pair_first, pair_second = ids[sources], reached
            weights = np.ones(sources.size, dtype=np.int64)
        if not pair_first.size:
            continue
        width = int(pair_second.max()) + 1
        keys, inverse = np.unique(_pair_keys(pair_first, pair_second), return_inverse=True)
        reached_by = np.bincount(inverse.reshape(-1), weights=weights).astype(np.int64)
        if np.any(reached_by != sizes[keys // width]):
            return False
    return True


def _dense_matrices(structure: list[_Edges], n: int) -> list[np.ndarray]:
    """Each relation as n x n 0/1 matrices (one per plausibility level where levels matter)."""
    matrices: list[np.ndarray] = []
    for edges in structure:
        if edges.labels is not None:
            matrices.append((edges.labels[:, None] == edges.labels[None, :]).astype(np.float32))
            continue
        assert edges.src is not None and edges.dst is not None
        levels = np.zeros(edges.src.size, dtype=np.int64) if edges.levels is None else edges.levels
        for level in range(int(levels.max(initial=0)) + 1):
            matrix = np.zeros((n, n), dtype=np.float32)
            keep = levels == level
            matrix[edges.src[keep], edges.dst[keep]] = 1.0
            matrices.append(matrix)
    return matrices


def _refine_dense(structure: list[_Edges], initial: np.ndarray) -> list[np.ndarray]:
    """:func:`_refine` for small models, exactly: a world's signature is its block and, per relation
    (and level), the set of blocks it reaches, as rows of a 0/1 matrix product (no hashing)."""
    history = [initial]
    ids = initial
    n = ids.size
    matrices = _dense_matrices(structure, n)
    while True:
        count = int(ids.max()) + 1
        members = np.zeros((n, count), dtype=np.float32)
        members[np.arange(n), ids] = 1.0
        reached = [ids.astype(np.int64).view(np.uint8).reshape(n, 8)]
        reached += [np.packbits(matrix @ members > 0, axis=1) for matrix in matrices]
        table = np.ascontiguousarray(np.concatenate(reached, axis=1))
        rows = table.view(np.dtype((np.void, table.shape[1]))).reshape(-1)
        new_ids = np.unique(rows, return_inverse=True)[1].reshape(-1).astype(np.int64)
        if int(new_ids.max()) + 1 == count:
            return history
        ids = new_ids
        history.append(ids)


def _refine(structure: list[_Edges], initial: np.ndarray, rng: np.random.Generator) -> list[np.ndarray]:
    """Block ids per refinement round (round 0 = valuation classes), until stable."""
    history = [initial]
    ids = initial
    if int(ids.max()) + 1 == ids.size:  # every world already alone: nothing to refine
        return history
    if ids.size <= DENSE_LIMIT:
        return _refine_dense(structure, initial)
    while True:
        count = int(ids.max()) + 1
        columns = [ids.astype(np.uint64)]
        for edges in structure:
            width = count if edges.levels is None else count * (int(edges.levels.max(initial=0)) + 1)
            for _ in range(2):  # two independent 64-bit weights: a 128-bit signature
                weights = rng.integers(0, np.iinfo(np.uint64).max, size=width, dtype=np.uint64, endpoint=True)
                columns.append(_signature(edges, ids, weights))
        table = np.ascontiguousarray(np.stack(columns, axis=1))
        rows = table.view(np.dtype((np.void, table.shape[1] * 8))).reshape(-1)
        _, new_ids = np.unique(rows, return_inverse=True)
        new_ids = new_ids.reshape(-1).astype(np.int64)
        if int(new_ids.max()) + 1 == count:
            if _stable(structure, ids):
                return history
            continue  # a signature collision: refine again with fresh weights
        ids = new_ids
        history.append(ids)


def bisimulation_classes(model: KripkeStructure, *, equal_ranks: bool = False) -> np.ndarray:
    """The coarsest bisimulation as a block id per world (ids numbered in order of first appearance).

    ``equal_ranks`` (used by contraction) also separates worlds of different dense rank for agents whose
    knowledge is not a partition.
    """
    history = _refine(_structure(model), _valuation_classes(model, equal_ranks=equal_ranks),
                      np.random.default_rng(0))
    ids = history[-1]
    _, first = np.unique(ids, return_index=True)
    order = np.argsort(first)
    renumber = np.empty_like(order)
    renumber[order] = np.arange(order.size)
    return renumber[ids]


def _quotient_relation(relation: Relation, ids: np.ndarray, size: int) -> Relation:
    if isinstance(relation, BlockRelation) and relation.is_partition():
        # blocks and knowledge cells form a bipartite graph; its components are the quotient's cells
        from scipy import sparse  # heavy: only when a contraction is asked for
        from scipy.sparse import csgraph

        labels = relation.labels
        offset = size
        graph = sparse.coo_array((np.ones(ids.size), (ids, offset + labels)),
                                 shape=(offset + relation.block_count,) * 2)
        _, components = csgraph.connected_components(graph, directed=False)
        return BlockRelation(components[:size])
    src, dst = relation.pairs()
    return EdgeRelation.from_pairs(ids[src], ids[dst], size)


def bisimulation_contraction(model: M) -> M:
    """The quotient of the model by its coarsest bisimulation (the smallest bisimilar model).

    Each class is named after its first world; plausibility ranks become, per class, the number of
    classes at least as plausible within its cell (which preserves the order the bisimulation respects).
    """
    ids = bisimulation_classes(model, equal_ranks=True)
    size = int(ids.max()) + 1
    _, representatives = np.unique(ids, return_index=True)
    names = SubsetNames(model.worlds, representatives)
    valuation = {a: model.truth(a)[representatives] for a in model.atoms}
    knowledge = {a: _quotient_relation(model.knowledge(a), ids, size) for a in model.agents}
    belief = {a: _quotient_relation(r, ids, size) for a in model.agents
              if (r := model.explicit_belief(a)) is not None}
    plausibility = {}
    for agent in model.agents:
        ranks = model.plausibility(agent)
        if ranks is None:
            continue
        if not model.knowledge(agent).is_partition():  # classes share one rank (see _valuation_classes)
            plausibility[agent] = ranks[representatives]
            continue
        src, dst = model.knowledge(agent).pairs()
        keep = ranks[dst] <= ranks[src]
        pairs = np.unique(np.stack([ids[src[keep]], ids[dst[keep]]], axis=1), axis=0)
        plausibility[agent] = np.bincount(pairs[:, 0], minlength=size).astype(np.int64)
    designated = np.unique(ids[model.designated_indices])
    return type(model)(names, model.agents, valuation, knowledge, designated, plausibility, belief)


def disjoint_union(first: M, second: KripkeStructure) -> tuple[M, int]:
    """Both models side by side (worlds renamed ``'1:'+name`` and ``'2:'+name``), of the class of the
    first; returns it and the offset of the second's worlds."""
    if set(first.agents) != set(second.agents):
        raise ModelError("bisimulation compares models with the same agents")
    if any((first.plausibility(a) is None) != (second.plausibility(a) is None)
           or (first.explicit_belief(a) is None) != (second.explicit_belief(a) is None) for a in first.agents):
        raise ModelError("bisimulation compares models whose agents have the same kind of belief structure")
    n1, n2 = first.size, second.size
    names = [f"1:{w}" for w in first.worlds] + [f"2:{w}" for w in second.worlds]
    atoms = first.atoms | second.atoms
    valuation = {a: np.concatenate([first.truth(a), second.truth(a)]) for a in atoms}

    def union(r1: Relation, r2: Relation) -> Relation:
        if isinstance(r1, BlockRelation) and isinstance(r2, BlockRelation) and r1.is_partition() and r2.is_partition():
            return BlockRelation(np.concatenate([r1.labels, r2.labels + r1.block_count]))
        s1, d1 = r1.pairs()
        s2, d2 = r2.pairs()
        return EdgeRelation.from_pairs(np.concatenate([s1, s2 + n1]), np.concatenate([d1, d2 + n1]), n1 + n2)

    knowledge = {a: union(first.knowledge(a), second.knowledge(a)) for a in first.agents}
    belief = {}
    plausibility = {}
    for a in first.agents:
        b1, b2 = first.explicit_belief(a), second.explicit_belief(a)
        if b1 is not None and b2 is not None:
            belief[a] = union(b1, b2)
        r1, r2 = first.plausibility(a), second.plausibility(a)
        if r1 is not None and r2 is not None:
            plausibility[a] = np.concatenate([r1, r2])
    designated = np.concatenate([first.designated_indices, second.designated_indices + n1])
    return type(first)(names, first.agents, valuation, knowledge, designated, plausibility, belief), n1


def bisimilar(first: KripkeStructure, first_world: str, second: KripkeStructure, second_world: str) -> bool:
    """Whether the pointed models ``(first, first_world)`` and ``(second, second_world)`` are bisimilar."""
    union, offset = disjoint_union(first, second)
    ids = bisimulation_classes(union)
    return bool(ids[first.index(first_world)] == ids[offset + second.index(second_world)])


def distinguishing_formula(first: KripkeStructure, first_world: str, second: KripkeStructure,
                           second_world: str) -> Formula | None:
    """A formula true at ``(first, first_world)`` and false at ``(second, second_world)``, or ``None`` if
    they are bisimilar. Built from the refinement rounds: atoms, ``M[a]`` and ``Bd[a]``.

    Two worlds that only a plausibility *order* tells apart (same knowledge and same most plausible
    worlds at every step) raise :class:`ModelError`: telling them apart needs conditional belief.
    """
    union, offset = disjoint_union(first, second)
    structure = _structure(union, plausibility_order=False)
    history = _refine(structure, _valuation_classes(union), np.random.default_rng(0))
    w, v = first.index(first_world), offset + second.index(second_world)
    if history[-1][w] == history[-1][v]:
        if bisimilar(first, first_world, second, second_world):
            return None
        raise ModelError("the worlds differ only in the plausibility order; no formula of M/Bd and atoms "
                         "separates them (use [!f] B[a] g)")
    successors = _successor_lists(union, structure)
    atoms = sorted(union.atoms, key=str)
    memo: dict[tuple[int, int], Formula] = {}
    stack = [(w, v)]
    while stack:  # explicit stack: the depth of the formula is the number of refinement rounds
        x, y = stack[-1]
        if (x, y) in memo:
            stack.pop()
            continue
        k = next(k for k, ids in enumerate(history) if ids[x] != ids[y])
        if k == 0:
            atom = next(a for a in atoms if union.truth(a)[x] != union.truth(a)[y])
            memo[(x, y)] = atom if union.truth(atom)[x] else Not(atom)
            stack.pop()
            continue
        modality, agent, negate, pairs = _separating_step(x, y, history[k - 1], successors)
        missing = [pair for pair in pairs if pair not in memo]
        if missing:
            stack.extend(missing)
            continue
        inner = conjunction([memo[pair] for pair in pairs]) if pairs else TOP
        formula = modality(agent, inner)
        memo[(x, y)] = Not(formula) if negate else formula
        stack.pop()
    return memo[(w, v)]


def _successor_lists(model: KripkeStructure, structure: list[_Edges]) -> list[tuple[str, str, list[list[int]]]]:
    lists = []
    for edges in structure:
        succ: list[list[int]] = [[] for _ in range(model.size)]
        if edges.labels is not None:
            members: dict[int, list[int]] = {}
            for world, label in enumerate(edges.labels.tolist()):
                members.setdefault(label, []).append(world)
            for world, label in enumerate(edges.labels.tolist()):
                succ[world] = members[label]
        else:
            assert edges.src is not None and edges.dst is not None
            for s, d in zip(edges.src.tolist(), edges.dst.tolist(), strict=True):
                succ[s].append(d)
        lists.append((edges.kind, edges.agent, succ))
    return lists


def _separating_step(x: int, y: int, previous: np.ndarray, successors
                     ) -> tuple[type, str, bool, list[tuple[int, int]]]:
    """x and y agree up to the previous round but reach different previous-round blocks somewhere.

    Returns ``(modality, agent, negate, pairs)``: the formula is ``modality(agent, AND of the pairs'
    formulas)``, negated if ``negate``. If x reaches a block y does not (through successor u), the pairs
    are (u, t) for every successor t of y: "a successor like u" holds at x and not at y. Otherwise y
    reaches a block x does not (through t), the pairs are (t, u) for every successor u of x, negated.
    """
    for kind, agent, succ in successors:
        modality = Possible if kind == "knowledge" else BelievesPossible
        blocks_x = {int(previous[u]) for u in succ[x]}
        blocks_y = {int(previous[u]) for u in succ[y]}
        if blocks_x == blocks_y:
            continue
        extra = blocks_x - blocks_y
        if extra:
            u = next(u for u in succ[x] if int(previous[u]) in extra)
            return modality, agent, False, [(u, t) for t in dict.fromkeys(succ[y])]
        t = next(t for t in succ[y] if int(previous[t]) in blocks_y - blocks_x)
        return modality, agent, True, [(t, u) for u in dict.fromkeys(succ[x])]
    raise ModelError("internal error: the refinement round did not split these worlds")  # pragma: no cover
