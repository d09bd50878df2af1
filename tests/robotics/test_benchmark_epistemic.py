"""The epistemic benchmark script runs in its reduced form and prints both tables."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

SCRIPT = Path(__file__).parents[2] / "benchmarks" / "epistemic.py"


def _load():
    spec = importlib.util.spec_from_file_location("benchmark_epistemic", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # dataclasses and friends look the module up by name
    try:
        spec.loader.exec_module(module)
    finally:
        sys.modules.pop(spec.name, None)
    return module


def test_quick_run_prints_both_tables(capsys):
    bench = _load()
    assert bench.main(["--quick"]) == 0
    out = capsys.readouterr().out
    assert "table 1: epistemic work (team model events + the minds' queries) per robot per step" in out
    assert "median" in out and "p95" in out and "lose_contact" in out
    assert "target < 1000 us per robot per step at 8 robots: not measured" in out
    assert "table 2: whole missions, --method proposed" in out
    assert "x real" in out and "decide" in out
    missions = [line.split() for line in out[out.index("table 2"):].splitlines()]
    rows = {(r[0], r[1]) for r in missions if len(r) > 3 and r[0].isdigit() and r[3] in ("yes", "no")}
    assert rows == {("2", "0"), ("2", "1"), ("3", "0"), ("3", "1")}
    assert "target 8 robots >= 20x real time" in out
