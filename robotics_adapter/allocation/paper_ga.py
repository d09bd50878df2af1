"""The paper's plain GA: Algorithm 1's population, then roulette selection, one-point crossover and point
mutation for a fixed number of generations; no enumeration, no local search, no restarts, no beam plan.

The paper names the operators but gives neither a population size nor a generation count: the values
of :data:`PAPER_GA` (50 individuals, 100 generations, no elite) are this project's choice, explained in
``docs/DESIGN.md``. The best plan seen in any generation is returned. The same seed gives the same plan.

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], position=(6, 0))],
...     [Task("door", (3, 0), {"aerial": 1, "ground": 1}, duration=1)])
>>> a = allocate_paper_ga(p, seed=1)
>>> a.method, a.cost, a.generations, a.stopped_by
('paper-ga', 8.0, 100, 'generations')
"""

from __future__ import annotations

import dataclasses

import numpy as np

from robotics_adapter.allocation.genetic import GAConfig, allocate
from robotics_adapter.allocation.problem import AllocationProblem
from robotics_adapter.allocation.result import Allocation

__all__ = ["PAPER_GA", "allocate_paper_ga"]

PAPER_GA = GAConfig(population=50, generations=100, stall=100, elite=0, local_search=False, restarts=0, beam=0)
"""The plain GA's settings: every generation is run (``stall`` = ``generations``), nothing is kept unchanged."""


def allocate_paper_ga(problem: AllocationProblem, *,
                      seed: int | np.random.Generator | np.random.SeedSequence | None = None) -> Allocation:
    """Allocate with the paper's plain GA (:data:`PAPER_GA`); the allocation's ``method`` is ``"paper-ga"``."""
    return dataclasses.replace(allocate(problem, seed=seed, config=PAPER_GA), method="paper-ga")
