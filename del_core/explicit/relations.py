"""Accessibility relations over worlds ``0..n-1``, stored as arrays, with vectorised box operators.

Two representations:

* :class:`BlockRelation` -- ``w R v`` iff ``label[w] == label[v]`` and ``target[v]``. With every world a
  target it is an equivalence relation (an S5 partition, stored as one block label per world); with
  targets it describes "the most plausible worlds of my cell" (belief derived from plausibility ranks).
* :class:`EdgeRelation` -- an arbitrary relation in CSR form (``indptr``, ``indices``), sorted rows.

``box(truth)`` is the vector "every successor satisfies truth" for all worlds at once; both cost
O(worlds + edges) in numpy, with no Python loop over worlds.

>>> import numpy as np
>>> r = BlockRelation(np.array([0, 0, 1]))
>>> r.box(np.array([True, False, True])).tolist()
[False, False, True]
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:  # scipy.sparse is imported where a sparse matrix is built: a small model never needs it
    from scipy import sparse

__all__ = ["Relation", "BlockRelation", "EdgeRelation", "FrameProperties", "union_reachability", "product_relation",
           "dense_matrix", "dense_union", "dense_closure", "dense_ranks"]

Mask = np.ndarray  # bool vector over worlds
Index = np.ndarray  # int64 vector


@dataclass(frozen=True)
class FrameProperties:
    """Which frame conditions a relation satisfies, and the strongest usual logic name for it."""

    reflexive: bool
    symmetric: bool
    transitive: bool
    euclidean: bool
    serial: bool

    @property
    def logic(self) -> str:
        """``S5``, ``KD45``, ``S4``, ``KD4``, ``T``, ``KD`` or ``K``."""
        if self.reflexive and self.euclidean:
            return "S5"
        if self.serial and self.transitive and self.euclidean:
            return "KD45"
        if self.reflexive and self.transitive:
            return "S4"
        if self.serial and self.transitive:
            return "KD4"
        if self.reflexive:
            return "T"
        return "KD" if self.serial else "K"

    def to_dict(self) -> dict[str, bool | str]:
        return {"reflexive": self.reflexive, "symmetric": self.symmetric, "transitive": self.transitive,
                "euclidean": self.euclidean, "serial": self.serial, "logic": self.logic}


class Relation(ABC):
    """A binary relation over ``size`` worlds."""

    size: int

    @abstractmethod
    def box(self, truth: Mask, alive: Mask | None = None) -> Mask:
        """``result[w]`` iff ``truth[v]`` for every ``v`` with ``w R v`` (and ``alive[v]``, if given).

        ``alive`` evaluates the box in the submodel of the alive worlds without building it; entries of
        the result at dead worlds are meaningless.
        """

    def diamond(self, truth: Mask, alive: Mask | None = None) -> Mask:
        """``result[w]`` iff ``truth[v]`` for some (alive) ``v`` with ``w R v``."""
        return ~self.box(~truth, alive)

    def box_either(self, truth: Mask, alive: Mask | None = None) -> Mask:
        """``box(truth) | box(~truth)`` ("knows whether"), in one pass where the representation allows."""
        return self.box(truth, alive) | self.box(~truth, alive)

    @abstractmethod
    def restrict(self, keep: Index) -> Relation:
        """The relation on the kept worlds only (``keep``: increasing world indices; renumbered in order)."""

    @abstractmethod
    def most_plausible(self, ranks: Index, alive: Mask | None = None) -> Relation:
        """``w R' v`` iff ``w R v`` and ``v`` has the least rank among the (alive) successors of ``w``."""

    @abstractmethod
    def box_at_least_as_plausible(self, ranks: Index, truth: Mask, alive: Mask | None = None) -> Mask:
        """Worlds w at which ``truth`` holds at every (alive) successor v with ``ranks[v] <= ranks[w]``
        (the box of safe belief)."""

    @abstractmethod
    def factored_edges(self, aux_offset: int) -> tuple[Index, Index, int]:
        """Edges of a graph whose world-to-world paths are this relation's steps.

        Returns ``(sources, targets, aux_count)``: nodes ``aux_offset .. aux_offset + aux_count - 1``
        are auxiliary (a block node for a partition), so a block of m worlds costs 2m edges, not m^2.
        """

    @abstractmethod
    def to_sparse(self) -> sparse.csr_array:
        """The relation as an n x n boolean sparse matrix (may be large for big blocks)."""

    @abstractmethod
    def intersect(self, other: Relation) -> Relation:
        """The intersection of two relations on the same worlds."""

    @abstractmethod
    def frame_properties(self) -> FrameProperties:
        """Check reflexivity, symmetry, transitivity, euclideanness and seriality."""

    @abstractmethod
    def pairs(self) -> tuple[Index, Index]:
        """All ``(w, v)`` pairs, as two index arrays (for export and pictures)."""

    def is_partition(self) -> bool:
        """True for an equivalence relation stored as blocks."""
        return False


