"""The allocator's answer: each robot's timed plan, makespans, cost, feasibility, readable and JSON forms.

>>> from robotics_adapter.allocation.problem import AllocationProblem, PerformTask, Robot, Task
>>> p = AllocationProblem([Robot("ugv", ["ground"], position=(0, 0))], [Task("t", (3, 4), {"ground": 1})])
>>> a = build_allocation(p, {"ugv": [PerformTask("t")]}, method="manual")
>>> print(a)
allocation (manual): cost 5, feasible
  ugv  makespan 5: task t (arrive 5, start 5, end 5)
>>> a.to_dict()["robots"][0]["steps"][0]
{'kind': 'task', 'task': 't', 'arrival': 5.0, 'start': 5.0, 'end': 5.0}
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from robotics_adapter.allocation.compiled import Compiled, compile_problem, plans_to_genes
from robotics_adapter.allocation.objective import Simulation, simulate
from robotics_adapter.allocation.problem import AllocationProblem, Gossip, PerformTask, ReturnToBase, Step

__all__ = ["TimedStep", "RobotPlan", "Allocation", "build_allocation"]


def _num(x: float) -> str:
    return f"{x:.6g}"


@dataclass(frozen=True, slots=True)
class TimedStep:
    """A plan step with its arrival, start and end times (``nan`` if it can never start)."""

    step: Step
    arrival: float
    start: float
    end: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form: ``kind`` (task / gossip / return), the step's fields, the times."""
        match self.step:
            case PerformTask(task=task):
                head: dict[str, Any] = {"kind": "task", "task": task}
            case Gossip(robot=robot, particle=particle):
                head = {"kind": "gossip", "robot": robot, "particle": particle}
            case _:
                head = {"kind": "return"}
        return head | {"arrival": self.arrival, "start": self.start, "end": self.end}


@dataclass(frozen=True, slots=True)
class RobotPlan:
    """One robot's ordered, timed steps and its makespan (0 when it has nothing to do)."""

    robot: str
    steps: tuple[TimedStep, ...]
    makespan: float

    def __str__(self) -> str:
        if not self.steps:
            return f"{self.robot}  idle"
        parts = []
        for s in self.steps:
            times = f"arrive {_num(s.arrival)}"
            if isinstance(s.step, PerformTask):
                times += f", start {_num(s.start)}, end {_num(s.end)}"
            parts.append(f"{s.step} ({times})")
        return f"{self.robot}  makespan {_num(self.makespan)}: " + "; ".join(parts)


@dataclass(frozen=True, slots=True)
class Allocation:
    """Plans for the whole team and how good they are.

    Attributes
    ----------
    plans : tuple of RobotPlan
        One per robot, in the problem's order.
    cost : float
        ``sum(makespans) + penalty * violations``.
    violations : int
        Number of violated constraints (0 when feasible).
    feasible : bool
        No constraint is violated.
    reasons : tuple of str
        Why the problem or these plans are infeasible (empty when feasible).
    method : str
        ``"ga"``, ``"exact"`` or who built it.
    warm_start_cost : float or None
        Best cost in the GA's Algorithm 1 initial population.
    generations : int
        GA generations run (0 for other methods).
    stopped_by : str
        Why the search stopped: ``"generations"``, ``"stall"``, ``"budget"``, ``"enumeration"`` or ``""``.
    """

    plans: tuple[RobotPlan, ...]
    cost: float
    violations: int
    feasible: bool
    reasons: tuple[str, ...]
    method: str
    warm_start_cost: float | None = None
    generations: int = 0
    stopped_by: str = ""

    @property
    def makespans(self) -> dict[str, float]:
        """Robot id -> makespan."""
        return {p.robot: p.makespan for p in self.plans}

    def steps(self) -> dict[str, tuple[Step, ...]]:
        """Robot id -> its untimed steps, the form :func:`evaluate` takes."""
        return {p.robot: tuple(s.step for s in p.steps) for p in self.plans}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "method": self.method,
            "cost": self.cost,
            "violations": self.violations,
            "feasible": self.feasible,
            "reasons": list(self.reasons),
            "warm_start_cost": self.warm_start_cost,
            "generations": self.generations,
            "stopped_by": self.stopped_by,
            "robots": [
                {"robot": p.robot, "makespan": p.makespan, "steps": [s.to_dict() for s in p.steps]} for p in self.plans
            ],
        }

    def to_json(self, indent: int | None = 2) -> str:
        """The :meth:`to_dict` form as JSON text (``nan`` times become ``null``)."""
        return json.dumps(_nan_to_none(self.to_dict()), indent=indent)

    def __str__(self) -> str:
        state = "feasible" if self.feasible else f"INFEASIBLE ({self.violations} violation(s))"
        lines = [f"allocation ({self.method}): cost {_num(self.cost)}, {state}"]
        width = max((len(p.robot) for p in self.plans), default=0)
        for p in self.plans:
            lines.append("  " + p.robot.ljust(width) + str(p)[len(p.robot) :])
        lines += [f"  reason: {r}" for r in self.reasons]
        return "\n".join(lines)


