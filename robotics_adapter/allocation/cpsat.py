"""The exact allocation as a constraint program (OR-Tools CP-SAT), for instances past enumeration.

One route per robot, a circuit through a depot and the columns it may take (``add_circuit``; a skipped
column loops on itself, the depot's own loop is "idle"). Times are integers in ``1 / scale`` seconds:

* every arc ``x -> y`` taken by robot ``i``: ``arrive[i, y] >= end(x) + travel[i, x, y]``; from the depot
  the robot leaves its known position at ``free_at``, or -- disconnected -- the particle of the gossip
  step that informs it, when that step arrives there (and not before ``free_at``);
* a task starts once every robot assigned to it has arrived (``start[t] >= arrive[i, t]``) and ends
  ``duration`` later, and not before the tasks it comes after end (``start[t] >= start[s] + duration[s]``);
  a gossip step ends when it arrives;
* each task's capabilities are covered; a disconnected robot is gossiped at most once, and exactly once
  when it has steps of its own;
* a robot's makespan is its last end (plus the way back to base when the problem asks for it), 0 idle;
* each step, and a gossiped robot's start, comes at least one tick after what precedes it (so no cycle
  of robots waiting for, or informing, one another is feasible, even with zero travel times).

The objective, the sum of makespans, is :func:`~robotics_adapter.allocation.objective.evaluate`'s for
feasible plans, up to the rounding of times to ``1 / scale`` s; the plan found is re-scored by the
evaluator, so the reported cost is exact. ``proven`` tells whether CP-SAT proved it optimal (within its
time limit). OR-Tools is an optional dependency (``pip install "epiplan[exact]"``).

>>> from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task
>>> p = AllocationProblem(
...     [Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], particles=[(10, 0)])],
...     [Task("t1", (1, 0), {"ground": 1}), Task("t2", (9, 0), {"ground": 1})])
>>> result = solve_cpsat(p)
>>> result.allocation.cost, result.proven
(9.0, True)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.compiled import Compiled, compile_problem, plans_of, plans_to_genes
from robotics_adapter.allocation.problem import AllocationProblem
from robotics_adapter.allocation.result import Allocation, build_allocation

__all__ = ["CpSatResult", "solve_cpsat", "cpsat_available"]


def cpsat_available() -> bool:
    """Whether OR-Tools (the ``exact`` extra) is installed."""
    try:
        from ortools.sat.python import cp_model  # noqa: F401
    except ImportError:
        return False
    return True


@dataclass(frozen=True, slots=True)
class CpSatResult:
    """The best allocation found, whether it is proven optimal, and CP-SAT's lower bound (seconds)."""

    allocation: Allocation
    proven: bool
    bound: float
    wall_s: float


def _genes_of(routes: list[list[int]]) -> np.ndarray:
    width = max(1, max(len(r) for r in routes))
    genes = np.full((len(routes), width), -1, dtype=np.int64)
    for i, route in enumerate(routes):
        genes[i, : len(route)] = route
    return genes


