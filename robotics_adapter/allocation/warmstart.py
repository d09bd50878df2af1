"""Algorithm 1 of the paper (feasible solution generation): the GA's warm start.

Starting from the connected set ``v_r = v0``, each pass walks the unassigned tasks; a task the informed
robots can cover, and whose predecessors (``Task.after``) are all assigned already, is assigned (always once
every robot is informed, otherwise when ``rand() > threshold``) to robots drawn uniformly from ``v_r`` for
each required capability. Then every informed robot that got no task this pass gossips a distinct, uniformly
drawn uninformed robot at a uniformly drawn particle, and the gossiped robots join ``v_r``. Steps are
appended, so each robot's plan follows one global order of the passes: no robot ever waits for another in a
cycle, every gossip precedes the target's own steps, and every task comes after the tasks it must wait for.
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


def _cover(
    needs: tuple[tuple[int, int], ...], caps: tuple[frozenset[int], ...], pool: list[int], keys: list[float]
) -> list[int] | None:
    """Robots drawn uniformly from ``pool`` for each required capability (``keys``: one uniform per robot,
    the lowest keys win), or ``None`` if the pool cannot cover the task."""
    chosen: list[int] = []
    for k, count in needs:
        missing = count - sum(k in caps[i] for i in chosen)
        if missing <= 0:
            continue
        candidates = sorted((keys[i], i) for i in pool if k in caps[i] and i not in chosen)
        if len(candidates) < missing:
            return None
        chosen.extend(i for _, i in candidates[:missing])
    return chosen


def feasible_solution(compiled: Compiled, rng: np.random.Generator, threshold: float = 0.5) -> list[list[int]]:
    """One run of Algorithm 1: each robot's ordered list of columns (tasks, then gossip columns)."""
    n = compiled.n
    needs, caps, gossip = compiled.needs, compiled.capability_sets, compiled.gossip_of
    plans: list[list[int]] = [[] for _ in range(n)]
    informed = [i for i in range(n) if compiled.connected[i]]
    remaining = list(range(compiled.m))
    while remaining:
        everyone = len(informed) == n
        busy: set[int] = set()
        order = rng.permutation(len(remaining)).tolist()
        chance = rng.random(len(remaining)).tolist()
        keys = rng.random((len(remaining), n)).tolist()
        for k, task in enumerate([remaining[o] for o in order]):
            if not everyone and chance[k] <= threshold:
                continue
            if any(s in remaining for s in compiled.predecessors[task]):
                continue
            chosen = _cover(needs[task], caps, informed, keys[k])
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
        reached = [outside[o] for o in rng.permutation(len(outside)).tolist()[: len(idle)]]
        particle = rng.random(len(reached)).tolist()
        for i, j, u in zip(idle, reached, particle, strict=False):
            plans[i].append(gossip[j][int(u * len(gossip[j]))])
        informed.extend(reached)
    return plans


def warm_start(compiled: Compiled, rng: np.random.Generator, size: int, threshold: float = 0.5) -> np.ndarray:
    """``size`` Algorithm 1 solutions as binary chromosomes ``(size, n, T, C)``, ``T = C`` columns.

    Each robot's steps go to random, increasing epochs so that later bit flips can insert steps between
    them (decoding skips idle epochs).
    """
    n, depth = compiled.n, max(1, compiled.n_columns)
    bits = np.zeros((size, n, depth, depth), dtype=bool)
    for s in range(size):
        slots = np.argsort(rng.random((n, depth)), axis=1)
        for i, plan in enumerate(feasible_solution(compiled, rng, threshold)):
            bits[s, i, np.sort(slots[i, : len(plan)]), plan] = True
    return bits