class BlockRelation(Relation):
    """``w R v`` iff same block label and ``v`` is a target (every world, unless ``targets`` is given).

    >>> import numpy as np
    >>> BlockRelation(np.array([0, 0, 1])).frame_properties().logic
    'S5'
    """

    def __init__(self, labels: Index, targets: Mask | None = None, *, pairs: bool | None = None) -> None:
        labels = np.asarray(labels).astype(np.int64, copy=False)
        if labels.ndim != 1:
            raise ValueError("block labels must be a 1-D array of non-negative integers")
        self.labels = labels
        self.labels.setflags(write=False)
        self.targets = None if targets is None else np.asarray(targets, dtype=bool)
        if self.targets is not None:
            self.targets.setflags(write=False)
        self.size = int(labels.size)
        self.block_count = int(labels.max()) + 1 if labels.size else 0
        if labels.size and labels.min() < 0:
            raise ValueError("block labels must be non-negative integers")
        self._pairs = pairs  # every block has at most two worlds (None: not yet known)

    def __getstate__(self) -> dict[str, Any]:
        """The relation without what is derived from it (equal relations pickle equal)."""
        state = dict(vars(self))
        state.pop("partner", None)
        state["_pairs"] = None
        return state

    @cached_property
    def partner(self) -> Index | None:
        """For a partition whose blocks have at most two worlds: the other world of each world's block
        (itself if alone); ``None`` otherwise. Boxes then cost one gather instead of a bincount."""
        if self.targets is not None or not self.size:
            return None
        if self._pairs is None:
            self._pairs = bool(np.bincount(self.labels, minlength=self.block_count).max() <= 2)
        if not self._pairs:
            return None
        worlds = np.arange(self.size, dtype=np.int64)
        first = np.full(self.block_count, self.size, dtype=np.int64)
        last = np.full(self.block_count, -1, dtype=np.int64)
        np.minimum.at(first, self.labels, worlds)
        np.maximum.at(last, self.labels, worlds)
        return first[self.labels] + last[self.labels] - worlds

    def is_partition(self) -> bool:
        return self.targets is None

    def box(self, truth: Mask, alive: Mask | None = None) -> Mask:
        partner = self.partner
        if partner is not None:
            return truth & (truth if alive is None else truth | ~alive)[partner]
        bad = ~truth if self.targets is None else (~truth & self.targets)
        if alive is not None:
            bad &= alive
        good_blocks = np.bincount(self.labels, weights=bad, minlength=self.block_count) == 0
        return good_blocks[self.labels]

    def box_either(self, truth: Mask, alive: Mask | None = None) -> Mask:
        partner = self.partner
        if partner is not None:
            same = truth == truth[partner]
            return same if alive is None else same | ~alive[partner]
        candidates = _and_masks(self.targets, alive)
        members = np.bincount(self.labels, weights=candidates, minlength=self.block_count)
        live = truth if candidates is None else truth & candidates
        count = np.bincount(self.labels, weights=live, minlength=self.block_count)
        decided = (count == 0) | (count == members)
        return decided[self.labels]

    @staticmethod
    def compact(labels: Index) -> Index:
        """Labels renumbered densely when their range is much wider than their number (keeps per-block
        arrays proportional to the model after restrictions and products)."""
        if labels.size and labels.size * 4 < int(labels.max()) + 1:
            return np.unique(labels, return_inverse=True)[1].reshape(-1)
        return labels

    def restrict(self, keep: Index) -> BlockRelation:
        pairs = True if self._pairs else None  # blocks only shrink
        targets = None if self.targets is None else self.targets[keep]
        return BlockRelation(self.compact(self.labels[keep]), targets, pairs=pairs)

    def most_plausible(self, ranks: Index, alive: Mask | None = None) -> BlockRelation:
        candidates = _and_masks(self.targets, alive)
        if candidates is None:
            candidates = np.ones(self.size, dtype=bool)
        best = np.full(self.block_count, np.iinfo(np.int64).max, dtype=np.int64)
        np.minimum.at(best, self.labels[candidates], ranks[candidates])
        return BlockRelation(self.labels, candidates & (ranks == best[self.labels]))

    def box_at_least_as_plausible(self, ranks: Index, truth: Mask, alive: Mask | None = None) -> Mask:
        # every world of a block has the same successors: it fails iff the block's most plausible
        # (alive) refuting successor is at least as plausible as the world itself
        bad = _and_masks(self.targets, alive)
        bad = ~truth if bad is None else ~truth & bad
        least = np.full(self.block_count, np.iinfo(np.int64).max, dtype=np.int64)
        np.minimum.at(least, self.labels[bad], ranks[bad])
        return least[self.labels] > ranks

    def factored_edges(self, aux_offset: int) -> tuple[Index, Index, int]:
        worlds = np.arange(self.size, dtype=np.int64)
        labels = self.labels.astype(np.int64)
        to_block = (worlds, aux_offset + labels)
        targets = worlds if self.targets is None else worlds[self.targets]
        from_block = (aux_offset + labels[targets], targets)
        return (np.concatenate([to_block[0], from_block[0]]), np.concatenate([to_block[1], from_block[1]]),
                self.block_count)

    def pairs(self) -> tuple[Index, Index]:
        order = np.argsort(self.labels, kind="stable")
        sorted_labels = self.labels[order]
        starts = np.searchsorted(sorted_labels, np.arange(self.block_count), side="left")
        ends = np.searchsorted(sorted_labels, np.arange(self.block_count), side="right")
        sources: list[Index] = []
        targets: list[Index] = []
        for start, end in zip(starts, ends, strict=True):  # per block, not per world pair
            if start == end:
                continue
            members = order[start:end]
            tgt = members if self.targets is None else members[self.targets[members]]
            sources.append(np.repeat(members, tgt.size))
            targets.append(np.tile(tgt, members.size))
        if not sources:
            return np.zeros(0, np.int64), np.zeros(0, np.int64)
        return np.concatenate(sources), np.concatenate(targets)

    def to_sparse(self) -> sparse.csr_array:
        rows, cols = self.pairs()
        return _csr(rows, cols, self.size)

    def intersect(self, other: Relation) -> Relation:
        if isinstance(other, BlockRelation):
            pairs = np.stack([self.labels, other.labels], axis=1)
            _, labels = np.unique(pairs, axis=0, return_inverse=True)
            targets = _and_masks(self.targets, other.targets)
            return BlockRelation(labels.reshape(-1), targets)
        return other.intersect(self)

    def frame_properties(self) -> FrameProperties:
        if self.targets is None:
            return FrameProperties(True, True, True, True, True)
        # w R v iff same block and v a target: symmetric iff every block is all targets or none.
        targets = np.bincount(self.labels, weights=self.targets, minlength=self.block_count)
        members = np.bincount(self.labels, minlength=self.block_count)
        used = members > 0
        symmetric = bool(np.all((targets[used] == 0) | (targets[used] == members[used])))
        return FrameProperties(reflexive=bool(self.targets.all()), symmetric=symmetric, transitive=True,
                               euclidean=True, serial=bool((targets[self.labels] > 0).all()))