def solve_cpsat(
    problem: AllocationProblem,
    *,
    time_limit_s: float = 10.0,
    workers: int = 1,
    scale: float = 1000.0,
    initial: Allocation | None = None,
) -> CpSatResult:
    """The optimal allocation by CP-SAT (see the module docstring).

    ``initial`` (a feasible allocation, e.g. the GA's) is given to CP-SAT as a hint, and its cost bounds
    every time variable.
    ``workers=1`` is deterministic; more workers are faster but may return another plan of equal cost.
    Raises :class:`ConfigError` when OR-Tools is missing or the team cannot cover every task.
    """
    try:
        from ortools.sat.python import cp_model
    except ImportError as exc:
        raise ConfigError('the CP-SAT exact solver needs OR-Tools: pip install "epiplan[exact]"') from exc
    reasons = problem.infeasibility_reasons()
    if reasons:
        raise ConfigError("the CP-SAT solver needs a feasible problem: " + "; ".join(reasons))
    c = compile_problem(problem)
    n, m = c.n, c.m
    ticks = lambda seconds: int(math.ceil(seconds * scale - 1e-9))  # noqa: E731
    travel = np.ceil(c.travel * scale - 1e-9).astype(np.int64)
    to_base = np.ceil(c.to_base * scale - 1e-9).astype(np.int64) if problem.return_to_base else \
        np.zeros_like(c.to_base, dtype=np.int64)
    duration = [ticks(d) for d in c.duration]
    upper_bound = initial.cost if initial is not None and initial.feasible else _crude_upper_bound(c)
    horizon = ticks(upper_bound) + ticks(float(np.max(c.free_at, initial=0.0))) + 1 + int(sum(duration))
    model = cp_model.CpModel()
    start = [model.new_int_var(0, horizon, f"start_t{t}") for t in range(m)]
    reached = {g: model.new_int_var(0, horizon, f"reach_g{g}") for g in range(m, c.n_columns)}
    makespan = [model.new_int_var(0, horizon, f"makespan_{i}") for i in range(n)]
    leave = [model.new_int_var(0, horizon, f"leave_{i}") for i in range(n)]  # when robot i sets off
    columns = [np.flatnonzero(c.allowed[i]).tolist() for i in range(n)]
    visit = {(i, x): model.new_bool_var(f"visit_{i}_{x}") for i in range(n) for x in columns[i]}
    arrive = {(i, x): model.new_int_var(0, horizon, f"arrive_{i}_{x}") for i in range(n) for x in columns[i]}
    informed = {}  # gossip column -> "some robot takes it" (at most one does)
    for g in range(m, c.n_columns):
        informed[g] = model.new_bool_var(f"informed_{g}")
        model.add(sum(visit[i, g] for i in range(n) if (i, g) in visit) == informed[g])
        for i in range(n):
            if (i, g) in visit:
                model.add(reached[g] == arrive[i, g]).only_enforce_if(visit[i, g])
    for t in range(m):
        for k, count in c.needs[t]:
            model.add(sum(visit[i, t] for i in range(n) if (i, t) in visit and c.capabilities[i, k]) >= count)
        for i in range(n):
            if (i, t) in visit:
                model.add(start[t] >= arrive[i, t]).only_enforce_if(visit[i, t])
        for s in c.predecessors[t]:
            model.add(start[t] >= start[s] + duration[s])

    def end(i: int, x: int):  # type: ignore[no-untyped-def]
        return start[x] + duration[x] if x < m else arrive[i, x]

    arcs_of: list[dict[tuple[int, int], Any]] = []
    for i in range(n):
        nodes = {x: 1 + k for k, x in enumerate(columns[i])}
        idle = model.new_bool_var(f"idle_{i}")
        arcs: dict[tuple[int, int], Any] = {(0, 0): idle}
        model.add(leave[i] >= ticks(float(c.free_at[i])))
        model.add(makespan[i] == 0).only_enforce_if(idle)
        # a disconnected robot's route starts at one "met here" node per gossip column that targets it
        met_at = {g: 1 + len(nodes) + k for k, g in enumerate(c.gossip_of[i])}
        if not c.connected[i]:
            model.add(sum(informed[g] for g in met_at) <= 1)
        for g, node in met_at.items():
            begin = arcs[0, node] = model.new_bool_var(f"met_{i}_{g}")
            arcs[node, node] = begin.negated()
            model.add_implication(begin, informed[g])
            model.add(leave[i] >= reached[g] + 1).only_enforce_if(begin)  # one tick later: no cycles
        for x, node in nodes.items():
            arcs[node, node] = visit[i, x].negated()
            # redundant, for a stronger relaxation: a visited step ends before the makespan, and is
            # reached no sooner than straight from where the robot sets off (triangle inequality)
            model.add(makespan[i] >= end(i, x) + int(to_base[i, n + x])).only_enforce_if(visit[i, x])
            if c.connected[i]:
                model.add(arrive[i, x] >= leave[i] + int(travel[i, i, x])).only_enforce_if(visit[i, x])
                first = arcs[0, node] = model.new_bool_var(f"first_{i}_{x}")
                model.add(arrive[i, x] >= leave[i] + int(travel[i, i, x])).only_enforce_if(first)
            else:
                nearest = min(int(travel[i, n + g, x]) for g in met_at)
                model.add(arrive[i, x] >= leave[i] + nearest).only_enforce_if(visit[i, x])
                for g, begin_node in met_at.items():  # from the particle where the gossip step meets it
                    first = arcs[begin_node, node] = model.new_bool_var(f"first_{i}_{g}_{x}")
                    model.add(arrive[i, x] >= leave[i] + int(travel[i, n + g, x])).only_enforce_if(first)
            last = arcs[node, 0] = model.new_bool_var(f"last_{i}_{x}")
            model.add(makespan[i] >= end(i, x) + int(to_base[i, n + x])).only_enforce_if(last)
            for y, other in nodes.items():
                if y != x:
                    arc = arcs[node, other] = model.new_bool_var(f"arc_{i}_{x}_{y}")
                    model.add(arrive[i, y] >= end(i, x) + int(travel[i, n + x, y]) + 1).only_enforce_if(arc)
        model.add_circuit([(a, b, lit) for (a, b), lit in arcs.items()])
        # redundant, the bound that makes the relaxation useful: a robot that works finishes no sooner
        # than its start plus its route's travel, ticks and task durations (waiting only adds)
        work = sum(_arc_ticks(i, a, b, nodes, met_at, columns[i], c, travel, to_base) * lit
                   for (a, b), lit in arcs.items() if a != b) + \
            sum(duration[x] * visit[i, x] for x in columns[i] if x < m)
        if c.connected[i]:
            model.add(makespan[i] >= ticks(float(c.free_at[i])) * idle.negated() + work)
        else:
            model.add(makespan[i] >= leave[i] + work).only_enforce_if(idle.negated())
        arcs_of.append(arcs)
    model.add(sum(makespan) <= ticks(upper_bound) + 2 * len(visit) + n)  # no better than the bound given: pruned
    if initial is not None and initial.feasible:
        _hint(model, c, initial, columns, visit, arcs_of)
    model.minimize(sum(makespan))
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = float(time_limit_s)
    solver.parameters.num_workers = int(workers)
    solver.parameters.random_seed = 0
    solver.parameters.linearization_level = 2
    status = solver.solve(model)
    if status not in (cp_model.OPTIMAL, cp_model.FEASIBLE):
        raise ConfigError(f"CP-SAT found no allocation within {time_limit_s} s (status {solver.status_name(status)})")
    routes = [_route(solver, arcs_of[i], columns[i]) for i in range(n)]
    allocation = build_allocation(problem, plans_of(c, _genes_of(routes)), method="cp-sat",
                                  stopped_by="optimal" if status == cp_model.OPTIMAL else "time limit",
                                  compiled=c)
    return CpSatResult(allocation, status == cp_model.OPTIMAL, solver.best_objective_bound / scale,
                       solver.wall_time)


