"""The allocation benchmark script runs and prints its tables (tiny sample sizes)."""

from __future__ import annotations

import runpy
from pathlib import Path

SCRIPT = Path(__file__).parents[2] / "benchmarks" / "allocation.py"


def test_gap_table_smoke():
    bench = runpy.run_path(str(SCRIPT))
    table = bench["gap_table"](4)
    assert "optimality gap" in table and "median" in table
