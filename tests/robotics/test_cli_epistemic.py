"""``epiplan sim run --method proposed --ask ...``: answers, exit codes and one-line errors."""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest

from epiplan.cli import main

MISSIONS = Path(__file__).resolve().parents[2] / "examples" / "missions"
ONE_TASK = str(MISSIONS / "one_task.toml")
ASKED = ["ugv2@9: K[ugv2] track(ugv2, 2)", "uav1@9: K[uav1] track(ugv2, 2)",
         "uav1@0: C[uav1,ugv1,ugv2] status(ugv2, exploring)", "ugv2@10.6: K[ugv2] B[uav1] track(ugv2, 1)"]
TRUTHS = ["37: done(tau1)", "5: done(tau1)"]


@pytest.fixture(scope="module")
def one_task_run() -> tuple[int, list[str]]:
    """One ``sim run`` of the one-task story in the sound reading, verbose, with every question and world
    question the tests below ask (the same mission each of them would run): its exit code and stdout lines."""
    argv = ["sim", "run", ONE_TASK, "--no-progress", "-v"]
    for question in ASKED:
        argv += ["--ask", question]
    for truth in TRUTHS:
        argv += ["--truth", truth]
    out = io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(io.StringIO()):
        code = main(argv)
    return code, out.getvalue().splitlines()


def test_questions_are_answered_in_order(one_task_run):
    code, out = one_task_run
    assert code == 0
    assert out[-6:-3] == ["ugv2@9: K[ugv2] track(ugv2, 2): true", "uav1@9: K[uav1] track(ugv2, 2): false",
                          "uav1@0: C[uav1,ugv1,ugv2] status(ugv2, exploring): true"]


def test_an_unfinished_mission_exits_1(tmp_path, capsys):
    short = tmp_path / "short.toml"
    short.write_text(Path(ONE_TASK).read_text().replace("time_limit_s = 300.0", "time_limit_s = 5.0"))
    assert main(["sim", "run", str(short), "--no-progress"]) == 1
    assert "not completed" in capsys.readouterr().out


@pytest.mark.parametrize(("question", "message"), [
    ("ugv9@3: K[ugv9] p", "unknown robot 'ugv9'"),
    ("uav1@3: K[uav1] (track(ugv2, 1)", "line 1, column"),
    ("uav1@3: K[uav1] flying(uav1)", "unknown atom flying(uav1)"),
    ("uav1@9999: K[uav1] track(ugv2, 1)", "outside the mission"),
    ("uav1: K[uav1] track(ugv2, 1)", "expected ROBOT@TIME: FORMULA"),
    ("uav1@soon: K[uav1] track(ugv2, 1)", "the time must be a number"),
])
def test_bad_questions_exit_2_with_one_line(question, message, capsys):
    assert main(["sim", "run", ONE_TASK, "--no-progress", "--ask", question]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


@pytest.mark.parametrize(("table", "message"), [
    ("[epistemic]\nparticles = 3\nspeed_factors = [1.0, 0.6]\n", "epistemic.speed_factors"),
    ("[epistemic]\nparticles = 9\nspeed_factors = [1.0]\n", "epistemic.particles"),
    ("[epistemic]\nspeed_factors = [1.0, 0.2, 0.6]\n", "decrease"),
    ("[faults]\nplaced = [{robot = \"ugv7\", time_s = 1.0, factor = 0.5}]\n", "unknown robot 'ugv7'"),
])
def test_bad_epistemic_tables_exit_2(tmp_path, table, message, capsys):
    path = tmp_path / "bad.toml"
    path.write_text('team = ["uav", "ugv"]\n' + table)
    assert main(["sim", "run", str(path), "--no-progress"]) == 2
    assert message in capsys.readouterr().err


def test_verbose_prints_the_event_story(one_task_run):
    code, out = one_task_run
    assert code == 0
    events = "\n".join(line for line in out if line.startswith("  t="))  # (the answers come after them)
    assert out[1].startswith("  t=") and out[-7].startswith("  t=")
    assert "perceive" in events and "~track(ugv2, 1)" in events and "allocate" in events


def test_a_robot_stopped_by_a_fault_does_not_keep_the_mission_from_ending(tmp_path, capsys):
    """At zero speed a robot is failed: its teammates learn it when they meet it, do the tasks without
    it, and the mission ends with everyone who can move at home."""
    path = tmp_path / "stop.toml"
    path.write_text('team = ["uav", "ugv", "ugv", "ugv"]\n[tasks]\nrequirements = [{aerial = 1, ground = 1}]\n'
                    '[faults]\nplaced = [{robot = "ugv1", time_s = 3.0, factor = 0.0}]\n')
    assert main(["sim", "run", str(path), "--no-progress", "--ask", "ugv1@4: K[ugv1] status(ugv1, failed)",
                 "--json", str(tmp_path / "r.json")]) == 0
    assert capsys.readouterr().out.splitlines()[-1].endswith(": true")
    import json

    data = json.loads((tmp_path / "r.json").read_text())
    ugv1 = next(r for r in data["robots"] if r["name"] == "ugv1")
    assert not ugv1["at_base"] and data["completed"]


def test_the_world_is_asked_beside_the_robots_and_the_reading_changes_only_k(one_task_run, capsys):
    question = ASKED[-1]
    code, sound = one_task_run
    assert code == 0
    assert sound[-3:] == [f"{question}: false", "world@37: done(tau1): true", "world@5: done(tau1): false"]
    assert main(["sim", "run", ONE_TASK, "--no-progress", "--knowledge", "paper", "--ask", question]) == 0
    assert capsys.readouterr().out.splitlines()[-1] == f"{question}: true"


@pytest.mark.parametrize(("truth", "message"), [
    ("5: K[uav1] done(tau1)", "without modalities"),
    ("done(tau1)", "expected TIME: FORMULA"),
    ("later: done(tau1)", "the time must be a number"),
])
def test_bad_truth_questions_exit_2_with_one_line(truth, message, capsys):
    assert main(["sim", "run", ONE_TASK, "--no-progress", "--truth", truth]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]


def test_sim_run_writes_a_still_picture_and_an_animation_with_particles(tmp_path, capsys):
    from PIL import Image

    png, gif = tmp_path / "at.png", tmp_path / "m.gif"
    assert main(["sim", "run", str(ONE_TASK), "--no-progress", "--png", str(png), "--at", "10.6", "--robot", "uav1",
                 "--gif", str(gif), "--frame-every", "10"]) == 0
    out = capsys.readouterr().out
    assert f"wrote {png} (t = 10.8 s)" in out  # the first step after 10.6 s: uav1 has ruled out ugv2's p1
    with Image.open(png) as image:
        assert image.format == "PNG" and image.size == (990, 660)
    with Image.open(gif) as image:
        assert image.n_frames == 8 and image.size == (720, 480)  # every 10 s of 53.4 s, the end, the still's step


@pytest.mark.parametrize(("extra", "message"), [
    (["--png", "x.png", "--robot", "ugv9"], "--robot: unknown robot 'ugv9'"),
    (["--at", "5"], "--at: gives the time of the --png picture"),
    (["--png", "x.gif"], "pictures are written as .png or .svg"),
    (["--png", "x.png", "--at", "1e9"], "lies outside the mission"),
])
def test_sim_run_picture_options_are_checked_before_the_mission(extra, message, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["sim", "run", str(ONE_TASK), "--no-progress", *extra]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and message in err, err
