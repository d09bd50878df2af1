"""The allocator's search: local-search moves, the memetic GA on a hard known case, the CP-SAT model."""

from __future__ import annotations

from unittest import mock

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import ConfigError
from robotics_adapter.allocation import (
    AllocationProblem,
    GAConfig,
    PerformTask,
    Robot,
    Task,
    allocate,
    as_generator,
    local_search,
    solve_exact,
)
from robotics_adapter.allocation.compiled import compile_problem, plans_of
from robotics_adapter.allocation.cpsat import solve_cpsat
from robotics_adapter.allocation.instances import mission_problem
from robotics_adapter.allocation.local_search import (
    _compact,
    _lazy_moves,
    costs_of,
    descend,
    kick,
    moves,
    neighbours,
)
from robotics_adapter.allocation.warmstart import feasible_solution
from tests.allocation.alloc_strategies import problems, reference
from tests.allocation.reference_moves import all_moves


def regression_problem() -> AllocationProblem:
    """Three robots, four tasks, no return, straight lines: the GA of the paper alone found 100 to 136."""
    robots = [
        Robot("ugv0", ["ground"], speed=1.24349, free_at=0.0, position=(16.191, 6.032)),
        Robot("uav1", ["aerial"], speed=2.01081, free_at=2.949, particles=[(0.457, 8.839), (13.097, 7.422)]),
        Robot("uav2", ["aerial"], speed=2.99816, free_at=2.261,
              particles=[(15.776, 0.517), (1.17, 4.868), (4.283, 9.246)]),
    ]
    tasks = [
        Task("t0", (4.287, 11.412), {"aerial": 1, "ground": 1}, duration=1.997),
        Task("t1", (15.177, 1.271), {"aerial": 1, "ground": 1}, duration=4.26),
        Task("t2", (4.704, 11.899), {"aerial": 1, "ground": 1}, duration=3.594),
        Task("t3", (2.523, 4.715), {"aerial": 2}, duration=1.034),
    ]
    return AllocationProblem(robots, tasks)


OPTIMUM = 73.44137257469123  # proven by CP-SAT and by enumeration


def test_the_regression_case_reaches_its_optimum_for_every_seed():
    problem = regression_problem()
    assert [round(allocate(problem, seed=s).cost, 2) for s in range(20)] == [round(OPTIMUM, 2)] * 20


def test_the_plain_ga_of_the_paper_stays_available_and_is_weaker_here():
    plain = GAConfig(local_search=False, restarts=0, stall=30, beam=0)
    costs = [allocate(regression_problem(), seed=s, config=plain).cost for s in range(3)]
    assert min(costs) > OPTIMUM + 1  # the warm start and GA operators alone stay in a worse basin


def _plan_genes(problem: AllocationProblem, seed: int) -> np.ndarray:
    compiled = compile_problem(problem)
    rows = feasible_solution(compiled, as_generator(seed))
    genes = np.full((compiled.n, max(1, max(len(r) for r in rows))), -1, dtype=np.int64)
    for i, row in enumerate(rows):
        genes[i, : len(row)] = row
    return genes


@settings(max_examples=60, deadline=None)
@given(problems(max_robots=3, max_tasks=4, feasible=True), st.integers(0, 2**16))
def test_every_neighbour_is_a_well_formed_plan_of_allowed_columns(problem, seed):
    compiled = compile_problem(problem)
    for genes in neighbours(compiled, _plan_genes(problem, seed)):
        for i, row in enumerate(genes):
            steps = row[row >= 0]
            assert (row[: steps.size] >= 0).all() and (row[steps.size :] < 0).all()  # steps first, then -1
            assert len(set(steps.tolist())) == steps.size  # no column twice in one robot's plan
            assert set(steps.tolist()) <= set(compiled.alleles[i, 1 : compiled.n_alleles[i]].tolist())


def _as_plans(genes: np.ndarray) -> list[tuple[tuple[int, ...], ...]]:
    return sorted(tuple(tuple(int(x) for x in row if x >= 0) for row in plan) for plan in genes)


