"""Precedence between tasks: validation, the evaluator against the reference, and every solver against a
brute-force schedule on small random problems."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import ConfigError
from robotics_adapter.allocation import (
    AllocationProblem,
    PerformTask,
    Robot,
    Task,
    allocate,
    allocate_paper_ga,
    evaluate,
    random_problem,
    solve_exact,
)
from robotics_adapter.allocation.branch_bound import solve_branch_bound
from robotics_adapter.allocation.compiled import compile_problem, plans_of
from robotics_adapter.allocation.cpsat import cpsat_available, solve_cpsat
from robotics_adapter.allocation.objective import simulate
from robotics_adapter.allocation.warmstart import feasible_solution
from tests.allocation.alloc_strategies import plans, problems, reference, with_precedence

TEAM = [Robot("a", ["ground"], position=(0, 0)), Robot("b", ["ground"], position=(10, 0))]
OPEN = Task("open", (1, 0), {"ground": 1}, duration=5)
LIFT = Task("lift", (9, 0), {"ground": 1}, after=["open"])


def test_a_task_waits_at_its_place_for_the_tasks_it_comes_after():
    problem = AllocationProblem(TEAM, [OPEN, LIFT])
    # a does open 1..6; b reaches lift at 1 and starts it at 6: 6 + 6
    assert evaluate(problem, {"a": [PerformTask("open")], "b": [PerformTask("lift")]}) == 12
    # one robot doing lift before open waits forever: both steps never start
    assert evaluate(problem, {"a": [PerformTask("lift"), PerformTask("open")]}) == 2 * problem.penalty
    found = solve_exact(problem)
    assert found.cost == 12 and found.plans[1].steps[0].start == 6


@pytest.mark.parametrize(("tasks", "message"), [
    ([Task("lift", (9, 0), {"ground": 1}, after=["door"])], "task 'lift': after names unknown task 'door'"),
    ([Task("x", (1, 0), {"ground": 1}, after=["y"]), Task("y", (2, 0), {"ground": 1}, after=["x"])],
     "tasks wait for one another in a cycle: x after y after x"),
])
def test_bad_precedence_is_refused(tasks, message):
    with pytest.raises(ConfigError, match=f"^{message}$"):
        AllocationProblem(TEAM, tasks)


def test_a_task_cannot_come_after_itself():
    with pytest.raises(ConfigError, match="^task 'x': a task cannot come after itself$"):
        Task("x", (1, 0), {"ground": 1}, after=["x"])


@given(st.data())
def test_evaluate_agrees_with_the_reference_with_precedence(data):
    problem = data.draw(problems().flatmap(with_precedence))
    chosen = data.draw(plans(problem))
    assert evaluate(problem, chosen) == pytest.approx(reference(problem, chosen)[0])


def _ordered(seed: int) -> AllocationProblem:
    """A small connected problem whose task ``k`` comes after each earlier task with probability 1/2."""
    rng = np.random.default_rng(seed)
    base = random_problem(seed, 2 + seed % 2, 2 + (seed % 4 == 3), disconnected=0.0,
                          return_to_base=seed % 3 == 0)
    tasks = [Task(t.id, t.position, dict(t.requires), duration=t.duration,
                  after=[s.id for s in base.tasks[:k] if rng.random() < 0.5]) for k, t in enumerate(base.tasks)]
    return AllocationProblem(base.robots, tasks, base=base.base, return_to_base=base.return_to_base)


def brute_force(problem: AllocationProblem) -> float:
    """The least cost over every crew (any set of robots) for every task and every order of each robot's tasks
    (every such plan is scored, a few thousand rows per :func:`simulate` call)."""
    c = compile_problem(problem)
    subsets = [s for k in range(1, c.n + 1) for s in itertools.combinations(range(c.n), k)]
    rows = []
    for crews in itertools.product(subsets, repeat=c.m):
        steps = [[t for t in range(c.m) if i in crews[t]] for i in range(c.n)]
        for order in itertools.product(*(itertools.permutations(s) for s in steps)):
            rows.append([list(o) + [-1] * (c.m - len(o)) for o in order])
    genes = np.array(rows, dtype=np.int64)
    returns = np.full(genes.shape[:2], problem.return_to_base) & (genes >= 0).any(axis=2)
    return min(float(simulate(c, genes[k:k + 4096], returns[k:k + 4096]).cost.min())
               for k in range(0, len(genes), 4096))


@pytest.mark.parametrize("seed", range(50))
def test_solvers_against_brute_force(seed):
    problem = _ordered(seed)
    best = brute_force(problem)
    assert best < problem.penalty
    assert solve_exact(problem).cost == pytest.approx(best)
    ga = allocate(problem, seed=seed)
    for found in (ga, allocate_paper_ga(problem, seed=seed)):
        assert found.feasible and found.cost >= best - 1e-9
        assert reference(problem, found.steps()) == (pytest.approx(found.cost), 0)
    # the branch and bound from the GA's plan, as solve_exact starts it (which runs the GA again: a few seeds)
    searched = solve_branch_bound(problem, initial=ga)
    assert searched.proven and searched.allocation.cost == pytest.approx(best)
    if seed % 10 == 0:
        assert solve_exact(problem, method="branch-and-bound").cost == pytest.approx(best)
    if cpsat_available() and seed % 5 == 0:
        assert solve_cpsat(problem).allocation.cost == pytest.approx(best, abs=1e-2)


@pytest.mark.parametrize("seed", range(20))
def test_algorithm_1_respects_precedence(seed):
    problem = _ordered(seed)
    c = compile_problem(problem)
    for draw in range(5):
        rows = feasible_solution(c, np.random.default_rng([seed, draw]))
        genes = np.full((c.n, c.m + c.n_columns), -1, dtype=np.int64)
        for i, row in enumerate(rows):
            genes[i, : len(row)] = row
        assert evaluate(problem, plans_of(c, genes)) < problem.penalty
