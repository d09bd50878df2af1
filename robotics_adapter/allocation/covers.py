"""The crews worth considering for a task: minimal covers of its capability needs.

With travel times that obey the triangle inequality, a robot that a task does not need never makes a
plan better, so the exact solvers consider only covers from which no robot can be dropped.

>>> from robotics_adapter.allocation.compiled import compile_problem
>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem([Robot("u", ["aerial"], position=(0, 0)), Robot("g1", ["ground"], position=(1, 0)),
...                        Robot("g2", ["ground"], position=(2, 0))], [Task("t", (5, 5), {"aerial": 1, "ground": 1})])
>>> minimal_covers(compile_problem(p), 0)
[(0, 1), (0, 2)]
"""

from __future__ import annotations

import itertools
import math

import numpy as np

from robotics_adapter.allocation.compiled import Compiled

__all__ = ["minimal_covers"]


def minimal_covers(compiled: Compiled, task: int) -> list[tuple[int, ...]]:
    """Sets of robots with the least capability shortfall for a task (0 when it can be covered) from which
    no robot can be dropped without raising it, by size and then in lexicographic order.

    A member that cannot be dropped has a capability the set holds no more of than the task needs, so a
    minimal set has at most as many members as the task needs robots: only those sizes are tried.
    """
    need = compiled.requires[task]
    useful = [i for i in range(compiled.n) if compiled.capabilities[i][need > 0].any()]
    capabilities = compiled.capabilities.astype(np.int64)
    sizes = range(min(int(need.sum()), len(useful)) + 1)
    subsets = [np.array(list(itertools.combinations(useful, size)), dtype=np.int64).reshape(
        math.comb(len(useful), size), size) for size in sizes]
    have = [capabilities[s].sum(axis=1) for s in subsets]  # (N, K) per size
    shortfall = [np.clip(need - h, 0, None).sum(axis=1) for h in have]
    least = min(int(f.min()) for f in shortfall)
    covers: list[tuple[int, ...]] = []
    for s, h, f in zip(subsets, have, shortfall, strict=True):
        keep = f == least
        for x in range(s.shape[1]):  # dropping any member must raise the shortfall
            keep &= np.clip(need - (h - capabilities[s[:, x]]), 0, None).sum(axis=1) > least
        covers += [tuple(int(r) for r in row) for row in s[keep]]
    return covers
