"""Algorithm 1 of the paper (feasible solution generation): the GA's warm start.

Starting from the connected set ``v_r = v0``, each pass walks the unassigned tasks; a task the informed
robots can cover is assigned (always once every robot is informed, otherwise when ``rand() > threshold``) to
robots drawn uniformly from ``v_r`` for each required capability. Then every informed robot that got no
task this pass gossips a distinct, uniformly drawn uninformed robot at a uniformly drawn particle, and the
gossiped robots join ``v_r``. Steps are appended, so each robot's plan follows one global order of the
passes: no robot ever waits for another in a cycle, and every gossip precedes the target's own steps.
When the team has every required capability the result is feasible; otherwise the impossible tasks stay
unassigned.

>>> import numpy as np
>>> from robotics_adapter.allocation.compiled import compile_problem
>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], particles=[(5, 0)])],
...     [Task("door", (3, 0), {"aerial": 1, "ground": 1})])
>>> feasible_solution(compile_problem(p), np.random.default_rng(0))
[[1, 0], [0]]
"""

from __future__ import annotations

import numpy as np

from robotics_adapter.allocation.compiled import Compiled

__all__ = ["feasible_solution", "warm_start"]


def _cover(compiled: Compiled, task: int, pool: list[int], rng: np.random.Generator) -> list[int] | None:
    """Robots drawn uniformly from ``pool`` for each required capability, or ``None`` if it cannot cover."""
    chosen: list[int] = []
    have = np.zeros(compiled.requires.shape[1], dtype=np.int64)
    for k in np.flatnonzero(compiled.requires[task]):
        missing = compiled.requires[task, k] - have[k]
        if missing <= 0:
            continue
        candidates = [i for i in pool if compiled.capabilities[i, k] and i not in chosen]
        if len(candidates) < missing:
            return None
        for i in rng.choice(candidates, size=missing, replace=False):
            chosen.append(int(i))
            have += compiled.capabilities[int(i)]
    return chosen


def feasible_solution(compiled: Compiled, rng: np.random.Generator, threshold: float = 0.5) -> list[list[int]]:
    """One run of Algorithm 1: each robot's ordered list of columns (tasks, then gossip columns)."""
    n = compiled.n
    plans: list[list[int]] = [[] for _ in range(n)]
    informed = [i for i in range(n) if compiled.connected[i]]
    remaining = list(range(compiled.m))
    while remaining:
        everyone = len(informed) == n
        busy: set[int] = set()
        for task in [remaining[k] for k in rng.permutation(len(remaining))]:
            if not everyone and rng.random() <= threshold:
                continue
            chosen = _cover(compiled, task, informed, rng)
            if chosen is None:
                continue
            for i in chosen:
                plans[i].append(task)
            busy.update(chosen)
            remaining.remove(task)
        if not remaining:
            break
        outside = [j for j in range(n) if j not in informed]
        idle = [i for i in informed if i not in busy]
        if not outside:
            if everyone and not busy:
                break  # every robot informed and still nothing assignable: the rest is impossible
            continue
        reached = rng.permutation(outside)[: len(idle)]
        for i, j in zip(idle, reached, strict=False):
            columns = compiled.gossip_columns(int(j))
            plans[i].append(columns[int(rng.integers(len(columns)))])
        informed.extend(int(j) for j in reached)
    return plans


def warm_start(compiled: Compiled, rng: np.random.Generator, size: int, threshold: float = 0.5) -> np.ndarray:
    """``size`` Algorithm 1 solutions as binary chromosomes ``(size, n, T, C)``, ``T = C`` columns.

    Each robot's steps go to random, increasing epochs so that later bit flips can insert steps between
    them (decoding skips idle epochs).
    """
    n, depth = compiled.n, max(1, compiled.n_columns)
    bits = np.zeros((size, n, depth, depth), dtype=bool)
    for s in range(size):
        for i, plan in enumerate(feasible_solution(compiled, rng, threshold)):
            if plan:
                bits[s, i, np.sort(rng.choice(depth, size=len(plan), replace=False)), plan] = True
    return bits
