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
    """Ideal: by construction. Flock: by its guard on the spanning tree's links (a robot slowed below half
    its speed leaves the flock: then the others stay connected, see test_flock_faults.py)."""
    scenario = sweep_scenario(small_base(), seed, MissionKey(size, 0, faults, "flock"))
    ideal, flock = run_mission(scenario, "ideal"), run_mission(scenario, "flock")
    assert ideal.connected_fraction == 1.0 and ideal.completed
    left = any(f.factor < 0.5 for f in flock.fault_plan)
    assert (left or flock.connected_fraction == 1.0) and flock.completed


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
    """Four missions: one world, 0 and 1 faults, ideal and proposed."""
    return [sys.executable, "-m", "epiplan", "sweep", "--teams", "2", "--worlds", "1", "--faults", "0,1",
            "--methods", "ideal,proposed", "--seed", "11", "--scenario", str(scenario), "--jobs", str(jobs),
            "--out", str(out), "--no-progress"]


def _records(out: Path) -> list[str]:
    return sorted(_lines(out))


def test_killing_a_sweep_mid_run_and_resuming_gives_the_same_results(tmp_path, capsys):
    """Only the sweep that is killed runs in a process of its own (the whole sweep and the resumption run
    the same command in this process: ``main`` with the same arguments)."""
    from epiplan.cli import main

    scenario = tmp_path / "small.toml"
    scenario.write_text(SMALL)
    whole, killed = tmp_path / "whole", tmp_path / "killed"
    assert main(_sweep_command(whole, scenario, 2)[3:]) == 0
    process = subprocess.Popen(_sweep_command(killed, scenario, 2), stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL, start_new_session=True)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        path = killed / "missions.jsonl"
        if path.exists() and path.read_text().count("\n") >= 1:
            break
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)  # the parent and its workers, mid-run
    process.wait()
    # one line when polled: within 50 ms at most the two missions under way can end, not the third
    assert len(_lines(killed)) < 4
    assert main(_sweep_command(killed, scenario, 1)[3:]) == 0
    capsys.readouterr()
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
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        run_sweep(spec, tmp_path / "dask", dask=cluster.scheduler_address, progress=False)
    assert _records(tmp_path / "dask") == _records(tmp_path / "pool")


def _lost_on_the_cluster(base, seed, key):
    raise OSError("worker lost")  # what the cluster reports for a mission whose worker vanished


def test_a_mission_lost_on_the_dask_cluster_is_retried_then_recorded_as_failed(tmp_path, monkeypatch):
    distributed = pytest.importorskip("dask.distributed")
    from robotics_adapter.sweep import runner

    original, tries = runner.run_keyed, tmp_path / "tries"

    def flaky(base, seed, key):  # (dask may copy the function: the tries are counted in a file)
        with tries.open("a") as log:
            log.write(f"{key.world}\n")
        return _lost_on_the_cluster(base, seed, key) if key.world == 0 else original(base, seed, key)

    monkeypatch.setattr(runner, "run_keyed", flaky)
    spec = SweepSpec(teams=(2,), worlds=2, faults=(0,), methods=("ideal",), seed=4, base=small_base())
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster:
        store = run_sweep(spec, tmp_path / "out", dask=cluster.scheduler_address, progress=False)
    lost = [r for r in store.done.values() if r.get("failed")]
    assert len(store.done) == 2 and len(lost) == 1
    assert lost[0]["key"]["world"] == 0 and "OSError on the dask cluster: worker lost" in lost[0]["error"]
    assert tries.read_text().split().count("0") == 2  # tried twice before it was recorded


def test_an_unreachable_dask_scheduler_is_a_clear_error(tmp_path):
    pytest.importorskip("dask.distributed")
    spec = SweepSpec(teams=(2,), worlds=1, faults=(0,), methods=("ideal",), base=small_base())
    with pytest.raises(ConfigError, match="cannot reach"):
        run_sweep(spec, tmp_path, dask="tcp://127.0.0.1:9", progress=False)


