"""The sweep benchmark, on a corner of the held-out sweep: the code still writes the stored Table I records."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

BENCHMARKS = Path(__file__).parents[2] / "benchmarks"


def _load(monkeypatch):
    monkeypatch.syspath_prepend(str(BENCHMARKS))  # (it imports its neighbour, calibration.py)
    spec = importlib.util.spec_from_file_location("benchmark_sweep", BENCHMARKS / "sweep.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_first_world_of_two_robots_rewrites_the_stored_records(monkeypatch, tmp_path, capsys):
    bench = _load(monkeypatch)
    assert bench.main(["--worlds", "1", "--teams", "2", "--methods", "ideal", "--jobs", "1",
                       "--out", str(tmp_path / "sweep")]) == 0
    out = capsys.readouterr().out
    rows = re.findall(r"^\s*(\d+)\s+(\d+)\s+[\d.]+\s+[\d.]+\s+[\d.]+-[\d.]+\s+[\d.]+$", out, re.M)
    assert rows == [("0", "3")]  # the world's three missions (faults 0, 1, 2)
    assert "records: 3 of 3 identical to heldout-2027.jsonl.gz" in out
    assert "on the reference machine" in out and "table: not compared" in out