class EdgeRelation(Relation):
    """An arbitrary relation stored in CSR form (row ``w`` lists the successors of ``w``, sorted).

    >>> import numpy as np
    >>> r = EdgeRelation.from_pairs([0, 1], [1, 1], size=3)
    >>> r.box(np.array([False, True, False])).tolist(), r.frame_properties().logic
    ([True, True, True], 'K')
    """

    def __init__(self, indptr: Index, indices: Index, size: int) -> None:
        self.indptr = np.asarray(indptr, dtype=np.int64)
        self.indices = np.asarray(indices, dtype=np.int64)
        self.size = int(size)
        if self.indptr.shape != (self.size + 1,) or self.indptr[-1] != self.indices.size:
            raise ValueError("malformed CSR relation")
        self.indptr.setflags(write=False)
        self.indices.setflags(write=False)

    @classmethod
    def from_pairs(cls, sources: Index | list[int], targets: Index | list[int], size: int) -> EdgeRelation:
        """Build from ``(source, target)`` index pairs (duplicates are merged).

        Pure numpy (one sort of the pair keys): for the many small relations of product updates this
        is several times faster than going through a scipy sparse matrix."""
        size = int(size)
        keys = np.unique(np.asarray(sources, dtype=np.int64) * size + np.asarray(targets, dtype=np.int64))
        rows, cols = np.divmod(keys, size) if size else (keys, keys)
        indptr = np.zeros(size + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=size), out=indptr[1:])
        return cls(indptr, cols, size)

    @classmethod
    def from_sparse(cls, matrix: sparse.csr_array | sparse.csr_matrix) -> EdgeRelation:
        from scipy import sparse  # heavy: only when a sparse matrix is at hand

        m = sparse.csr_array(matrix, dtype=bool)
        m.sum_duplicates()
        m.eliminate_zeros()
        m.sort_indices()
        return cls(m.indptr, m.indices, m.shape[0])

    def __getstate__(self) -> dict[str, Any]:
        """The relation without what is derived from it (equal relations pickle equal)."""
        state = dict(vars(self))
        state.pop("rows", None)
        return state

    @cached_property
    def rows(self) -> Index:
        """The source world of each stored edge."""
        return np.repeat(np.arange(self.size, dtype=np.int64), np.diff(self.indptr))

    @property
    def edge_count(self) -> int:
        return int(self.indices.size)

    def box(self, truth: Mask, alive: Mask | None = None) -> Mask:
        bad = ~truth if alive is None else ~truth & alive
        return np.bincount(self.rows[bad[self.indices]], minlength=self.size) == 0

    def restrict(self, keep: Index) -> EdgeRelation:
        keep = np.asarray(keep, dtype=np.int64)
        new_index = np.full(self.size, -1, dtype=np.int64)
        new_index[keep] = np.arange(keep.size, dtype=np.int64)
        src, dst = new_index[self.rows], new_index[self.indices]
        both = (src >= 0) & (dst >= 0)
        return EdgeRelation.from_pairs(src[both], dst[both], keep.size)

    def most_plausible(self, ranks: Index, alive: Mask | None = None) -> EdgeRelation:
        if not self.edge_count:
            return self
        edge_rank = ranks[self.indices]
        if alive is not None:  # dead successors never count as most plausible
            edge_rank = np.where(alive[self.indices], edge_rank, np.iinfo(np.int64).max)
        best = np.full(self.size, np.iinfo(np.int64).max, dtype=np.int64)
        np.minimum.at(best, self.rows, edge_rank)
        keep = edge_rank == best[self.rows]
        if alive is not None:
            keep &= alive[self.indices]
        return EdgeRelation.from_pairs(self.rows[keep], self.indices[keep], self.size)

    def box_at_least_as_plausible(self, ranks: Index, truth: Mask, alive: Mask | None = None) -> Mask:
        bad = ~truth if alive is None else ~truth & alive
        hit = bad[self.indices] & (ranks[self.indices] <= ranks[self.rows])
        return np.bincount(self.rows[hit], minlength=self.size) == 0

    def factored_edges(self, aux_offset: int) -> tuple[Index, Index, int]:
        return self.rows, self.indices, 0

    def pairs(self) -> tuple[Index, Index]:
        return self.rows, self.indices

    def to_sparse(self) -> sparse.csr_array:
        from scipy import sparse  # heavy: only when a sparse matrix is asked for

        data = np.ones(self.indices.size, dtype=bool)
        return sparse.csr_array((data, self.indices, self.indptr), shape=(self.size, self.size))

    def intersect(self, other: Relation) -> EdgeRelation:
        if isinstance(other, BlockRelation):
            keep = other.labels[self.rows] == other.labels[self.indices]
            if other.targets is not None:
                keep &= other.targets[self.indices]
            return EdgeRelation.from_pairs(self.rows[keep], self.indices[keep], self.size)
        return EdgeRelation.from_sparse(self.to_sparse().multiply(other.to_sparse()))

    def frame_properties(self) -> FrameProperties:
        a = self.to_sparse().astype(np.int64)
        reflexive = bool(np.all(a.diagonal() > 0))
        symmetric = (a != a.T).nnz == 0
        transitive = _contained(a @ a, a)
        euclidean = _contained(a.T @ a, a)
        serial = bool(np.all(np.diff(self.indptr) > 0))
        return FrameProperties(reflexive, symmetric, transitive, euclidean, serial)


