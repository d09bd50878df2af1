"""Exact allocation: enumeration for small instances, the branch and bound of :mod:`.branch_bound` past
them (or the CP-SAT model of :mod:`.cpsat`, which proves less in the same time).

The enumeration covers every plan that can be optimal when travel times obey the triangle inequality
(the default straight-line time does, and so do shortest-path distances): removing a robot from a task,
or a step from a plan, never delays anything, because every time is a non-decreasing function of the
earlier ones. So it is enough to enumerate

* for each task, a *minimal* covering set of robots (no robot can be dropped); for a task the team cannot
  cover, a minimal set with the least shortfall (the penalty dominates every makespan);
* for each disconnected robot, no gossip or one gossip (gossiper, particle); a gossiped robot must have
  steps of its own, every robot with steps must be reachable from ``v0`` through the gossips;
* every order of each robot's steps.

All candidates are scored by the same vectorised evaluator as the GA, in batches; ties keep the first.

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], position=(10, 0))],
...     [Task("t1", (1, 0), {"ground": 1}), Task("t2", (9, 0), {"ground": 1})])
>>> a = solve_exact(p)
>>> a.cost, a.steps()["a"], a.steps()["b"]
(2.0, (PerformTask(task='t1'),), (PerformTask(task='t2'),))
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.branch_bound import solve_branch_bound
from robotics_adapter.allocation.compiled import Compiled, compile_problem, plans_of
from robotics_adapter.allocation.covers import minimal_covers
from robotics_adapter.allocation.cpsat import solve_cpsat
from robotics_adapter.allocation.genetic import allocate
from robotics_adapter.allocation.objective import simulate
from robotics_adapter.allocation.problem import AllocationProblem
from robotics_adapter.allocation.result import Allocation, build_allocation

__all__ = ["solve_exact", "allocate_auto"]

_BATCH = 8192


def _gossip_options(compiled: Compiled, j: int) -> list[tuple[int, int] | None]:
    columns = compiled.gossip_columns(j)
    return [None] + [(g, c) for g in range(compiled.n) if g != j for c in columns]


def _reachable(compiled: Compiled, gossip: dict[int, tuple[int, int]], robot: int) -> bool:
    seen = set()
    while not compiled.connected[robot]:
        if robot in seen or robot not in gossip:
            return False
        seen.add(robot)
        robot = gossip[robot][0]
    return True


def _step_sets(compiled: Compiled) -> Iterator[list[list[int]]]:
    """Each robot's (unordered) steps, for every relevant assignment and gossip pattern."""
    n = compiled.n
    covers = [minimal_covers(compiled, t) for t in range(compiled.m)]
    disconnected = [j for j in range(n) if not compiled.connected[j]]
    options = [_gossip_options(compiled, j) for j in disconnected]
    for assignment in itertools.product(*covers):
        tasks = [[t for t, cover in enumerate(assignment) if i in cover] for i in range(n)]
        for pattern in itertools.product(*options):
            gossip = {j: o for j, o in zip(disconnected, pattern, strict=True) if o is not None}
            steps = [list(tasks[i]) for i in range(n)]
            for _, (g, column) in gossip.items():
                steps[g].append(column)
            if any(not steps[j] for j in gossip):
                continue
            if all(_reachable(compiled, gossip, i) for i in range(n) if steps[i]):
                yield steps


def _orders(steps: list[list[int]], depth: int) -> np.ndarray:
    """Every combination of per-robot orders, as genes ``(N, n, depth)``."""
    per_robot = [
        np.array(list(itertools.permutations(s)), dtype=np.int64).reshape(math.factorial(len(s)), len(s)) for s in steps
    ]
    grids = np.meshgrid(*[np.arange(len(p)) for p in per_robot], indexing="ij")
    index = [g.ravel() for g in grids]
    genes = np.full((index[0].size, len(steps), depth), -1, dtype=np.int64)
    for i, perms in enumerate(per_robot):
        genes[:, i, : perms.shape[1]] = perms[index[i]]
    return genes


def _enumeration_size(compiled: Compiled, pattern_limit: int = 200_000) -> int | None:
    """How many plans enumeration would score, or None when it is clearly more than sensible (the covers
    and gossip patterns alone, which take about 0.1 ms each to count, exceed ``pattern_limit``)."""
    covers = [len(minimal_covers(compiled, t)) for t in range(compiled.m)]
    options = [len(_gossip_options(compiled, j)) for j in range(compiled.n) if not compiled.connected[j]]
    if math.prod(covers) * math.prod(options) > pattern_limit:
        return None
    return sum(math.prod(math.factorial(len(s)) for s in steps) for steps in _step_sets(compiled))


