"""The paper's plain GA: reproducible by seed, feasible, never better than the exact optimum; the choice."""

from __future__ import annotations

import pytest

from del_core.errors import ConfigError
from robotics_adapter.allocation import (
    PAPER_GA,
    Allocator,
    Solver,
    allocate_paper_ga,
    plan,
    random_problem,
    solve_exact,
)


def test_settings_are_the_plain_ga():
    assert not PAPER_GA.local_search and PAPER_GA.beam == 0 and PAPER_GA.restarts == 0
    assert PAPER_GA.stall == PAPER_GA.generations  # every generation runs


@pytest.mark.parametrize("seed", range(3))
def test_same_seed_same_plan(seed):
    problem = random_problem(seed, 5, 4)
    first, again = allocate_paper_ga(problem, seed=seed), allocate_paper_ga(problem, seed=seed)
    assert first.to_dict() == again.to_dict()
    assert first.generations == PAPER_GA.generations and first.stopped_by == "generations"


@pytest.mark.parametrize("seed", range(12))
def test_feasible_on_random_problems(seed):
    problem = random_problem(seed, 2 + seed % 5, 1 + seed % 6, return_to_base=seed % 2 == 0)
    found = allocate_paper_ga(problem, seed=seed)
    assert found.feasible and found.method == "paper-ga"
    assert found.cost <= found.warm_start_cost


@pytest.mark.parametrize("seed", range(15))
def test_never_better_than_the_exact_optimum(seed):
    problem = random_problem(100 + seed, 2 + seed % 2, 1 + seed % 3)
    assert allocate_paper_ga(problem, seed=seed).cost >= solve_exact(problem).cost - 1e-9


def test_the_choice_names_its_solver():
    problem = random_problem(4, 3, 2)
    assert plan(problem, Allocator.AUTO, seed=0)[1] is Solver.ENUMERATION
    assert plan(problem, Allocator.PAPER_GA, seed=0)[1] is Solver.PAPER_GA
    big = random_problem(4, 8, 8)
    assert plan(big, Allocator.AUTO, seed=0)[1] is Solver.GA


def test_unknown_allocator_is_one_line_naming_the_option():
    with pytest.raises(ConfigError, match=r"^--allocator: unknown allocator 'best' \(choose one of: auto, "
                                          r"paper-ga\)$"):
        Allocator.parse("best", "--allocator")