# Fault injection (issue 25): a shared folder, torn and blank lines, lost workers, a killed parent, Ctrl-C,
# a full disk. A "doomed" or "sleeper" method is registered in the test process: workers are forked from it.

def _sweep_args(out: Path, scenario: Path, methods: str, jobs: int = 2) -> list[str]:
    return ["sweep", "--teams", "2", "--worlds", "1", "--faults", "0", "--methods", methods, "--scenario",
            str(scenario), "--jobs", str(jobs), "--out", str(out), "--no-progress"]


def _small_file(tmp_path: Path) -> Path:
    scenario = tmp_path / "small.toml"
    scenario.write_text(SMALL)
    return scenario


def test_a_second_sweep_on_a_held_folder_names_the_holder_and_exits_2(tmp_path, capsys):
    from epiplan.cli import main
    from robotics_adapter.sweep.lock import hold

    out = tmp_path / "sweep"
    out.mkdir()
    with hold(out):  # another open file description: flock refuses it even in this process
        status = main(_sweep_args(out, _small_file(tmp_path), "ideal", jobs=1))
    err = capsys.readouterr().err.splitlines()
    assert status == 2 and len(err) == 1
    assert f"in use by another sweep (pid {os.getpid()} on " in err[0] and " since 20" in err[0]
    assert not (out / "missions.jsonl").exists()


def test_a_refused_command_leaves_no_file(tmp_path, capsys):
    from epiplan.cli import main

    out = tmp_path / "never"
    assert main(_sweep_args(out, _small_file(tmp_path), "ideal", jobs=0)) == 2
    assert "--jobs: must be >= 1" in capsys.readouterr().err and not out.exists()


def _key(world: int, method: str = "ideal") -> dict:
    return {"team_size": 2, "world": world, "faults": 0, "method": method}


def test_torn_and_blank_lines_and_the_record_guard_without_sweep_json(tmp_path):
    out = tmp_path / "sweep"
    store = open_store(out, seed=1, base_hash="aaaa")
    store.append({"key": _key(0), "mission_time_s": 9.5})
    with (out / "missions.jsonl").open("a") as handle:
        handle.write('\n   \n{"key": {"team_size": 2, "wor')  # blank lines, then a torn last line
    assert list(open_store(out, seed=1, base_hash="aaaa").done) == [MissionKey.from_dict(_key(0))]
    assert json.loads(_lines(out)[0])["seed"] == 1 and _lines(out)[-1].strip() == ""
    (out / "sweep.json").unlink()
    with pytest.raises(ConfigError, match="line 1 is a mission of a sweep with --seed 1, not 2"):
        open_store(out, seed=2, base_hash="aaaa")
    with pytest.raises(ConfigError, match="base scenario"):
        open_store(out, seed=1, base_hash="bbbb")
    assert not (out / "sweep.json").exists()  # refused: nothing written
    (out / "missions.jsonl").write_text(json.dumps({"key": _key(0)}) + "\n")  # no guard, no sweep.json
    with pytest.raises(ConfigError, match="names no seed"):
        open_store(out, seed=1, base_hash="aaaa")


def test_no_ratio_row_for_a_method_not_swept_and_plain_progress_lines(tmp_path):
    import io

    from robotics_adapter.sweep.runner import Progress

    store = open_store(tmp_path, seed=0, base_hash="x")
    store.append({"key": _key(0), "completed": True, "mission_time_s": 10.0, "time_limit_s": 400.0})
    text = report(tmp_path, picture=False)
    assert "nan" not in text and "proposed/ideal" not in text and "| ratio |" not in text
    stream = io.StringIO()
    bar = Progress(20, stream=stream)
    for k in range(20):
        bar.step(failed=k == 3)
    bar.close()
    lines = stream.getvalue().splitlines()
    assert "\r" not in stream.getvalue() and len(lines) == 10 and lines[-1] == "sweep: 20/20 missions done (1 failed)"