def union_reachability(relations: list[Relation], bad: Mask, alive: Mask | None = None) -> Mask:
    """Worlds from which a ``bad`` world is reachable in one or more steps of the union of ``relations``.

    With ``alive``, paths may only pass through (and end in) alive worlds.

    One breadth-first search (scipy.sparse.csgraph) over the factored union graph, linear in its size.

    >>> import numpy as np
    >>> chain = EdgeRelation.from_pairs([0, 1], [1, 2], size=3)
    >>> union_reachability([chain], np.array([False, False, True])).tolist()
    [True, True, False]
    """
    n = bad.size
    if n <= DENSE_LIMIT:
        return _dense_reachability(relations, bad, alive)
    sources: list[Index] = []
    targets: list[Index] = []
    offset = n
    for relation in relations:
        src, dst, aux = relation.factored_edges(offset)
        if alive is not None:
            keep = (src >= n) | alive[np.minimum(src, n - 1)]
            keep &= (dst >= n) | alive[np.minimum(dst, n - 1)]
            src, dst = src[keep], dst[keep]
        sources.append(src)
        targets.append(dst)
        offset += aux
    super_source = offset
    src = np.concatenate(sources) if sources else np.zeros(0, np.int64)
    dst = np.concatenate(targets) if targets else np.zeros(0, np.int64)
    # Reverse graph (search from the bad worlds backwards) plus a super source pointing at them.
    bad_worlds = np.flatnonzero(bad if alive is None else bad & alive)
    rev_src = np.concatenate([dst, np.full(bad_worlds.size, super_source)])
    rev_dst = np.concatenate([src, bad_worlds])
    from scipy.sparse import csgraph  # heavy: only for models too large for the dense fixed point

    graph = _csr(rev_src, rev_dst, super_source + 1)
    reached = csgraph.breadth_first_order(graph, super_source, directed=True, return_predecessors=False)
    reaches_bad = np.zeros(super_source + 1, dtype=bool)
    reaches_bad[reached] = True
    reaches_bad[super_source] = False
    # w is bad iff one forward edge leads to a node from which a bad world is reachable (>= 0 steps).
    hit = reaches_bad[dst] & (src < n)
    result = np.zeros(n, dtype=bool)
    result[src[hit]] = True
    return result