def _allowed_sets(compiled) -> list[set[int]]:
    return [set(compiled.alleles[i, 1 : compiled.n_alleles[i]].tolist()) for i in range(compiled.n)]


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000), st.integers(1, 6), st.integers(0, 8), st.integers(0, 2))
def test_the_numpy_moves_are_the_plain_python_moves(seed, n, m, spare):
    """Same plans, as many times each, as the one-at-a-time statement (also with spare -1 columns)."""
    problem = mission_problem(seed, n, m)
    compiled = compile_problem(problem)
    genes = _plan_genes(problem, seed)
    genes = np.concatenate([genes, np.full((compiled.n, spare), -1)], axis=1)
    plan = [[int(x) for x in row if x >= 0] for row in genes]
    expected = sorted(tuple(tuple(row) for row in p) for p in all_moves(plan, _allowed_sets(compiled), compiled.m))
    assert _as_plans(neighbours(compiled, genes)) == expected
    found = moves(compiled, genes)
    assert len(found) == len(expected)
    # the kick makes one move alone, in plain Python: the same compacted plan as building it among all
    lazy = _lazy_moves(compiled, genes)
    assert lazy.count == len(found)
    built = found.build()
    for k in range(len(found)):
        assert np.array_equal(lazy.one_compact(k), _compact(built[k])), k


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 10_000), st.integers(2, 5), st.integers(1, 7))
def test_the_moves_left_out_of_a_feasible_plan_never_beat_the_best_kept_one(seed, n, m):
    """With straight-line travel (the triangle inequality holds), leaving out additions and
    replacements by another column loses no improving move: the best cost one move away is the same."""
    problem = mission_problem(seed, n, m)
    compiled = compile_problem(problem)
    genes = _plan_genes(problem, seed)  # Algorithm 1: feasible
    cost = float(costs_of(compiled, genes[None])[0])
    assert cost < problem.penalty
    every = costs_of(compiled, neighbours(compiled, genes))
    kept = costs_of(compiled, neighbours(compiled, genes, feasible=True))
    assert len(kept) <= len(every)
    assert min(cost, kept.min(initial=np.inf)) == pytest.approx(min(cost, every.min(initial=np.inf)))


@settings(max_examples=60, deadline=None)
@given(problems(max_robots=3, max_tasks=4, feasible=True), st.integers(0, 2**16))
def test_descent_never_makes_a_plan_worse_and_keeps_it_feasible(problem, seed):
    compiled = compile_problem(problem)
    start = _plan_genes(problem, seed)  # Algorithm 1: feasible
    before = float(costs_of(compiled, start[None])[0])
    found, cost, _ = descend(compiled, kick(compiled, start, as_generator(seed), 2))
    kicked_cost = float(costs_of(compiled, kick(compiled, start, as_generator(seed), 2)[None])[0])
    assert cost <= kicked_cost + 1e-9
    reference_cost, violations = reference(problem, plans_of(compiled, found))
    assert reference_cost == pytest.approx(cost)
    found_again, cost_again, _ = descend(compiled, start)
    assert cost_again <= before + 1e-9 and reference(problem, plans_of(compiled, found_again))[1] == 0
    assert (violations == 0) or kicked_cost >= problem.penalty  # only an infeasible kick may stay infeasible


@settings(max_examples=12, deadline=None)
@given(problems(max_robots=4, max_tasks=4), st.integers(0, 2**16))
def test_a_remembered_descent_is_the_descent_itself(problem, seed):
    """Descents sharing a memo (as the GA's kicks do) end where fresh ones end, having scored as many,
    and draw the same numbers: every start is met twice, so the second time reads what the first left."""
    compiled = compile_problem(problem)
    starts = [kick(compiled, _plan_genes(problem, seed), as_generator(seed + k), 3) for k in range(3)] * 2
    for search in ({"limit": 40, "chunk": 8}, {}):  # sampled and chunked rounds; best improvement (no rng)
        memo: dict = {}
        fresh_rng, remembered_rng = as_generator(seed), as_generator(seed)
        enumerated = {"fresh": 0, "remembered": 0}
        for start in starts:
            for run, rng, kept in (("fresh", fresh_rng, None), ("remembered", remembered_rng, memo)):
                with mock.patch.object(local_search, "moves", wraps=local_search.moves) as spy:
                    found = descend(compiled, start, rng=rng if search else None, memo=kept, **search)
                enumerated[run] += spy.call_count
                if kept is None:
                    fresh = found
            assert fresh[0].tolist() == found[0].tolist() and fresh[1:] == found[1:]
        assert fresh_rng.integers(2**32) == remembered_rng.integers(2**32)
        assert enumerated["remembered"] < enumerated["fresh"]  # the second meeting of a plan is a lookup