fork_only = pytest.mark.skipif(__import__("multiprocessing").get_start_method() != "fork",
                               reason="the test's methods reach the workers by fork")


@fork_only
def test_a_killed_worker_is_retried_once_then_recorded_and_retry_failed_reruns_it(tmp_path, monkeypatch):
    from robotics_adapter.methods import METHODS, EpistemicController, Method

    def dies():  # as the out-of-memory killer would
        os.kill(os.getpid(), signal.SIGKILL)

    marker = tmp_path / "died-once"

    def dies_once():
        if not marker.exists():
            marker.touch()
            dies()
        return EpistemicController()

    monkeypatch.setitem(METHODS, "doomed", Method("doomed", dies))
    spec = SweepSpec(teams=(2,), worlds=1, faults=(0,), methods=("ideal", "doomed"), seed=3, base=small_base())
    out = tmp_path / "sweep"
    store = run_sweep(spec, out, jobs=2, progress=False)
    doomed = store.done[MissionKey(2, 0, 0, "doomed")]
    assert doomed["failed"] and "killed by SIGKILL" in doomed["error"] and "2 times" in doomed["error"]
    assert store.done[MissionKey(2, 0, 0, "ideal")]["completed"]
    monkeypatch.setitem(METHODS, "doomed", Method("doomed", dies_once))
    assert len(run_sweep(spec, out, jobs=2, progress=False).done) == 2  # resume: nothing to do
    store = run_sweep(spec, out, jobs=2, progress=False, retry_failed=True)
    assert marker.exists() and store.done[MissionKey(2, 0, 0, "doomed")]["completed"]
    assert len(_lines(out)) == 3 and report(out, picture=False).count("WorkerDied") == 0