def _arc_ticks(i: int, a: int, b: int, nodes: dict[int, int], met_at: dict[int, int], columns: list[int],
               c: Compiled, travel: np.ndarray, to_base: np.ndarray) -> int:
    """The least time, in ticks, that robot ``i``'s route arc from node ``a`` to node ``b`` adds."""
    n = c.n
    column = {node: x for x, node in nodes.items()}
    particle = {node: g for g, node in met_at.items()}
    if a == 0:
        return 0 if b in particle else int(travel[i, i, column[b]])
    if b == 0:
        return int(to_base[i, n + column[a]])
    if a in particle:
        return int(travel[i, n + particle[a], column[b]])
    return int(travel[i, n + column[a], column[b]]) + 1


def _hint(model, c: Compiled, start: Allocation, columns, visit, arcs_of) -> None:  # type: ignore[no-untyped-def]
    """Hint CP-SAT with a known plan: the columns each robot takes and the arcs of its route."""
    genes, _ = plans_to_genes(c, start.steps())
    informer = {int(c.target[x]): x for row in genes[0] for x in row if x >= c.m}
    for i, row in enumerate(genes[0]):
        steps = [int(x) for x in row if x >= 0]
        nodes = {x: 1 + k for k, x in enumerate(columns[i])}
        met = {g: 1 + len(nodes) + k for k, g in enumerate(c.gossip_of[i])}
        for x in columns[i]:
            model.add_hint(visit[i, x], x in steps)
        path = [0] + ([met[informer[i]]] if steps and i in informer and not c.connected[i] else [])
        path += [nodes[x] for x in steps] + [0]
        taken = set(zip(path[:-1], path[1:], strict=True)) if steps else {(0, 0)}
        for arc, literal in arcs_of[i].items():
            if arc[0] != arc[1] or arc == (0, 0):
                model.add_hint(literal, arc in taken)


def _route(solver: Any, arcs: dict[tuple[int, int], Any], columns: list[int]) -> list[int]:
    """The columns of one robot's circuit, in order from the depot."""
    following = {a: b for (a, b), lit in arcs.items() if a != b and solver.boolean_value(lit)}
    route, node = [], following.get(0, 0)
    while node != 0:
        if node <= len(columns):  # (the nodes after the columns are where a gossip step meets the robot)
            route.append(columns[node - 1])
        node = following[node]
    return route


def _crude_upper_bound(c: Compiled) -> float:
    """A time no sensible schedule exceeds: everything done one after the other by the slowest robot,
    from the latest free time, per robot."""
    longest = float(np.max(c.travel)) if c.travel.size else 0.0
    per_robot = float(np.max(c.free_at, initial=0.0)) + (c.n_columns + 1) * longest + float(np.sum(c.duration))
    back = float(np.max(c.to_base)) if c.to_base.size else 0.0
    return c.n * (per_robot + back) + 1.0
