"""The exact branch and bound, its beam search and the minimal covers they share."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from del_core.errors import ConfigError
from robotics_adapter.allocation import AllocationProblem, GAConfig, Robot, Task, allocate, solve_exact
from robotics_adapter.allocation.branch_bound import beam_schedule, solve_branch_bound
from robotics_adapter.allocation.compiled import compile_problem, plans_of
from robotics_adapter.allocation.covers import minimal_covers
from robotics_adapter.allocation.instances import mission_problem
from robotics_adapter.allocation.objective import evaluate
from tests.allocation.alloc_strategies import problems, reference
from tests.allocation.test_search import OPTIMUM, regression_problem

# Algorithm 1's warm start alone: a poor first incumbent, so the search itself must find the optimum
POOR = GAConfig(population=2, elite=0, generations=0, local_search=False, restarts=0, beam=0)


@settings(max_examples=80, deadline=None)
@given(problems(max_robots=3, max_tasks=4, feasible=True))
def test_branch_and_bound_agrees_with_enumeration(problem):
    enumerated = solve_exact(problem, method="enumerate")
    searched = solve_branch_bound(problem, initial=allocate(problem, seed=0, config=POOR))
    assert searched.proven
    assert searched.allocation.cost == pytest.approx(enumerated.cost, abs=1e-9)
    assert searched.allocation.cost == pytest.approx(reference(problem, searched.allocation.steps())[0])


@settings(max_examples=40, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 4), st.integers(2, 5), st.booleans())
def test_branch_and_bound_agrees_with_enumeration_on_mission_shaped_problems(seed, n, m, home):
    problem = mission_problem(seed, n, m, return_to_base=home)
    try:
        enumerated = solve_exact(problem, method="enumerate", max_candidates=3_000_000)
    except ConfigError:  # too many plans to enumerate in a test (a few 4 x 5 problems with gossip)
        assume(False)
    searched = solve_branch_bound(problem, initial=allocate(problem, seed=0, config=POOR))
    assert searched.proven and searched.allocation.cost == pytest.approx(enumerated.cost, abs=1e-9)


def test_branch_and_bound_proves_the_regression_optimum_from_a_poor_start():
    poor = allocate(regression_problem(), seed=0, config=POOR)
    assert poor.cost > OPTIMUM + 10
    result = solve_branch_bound(regression_problem(), initial=poor)
    assert result.proven and result.bound == pytest.approx(OPTIMUM)
    assert result.allocation.cost == pytest.approx(OPTIMUM)
    assert solve_exact(regression_problem(), method="branch-and-bound").cost == pytest.approx(OPTIMUM)


def test_a_time_limit_returns_the_best_plan_and_a_lower_bound():
    problem = mission_problem(7, 5, 8)
    start = allocate(problem, seed=0, config=POOR)
    stopped = solve_branch_bound(problem, initial=start, time_limit_s=0.0)
    assert not stopped.proven and stopped.allocation.cost == start.cost
    assert stopped.bound <= start.cost
    with pytest.raises(ConfigError, match="did not prove the optimum"):
        solve_exact(problem, method="branch-and-bound", time_limit_s=0.0)


def test_infeasible_problems_are_refused():
    infeasible = AllocationProblem([Robot("a", ["aerial"], position=(0, 0))], [Task("t", (1, 1), {"ground": 1})])
    with pytest.raises(ConfigError, match="feasible"):
        solve_branch_bound(infeasible)
    genes, cost = beam_schedule(compile_problem(infeasible))
    assert cost == np.inf and (genes < 0).all()


@settings(max_examples=60, deadline=None)
@given(problems(max_robots=4, max_tasks=5, feasible=True), st.sampled_from([1, 4, 64]))
def test_the_beam_returns_a_plan_scored_as_the_evaluator_scores_it(problem, width):
    compiled = compile_problem(problem)
    genes, cost = beam_schedule(compiled, width)
    plans = plans_of(compiled, genes)
    assert cost == pytest.approx(evaluate(problem, plans))
    assert cost >= solve_exact(problem).cost - 1e-9  # (a plan, so never below the optimum)


def test_the_beam_warm_start_only_helps_and_is_off_in_the_papers_ga():
    problem = mission_problem(3, 5, 8)
    compiled = compile_problem(problem)
    _, beam_cost = beam_schedule(compiled, GAConfig().beam)
    assert allocate(problem, seed=0).cost <= beam_cost + 1e-9  # the beam's plan is in the first population
    with pytest.raises(ConfigError, match="beam"):
        GAConfig(beam=-1)


def _covers_by_brute_force(compiled, task):
    """Every subset of the team, kept when its shortfall is least and no member can be dropped."""
    need = compiled.requires[task]

    def shortfall(robots):
        return int(np.clip(need - compiled.capabilities[list(robots)].sum(axis=0), 0, None).sum())

    subsets = [s for size in range(compiled.n + 1) for s in itertools.combinations(range(compiled.n), size)]
    least = min(shortfall(s) for s in subsets)
    return sorted(s for s in subsets if shortfall(s) == least
                  and not any(shortfall(tuple(r for r in s if r != x)) == least for x in s))


@settings(max_examples=80, deadline=None)
@given(problems(max_robots=5, max_tasks=3))
def test_minimal_covers_are_exactly_the_brute_force_ones(problem):
    compiled = compile_problem(problem)
    for task in range(compiled.m):
        assert sorted(minimal_covers(compiled, task)) == _covers_by_brute_force(compiled, task)


def test_problems_past_the_bit_masks_are_refused_by_the_search_and_skipped_by_the_beam():
    problem = mission_problem(1, 64, 3)
    with pytest.raises(ConfigError, match="at most 62 robots"):
        solve_branch_bound(problem, initial=allocate(problem, seed=0, config=POOR))
    assert beam_schedule(compile_problem(problem))[1] == np.inf
    assert allocate(problem, seed=0).feasible  # the GA alone, as before