def _nan_to_none(value: Any) -> Any:
    if isinstance(value, float) and value != value:
        return None
    if isinstance(value, dict):
        return {k: _nan_to_none(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_nan_to_none(v) for v in value]
    return value


def _reasons(compiled: Compiled, genes: np.ndarray, sim: Simulation) -> tuple[str, ...]:
    """Human-readable violations of individual 0 (the capability impossibilities first)."""
    problem = compiled.problem
    out = list(problem.infeasibility_reasons())
    caps = sorted({c for t in problem.tasks for c, _ in t.requires})
    for t, k in zip(*np.nonzero(sim.shortfall[0]), strict=True):
        out.append(f"task {problem.tasks[t].id!r} lacks {sim.shortfall[0, t, k]} robot(s) with {caps[k]!r}")
    for i, e in zip(*np.nonzero(sim.duplicate_gossip[0]), strict=True):
        out.append(f"robot {problem.robots[i].id!r}: {compiled.column_step(int(genes[0, i, e]))} repeats a gossip")
    for i, robot in enumerate(problem.robots):
        never = [e for e, col in enumerate(genes[0, i]) if col >= 0 and np.isnan(sim.start[0, i, e])]
        if never:
            out.append(
                f"robot {robot.id!r}: {len(never)} step(s) can never start (robot never informed, or robots "
                f"waiting for each other in a cycle), first {compiled.column_step(int(genes[0, i, never[0]]))}"
            )
    return tuple(out)


def build_allocation(
    problem: AllocationProblem,
    plans: Mapping[str, Sequence[Step]],
    *,
    method: str,
    warm_start_cost: float | None = None,
    generations: int = 0,
    stopped_by: str = "",
    compiled: Compiled | None = None,
) -> Allocation:
    """Schedule explicit plans and wrap them, with their times and cost, in an :class:`Allocation`.

    ``compiled`` (the problem's :func:`compile_problem`) saves recompiling it.
    """
    compiled = compiled if compiled is not None else compile_problem(problem)
    genes, returns = plans_to_genes(compiled, plans)
    sim = simulate(compiled, genes, returns, detail=True)
    robot_plans = []
    for i, robot in enumerate(problem.robots):
        timed = []
        for e, col in enumerate(genes[0, i]):
            if col < 0:
                break
            start = float(sim.start[0, i, e])
            duration = float(compiled.duration[col])
            timed.append(
                TimedStep(compiled.column_step(int(col)), float(sim.arrival[0, i, e]), start, start + duration)
            )
        if returns[0, i]:
            done = float(sim.makespan[0, i]) if sim.returned[0, i] else float("nan")
            timed.append(TimedStep(ReturnToBase(), done, done, done))
        robot_plans.append(RobotPlan(robot.id, tuple(timed), float(sim.makespan[0, i])))
    violations = int(sim.violations[0])
    return Allocation(
        plans=tuple(robot_plans),
        cost=float(sim.cost[0]),
        violations=violations,
        feasible=violations == 0,
        reasons=_reasons(compiled, genes, sim) if violations else (),
        method=method,
        warm_start_cost=warm_start_cost,
        generations=generations,
        stopped_by=stopped_by,
    )