def test_a_full_disk_stops_the_sweep_with_one_line_and_the_file_stays_whole(tmp_path, capsys, monkeypatch):
    import errno

    from epiplan.cli import main
    from robotics_adapter.sweep import store as store_module

    write = store_module._write
    calls = []

    def fills_up(fd: int, data: bytes) -> None:
        calls.append(fd)
        if len(calls) == 2:
            os.write(fd, data[: len(data) // 2])
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        write(fd, data)

    monkeypatch.setattr(store_module, "_write", fills_up)
    out = tmp_path / "sweep"
    assert main(_sweep_args(out, _small_file(tmp_path), "ideal,proposed", jobs=1)) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == [f"epiplan sweep: error: No space left on device: {out / 'missions.jsonl'}"]
    assert [json.loads(line)["key"]["method"] for line in _lines(out)] == ["ideal"]
    assert (out / "missions.jsonl").read_text().endswith("\n")


SLEEPER = """
import signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)  # not SIGINT ignored, as a shell's '&' leaves it
from robotics_adapter.methods import METHODS, Method
METHODS["sleeper"] = Method("sleeper", lambda: time.sleep(600))  # a mission that never ends
from epiplan.cli import main
sys.exit(main(sys.argv[1:]))
"""


def _children(pid: int) -> list[int]:
    """The live child processes of ``pid`` (Linux /proc)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            state, ppid = stat.read_text().rsplit(")", 1)[1].split()[:2]
        except OSError:
            continue
        if int(ppid) == pid and state != "Z":
            found.append(int(stat.parent.name))
    return found


def _alive(pid: int) -> bool:
    try:
        return Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0] != "Z"
    except OSError:
        return False


def _until(condition, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.05)
    return True


def _sleeper_sweep(tmp_path: Path) -> tuple[subprocess.Popen, Path, list[int]]:
    """A sweep of an ideal and a never-ending mission on 2 workers, once the ideal one is on disk."""
    out = tmp_path / "sweep"
    process = subprocess.Popen([sys.executable, "-c", SLEEPER, *_sweep_args(out, _small_file(tmp_path),
                                                                           "ideal,sleeper")],
                               stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
                               start_new_session=True)
    path = out / "missions.jsonl"
    assert _until(lambda: path.exists() and path.read_text().count("\n") == 1, 120)
    workers = _children(process.pid)
    assert len(workers) == 2
    return process, out, workers


@fork_only
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_no_worker_outlives_its_killed_parent(tmp_path):
    process, _, workers = _sleeper_sweep(tmp_path)
    process.kill()  # the parent alone, as kill -9 would
    process.wait()
    assert _until(lambda: not any(_alive(pid) for pid in workers), 3)


@fork_only
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="reads /proc")
def test_ctrl_c_ends_the_sweep_at_once_with_one_line_and_status_130(tmp_path):
    process, out, workers = _sleeper_sweep(tmp_path)
    started = time.monotonic()
    os.killpg(process.pid, signal.SIGINT)  # as a terminal does: the whole process group
    _, err = process.communicate(timeout=30)
    assert time.monotonic() - started < 3
    assert process.returncode == 130
    assert err.splitlines() == ["epiplan sweep: interrupted: 1 of 2 done; rerun to resume"]
    assert not any(_alive(pid) for pid in workers) and len(_lines(out)) == 1


def test_the_report_says_why_proposed_beat_ideal_in_a_pair():
    from robotics_adapter.sweep.report import _upsets, summarise

    def record(method, work, tasks, cover, found):
        return {"key": {"team_size": 3, "world": 4, "faults": 0, "method": method}, "completed": True,
                "mission_time_s": work + 10, "time_limit_s": 1500.0,
                "times": {"work_s": work, "tasks_done_s": tasks, "covered_s": cover, "coverage_bound_s": 17.0},
                "tasks": [{"position": [1.0, 2.0], "discovered_at_s": found, "completed_at_s": tasks}]}

    cells = summarise([record("ideal", 47.2, 47.2, 35.0, 33.6), record("proposed", 37.2, 37.2, 35.0, 13.4)])
    lines = _upsets(cells, "ideal", "proposed", [0])
    assert "ended with its last task in 1, with the map's cover in 0" in lines[1]
    assert lines[-1] == "| 0 | 3 | 4 | 47.2 | 37.2 | last task | 47.2 / 37.2 | 33.6 / 13.4 | 35.0 / 35.0 |"
    assert _upsets(summarise([record("ideal", 30.0, 30.0, 30.0, 5.0), record("proposed", 37.2, 37.2, 35.0, 13.4)]),
                   "ideal", "proposed", [0]) == []


def test_the_report_shows_the_fault_trend_and_the_work_bound_by_team_size():
    from robotics_adapter.sweep.report import _by_team

    def record(n, faults, work, bound):
        return {"key": {"team_size": n, "world": 0, "faults": faults, "method": "ideal"}, "completed": True,
                "times": {"work_s": work, "work_bound_s": bound}}

    records = [record(2, 0, 60.0, 30.0), record(2, 2, 120.0, 30.0), record(8, 0, 24.0, 20.0), record(8, 2, 25.0, 20.0),
               {"key": {"team_size": 8, "world": 1, "faults": 2, "method": "ideal"}, "failed": True, "error": "x"}]
    lines = _by_team(records, ["ideal"], [0, 2])
    assert lines[-2:] == ["| ideal | 2 | 60.0 | 120.0 | 2.00 | 2.00 | 4.00 |",
                          "| ideal | 8 | 24.0 | 25.0 | 1.04 | 1.20 | 1.25 |"]
    no_bound = _by_team([{**r, "times": {"work_s": r["times"]["work_s"]}} for r in records[:2]], ["ideal"], [0, 2])
    assert no_bound[-1] == "| ideal | 2 | 60.0 | 120.0 | 2.00 | - | - |"
