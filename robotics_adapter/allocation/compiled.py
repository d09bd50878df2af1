"""A problem compiled to arrays: step columns, travel-time tensors, alleles, and plan/gene conversion.

Columns are every step a robot can take: the ``m`` discovered tasks first, then one gossip column per
(disconnected robot ``j``, particle ``b``). Locations are the robots' start slots ``0..n-1`` followed by one
slot per column (``n + c``: the task's position, or particle ``b`` of robot ``j``). A gene array has shape
``(..., n, T)``: gene ``[i, e]`` is robot ``i``'s ``e``-th step (a column), ``-1`` after its last step.

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("a", ["aerial"], position=(0, 0)), Robot("g", ["ground"], particles=[(3, 4), (0, 4)])],
...     [Task("t", (3, 0), {"ground": 1})])
>>> c = compile_problem(p)
>>> c.n, c.m, c.n_columns, c.column_step(1)
(2, 1, 3, Gossip(robot='g', particle=0))
>>> float(c.travel[0, 0, 1])  # robot a from its start to particle 0 of g
5.0
>>> float(c.travel[0, 0, 2])  # ... to particle 1, searching particle 0 first: 5 + 3
8.0
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.problem import (
    AllocationProblem,
    Gossip,
    PerformTask,
    ReturnToBase,
    Step,
)

__all__ = ["Compiled", "compile_problem", "plans_of", "plans_to_genes"]


@dataclass(frozen=True, slots=True, eq=False)
class Compiled:
    """Array form of an :class:`AllocationProblem` (see the module docstring for the layout)."""

    problem: AllocationProblem
    n: int
    m: int
    n_columns: int
    capabilities: np.ndarray  # (n, K) bool: robot has capability k
    requires: np.ndarray  # (m, K) int: robots of capability k a task needs
    duration: np.ndarray  # (C,) float: task duration, 0 for gossip columns
    target: np.ndarray  # (C,) int: gossiped robot of a column, -1 for tasks
    particle: np.ndarray  # (C,) int: particle index of a gossip column, -1 for tasks
    connected: np.ndarray  # (n,) bool
    free_at: np.ndarray  # (n,) float
    travel: np.ndarray  # (n, n + C, C) float: robot i from location l through column c's search path
    to_base: np.ndarray  # (n, n + C) float: robot i from location l to the base
    alleles: np.ndarray  # (n, A) int: the genes robot i may take, padded with -1
    n_alleles: np.ndarray  # (n,) int
    allowed: np.ndarray  # (n, C) bool: the same as a mask (robot i may take column c)
    needs: tuple[tuple[tuple[int, int], ...], ...]  # per task: (capability index, count) pairs
    capability_sets: tuple[frozenset[int], ...]  # per robot: its capability indices
    gossip_of: tuple[tuple[int, ...], ...]  # per robot: its gossip columns, in particle order
    after: np.ndarray  # (m, m) bool: task t comes after task s (``after[t, s]``)
    predecessors: tuple[tuple[int, ...], ...]  # per task: the tasks it comes after

    @property
    def ordered(self) -> bool:
        """Whether some task must wait for another (the problem has precedence)."""
        return bool(self.after.any())

    def column_step(self, column: int) -> Step:
        """The plan step a column stands for."""
        if column < self.m:
            return PerformTask(self.problem.tasks[column].id)
        j = int(self.target[column])
        return Gossip(self.problem.robots[j].id, int(self.particle[column]))

    def gossip_columns(self, robot: int) -> tuple[int, ...]:
        """The gossip columns targeting robot ``robot`` (one per particle, in particle order)."""
        return self.gossip_of[robot]


def _travel_matrices(
    problem: AllocationProblem, points: np.ndarray, entries: list[int], pairs: list[tuple[int, int]]
) -> np.ndarray:
    """``(n, P, P)`` travel times between points, per robot; validated finite and non-negative.

    A custom ``travel_time`` is only called, for robot ``i``, from its own start (point ``i``) to the
    ``entries`` and for the (from, to) ``pairs``; the other entries stay 0 and are never read.
    """
    robots = problem.robots
    if problem.travel_time is None:
        dist = np.linalg.norm(points[:, None, :] - points[None, :, :], axis=2)
        speeds = np.array([r.speed for r in robots])
        return dist[None, :, :] / speeds[:, None, None]
    tuples = [tuple(float(v) for v in p) for p in points]
    out = np.zeros((len(robots), len(tuples), len(tuples)))
    for i, robot in enumerate(robots):
        for a, b in [(i, e) for e in entries] + pairs:
            out[i, a, b] = problem.travel_time(robot, tuples[a], tuples[b])
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise ConfigError("travel_time must return finite, non-negative times for every pair of points")
    return out


def compile_problem(problem: AllocationProblem) -> Compiled:
    """Build the arrays every allocator and the evaluator share."""
    robots, tasks = problem.robots, problem.tasks
    n, m = len(robots), len(tasks)
    caps = sorted({c for t in tasks for c, _ in t.requires})
    cap_index = {c: k for k, c in enumerate(caps)}
    capabilities = np.array([[c in r.capabilities for c in caps] for r in robots], dtype=bool).reshape(n, len(caps))
    requires = np.zeros((m, len(caps)), dtype=np.int64)
    for t, task in enumerate(tasks):
        for cap, count in task.requires:
            requires[t, cap_index[cap]] = count
    gossip = [(j, b) for j, r in enumerate(robots) for b in range(len(r.particles))]
    n_columns = m + len(gossip)
    target = np.array([-1] * m + [j for j, _ in gossip], dtype=np.int64)
    particle = np.array([-1] * m + [b for _, b in gossip], dtype=np.int64)
    duration = np.array([t.duration for t in tasks] + [0.0] * len(gossip))

    # Points: robot starts (connected only; a placeholder for the others), tasks, particles, base.
    dim = len(problem.base)
    starts = [r.position if r.position is not None else problem.base for r in robots]
    column_points = [t.position for t in tasks] + [robots[j].particles[b] for j, b in gossip]
    points = np.array([*starts, *column_points, problem.base], dtype=float).reshape(-1, dim)
    base_pt = len(points) - 1
    entries = [n + c for c in range(n_columns) if c < m or particle[c] == 0] + [base_pt]
    legs = [(n + c - 1, n + c) for c in range(m, n_columns) if particle[c] > 0]
    tt = _travel_matrices(problem, points, entries, [(n + c, e) for c in range(n_columns) for e in entries] + legs)
    # Search path cost of a gossip column (j, b) after reaching particle 0: legs 0->1->...->b.
    search = np.zeros((n, n_columns))
    for c in range(m, n_columns):
        b = int(particle[c])
        first = c - b
        for q in range(b):
            search[:, c] += tt[:, n + first + q, n + first + q + 1]
    entry = np.array([c if c < m else c - int(particle[c]) for c in range(n_columns)], dtype=np.int64)
    travel = tt[:, : n + n_columns, n + entry] + search[:, None, :]
    to_base = tt[:, : n + n_columns, base_pt]

    after = np.zeros((m, m), dtype=bool)
    for t, task in enumerate(tasks):
        after[t, [problem.task_index(b) for b in task.after]] = True
    useful = [
        [c for c in range(m) if capabilities[i][requires[c] > 0].any()]
        + [c for c in range(m, n_columns) if target[c] != i]
        for i in range(n)
    ]
    width = 2 + max(len(u) for u in useful)  # always room for one allowed column, -1 when there is none
    alleles = np.full((n, width), -1, dtype=np.int64)
    allowed = np.zeros((n, n_columns), dtype=bool)
    for i, u in enumerate(useful):
        alleles[i, 1 : 1 + len(u)] = u
        allowed[i, u] = True
    return Compiled(
        problem=problem,
        n=n,
        m=m,
        n_columns=n_columns,
        capabilities=capabilities,
        requires=requires,
        duration=duration,
        target=target,
        particle=particle,
        connected=np.array([r.connected for r in robots], dtype=bool),
        free_at=np.array([r.free_at for r in robots]),
        travel=travel,
        to_base=to_base,
        alleles=alleles,
        n_alleles=np.array([1 + len(u) for u in useful], dtype=np.int64),
        allowed=allowed,
        needs=tuple(tuple((int(k), int(v)) for k, v in enumerate(row) if v > 0) for row in requires),
        capability_sets=tuple(frozenset(int(k) for k in np.flatnonzero(row)) for row in capabilities),
        gossip_of=tuple(tuple(int(c) for c in np.flatnonzero(target == j)) for j in range(n)),
        after=after,
        predecessors=tuple(tuple(int(s) for s in np.flatnonzero(row)) for row in after),
    )


def plans_of(compiled: Compiled, genes: np.ndarray) -> dict[str, list[Step]]:
    """Canonical genes ``(n, T)`` of one individual -> robot id -> ordered steps (plus the return leg when
    the problem asks for it)."""
    problem = compiled.problem
    plans: dict[str, list[Step]] = {}
    for i, robot in enumerate(problem.robots):
        steps: list[Step] = [compiled.column_step(int(c)) for c in genes[i] if c >= 0]
        if steps and problem.return_to_base:
            steps.append(ReturnToBase())
        plans[robot.id] = steps
    return plans


def plans_to_genes(compiled: Compiled, plans: Mapping[str, Sequence[Step]]) -> tuple[np.ndarray, np.ndarray]:
    """Turn user plans into one canonical individual ``(1, n, T)`` and its return-to-base flags ``(1, n)``.

    Robots absent from ``plans`` do nothing. Structural mistakes (unknown ids, a repeated step, a gossip to a
    connected robot or to oneself, a particle out of range, ``ReturnToBase`` before the last step) raise
    :class:`ConfigError`; violated constraints are left to the evaluator.
    """
    problem = compiled.problem
    rows: list[list[int]] = [[] for _ in range(compiled.n)]
    ret = np.zeros((1, compiled.n), dtype=bool)
    for robot_id, steps in plans.items():
        i = problem.robot_index(robot_id)
        steps = list(steps)
        for pos, step in enumerate(steps):
            match step:
                case PerformTask(task=task_id):
                    column = problem.task_index(task_id)
                case Gossip(robot=target_id, particle=b):
                    j = problem.robot_index(target_id)
                    columns = compiled.gossip_columns(j)
                    if j == i or not columns:
                        raise ConfigError(f"robot {robot_id!r} cannot gossip {target_id!r} (self or connected)")
                    if not (isinstance(b, int | np.integer) and not isinstance(b, bool) and 0 <= b < len(columns)):
                        raise ConfigError(f"robot {target_id!r} has no particle {b!r}")
                    column = columns[int(b)]
                case ReturnToBase():
                    if pos != len(steps) - 1:
                        raise ConfigError(f"robot {robot_id!r}: ReturnToBase must be the last step")
                    ret[0, i] = True
                    continue
                case _:
                    raise ConfigError(f"robot {robot_id!r}: unknown plan step {step!r}")
            if column in rows[i]:
                raise ConfigError(f"robot {robot_id!r} repeats the step {step}")
            rows[i].append(column)
    width = max(1, max(len(r) for r in rows))
    genes = np.full((1, compiled.n, width), -1, dtype=np.int64)
    for i, row in enumerate(rows):
        genes[0, i, : len(row)] = row
    return genes, ret
