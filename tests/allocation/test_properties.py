"""Properties on random problems, checked against the independent reference evaluator."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robotics_adapter.allocation import allocate, as_generator, evaluate, solve_exact
from robotics_adapter.allocation.compiled import compile_problem
from robotics_adapter.allocation.warmstart import feasible_solution
from tests.allocation.alloc_strategies import plans, problems, reference

seeds = st.integers(0, 2**32 - 1)


@given(st.data())
def test_evaluate_agrees_with_the_reference_on_arbitrary_plans(data):
    problem = data.draw(problems())
    chosen = data.draw(plans(problem))
    cost, _ = reference(problem, chosen)
    assert evaluate(problem, chosen) == pytest.approx(cost)


@given(problems(), seeds)
def test_allocation_is_feasible_when_possible_scored_right_the_same_for_a_seed_and_never_beats_the_exact(
        problem, seed):
    a = allocate(problem, seed=seed)
    assert allocate(problem, seed=seed).to_json() == a.to_json()  # (nan-safe)
    cost, violations = reference(problem, a.steps())
    assert a.cost == pytest.approx(cost) and a.violations == violations
    assert a.feasible == (not problem.infeasibility_reasons())
    assert bool(a.reasons) == (not a.feasible)
    assert a.cost <= a.warm_start_cost
    assert sum(a.makespans.values()) == pytest.approx(a.cost - problem.penalty * a.violations)
    if len(problem.robots) <= 3 and len(problem.tasks) <= 3:  # small enough to enumerate: the optimum
        exact = solve_exact(problem)
        assert exact.cost == pytest.approx(reference(problem, exact.steps())[0])
        assert exact.feasible == (not problem.infeasibility_reasons())
        assert exact.cost <= a.cost + 1e-9 * max(1.0, exact.cost)


@given(problems(feasible=True), seeds)
def test_algorithm_1_always_builds_feasible_plans(problem, seed):
    compiled, rng = compile_problem(problem), as_generator(seed)
    for _ in range(3):
        columns = feasible_solution(compiled, rng)
        steps = {r.id: [compiled.column_step(c) for c in cols] for r, cols in zip(problem.robots, columns, strict=True)}
        assert reference(problem, steps)[1] == 0
