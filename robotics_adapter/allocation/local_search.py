"""Schedule-aware local search on plans: every plan one move away, scored at once, best move taken.

A plan is each robot's ordered columns (tasks and gossip steps, see :mod:`.compiled`). The moves:

* ``shift``: move one step elsewhere in the same robot's order;
* ``hand over``: give one step to another robot (a crew place, or a gossip step), at any position,
  or a run of consecutive steps (up to a whole route, which frees a robot);
* ``swap``: exchange two steps of different robots, in place;
* ``reorder``: exchange the order of two tasks in every robot that does both (a crew keeps meeting
  in the same order; reordering one robot alone would make its crew wait in a cycle);
* ``replace``: put another column in a step's place (another particle of the same teammate, another task);
* ``add``: insert a column a robot may take (a crew member more, a new gossip step), at any position;
* ``drop``: remove one step.

Only columns a robot may take (:attr:`Compiled.alleles`) are used. All neighbours are scored together
by the vectorised evaluator; the descent takes the best strictly cheaper one until none is (a local
optimum), so a move never makes a plan worse and a feasible plan stays feasible (an infeasible one
carries the evaluator's penalty, which no feasible neighbour has).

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

import numpy as np

from robotics_adapter.allocation.compiled import Compiled
from robotics_adapter.allocation.objective import simulate

__all__ = ["neighbours", "descend", "costs_of"]

Plan = list[list[int]]


def _rows(genes: np.ndarray) -> Plan:
    return [[int(x) for x in row if x >= 0] for row in genes]


def _pack(plans: list[Plan], n: int, width: int = 0) -> np.ndarray:
    width = max(width, 1, max((len(r) for plan in plans for r in plan), default=1))
    out = np.full((len(plans), n, width), -1, dtype=np.int64)
    for k, plan in enumerate(plans):
        for i, row in enumerate(plan):
            out[k, i, : len(row)] = row
    return out


def costs_of(compiled: Compiled, genes: np.ndarray) -> np.ndarray:
    """Objective of genes ``(P, n, T)`` (a robot with steps goes home when the problem asks for it)."""
    returns = np.full(genes.shape[:2], compiled.problem.return_to_base) & (genes >= 0).any(axis=2)
    return simulate(compiled, genes, returns).cost


def _allowed(compiled: Compiled) -> list[set[int]]:
    return [set(int(x) for x in compiled.alleles[i, 1 : compiled.n_alleles[i]]) for i in range(compiled.n)]


def _all_moves(plan: Plan, allowed: list[set[int]], tasks: int) -> list[dict[int, list[int]]]:
    """Every move, as the rows it changes (columns below ``tasks`` are tasks)."""
    out: list[dict[int, list[int]]] = []
    with_rows = out.append
    for i, row in enumerate(plan):
        for p, x in enumerate(row):
            rest = row[:p] + row[p + 1 :]
            with_rows({i: rest})  # drop
            for q in range(len(row)):  # shift
                if q != p:
                    with_rows({i: rest[:q] + [x] + rest[q:]})
            for y in allowed[i] - set(row):  # replace
                with_rows({i: row[:p] + [y] + row[p + 1 :]})
            for k, other in enumerate(plan):
                if k == i or x not in allowed[k] or x in other:
                    continue
                for q in range(len(other) + 1):  # hand over
                    with_rows({i: rest, k: other[:q] + [x] + other[q:]})
                for r, y in enumerate(other):  # swap
                    if k > i and y in allowed[i] and y not in row:
                        with_rows({i: row[:p] + [y] + row[p + 1 :], k: other[:r] + [x] + other[r + 1 :]})
        for p in range(len(row)):  # exchange two tasks' order in every robot that does both (crews
            for q in range(p + 1, len(row)):  # meet in the same order, so no one waits in a cycle)
                x, y = row[p], row[q]
                if x < tasks and y < tasks and not any(x in o and y in o for o in plan[:i]):
                    with_rows({k: [y if z == x else x if z == y else z for z in other]
                               for k, other in enumerate(plan) if x in other and y in other})
        for p in range(len(row)):  # hand over a run of two or more steps (a whole route: a robot freed)
            for q in range(p + 2, len(row) + 1):
                run, rest = row[p:q], row[:p] + row[q:]
                for k, other in enumerate(plan):
                    if k != i and all(x in allowed[k] and x not in other for x in run):
                        for r in range(len(other) + 1):
                            with_rows({i: rest, k: other[:r] + run + other[r:]})
        for y in allowed[i] - set(row):  # add
            for q in range(len(row) + 1):
                with_rows({i: row[:q] + [y] + row[q:]})
    return out


def neighbours(compiled: Compiled, genes: np.ndarray, *, rng: np.random.Generator | None = None,
               limit: int | None = None) -> np.ndarray:
    """Plans one move from ``genes`` ``(n, T)``, as genes ``(K, n, T')`` (see the module docstring):
    all of them, or -- when there are more than ``limit`` and an ``rng`` is given -- ``limit`` drawn at
    random."""
    plan = _rows(genes)
    n = compiled.n
    allowed = _allowed(compiled)
    out = _all_moves(plan, allowed, compiled.m)
    if limit is not None and rng is not None and len(out) > limit:
        out = [out[k] for k in np.sort(rng.choice(len(out), size=limit, replace=False))]
    if not out:
        return np.zeros((0, n, 1), dtype=np.int64)
    width = max(1, max(len(r) for r in plan), max(len(r) for changes in out for r in changes.values()))
    result = np.repeat(_pack([plan], n, width), len(out), axis=0)
    for k, changes in enumerate(out):
        for i, row in changes.items():
            result[k, i] = -1
            result[k, i, : len(row)] = row
    return result


def descend(compiled: Compiled, genes: np.ndarray, *, rng: np.random.Generator | None = None,
            limit: int | None = None, budget: int | None = None) -> tuple[np.ndarray, float, int]:
    """Best-improvement descent from ``genes`` ``(n, T)``: the local optimum reached, its cost, and
    how many neighbours were scored.

    With ``rng`` and ``limit``, a neighbourhood larger than ``limit`` is sampled (``limit`` random moves
    per round; the descent stops after three rounds without a better one). It also stops once
    ``budget`` neighbours have been scored (at a plan no worse than the start)."""
    current = _pack([_rows(genes)], compiled.n)[0]
    cost = float(costs_of(compiled, current[None])[0])
    misses = scored = 0
    while budget is None or scored < budget:
        candidates = neighbours(compiled, current, rng=rng, limit=limit)
        if not len(candidates):
            break
        costs = costs_of(compiled, candidates)
        scored += len(candidates)
        best = int(np.argmin(costs))
        if not costs[best] < cost - 1e-9:
            sampled = limit is not None and rng is not None and len(candidates) >= limit
            misses += 1
            if not sampled or misses >= 3:
                break
            continue
        current, cost, misses = _pack([_rows(candidates[best])], compiled.n)[0], float(costs[best]), 0
    return current, cost, scored


def kick(compiled: Compiled, genes: np.ndarray, rng: np.random.Generator, moves: int = 3) -> np.ndarray:
    """``moves`` random moves in a row from ``genes`` (the perturbation of iterated local search)."""
    plan = _rows(genes)
    allowed = _allowed(compiled)
    for _ in range(moves):
        options = _all_moves(plan, allowed, compiled.m)
        if not options:
            break
        move = options[int(rng.integers(len(options)))]
        plan = [move.get(i, row) for i, row in enumerate(plan)]
    return _pack([plan], compiled.n)[0]