@settings(max_examples=12, deadline=None)
@given(problems(max_robots=4, max_tasks=4), st.integers(0, 2**16))
def test_a_remembered_kick_is_the_kick_itself(problem, seed):
    compiled = compile_problem(problem)
    start = _plan_genes(problem, seed)
    memo: dict = {}
    fresh_rng, remembered_rng = as_generator(seed), as_generator(seed)
    for _ in range(4):  # every kick starts from the same plan, as the GA's kicks from its incumbent do
        assert (kick(compiled, start, fresh_rng, 4).tolist() == kick(compiled, start, remembered_rng, 4, memo).tolist())
    assert fresh_rng.integers(2**32) == remembered_rng.integers(2**32)


def test_a_crew_reorders_its_tasks_together():
    """Two robots do t1 then t2 together, far side first: only swapping both orders at once helps."""
    team = [Robot("uav", ["aerial"], position=(0, 0)), Robot("ugv", ["ground"], position=(0, 1))]
    tasks = [Task("t1", (10, 0), {"aerial": 1, "ground": 1}), Task("t2", (1, 0), {"aerial": 1, "ground": 1})]
    problem = AllocationProblem(team, tasks)
    compiled = compile_problem(problem)
    far_first = np.array([[0, 1], [0, 1]])
    found, cost, _ = descend(compiled, far_first)
    assert found.tolist() == [[1, 0], [1, 0]]
    assert cost < float(costs_of(compiled, far_first[None])[0])


def test_the_search_is_bounded_by_its_evaluation_budget():
    problem = mission_problem(3, 8, 10)
    small = allocate(problem, seed=0, config=GAConfig(evaluations=500))
    large = allocate(problem, seed=0, config=GAConfig(evaluations=20_000))
    assert small.feasible and large.feasible and large.cost <= small.cost + 1e-9


ortools = pytest.importorskip("ortools")


@settings(max_examples=40, deadline=None)
@given(problems(max_robots=3, max_tasks=3, feasible=True))
def test_cp_sat_agrees_with_enumeration(problem):
    enumerated = solve_exact(problem, method="enumerate")
    found = solve_cpsat(problem, time_limit_s=60.0)  # (solve_exact's cp-sat route, from a GA plan: below)
    assert found.proven
    constrained = found.allocation
    tolerance = 1e-3 * (len(problem.tasks) + len(problem.robots)) * 4  # times are rounded to 1 ms
    assert constrained.cost == pytest.approx(enumerated.cost, abs=tolerance)
    assert constrained.cost == pytest.approx(reference(problem, constrained.steps())[0])


def test_cp_sat_proves_the_regression_optimum():
    result = solve_exact(regression_problem(), method="cp-sat")
    assert result.cost == pytest.approx(OPTIMUM)
    assert result.steps()["uav1"] == (PerformTask("t3"),)


def test_exact_methods_and_their_errors():
    with pytest.raises(ConfigError, match="unknown exact method"):
        solve_exact(regression_problem(), method="guess")
    infeasible = AllocationProblem([Robot("a", ["aerial"], position=(0, 0))], [Task("t", (1, 1), {"ground": 1})])
    with pytest.raises(ConfigError, match="feasible"):
        solve_exact(infeasible, method="cp-sat")
    assert solve_exact(infeasible).violations > 0  # enumeration still reports the least-bad plan
