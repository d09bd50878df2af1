"""Schedule-aware local search on plans: every plan one move away, scored at once, best move taken.

A plan is each robot's ordered columns (tasks and gossip steps, see :mod:`.compiled`). The moves:

* ``drop``: remove one step;
* ``shift``: move one step elsewhere in the same robot's order;
* ``replace``: put another column in a step's place (another particle of the same teammate, another task);
* ``hand over``: give one step to another robot (a crew place, or a gossip step), at any position;
* ``swap``: exchange two steps of different robots, in place;
* ``reorder``: exchange the order of two tasks in every robot that does both (a crew keeps meeting
  in the same order; reordering one robot alone would make its crew wait in a cycle);
* ``hand over a run``: give two or more consecutive steps (up to a whole route, which frees a robot)
  to another robot, at any position;
* ``add``: insert a column a robot may take (a crew member more, a new gossip step), at any position.

Only columns a robot may take (:attr:`Compiled.alleles`), and never one it already does, are used. All
neighbours are scored together by the vectorised evaluator; the descent takes the best strictly cheaper
one until none is (a local optimum), so a move never makes a plan worse and a feasible plan stays
feasible (an infeasible one carries the evaluator's penalty, which no feasible neighbour has).

Moves are enumerated and built with numpy, never one at a time (:class:`Moves`): every kind but
``reorder`` is one or two *row edits* (cut a segment out of a robot's row, then insert a segment of
some row, or one column, at a place of what is left), and ``reorder`` swaps two values in every row
that holds both.

>>> from robotics_adapter.allocation.compiled import compile_problem
>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], position=(10, 0))],
...     [Task("t1", (1, 0), {"ground": 1}), Task("t2", (9, 0), {"ground": 1})])
>>> c = compile_problem(p)
>>> genes, cost, _ = descend(c, np.array([[1, 0], [-1, -1]]))  # a does t2 then t1: 9 + 8
>>> genes.tolist(), cost
([[0], [1]], 2.0)
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from robotics_adapter.allocation.compiled import Compiled
from robotics_adapter.allocation.objective import simulate

__all__ = ["Moves", "moves", "neighbours", "descend", "costs_of", "kick"]


@dataclass(frozen=True, slots=True, eq=False)
class Moves:
    """Every move from one plan, not yet built (:func:`moves`); :meth:`build` makes plans of some.

    ``plan`` ``(n, W)`` is the compacted plan and ``source`` the same rows plus a row ``0, 1, ..., C-1``
    (so a single column ``y`` is the segment ``[y, y + 1)`` of row ``n``). ``edits[k, e]`` is move
    ``k``'s ``e``-th row edit ``(row, cut_from, cut_to, insert_at, source_row, source_from, source_to)``
    (``row = -1``: none); ``reorder[k] = (x, y)`` swaps tasks ``x`` and ``y`` in every row holding both
    (``-1``: not a reorder).
    """

    plan: np.ndarray
    source: np.ndarray
    edits: np.ndarray
    reorder: np.ndarray

    def __len__(self) -> int:
        return len(self.edits)

    def build(self, chosen: np.ndarray | None = None) -> np.ndarray:
        """The plans ``(K, n, W')`` of the ``chosen`` moves (all by default), steps first, ``-1`` after."""
        edits = self.edits if chosen is None else self.edits[chosen]
        reorder = self.reorder if chosen is None else self.reorder[chosen]
        n, width = self.plan.shape
        lengths = (self.plan >= 0).sum(axis=1)
        row = edits[:, :, 0]
        grown = np.where(row >= 0, lengths[np.maximum(row, 0)] - edits[:, :, 2] + edits[:, :, 1]
                         + edits[:, :, 6] - edits[:, :, 5], 0)
        out_width = max(1, width, int(grown.max(initial=0)))
        out = np.full((len(edits), n, out_width), -1, dtype=np.int64)
        out[:, :, :width] = self.plan
        for e in range(edits.shape[1]):
            k = np.flatnonzero(edits[:, e, 0] >= 0)
            if k.size:
                out[k, edits[k, e, 0]] = self._edited(edits[k, e], lengths, out_width)
        k = np.flatnonzero(reorder[:, 0] >= 0)
        if k.size:
            x, y = reorder[k, 0][:, None, None], reorder[k, 1][:, None, None]
            rows = out[k]
            both = ((rows == x).any(axis=2) & (rows == y).any(axis=2))[:, :, None]
            out[k] = np.where(both & (rows == x), y, np.where(both & (rows == y), x, rows))
        return out

    def _edited(self, edit: np.ndarray, lengths: np.ndarray, width: int) -> np.ndarray:
        row, cut_from, cut_to, at, src, src_from, src_to = (edit[:, f, None] for f in range(7))
        cut, inserted = cut_to - cut_from, src_to - src_from
        j = np.arange(width)[None, :]
        before = j < at
        inside = ~before & (j < at + inserted)
        rest = np.where(before, j, j - inserted)  # place in the row once the segment is cut
        last = self.source.shape[1] - 1  # (np.clip is a slow wrapper of these two)
        kept = self.source[row, np.minimum(np.maximum(np.where(rest < cut_from, rest, rest + cut), 0), last)]
        new = self.source[src, np.minimum(np.maximum(src_from + j - at, 0), last)]
        return np.where(j < lengths[row] - cut + inserted, np.where(inside, new, kept), -1)


def _compact(genes: np.ndarray) -> np.ndarray:
    """Each row's steps first (in their order), ``-1`` after, as narrow as the longest row (at least 1)."""
    genes = np.asarray(genes, dtype=np.int64)
    packed = np.take_along_axis(genes, np.argsort(genes < 0, axis=1, kind="stable"), axis=1)
    return np.ascontiguousarray(packed[:, : max(1, int((packed >= 0).sum(axis=1).max(initial=0)))])


def _edits(*fields: np.ndarray | int) -> np.ndarray:
    """One row edit per move ``(K, 7)`` from its seven fields (arrays of one length, or constants)."""
    out = np.empty((np.size(fields[0]), 7), dtype=np.int64)  # the first field (the row) is always an array
    for column, field in enumerate(fields):
        out[:, column] = field
    return out


def _single(edit: np.ndarray) -> np.ndarray:
    """Moves of one row edit ``(K, 7)`` as ``(K, 2, 7)`` (no second edit)."""
    out = np.full((len(edit), 2, 7), -1, dtype=np.int64)
    out[:, 0] = edit
    return out


def _pair(first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """Moves of two row edits (on two different rows) as ``(K, 2, 7)``."""
    return np.stack([first, second], axis=1)


def moves(compiled: Compiled, genes: np.ndarray, *, feasible: bool = False) -> Moves:
    """Every move from the plan ``genes`` ``(n, T)`` (the kinds of the module docstring, in that order).

    ``feasible=True`` (the plan violates nothing) leaves out the moves that can never make such a plan
    cheaper when travel times obey the triangle inequality (as the exact solvers also assume): every
    ``add`` (an extra crew member, a detour or a gossip to a teammate already told or with nothing to
    do), and a ``replace`` by anything but another particle of the same teammate (no cheaper than
    dropping the step, which is a move too).

    >>> from robotics_adapter.allocation.compiled import compile_problem
    >>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
    >>> c = compile_problem(AllocationProblem([Robot("a", ["ground"], position=(0, 0))],
    ...                                       [Task("t", (1, 0), {"ground": 1}), Task("u", (2, 0), {"ground": 1})]))
    >>> [plan[0].tolist() for plan in moves(c, np.array([[0]])).build()]  # drop t, replace by u, add u
    [[-1, -1], [1, -1], [1, 0], [0, 1]]
    """
    return _lazy_moves(compiled, genes, feasible=feasible).all()


class _Kind:
    """One kind of move not yet built: the move count and the fields of each move's row edits, from which
    :meth:`edits` makes the ``(K, 2, 7)`` edits of all of them or of some (the same rows either way)."""

    __slots__ = ("count", "first", "second")

    def __init__(self, first: tuple[np.ndarray | int, ...], second: tuple[np.ndarray | int, ...] | None = None,
                 count: int | None = None) -> None:
        self.first, self.second = first, second
        self.count = int(np.size(first[0])) if count is None else count

    def edits(self, chosen: np.ndarray | None = None) -> np.ndarray:
        def fields(of: tuple[np.ndarray | int, ...]) -> tuple[np.ndarray | int, ...]:
            if chosen is None:
                return of
            return tuple(f[chosen] if isinstance(f, np.ndarray) else f for f in of)

        if self.second is None:
            return _single(_edits(*fields(self.first)))
        return _pair(_edits(*fields(self.first)), _edits(*fields(self.second)))


@dataclass(frozen=True, slots=True, eq=False)
class _LazyMoves:
    """Every move from one plan as kinds not yet built: :meth:`all` is :func:`moves`' :class:`Moves`;
    :meth:`one_compact` makes the plan of a single move (what :func:`kick` takes), the same plan as
    ``_compact(all().build(np.array([k]))[0])`` without building the others' edits."""

    plan: np.ndarray
    source: np.ndarray
    kinds: tuple[_Kind, ...]
    reorder_kind: int  # the index of the reorder kind in ``kinds``
    pairs: np.ndarray  # (its pairs of tasks)

    @property
    def count(self) -> int:
        return sum(kind.count for kind in self.kinds)

    def all(self) -> Moves:
        edits = np.concatenate([kind.edits() if k != self.reorder_kind else
                                np.full((kind.count, 2, 7), -1, dtype=np.int64) for k, kind in enumerate(self.kinds)])
        reorder = np.full((len(edits), 2), -1, dtype=np.int64)
        reorder_from = sum(kind.count for kind in self.kinds[: self.reorder_kind])
        reorder[reorder_from : reorder_from + len(self.pairs)] = self.pairs
        return Moves(self.plan, self.source, edits, reorder)

    def one_compact(self, index: int) -> np.ndarray:
        """The compacted plan of move ``index`` (``0 <= index < count``), made in plain Python (a move is
        one or two row edits of a few steps, or a swap of two tasks: numpy's set-up would cost more)."""
        if not 0 <= index < self.count:
            raise IndexError(f"no move {index} among {self.count}")
        k = 0
        while index >= self.kinds[k].count:
            index -= self.kinds[k].count
            k += 1
        kind = self.kinds[k]
        plan = self.plan.tolist()
        rows = [[x for x in row if x >= 0] for row in plan]
        if k == self.reorder_kind:
            x, y = (int(v) for v in self.pairs[index])
            for row in rows:
                if x in row and y in row:
                    at_x, at_y = row.index(x), row.index(y)
                    row[at_x], row[at_y] = y, x
        else:
            # every edit reads the plan before the move, and row n: the columns (as ``source`` does)
            before = [*rows, [x for x in self.source[-1].tolist() if x >= 0]]
            for fields in (kind.first, kind.second):
                if fields is None:
                    continue
                edited, cut_from, cut_to, at, src, src_from, src_to = (
                    int(f[index]) if isinstance(f, np.ndarray) else int(f) for f in fields)
                kept = before[edited][:cut_from] + before[edited][cut_to:]
                rows[edited] = kept[:at] + before[src][src_from:src_to] + kept[at:]
        width = max(1, max((len(row) for row in rows), default=0))
        out = np.full((len(rows), width), -1, dtype=np.int64)
        for i, row in enumerate(rows):
            out[i, : len(row)] = row
        return out


def _lazy_moves(compiled: Compiled, genes: np.ndarray, *, feasible: bool = False) -> _LazyMoves:
    """The moves of :func:`moves`, kind by kind, not yet built."""
    plan = _compact(genes)
    n, width = plan.shape
    m, columns = compiled.m, compiled.n_columns
    valid = plan >= 0
    lengths = valid.sum(axis=1)
    does = np.zeros((n, columns), dtype=bool)
    does[np.nonzero(valid)[0], plan[valid]] = True
    may = compiled.allowed & ~does  # (n, C)
    source = np.full((n + 1, max(width, columns)), -1, dtype=np.int64)
    source[:n, :width] = plan
    source[n, :columns] = np.arange(columns)
    position = np.arange(width + 1)
    place = position[None, :] <= lengths[:, None]  # (i, q): a place to insert in row i
    other = np.arange(n)[:, None] != np.arange(n)[None, :]
    may_or_pad = np.concatenate([may, np.zeros((n, 1), dtype=bool)], axis=1)  # column C: a padding place
    takes = may_or_pad[:, np.where(valid, plan, columns)] & other[:, :, None]  # (k, i, p): k may take i's step p
    by_owner = takes.transpose(1, 2, 0)  # (i, p, k)
    kinds: list[_Kind] = []  # in the order of the module docstring

    i, p = np.nonzero(valid)
    kinds.append(_Kind((i, p, p + 1, 0, n, 0, 0)))  # drop
    i, p, q = np.nonzero(valid[:, :, None] & (position[None, None, :width] < lengths[:, None, None])
                         & (position[:width, None] != position[None, :width])[None])
    kinds.append(_Kind((i, p, p + 1, q, i, p, p + 1)))  # shift
    replaces = valid[:, :, None] & may[:, None, :]
    if feasible:  # only another particle of the teammate the step gossips
        target = compiled.target
        replaces &= (np.r_[target, -1][np.where(valid, plan, columns)][:, :, None] == target[None, None, :]) \
            & (target >= 0)
    i, p, y = np.nonzero(replaces)
    kinds.append(_Kind((i, p, p + 1, p, n, y, y + 1)))  # replace
    i, p, k, q = np.nonzero(by_owner[:, :, :, None] & place[None, None])
    kinds.append(_Kind((i, p, p + 1, 0, n, 0, 0), (k, 0, 0, q, i, p, p + 1)))  # hand over
    lower = (np.arange(n)[:, None] < np.arange(n)[None, :])[:, None, :, None]
    i, p, k, r = np.nonzero(by_owner[:, :, :, None] & takes[:, None] & lower)
    kinds.append(_Kind((i, p, p + 1, p, k, r, r + 1), (k, r, r + 1, r, i, p, p + 1)))  # swap
    task_rows = does[:, :m].astype(np.int64)
    pairs = np.argwhere(np.triu(task_rows.T @ task_rows > 0, 1))  # two tasks some robot does both of
    reorder_kind = len(kinds)
    kinds.append(_Kind((), count=len(pairs)))  # reorder (its pairs are kept beside the kinds)
    blocked = np.concatenate([np.zeros((n, n, 1), dtype=np.int64),
                              np.cumsum(~takes.transpose(1, 0, 2), axis=2)], axis=2)  # (i, k, p + 1)
    run = (position[None, :, None] + 2 <= position[None, None, :]) & place[:, None, :]  # (i, p, q)
    clear = blocked[:, :, None, :] == blocked[:, :, :, None]  # (i, k, p, q): k may take all of i's p..q-1
    i, p, q, k, r = np.nonzero(run[:, :, :, None, None] & clear.transpose(0, 2, 3, 1)[..., None]
                               & other[:, None, None, :, None] & place[None, None, None])
    kinds.append(_Kind((i, p, q, 0, n, 0, 0), (k, 0, 0, r, i, p, q)))  # hand over a run
    i, y, q = np.nonzero(may[:, :, None] & place[:, None, :] & (not feasible))
    kinds.append(_Kind((i, 0, 0, q, n, y, y + 1)))  # add
    return _LazyMoves(plan, source, tuple(kinds), reorder_kind, pairs)


def costs_of(compiled: Compiled, genes: np.ndarray) -> np.ndarray:
    """Objective of genes ``(P, n, T)`` (a robot with steps goes home when the problem asks for it)."""
    returns = np.full(genes.shape[:2], compiled.problem.return_to_base) & (genes >= 0).any(axis=2)
    return simulate(compiled, genes, returns).cost


def neighbours(compiled: Compiled, genes: np.ndarray, *, rng: np.random.Generator | None = None,
               limit: int | None = None, feasible: bool = False) -> np.ndarray:
    """Plans one move from ``genes`` ``(n, T)``, as genes ``(K, n, T')`` (see the module docstring):
    all of them, or -- when there are more than ``limit`` and an ``rng`` is given -- ``limit`` drawn at
    random. ``feasible``: the plan violates nothing, so moves that cannot help are left out (:func:`moves`)."""
    found = moves(compiled, genes, feasible=feasible)
    chosen = None
    if limit is not None and rng is not None and len(found) > limit:
        chosen = np.sort(rng.choice(len(found), size=limit, replace=False))
    return found.build(chosen)


def descend(compiled: Compiled, genes: np.ndarray, *, rng: np.random.Generator | None = None,
            limit: int | None = None, budget: int | None = None,
            chunk: int | None = None, memo: dict[tuple[Any, ...], Any] | None = None) -> tuple[np.ndarray, float, int]:
    """Descent from ``genes`` ``(n, T)``: the local optimum reached, its cost, and how many neighbours
    were scored.

    Best improvement by default: every round scores the whole neighbourhood and takes its best plan.
    With ``chunk`` and an ``rng``, each round scores the neighbourhood in a random order, ``chunk``
    plans at a time, and takes the best plan of the first chunk that holds a cheaper one (a local
    optimum still needs the whole neighbourhood scored once). With ``rng`` and ``limit``, a
    neighbourhood larger than ``limit`` is sampled (``limit`` random moves per round; the descent stops
    after three rounds without a better one). It also stops once ``budget`` neighbours have been scored
    (at a plan no worse than the start).

    ``memo`` (a dict kept by the caller for one ``compiled``) remembers each plan's moves, and the best
    neighbour of every round that scores a whole neighbourhood without drawing from ``rng``: a plan
    met again (iterated local search returns to the same optima) costs a lookup, with the same result."""
    current = _compact(genes)
    cost = float(costs_of(compiled, current[None])[0])
    misses = scored = 0
    while budget is None or scored < budget:
        feasible = cost < compiled.problem.penalty
        key = ("round", feasible, current.tobytes())  # (a plan's row count is the problem's)
        known = memo.get(key) if memo is not None else None
        if known is None:
            known = [moves(compiled, current, feasible=feasible), None]
            if memo is not None:
                memo[key] = known
        found = known[0]
        chosen, sampled = np.arange(len(found)), False
        if limit is not None and rng is not None and len(found) > limit:
            chosen, sampled = np.sort(rng.choice(len(found), size=limit, replace=False)), True
        if not len(chosen):
            break
        whole = not sampled  # this round scores the whole neighbourhood, drawing nothing
        if chunk and rng is not None and len(chosen) > chunk:  # build and score a chunk at a time
            whole = False
            chosen = chosen[rng.permutation(len(chosen))]
            for lo in range(0, len(chosen), chunk):
                candidates = found.build(chosen[lo : lo + chunk])
                costs = costs_of(compiled, candidates)
                scored += len(costs)
                if costs.min() < cost - 1e-9:
                    break
        elif whole and known[1] is not None:  # scored before: its best neighbour is known
            best_plan, best_cost, size = known[1]
            scored += size
            if not best_cost < cost - 1e-9:
                break
            current, cost, misses = best_plan, best_cost, 0
            continue
        else:
            candidates = found.build(chosen)
            costs = costs_of(compiled, candidates)
            scored += len(costs)
        best = int(np.argmin(costs))
        if whole and known[1] is None:
            kept = _compact(candidates[best])
            kept.flags.writeable = False  # (handed out again on every hit)
            known[1] = (kept, float(costs[best]), len(costs))
        if not costs[best] < cost - 1e-9:
            misses += 1
            if not sampled or misses >= 3:
                break
            continue
        current, cost, misses = _compact(candidates[best]), float(costs[best]), 0
    return current, cost, scored


def kick(compiled: Compiled, genes: np.ndarray, rng: np.random.Generator, moves_made: int = 3,
         memo: dict[tuple[Any, ...], Any] | None = None) -> np.ndarray:
    """``moves_made`` random moves in a row from ``genes`` (the perturbation of iterated local search);
    ``memo`` as in :func:`descend` (a kick mostly starts from the same local optimum)."""
    plan = _compact(genes)
    for _ in range(moves_made):
        options = _remembered(memo, ("kick", plan.tobytes()), partial(_lazy_moves, compiled, plan))  # (not built)
        if not options.count:
            break
        plan = options.one_compact(int(rng.integers(options.count)))
    return plan


def _remembered(memo: dict[tuple[Any, ...], Any] | None, key: tuple[Any, ...], compute: Callable[[], Any]) -> Any:
    """``memo[key]``, computed by ``compute`` the first time (every time without a memo)."""
    if memo is None:
        return compute()
    if key not in memo:
        memo[key] = compute()
    return memo[key]
