"""Exact allocation by branch and bound over the order of events, vectorised over chunks of nodes.

Every plan the evaluator scores is *semi-active*: a robot leaves as soon as its previous step ends, a
task starts when its last crew member arrives. Sorted by time, a plan's events (a task starting, a
gossip step reaching its particle) are consistent with every robot's own order, so the plan is built by
taking its events in that order, each at the earliest time its crew allows. The search does exactly
that: a node is a partial schedule (per robot: where it is, when it is free, whether it has worked or
been told the plan), a child adds one event whose time is not earlier than its parent's last event
(which removes the orders of independent events that are not sorted by time), and a leaf has every task
done. As in :mod:`.exact`, task crews are *minimal* covers (with travel times that obey the triangle
inequality, an extra member never helps).

The lower bound of a node: the robots that have worked finish no sooner than now; each open task adds,
for the cheapest cover, every member's duration and the least time that can bring it there: as its
first open task (from where it is, not before the last event, and a robot not yet told the plan not
before it is told), or from another open task or gossip step; with a return to base, every robot that
has worked still has to get back from somewhere. Nodes whose bound reaches the best cost known are dropped; the rest are
searched depth first, the lowest bound first, ``chunk`` nodes at a time (one numpy pass per chunk).
States reached twice (same tasks done, same robots told, same places, times and work) are searched once.

Precedence (``Task.after``): a task event is possible once the tasks it comes after are done, at the
latest of its crew's arrivals and their ends (their end times are part of the state). The bound ignores
precedence, which only delays, so it stays a lower bound.

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], particles=[(10, 0)])],
...     [Task("t1", (1, 0), {"ground": 1}), Task("t2", (9, 0), {"ground": 1})])
>>> result = solve_branch_bound(p)
>>> result.allocation.cost, result.proven
(9.0, True)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.compiled import Compiled, compile_problem, plans_of
from robotics_adapter.allocation.covers import minimal_covers
from robotics_adapter.allocation.problem import AllocationProblem
from robotics_adapter.allocation.result import Allocation, build_allocation

__all__ = ["BranchBoundResult", "solve_branch_bound"]

_EPS = 1e-9
_BEAM_PAIRS = 4_000_000
_PRESELECT = 8  # a beam gives the full bound only to this many children per node kept (lowest quick bound)
_MAX_BITS = 62  # robots and tasks per problem: the sets of tasks done and robots told are int64 bit masks
_INTO_CELLS = 20_000_000


@dataclass(frozen=True, slots=True)
class BranchBoundResult:
    """The best allocation found, whether the search finished (so it is optimal), the least bound of the
    nodes left when it did not, and the work done."""

    allocation: Allocation
    proven: bool
    bound: float
    nodes: int
    wall_s: float


@dataclass(frozen=True, slots=True, eq=False)
class _Events:
    """Every event a child may add: a task with one of its minimal covers, or a gossip step by one robot."""

    column: np.ndarray  # (E,) the column: a task, or a gossip column
    crew: np.ndarray  # (E, W) the robots that take part, padded with n (a dummy robot)
    crew_bits: np.ndarray  # (E,) the crew as a bit mask
    target: np.ndarray  # (E,) the gossiped robot, -1 for a task
    task_of: np.ndarray  # (E_tasks,) the task of each task event (task events come first, by task)


def _events(c: Compiled) -> _Events:
    rows: list[tuple[int, tuple[int, ...], int]] = []
    for t in range(c.m):
        rows += [(t, cover, -1) for cover in minimal_covers(c, t)]
    n_task_events = len(rows)
    for g in range(c.m, c.n_columns):
        j = int(c.target[g])
        rows += [(g, (i,), j) for i in range(c.n) if i != j]
    width = max([len(crew) for _, crew, _ in rows], default=1)
    crew = np.full((len(rows), width), c.n, dtype=np.int64)
    for e, (_, members, _) in enumerate(rows):
        crew[e, : len(members)] = members
    return _Events(
        column=np.array([col for col, _, _ in rows], dtype=np.int64),
        crew=crew,
        crew_bits=np.array([sum(1 << i for i in members) for _, members, _ in rows], dtype=np.int64),
        target=np.array([j for _, _, j in rows], dtype=np.int64),
        task_of=np.array([col for col, _, _ in rows[:n_task_events]], dtype=np.int64),
    )


@dataclass(slots=True)
class _Nodes:
    """A chunk of search nodes (``K`` of them)."""

    done: np.ndarray  # (K,) bit mask of the tasks done
    told: np.ndarray  # (K,) bit mask of the robots that know the plan (the connected ones from the start)
    loc: np.ndarray  # (K, n) location slot of each robot
    clock: np.ndarray  # (K, n) when each robot is free there
    worked: np.ndarray  # (K, n) bool: the robot has taken a step
    last: np.ndarray  # (K,) time of the last event
    history: np.ndarray  # (K, D) the events taken, -1 after the last
    bound: np.ndarray  # (K,) lower bound of every leaf below
    ends: np.ndarray  # (K, m) when each task done ended (0 for the others)

    def take(self, index: np.ndarray) -> _Nodes:
        return _Nodes(self.done[index], self.told[index], self.loc[index], self.clock[index],
                      self.worked[index], self.last[index], self.history[index], self.bound[index],
                      self.ends[index])

    def __len__(self) -> int:
        return len(self.done)


class _Search:
    """The static tables of one problem and the expansion of a chunk of nodes."""

    def __init__(self, c: Compiled) -> None:
        self.c = c
        n, m = c.n, c.m
        self.ev = _events(c)
        self.all_done = (1 << m) - 1
        # travel with a dummy robot n (zero everywhere) for padded crews
        self.travel = np.concatenate([c.travel, np.zeros((1, *c.travel.shape[1:]))])
        self.duration = c.duration
        self.to_base = c.to_base if c.problem.return_to_base else np.zeros_like(c.to_base)
        # travel into task t from every column but t itself, per robot: (n, C, m)
        self.into_from = c.travel[:, n:, :m].copy()
        self.into_from[:, np.arange(m), np.arange(m)] = np.inf
        self.into_any = self.into_from.min(axis=1) if c.n_columns > 1 else np.full((n, m), np.inf)
        # a robot not yet told starts at one of its particles: the least travel from them, (n, m)
        self.entry = np.full((n, m), np.inf)
        for j in range(n):
            for g in c.gossip_of[j]:
                self.entry[j] = np.minimum(self.entry[j], c.travel[j, n + g, :m])
        self.to_base_min = np.min(self.to_base[:, n : n + m], axis=1) if m else np.zeros(n)
        self.task_start = np.flatnonzero(np.r_[True, self.ev.task_of[1:] != self.ev.task_of[:-1]]) \
            if len(self.ev.task_of) else np.zeros(0, dtype=np.int64)
        self.task_ids = self.ev.task_of[self.task_start]
        self.locations = n + c.n_columns
        self.travel_rows = np.ascontiguousarray(c.travel[:, :, :m].reshape(n * self.locations, m))
        crews = self.ev.crew[: len(self.ev.task_of)]
        reach = np.min(c.travel[:, :, :m], axis=1)  # from anywhere at all
        least = np.concatenate([self.duration[None, :m] + reach, np.zeros((1, m))])[crews, self.ev.task_of[:, None]]
        self.least_task_cost = np.zeros(m)
        self.least_task_cost[self.task_ids] = np.minimum.reduceat(least.sum(axis=1), self.task_start)
        real = crews < n  # (E_tasks, W): which crew slots hold a robot
        self.crew_rows = [np.flatnonzero(real[:, w]) for w in range(crews.shape[1])]  # events with a w-th member
        self.crew_robot = np.where(real, crews, 0)
        self.crew_cell = self.crew_robot * m + self.ev.task_of[:, None]  # ... and its (robot, task) cell
        self.crew_work = self.duration[self.ev.task_of] * real.sum(axis=1)  # every member stays to the end
        task_event = self.ev.target < 0
        self.event_after = np.zeros((len(self.ev.column), m), dtype=bool)  # (E, m): the tasks it waits for
        self.event_after[task_event] = c.after[self.ev.column[task_event]]
        self.event_waits = np.array([sum(1 << int(s) for s in np.flatnonzero(row)) for row in self.event_after],
                                    dtype=np.int64)

    def root(self) -> _Nodes:
        c = self.c
        told = sum(1 << i for i in range(c.n) if c.connected[i])
        nodes = _Nodes(np.zeros(1, dtype=np.int64), np.array([told], dtype=np.int64),
                       np.arange(c.n, dtype=np.int64)[None], c.free_at[None].astype(float).copy(),
                       np.zeros((1, c.n), dtype=bool), np.zeros(1),
                       np.full((1, c.m + int((~c.connected).sum())), -1, dtype=np.int64), np.zeros(1),
                       np.zeros((1, c.m)))
        nodes.bound = self.bounds(nodes)
        return nodes

    def bounds(self, s: _Nodes) -> np.ndarray:
        """The lower bound of every node (see the module docstring)."""
        c, n, m = self.c, self.c.n, self.c.m
        bound = np.where(s.worked, s.clock, 0.0).sum(axis=1)
        if self.c.problem.return_to_base:
            here = self.to_base[np.arange(n), s.loc]  # (K, n): home from where each robot is
            bound += np.where(s.worked, np.minimum(here, self.to_base_min[None]), 0.0).sum(axis=1)
        if not m or not len(self.task_ids):
            return bound
        robots = np.arange(n)
        # the earliest a robot can reach each task (travel times obey the triangle inequality, so no
        # way round is shorter than the direct one), not before the last event
        arrive = self.travel_rows[robots[None] * self.locations + s.loc]  # (K, n, m), rows gathered
        arrive += s.clock[:, :, None]
        np.maximum(arrive, s.last[:, None, None], out=arrive)
        told = ((s.told[:, None] >> robots[None]) & 1).astype(bool)
        k, i = np.nonzero(~told)  # not told yet: from one of its particles, once told (not before now)
        if len(k):
            arrive[k, i] = np.maximum(c.free_at[i], s.last[k])[:, None] + self.entry[i]
        # any later one: reached from another open task, or from a gossip step still to be made
        # (it depends on the tasks done and the robots told only: computed once per such pattern)
        # (too many patterns: from any column but the task itself)
        pattern, index = np.unique(s.done | (s.told << m), return_inverse=True)
        if len(pattern) * self.into_from.size <= _INTO_CELLS:
            done, told_bits = pattern & self.all_done, pattern >> m
            columns = np.arange(c.n_columns)
            open_column = np.where(columns[None] < m, ((done[:, None] >> np.minimum(columns, 62)[None]) & 1) == 0,
                                   ((told_bits[:, None] >> np.maximum(c.target, 0)[None]) & 1) == 0)  # (U, C)
            into = np.where(open_column[:, None, :, None], self.into_from[None], np.inf).min(axis=2)[index.ravel()]
        else:
            into = np.broadcast_to(self.into_any, (len(s), n, m))
        # a cover starts the task once its last member is there; a member for which it is the first
        # open task adds the time from its clock to the task's end, any other member its travel from
        # the previous step and the duration (cells-major layout: gathering rows is fast)
        arrive_cells = np.ascontiguousarray(arrive.reshape(len(s), n * m).T)
        into_cells = np.ascontiguousarray(into.reshape(len(s), n * m).T)
        base = np.ascontiguousarray(np.where(s.worked, s.clock, 0.0).T)
        cells, robot = self.crew_cell, self.crew_robot
        start = arrive_cells[cells[:, 0]]  # (E_tasks, K): every cover has a first member
        for w, rows in enumerate(self.crew_rows[1:], start=1):
            start[rows] = np.maximum(start[rows], arrive_cells[cells[rows, w]])
        per_event = np.minimum(start - base[robot[:, 0]], into_cells[cells[:, 0]])
        for w, rows in enumerate(self.crew_rows[1:], start=1):
            per_event[rows] += np.minimum(start[rows] - base[robot[rows, w]], into_cells[cells[rows, w]])
        per_event += self.crew_work[:, None]
        cheapest = np.minimum.reduceat(per_event, self.task_start, axis=0)  # (tasks with a cover, K)
        open_ = ((s.done[None, :] >> self.task_ids[:, None]) & 1) == 0
        return bound + np.where(open_, cheapest, 0.0).sum(axis=0)

    def children(self, s: _Nodes, ordered: bool = True) -> _Nodes:
        """Every child of every node (without bounds); ``ordered``: only events not earlier than the
        node's last one."""
        c, ev, n = self.c, self.ev, self.c.n
        K = len(s)
        clock = np.concatenate([s.clock, np.full((K, 1), -np.inf)], axis=1)
        loc = np.concatenate([s.loc, np.zeros((K, 1), dtype=np.int64)], axis=1)
        crew_loc = loc[:, ev.crew]  # (K, E, W)
        arrive = clock[:, ev.crew] + self.travel[ev.crew[None], crew_loc, ev.column[None, :, None]]
        when = arrive.max(axis=2)  # (K, E)
        if c.ordered:  # not before the tasks it waits for end
            when = np.maximum(when, np.where(self.event_after[None], s.ends[:, None, :], -np.inf).max(axis=2))
        is_task = ev.target < 0
        bit = np.where(is_task, np.left_shift(1, np.where(is_task, ev.column, 0)), 0)
        target_bit = np.where(is_task, 0, np.left_shift(1, np.maximum(ev.target, 0)))
        fresh = np.where(is_task[None], (s.done[:, None] & bit[None]) == 0, (s.told[:, None] & target_bit[None]) == 0)
        ready = (s.told[:, None] & ev.crew_bits[None]) == ev.crew_bits[None]
        ok = fresh & ready & ((when >= s.last[:, None] - _EPS) if ordered else True)
        if c.ordered:
            ok &= (s.done[:, None] & self.event_waits[None]) == self.event_waits[None]
        k, e = np.nonzero(ok)
        child = s.take(k)
        t = when[k, e]
        child.clock, child.loc, child.worked = child.clock.copy(), child.loc.copy(), child.worked.copy()
        end = t + self.duration[ev.column[e]]
        for w in range(ev.crew.shape[1]):
            r = ev.crew[e, w]
            real = r < n
            rows, r = np.flatnonzero(real), r[real]
            child.clock[rows, r] = end[rows]
            child.loc[rows, r] = n + ev.column[e[rows]]
            child.worked[rows, r] = True
        if c.ordered:
            child.ends = child.ends.copy()
            tasks = np.flatnonzero(is_task[e])
            child.ends[tasks, ev.column[e[tasks]]] = end[tasks]
        gossip = np.flatnonzero(~is_task[e])
        j = ev.target[e[gossip]]
        child.clock[gossip, j] = np.maximum(c.free_at[j], t[gossip])
        child.loc[gossip, j] = n + ev.column[e[gossip]]
        child.done = child.done | bit[e]
        child.told = child.told | target_bit[e]
        child.last = t
        child.history = child.history.copy()
        child.history[np.arange(len(k)), (s.history[k] >= 0).sum(axis=1)] = e
        return child

    def quick_bounds(self, s: _Nodes) -> np.ndarray:
        """A weaker bound, cheap enough to sift every child with: the robots that have worked finish no
        sooner than now, and each open task costs at least its cover's least duration and travel."""
        bound = np.where(s.worked, s.clock, 0.0).sum(axis=1)
        open_ = ((s.done[:, None] >> np.arange(self.c.m)[None]) & 1) == 0
        return bound + open_ @ self.least_task_cost

    def leaf_costs(self, s: _Nodes) -> np.ndarray:
        """The cost of finished schedules: every robot that worked, at its last end (and back at base)."""
        back = self.to_base[np.arange(self.c.n), s.loc] if self.c.problem.return_to_base else 0.0
        return np.where(s.worked, s.clock + back, 0.0).sum(axis=1)

    def sift(self, child: _Nodes, best: float, slack: float = 0.0,
             keep: int | None = None) -> tuple[float, np.ndarray | None, _Nodes]:
        """What a search keeps of a batch of children: the cost and events of its cheapest leaf when it
        beats ``best`` by more than ``slack`` (else ``best`` and None), and the other children whose
        bound stays below the best cost then (the quick bound first), bounded, each state once;
        ``keep``: only that many, of the lowest quick bound, are given the full bound (a beam's filter)."""
        found = None
        leaf = child.done == self.all_done
        if leaf.any():
            leaves = child.take(np.flatnonzero(leaf))
            costs = self.leaf_costs(leaves)
            k = int(np.argmin(costs))
            if costs[k] < best - slack:
                best, found = float(costs[k]), leaves.history[k].copy()
        quick = self.quick_bounds(child)
        chosen = np.flatnonzero(~leaf & (quick < best - slack))
        chosen = chosen[_first_of_each_state(child.take(chosen))]
        if keep is not None and len(chosen) > keep:
            chosen = np.sort(chosen[np.argsort(quick[chosen], kind="stable")[:keep]])
        child = child.take(chosen)
        child.bound = self.bounds(child)
        return best, found, child.take(np.flatnonzero(child.bound < best - slack))

    def routes(self, history: np.ndarray) -> np.ndarray:
        """Genes ``(n, T)`` of the schedule that took ``history``'s events, in order."""
        c, ev = self.c, self.ev
        rows: list[list[int]] = [[] for _ in range(c.n)]
        for e in history[history >= 0]:
            for r in ev.crew[e]:
                if r < c.n:
                    rows[r].append(int(ev.column[e]))
        genes = np.full((c.n, max(1, max(len(r) for r in rows))), -1, dtype=np.int64)
        for i, row in enumerate(rows):
            genes[i, : len(row)] = row
        return genes


