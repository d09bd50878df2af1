"""Arrival times, makespans and the penalised objective, vectorised over a population of plans.

The objective is the paper's ``val = sum_i makespan(b_i) + V``: the sum over robots of the time each one
finishes its last step (0 for a robot with nothing to do) plus ``penalty`` per violated constraint.

Timing rules. A robot starts at its ``free_at`` from its known position; a disconnected robot starts when
it is gossiped (not before its ``free_at``) from the particle where it is met. A robot's next step starts
when its previous one ends. A task starts when the last of its assigned robots arrives; every assigned
robot stays until it ends; a task that comes after others (``Task.after``) starts no earlier than the
last of them ends, its crew waiting at its place. A gossip step travels through the target's particles
``0, 1, ..., b`` and ends on arrival at particle ``b``. ``ReturnToBase`` travels to the base.

Violations (each adds ``penalty``): a robot-capability a task lacks (counting every required capability an
assigned robot has, as in the paper's integer program); a step that can never start (its robot is never
informed, robots wait for one another in a cycle, or a task waits for one that is never done or that
comes later in the same robot's order); a robot gossiped again after its first gossip step
(the first in robot order, then plan order, is the one that informs it).

>>> from robotics_adapter.allocation.problem import AllocationProblem, PerformTask, Robot, Task
>>> p = AllocationProblem(
...     [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], position=(0, 6))],
...     [Task("door", (0, 3), {"aerial": 1, "ground": 1}, duration=2)])
>>> evaluate(p, {"uav": [PerformTask("door")], "ugv": [PerformTask("door")]})
10.0
>>> evaluate(p, {"uav": [PerformTask("door")]})  # the UGV is missing: one violation
1000005.0
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from robotics_adapter.allocation.compiled import Compiled, compile_problem, plans_to_genes
from robotics_adapter.allocation.problem import AllocationProblem, Step

__all__ = ["Simulation", "simulate", "evaluate"]


@dataclass(frozen=True, slots=True, eq=False)
class Simulation:
    """What :func:`simulate` computes for ``P`` individuals (times are ``nan`` for steps never started)."""

    cost: np.ndarray  # (P,)
    violations: np.ndarray  # (P,) int
    makespan: np.ndarray  # (P, n)
    shortfall: np.ndarray  # (P, m, K) int: missing robots per task and capability
    duplicate_gossip: np.ndarray  # (P, n, T) bool: gossip steps that inform nobody
    arrival: np.ndarray  # (P, n, T) (a read-only view of nan unless ``detail``)
    start: np.ndarray  # (P, n, T) (idem)
    returned: np.ndarray  # (P, n) bool: the return-to-base step was made


def simulate(compiled: Compiled, genes: np.ndarray, returns: np.ndarray, *, detail: bool = False) -> Simulation:
    """Schedule genes ``(P, n, T)`` (each row: distinct columns in order, then ``-1``) with return flags ``(P, n)``.

    The schedule is built in rounds: each round every robot whose next step can start (its robot informed;
    for a task, every assigned robot has reached it in its own order and the tasks it comes after are
    done) resolves it. Steps left when no
    round makes progress can never start. ``detail`` also records every step's arrival and start (else
    those arrays are ``nan``). Individuals and robots are flattened to one axis for speed.
    """
    c = compiled
    pop, n, t = genes.shape
    m, size = c.m, pop * n
    keys = pop * (m + 1)  # one slot per (individual, task), plus one for "not at a task"
    sp, si, se = np.nonzero(genes >= 0)
    col = genes[sp, si, se]
    at_task = col < m
    task_key = sp[at_task] * (m + 1) + col[at_task]
    need = np.bincount(task_key, minlength=keys)
    need[m :: m + 1] = -1
    crew = si[at_task]
    have = np.zeros((keys, c.requires.shape[1]))
    for k in range(c.requires.shape[1]):
        have[:, k] = np.bincount(task_key, weights=c.capabilities[crew, k], minlength=keys)
    have = have.reshape(pop, m + 1, -1)[:, :m]
    shortfall = np.maximum(c.requires[None] - have, 0).astype(np.int64)

    step = (sp * n + si) * t + se  # flat index of every step
    told_step, told_key = step[~at_task], sp[~at_task] * n + c.target[col[~at_task]]
    first = np.full(pop * n, pop * n * t)  # per (individual, target robot): flat index of its informing step
    np.minimum.at(first, told_key, told_step)
    informs = np.zeros(pop * n * t + 1, dtype=bool)
    informs[first] = True
    duplicate = np.zeros(pop * n * t, dtype=bool)
    duplicate[told_step[~informs[told_step]]] = True
    duplicate = duplicate.reshape(pop, n, t)

    flat = np.full((pop, n, t + 1), -1, dtype=np.int64)  # a -1 after every row
    flat[:, :, :t] = genes
    flat = flat.ravel()
    lengths = np.bincount(sp * n + si, minlength=size)
    robot = np.tile(np.arange(n), pop)
    member = np.repeat(np.arange(pop), n)
    row_start = np.arange(size) * (t + 1)
    not_at_task = member * (m + 1) + m
    travel = c.travel.ravel()
    travel_row = robot * ((n + c.n_columns) * c.n_columns)
    ptr = np.zeros(size, dtype=np.int64)
    informed = np.tile(c.connected, pop)
    clock = np.tile(c.free_at, pop)
    loc = robot.copy()
    arrival_at = np.full(size * t if detail else 0, np.nan)
    start_at = np.full(size * t if detail else 0, np.nan)
    ordered = c.ordered
    task_end = np.full((pop, m), np.inf)  # when each task ended (inf: not yet); read only with precedence
    while True:
        cur = flat[row_start + ptr]
        active = (cur >= 0) & informed
        on_task = active & (cur < m)
        key = np.where(on_task, not_at_task - m + cur, not_at_task)
        present = np.bincount(key, minlength=keys)
        ready = active & (~on_task | (present[key] == need[key]))
        if ordered:  # a task whose predecessors are not all done waits
            waiting = (c.after[None] & np.isinf(task_end)[:, None, :]).any(axis=2)  # (P, m)
            ready &= ~on_task | ~waiting[member, np.where(on_task, cur, 0)]
        r = np.flatnonzero(ready)
        if not r.size:
            break
        col, rkey = cur[r], key[r]
        arrive = clock[r] + travel[travel_row[r] + loc[r] * c.n_columns + col]
        latest = np.full(keys, -np.inf)
        np.maximum.at(latest, rkey, arrive)
        start = np.where(col < m, latest[rkey], arrive)
        if ordered:
            on = col < m
            before = np.where(c.after[None], task_end[:, None, :], -np.inf).max(axis=2)  # (P, m) last end
            start = np.where(on, np.maximum(start, before[member[r], np.where(on, col, 0)]), start)
            task_end[member[r[on]], col[on]] = start[on] + c.duration[col[on]]
        if detail:
            done = r * t + ptr[r]
            arrival_at[done], start_at[done] = arrive, start
        tell = informs[(r * t + ptr[r])]
        clock[r] = start + c.duration[col]
        loc[r] = n + col
        ptr[r] += 1
        if tell.any():
            g = r[tell]
            j = c.target[col[tell]]
            told = member[g] * n + j
            informed[told] = True
            clock[told] = np.maximum(c.free_at[j], arrive[tell])
            loc[told] = n + col[tell]
    last_end = np.where(ptr > 0, clock, 0.0)

    finished = (ptr >= lengths) & informed
    back = returns.ravel() & finished
    makespan = np.where(back, clock + c.to_base[robot, loc], last_end).reshape(pop, n)
    stuck = (lengths - ptr).reshape(pop, n).sum(axis=1) + (returns.ravel() & ~finished).reshape(pop, n).sum(axis=1)
    violations = shortfall.sum(axis=(1, 2)) + stuck + duplicate.sum(axis=(1, 2))
    cost = makespan.sum(axis=1) + c.problem.penalty * violations
    return Simulation(
        cost,
        violations,
        makespan,
        shortfall,
        duplicate,
        arrival_at.reshape(pop, n, t) if detail else np.broadcast_to(np.nan, (pop, n, t)),
        start_at.reshape(pop, n, t) if detail else np.broadcast_to(np.nan, (pop, n, t)),
        back.reshape(pop, n),
    )


def evaluate(problem: AllocationProblem, plans: Mapping[str, Sequence[Step]]) -> float:
    """The penalised objective of explicit plans (robot id -> ordered steps; absent robots do nothing).

    Raises :class:`del_core.errors.ConfigError` for plans that name unknown robots, tasks or particles.
    """
    compiled = compile_problem(problem)
    genes, returns = plans_to_genes(compiled, plans)
    return float(simulate(compiled, genes, returns).cost[0])