def product_relation(relation: Relation, other: Relation, first_of: Index, second_of: Index,
                     pair_index: Index) -> Relation:
    """``(w, e) R (v, f)`` iff ``w relation v`` and ``e other f``, over the listed pairs: pair ``k`` is
    ``(first_of[k], second_of[k])`` and ``pair_index[w, e]`` is the index of pair ``(w, e)``, or -1.

    The relations of a product update (worlds x events) and of a composed action (events x events).

    >>> r = product_relation(BlockRelation(np.array([0, 0])), BlockRelation(np.array([0, 1])),
    ...                      np.array([0, 0, 1]), np.array([0, 1, 0]), np.array([[0, 1], [2, -1]]))
    >>> r.labels.tolist()
    [0, 1, 0]
    """
    size = first_of.size
    if relation.is_partition() and other.is_partition():
        assert isinstance(relation, BlockRelation) and isinstance(other, BlockRelation)
        labels = relation.labels[first_of] * other.block_count + other.labels[second_of]
        return BlockRelation(BlockRelation.compact(labels))
    # General case: every first edge (w, v) times every second edge (e, f), kept when both pairs exist.
    src_w, dst_w = relation.pairs()
    src_e, dst_e = other.pairs()
    sources, targets = [], []
    for e, f in zip(src_e.tolist(), dst_e.tolist(), strict=True):  # per second edge, vectorised over the first
        a = pair_index[src_w, e]
        b = pair_index[dst_w, f]
        keep = (a >= 0) & (b >= 0)
        sources.append(a[keep])
        targets.append(b[keep])
    if not sources:
        return EdgeRelation.from_pairs(np.zeros(0, np.int64), np.zeros(0, np.int64), size)
    return EdgeRelation.from_pairs(np.concatenate(sources), np.concatenate(targets), size)