def _first_of_each_state(s: _Nodes) -> np.ndarray:
    """The indices (ascending) of one node per state (same tasks done, robots told, places, times, work,
    last event and, with precedence, ends of the tasks done).

    Rows are sorted by a 64-bit hash of the state and a row is dropped only when it equals the row
    before it, so a collision of hashes can keep a duplicate but never drops a distinct state.
    """
    if len(s) < 2:
        return np.arange(len(s))
    key = np.concatenate([s.done[:, None], s.told[:, None], s.loc, np.round(s.clock * 1e6).astype(np.int64),
                          s.worked.astype(np.int64), np.round(s.last * 1e6).astype(np.int64)[:, None]]
                         + ([np.round(s.ends * 1e6).astype(np.int64)] if s.ends.any() else []), axis=1)
    weights = np.random.default_rng(0).integers(1, 2**62, size=key.shape[1], dtype=np.int64) | 1
    with np.errstate(over="ignore"):
        order = np.argsort((key * weights).sum(axis=1), kind="stable")
    ordered = key[order]
    repeat = np.r_[False, (ordered[1:] == ordered[:-1]).all(axis=1)]
    return np.sort(order[~repeat])


def solve_branch_bound(
    problem: AllocationProblem,
    *,
    initial: Allocation | None = None,
    time_limit_s: float = 60.0,
    chunk: int = 4096,
) -> BranchBoundResult:
    """The optimal allocation by branch and bound (see the module docstring).

    ``initial`` (a feasible allocation, e.g. the GA's) is the first best plan; without one, the beam
    search's (:func:`beam_schedule`) is. When ``time_limit_s`` runs out, the best plan found is returned
    with ``proven=False`` and ``bound`` the least bound of the nodes left. No randomness; the limit is
    checked between chunks only, so only a run cut by it depends on the machine's speed.
    Raises :class:`ConfigError` when the team cannot cover every task.
    """
    reasons = problem.infeasibility_reasons()
    if reasons:
        raise ConfigError("the branch and bound needs a feasible problem: " + "; ".join(reasons))
    if max(len(problem.robots), len(problem.tasks)) > _MAX_BITS:
        raise ConfigError(f"the branch and bound handles at most {_MAX_BITS} robots and {_MAX_BITS} tasks "
                          "(tasks done and robots told are bit masks)")
    began = time.perf_counter()
    c = compile_problem(problem)
    search = _Search(c)
    if initial is not None and initial.feasible:
        start = initial
    else:
        genes, _ = beam_schedule(c)
        start = build_allocation(problem, plans_of(c, genes), method="beam search", stopped_by="beam", compiled=c)
    best_cost, best_history = start.cost if start.feasible else np.inf, None
    stack = [search.root()]
    nodes = 0
    while stack:
        if time.perf_counter() - began > time_limit_s:
            break
        s = stack.pop()
        if len(s) > chunk:  # (sorted by falling bound: the lowest bounds are at the end)
            stack.append(s.take(np.arange(len(s) - chunk)))
            s = s.take(np.arange(len(s) - chunk, len(s)))
        s = s.take(np.flatnonzero(s.bound < best_cost - _EPS))
        if not len(s):
            continue
        nodes += len(s)
        best_cost, found, child = search.sift(search.children(s), best_cost, _EPS)
        best_history = found if found is not None else best_history
        if len(child):
            stack.append(child.take(np.argsort(-child.bound, kind="stable")))  # lowest bound on top
    left = [float(s.bound.min()) for s in stack if len(s)]
    proven = not stack or min(left, default=np.inf) >= best_cost - _EPS
    if best_history is None:
        allocation = start
    else:
        allocation = build_allocation(problem, plans_of(c, search.routes(best_history)), method="branch and bound",
                                      stopped_by="optimal" if proven else "time limit", compiled=c)
    bound = best_cost if proven else min(left)
    return BranchBoundResult(allocation, proven, bound, nodes, time.perf_counter() - began)


