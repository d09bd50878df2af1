"""Which allocator a mission uses (:class:`Allocator`) and which solver made a plan (:class:`Solver`).

``auto`` enumerates the small problems exactly and runs the GA with local search on the others
(:func:`~robotics_adapter.allocation.exact.allocate_auto`); ``paper-ga`` always runs the paper's plain GA
(:func:`~robotics_adapter.allocation.paper_ga.allocate_paper_ga`).

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem([Robot("a", ["ground"], position=(0, 0))], [Task("t", (3, 4), {"ground": 1})])
>>> [(plan(p, a, seed=0)[1].value, plan(p, a, seed=0)[0].cost) for a in Allocator]
[('enumeration', 5.0), ('paper-ga', 5.0)]
>>> planner = Planner(Allocator.AUTO)
>>> planner(p, seed=0).cost, dict(planner.counts)
(5.0, {<Solver.ENUMERATION: 'enumeration'>: 1})
"""

from __future__ import annotations

import enum
from collections import Counter

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.exact import allocate_auto
from robotics_adapter.allocation.paper_ga import allocate_paper_ga
from robotics_adapter.allocation.problem import AllocationProblem
from robotics_adapter.allocation.result import Allocation

__all__ = ["Allocator", "Solver", "plan", "Planner"]


class Allocator(enum.Enum):
    """The allocator a mission's robots run."""

    AUTO = "auto"
    PAPER_GA = "paper-ga"

    @classmethod
    def parse(cls, name: str, option: str) -> Allocator:
        """The allocator called ``name``; a one-line :class:`ConfigError` naming ``option`` otherwise.

        >>> Allocator.parse("best", "--allocator")
        Traceback (most recent call last):
        ...
        del_core.errors.ConfigError: --allocator: unknown allocator 'best' (choose one of: auto, paper-ga)
        """
        try:
            return cls(name)
        except ValueError:
            choices = ", ".join(a.value for a in cls)
            raise ConfigError(f"{option}: unknown allocator {name!r} (choose one of: {choices})") from None


class Solver(enum.Enum):
    """What made a plan: exhaustive enumeration, the GA with local search, or the paper's plain GA."""

    ENUMERATION = "enumeration"
    GA = "ga"
    PAPER_GA = "paper-ga"


def plan(problem: AllocationProblem, allocator: Allocator, *,
         seed: int | np.random.Generator | None = None) -> tuple[Allocation, Solver]:
    """Allocate with ``allocator`` and say which solver made the plan."""
    if allocator is Allocator.PAPER_GA:
        return allocate_paper_ga(problem, seed=seed), Solver.PAPER_GA
    found = allocate_auto(problem, seed=seed)
    return found, Solver.ENUMERATION if found.stopped_by == "enumeration" else Solver.GA


class Planner:
    """A mission's allocator: :func:`plan` with one :class:`Allocator`, counting which solver made each plan."""

    def __init__(self, allocator: Allocator) -> None:
        self.allocator = allocator
        self.counts: Counter[Solver] = Counter()

    def __call__(self, problem: AllocationProblem, *, seed: int | np.random.Generator | None = None) -> Allocation:
        found, solver = plan(problem, self.allocator, seed=seed)
        self.counts[solver] += 1
        return found
