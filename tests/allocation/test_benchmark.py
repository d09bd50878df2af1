"""The allocation benchmark script runs and prints its tables (tiny sample sizes)."""

from __future__ import annotations

import runpy
from pathlib import Path

SCRIPT = Path(__file__).parents[2] / "benchmarks" / "allocation.py"


def test_gap_table_smoke():
    bench = runpy.run_path(str(SCRIPT))
    table = bench["gap_table"](2, big=0, limit_s=5.0, seeds=1)
    assert "2-3 x 2-5: optimum proven for 2 of 2" in table and "median" in table
    assert "3-4 x 4-6" in table and "5 x 8" not in table


def test_instances_are_never_padded_with_single_robot_or_task_cases():
    bench = runpy.run_path(str(SCRIPT))
    for size_class, ((r_lo, _), (t_lo, _)) in bench["CLASSES"].items():
        for problem in bench["instances"](size_class, 5):
            assert len(problem.robots) >= max(2, r_lo) and len(problem.tasks) >= max(2, t_lo)


def test_exact_table_smoke():
    bench = runpy.run_path(str(SCRIPT))
    table = bench["exact_table"](1, 30.0, 0.5)
    assert "branch and bound" in table and "1/1" in table