DENSE_LIMIT = 128
"""Up to this many worlds, reachability is a dense boolean fixed point (no sparse graph to build)."""


def dense_matrix(relation: Relation) -> np.ndarray:
    """The relation as a dense boolean matrix (for small models).

    >>> dense_matrix(BlockRelation(np.array([0, 0, 1]))).astype(int).tolist()
    [[1, 1, 0], [1, 1, 0], [0, 0, 1]]
    """
    if isinstance(relation, BlockRelation):
        matrix = relation.labels[:, None] == relation.labels[None, :]
        if relation.targets is not None:
            matrix &= relation.targets[None, :]
        return matrix
    sources, targets = relation.pairs()
    matrix = np.zeros((relation.size, relation.size), dtype=bool)
    matrix[sources, targets] = True
    return matrix


def dense_union(relations: Iterable[Relation], size: int) -> np.ndarray:
    """The union of relations as one dense boolean matrix (for small models)."""
    adjacency = np.zeros((size, size), dtype=bool)
    for relation in relations:
        adjacency |= dense_matrix(relation)
    return adjacency


def dense_closure(adjacency: np.ndarray, start: Mask) -> Mask:
    """``start`` and every world reachable from it (0 or more steps) along a dense adjacency matrix.

    >>> chain = np.array([[0, 1, 0], [0, 0, 1], [0, 0, 0]], dtype=bool)
    >>> dense_closure(chain, np.array([False, True, False])).tolist()
    [False, True, True]
    """
    reached = np.asarray(start, dtype=bool)
    while True:
        grown = np.asarray(reached | adjacency[reached].any(axis=0))
        if np.array_equal(grown, reached):
            return reached
        reached = grown


def dense_ranks(values: Index) -> Index:
    """Integers renumbered 0, 1, 2... in the same order: ``np.unique(values, return_inverse=True)[1]``,
    through a table of the values present (no sort) when they span a short range.

    >>> dense_ranks(np.array([7, 3, 7, 9])).tolist()
    [1, 0, 1, 2]
    """
    if values.size:
        low = int(values.min())
        span = int(values.max()) - low + 1
        if span <= 4 * values.size + 64:
            shifted = values - low
            table = np.cumsum(np.bincount(shifted, minlength=span) > 0, dtype=np.int64) - 1
            return table[shifted]
    return np.unique(values, return_inverse=True)[1].reshape(-1).astype(np.int64)


def _dense_reachability(relations: list[Relation], bad: Mask, alive: Mask | None) -> Mask:
    adjacency = dense_union(relations, bad.size)
    if alive is not None:
        adjacency &= alive[:, None] & alive[None, :]
        bad = bad & alive
    # worlds reaching a bad world in >= 1 steps: the predecessors of the bad worlds, and theirs
    return dense_closure(adjacency.T, np.asarray(adjacency[:, bad].any(axis=1)))


def _csr(rows: Index, cols: Index, size: int) -> sparse.csr_array:
    from scipy import sparse  # heavy: only when a sparse matrix is built

    data = np.ones(rows.size, dtype=bool)
    m = sparse.csr_array((data, (rows, cols)), shape=(size, size))
    m.sum_duplicates()
    return m


def _contained(a: sparse.csr_array, b: sparse.csr_array) -> bool:
    """Every non-zero of ``a`` is a non-zero of ``b``."""
    a_bool = a.astype(bool)
    return (a_bool > b.astype(bool)).nnz == 0


def _and_masks(a: Mask | None, b: Mask | None) -> Mask | None:
    if a is None:
        return b
    return a if b is None else a & b