def solve_exact(problem: AllocationProblem, *, method: str = "auto", max_candidates: int = 2_000_000,
                time_limit_s: float = 60.0) -> Allocation:
    """The optimal allocation (same objective as :func:`allocate`).

    ``method``: ``"enumerate"`` scores every candidate plan (see the module docstring);
    ``"branch-and-bound"`` searches the orders of events (:func:`.branch_bound.solve_branch_bound`);
    ``"cp-sat"`` solves the constraint program of :mod:`.cpsat` (needs OR-Tools, the ``exact`` extra);
    ``"auto"`` enumerates when at most ``max_candidates`` plans would be scored, else branches and bounds.
    The searches start from the GA's plan, ``allocate(problem, seed=0)``.

    Raises :class:`del_core.errors.ConfigError` when enumeration would score more than ``max_candidates``
    plans, or a search does not prove the optimum within ``time_limit_s``.
    """
    if method not in ("auto", "enumerate", "branch-and-bound", "cp-sat"):
        raise ConfigError(f"unknown exact method {method!r}: choose 'auto', 'enumerate', 'branch-and-bound' "
                          "or 'cp-sat'")
    compiled = compile_problem(problem)
    total = _enumeration_size(compiled) if method in ("auto", "enumerate") else None
    search = method if method != "auto" else "branch-and-bound"
    if method in ("branch-and-bound", "cp-sat") or (method == "auto" and (total is None or total > max_candidates)
                                                    and not problem.infeasibility_reasons()):
        start = allocate(problem, seed=0)
        if search == "cp-sat":
            found = solve_cpsat(problem, time_limit_s=time_limit_s, initial=start)
            proven, allocation, bound = found.proven, found.allocation, found.bound
        else:
            searched = solve_branch_bound(problem, time_limit_s=time_limit_s, initial=start)
            proven, allocation, bound = searched.proven, searched.allocation, searched.bound
        if not proven:
            raise ConfigError(f"{search} did not prove the optimum within {time_limit_s} s "
                              f"(best {allocation.cost:.6g}, lower bound {bound:.6g})")
        return allocation
    if total is None or total > max_candidates:
        shown = "more than " + str(max_candidates) if total is None else str(total)
        raise ConfigError(f"instance too large for the exact solver: {shown} candidate plans > {max_candidates}")
    return _enumerate(problem, compiled)


def allocate_auto(problem: AllocationProblem, *, seed: int | np.random.Generator | None = None,
                  enumerate_below: int = 1024) -> Allocation:
    """The optimum by enumeration when it scores at most ``enumerate_below`` plans (then it takes a few
    milliseconds, where the GA spends its fixed effort of about 150 ms), else :func:`allocate` with
    ``seed``. What the controllers call: a mission's allocations are mostly one or two tasks.

    >>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
    >>> p = AllocationProblem([Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], position=(9, 0))],
    ...                       [Task("t", (1, 0), {"ground": 1})])
    >>> allocate_auto(p, seed=0).method, allocate_auto(p, seed=0, enumerate_below=0).method
    ('exact', 'ga')
    """
    compiled = compile_problem(problem)
    size = _enumeration_size(compiled, pattern_limit=enumerate_below)
    if size is not None and size <= enumerate_below:
        return _enumerate(problem, compiled)
    return allocate(problem, seed=seed)


def _enumerate(problem: AllocationProblem, compiled: Compiled) -> Allocation:
    sets = list(_step_sets(compiled))
    depth = max(1, max((len(s) for steps in sets for s in steps), default=1))
    best_cost, best_genes = math.inf, np.full((compiled.n, depth), -1, dtype=np.int64)
    batch: list[np.ndarray] = []
    pending = 0

    def flush() -> None:
        nonlocal best_cost, best_genes, pending
        genes = np.concatenate(batch)
        returns = np.full(genes.shape[:2], problem.return_to_base) & (genes >= 0).any(axis=2)
        costs = simulate(compiled, genes, returns).cost
        k = int(np.argmin(costs))
        if costs[k] < best_cost:
            best_cost, best_genes = float(costs[k]), genes[k]
        batch.clear()
        pending = 0

    for steps in sets:
        batch.append(_orders(steps, depth))
        pending += len(batch[-1])
        if pending >= _BATCH:
            flush()
    if batch:
        flush()
    return build_allocation(
        problem, plans_of(compiled, best_genes), method="exact", stopped_by="enumeration", compiled=compiled
    )
