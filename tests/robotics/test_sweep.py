"""The baselines and the sweep: connectivity of ideal and flock, resumable sweep files, the report."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import ConfigError
from robotics_adapter import Scenario, run_mission
from robotics_adapter.config import TaskConfig, WorldConfig
from robotics_adapter.sweep import MissionKey, SweepSpec, report, run_sweep, sweep_scenario
from robotics_adapter.sweep.store import open_store

SMALL = """
name = "small"
time_limit_s = 400.0
[world]
width_m = 24.0
height_m = 24.0
obstacles_min = 1
obstacles_max = 2
[tasks]
count = 1
"""


def small_base() -> Scenario:
    return Scenario(world=WorldConfig(width_m=24.0, height_m=24.0, obstacles_min=1, obstacles_max=2),
                    tasks=TaskConfig(count=1), time_limit_s=400.0, name="small")


@settings(max_examples=4, deadline=None)
@given(st.integers(0, 10_000), st.sampled_from([2, 3]), st.sampled_from([0, 1]))
def test_ideal_and_flock_keep_the_team_connected_on_every_step(seed, size, faults):
    """Ideal: by construction. Flock: by its guard on the spanning tree's links."""
    scenario = sweep_scenario(small_base(), seed, MissionKey(size, 0, faults, "flock"))
    ideal, flock = run_mission(scenario, "ideal"), run_mission(scenario, "flock")
    assert ideal.connected_fraction == 1.0 and ideal.completed
    assert flock.connected_fraction == 1.0 and flock.completed


def test_every_method_meets_the_same_world_team_and_faults():
    base = small_base()
    runs = {m: run_mission(sweep_scenario(base, 3, MissionKey(3, 1, 1, m)), m) for m in ("ideal", "proposed", "flock")}
    plans = {m: [(f.robot, f.time_s, f.factor) for f in r.fault_plan] for m, r in runs.items()}
    assert plans["ideal"] == plans["proposed"] == plans["flock"] and len(plans["ideal"]) == 1
    assert len({tuple(r.team) for r in runs.values()}) == 1
    assert len({tuple(t.position for t in r.tasks) for r in runs.values()}) == 1
    assert runs["ideal"].mission_time_s <= runs["flock"].mission_time_s


def _lines(out: Path) -> list[str]:
    return (out / "missions.jsonl").read_text().splitlines()


def test_a_sweep_resumes_redoes_a_half_line_and_grows_its_axes(tmp_path):
    spec = SweepSpec(teams=(2,), worlds=2, faults=(0,), methods=("ideal",), seed=5, base=small_base())
    out = tmp_path / "sweep"
    run_sweep(spec, out, jobs=1, progress=False)
    first = _lines(out)
    assert len(first) == 2
    with (out / "missions.jsonl").open("a") as handle:  # a crash in the middle of writing a line
        handle.write(first[0][: len(first[0]) // 2])
    grown = SweepSpec(teams=(2,), worlds=3, faults=(0,), methods=("ideal", "proposed"), seed=5, base=small_base())
    seen = []
    run_sweep(grown, out, jobs=1, progress=False, on_record=lambda r: seen.append(MissionKey.from_dict(r["key"])))
    lines = _lines(out)
    assert lines[:2] == first and len(lines) == 6  # nothing lost or duplicated, whole lines only
    assert sorted(seen) == sorted(set(grown.keys()) - set(spec.keys()))
    assert all(json.loads(line)["key"] for line in lines)


def test_a_changed_seed_or_base_scenario_is_refused(tmp_path):
    out = tmp_path / "sweep"
    open_store(out, seed=1, base_hash="aaaa")
    with pytest.raises(ConfigError, match="--seed 1"):
        open_store(out, seed=2, base_hash="aaaa")
    with pytest.raises(ConfigError, match="base scenario"):
        open_store(out, seed=1, base_hash="bbbb")
    (out / "missions.jsonl").write_text('{"key": {"team_size": 2}}\nnot json\n')
    with pytest.raises(ConfigError, match="line 1"):
        open_store(out, seed=1, base_hash="aaaa")


def _sweep_command(out: Path, scenario: Path, jobs: int) -> list[str]:
    return [sys.executable, "-m", "epiplan", "sweep", "--teams", "2", "--worlds", "3", "--faults", "0,1",
            "--methods", "ideal,proposed", "--seed", "11", "--scenario", str(scenario), "--jobs", str(jobs),
            "--out", str(out), "--no-progress"]


def _records(out: Path) -> list[str]:
    return sorted(_lines(out))


def test_killing_a_sweep_mid_run_and_resuming_gives_the_same_results(tmp_path):
    scenario = tmp_path / "small.toml"
    scenario.write_text(SMALL)
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    subprocess.run(_sweep_command(whole, scenario, 2), check=True, capture_output=True)
    process = subprocess.Popen(_sweep_command(killed, scenario, 2), stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        path = killed / "missions.jsonl"
        if path.exists() and path.read_text().count("\n") >= 2:
            break
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)  # the parent and its workers, mid-run
    process.wait()
    assert len(_lines(killed)) < 12
    subprocess.run(_sweep_command(killed, scenario, 1), check=True, capture_output=True)
    assert _records(killed) == _records(whole)
    assert report(killed, picture=False) == report(whole, picture=False)


def test_the_report_writes_table_i_and_the_box_plot(tmp_path):
    spec = SweepSpec(teams=(2,), worlds=2, faults=(0, 1), methods=("ideal", "proposed"), seed=2, base=small_base())
    run_sweep(spec, tmp_path, jobs=1, progress=False)
    text = report(tmp_path)
    assert "| ideal |" in text and "| ideal (paper) | 28.0 | 30.4 |" in text
    assert "proposed/ideal" in text and "1.44-1.60" in text
    assert (tmp_path / "table.md").read_text() == text
    assert (tmp_path / "comparison.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_bad_sweep_arguments_are_clear_errors():
    with pytest.raises(ConfigError, match="--methods"):
        SweepSpec(methods=("ideal", "telepathy"))
    with pytest.raises(ConfigError, match="--teams"):
        SweepSpec(teams=(1,))
    with pytest.raises(ConfigError, match="--faults"):
        SweepSpec(faults=(3,))
    result = subprocess.run([sys.executable, "-m", "epiplan", "sweep", "--worlds", "2"], capture_output=True,
                            text=True)
    assert result.returncode == 2 and "--out DIR is required" in result.stderr


def test_the_dask_path_writes_what_the_process_pool_writes(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    spec = SweepSpec(teams=(2,), worlds=2, faults=(0,), methods=("ideal", "flock"), seed=4, base=small_base())
    run_sweep(spec, tmp_path / "pool", jobs=2, progress=False)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        run_sweep(spec, tmp_path / "dask", dask=cluster.scheduler_address, progress=False)
    assert _records(tmp_path / "dask") == _records(tmp_path / "pool")


def test_an_unreachable_dask_scheduler_is_a_clear_error(tmp_path):
    pytest.importorskip("dask.distributed")
    spec = SweepSpec(teams=(2,), worlds=1, faults=(0,), methods=("ideal",), base=small_base())
    with pytest.raises(ConfigError, match="cannot reach"):
        run_sweep(spec, tmp_path, dask="tcp://127.0.0.1:9", progress=False)