def beam_schedule(compiled: Compiled, width: int = 256) -> tuple[np.ndarray, float]:
    """A good plan fast: the search above, keeping only the ``width`` nodes of lowest bound at each
    depth (a beam search), as genes ``(n, T)`` and their cost (``inf`` when it found none).

    Events may come in any order here (the order of times only prunes an exact search; a beam that
    keeps it can run into nodes with no child). On big problems the width shrinks so that the beam
    scores at most ``_BEAM_PAIRS`` (child, cover) pairs, and no beam is run below width 1. At each depth
    only the ``_PRESELECT * width`` children of lowest quick bound get the full bound.

    >>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
    >>> p = AllocationProblem([Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], position=(10, 0))],
    ...                       [Task("t1", (1, 0), {"ground": 1}), Task("t2", (9, 0), {"ground": 1})])
    >>> genes, cost = beam_schedule(compile_problem(p))
    >>> genes.tolist(), cost
    ([[0], [1]], 2.0)
    """
    idle = np.full((compiled.n, 1), -1, dtype=np.int64)
    if compiled.m == 0:  # nothing to do: every robot stays idle
        return idle, 0.0
    if compiled.problem.infeasibility_reasons() or max(compiled.n, compiled.m) > _MAX_BITS:
        return idle, np.inf  # (infeasible: left to the GA, which reports why; too big: no beam)
    search = _Search(compiled)
    depth = compiled.m + int((~compiled.connected).sum())
    width = min(width, _BEAM_PAIRS // max(1, len(search.ev.column) * len(search.ev.task_of) * depth))
    layer = search.root() if width >= 1 else search.root().take(np.zeros(0, dtype=np.int64))
    best_cost, best_history = np.inf, None
    while len(layer):
        best_cost, found, child = search.sift(search.children(layer, ordered=False), best_cost,
                                              keep=_PRESELECT * width)
        best_history = found if found is not None else best_history
        layer = child.take(np.argsort(child.bound, kind="stable")[:width])
    if best_history is None:
        return idle, np.inf
    return search.routes(best_history), best_cost
