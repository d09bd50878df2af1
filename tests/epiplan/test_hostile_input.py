"""Hostile input to the command line: one-line errors with exit status 2, never a traceback (issue 25)."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest

from del_core.io.documents import MAX_NESTING
from epiplan.cli import main

MODEL = Path(__file__).resolve().parents[2] / "examples" / "models" / "basic.toml"


def _one_line_error(capsys: pytest.CaptureFixture[str], argv: list[str]) -> str:
    """Run ``epiplan argv``, check it exits 2 with exactly one line on stderr, and return that line."""
    status = main(argv)
    err = capsys.readouterr().err
    assert status == 2, err
    assert len(err.strip().splitlines()) == 1, err
    return err.strip()


@pytest.mark.parametrize(("name", "text"), [
    ("deep.json", "[" * 100_000 + "]" * 100_000),
    ("deep.toml", "agents = " + "[" * 5_000 + "]" * 5_000 + "\n"),
    ("shallow_but_over.json", '{"agents": ' + "[" * (MAX_NESTING + 1) + "]" * (MAX_NESTING + 1) + "}"),
])
@pytest.mark.parametrize("command", ["check", "show"])
def test_deeply_nested_model_files_are_a_one_line_error(tmp_path, capsys, name, text, command):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    argv = [command, str(path), *(["p"] if command == "check" else [])]
    line = _one_line_error(capsys, argv)
    assert str(path) in line and "nested too deeply" in line


def test_a_deeply_nested_mission_file_is_a_one_line_error(tmp_path, capsys):
    path = tmp_path / "deep.toml"
    path.write_text("team = " + "[" * 5_000 + "]" * 5_000 + "\n", encoding="utf-8")
    line = _one_line_error(capsys, ["sim", "run", str(path), "--no-progress"])
    assert str(path) in line and "nested too deeply" in line


def test_a_deeply_nested_action_file_is_a_one_line_error(tmp_path, capsys):
    path = tmp_path / "act.json"
    path.write_text('{"events": ' + "[" * 10_000 + "]" * 10_000 + "}", encoding="utf-8")
    line = _one_line_error(capsys, ["check", str(MODEL), "p", "--actions", str(path)])
    assert "nested too deeply" in line


@pytest.mark.parametrize(("option", "question", "words"), [
    ("--ask", "uav1@99999: K[uav1] done(tau1)", "outside the mission (0 to its time limit, 300 s)"),
    ("--ask", "ugv7@5: done(tau1)", "unknown robot 'ugv7'"),
    ("--ask", "uav1@5: K[bob] done(tau1)", "unknown agent(s) 'bob'"),
    ("--ask", "uav1@5: K[uav1] foo", "unknown atom foo"),
    ("--truth", "5: track(ugv1, 9)", "unknown atom track(ugv1, 9)"),
    ("--truth", "1e9: done(tau1)", "outside the mission"),
])
def test_questions_are_checked_before_the_mission_runs(capsys, monkeypatch, option, question, words):
    import robotics_adapter.simulator as simulator

    def never(*args: object, **kwargs: object) -> None:
        raise AssertionError("the mission ran before the question was checked")

    monkeypatch.setattr(simulator.Simulator, "run", never)
    line = _one_line_error(capsys, ["sim", "run", "--no-progress", f"{option}={question}"])
    assert line.startswith(f"epiplan sim: error: {option}: ") and words in line


@pytest.mark.parametrize("argv", [["parse", "p", "-v"], ["check", str(MODEL), "p", "-v"], ["-v", "parse", "p"]])
def test_verbose_is_accepted_before_and_after_the_sub_command(capsys, argv):
    assert main(argv) == 0


def test_verbose_check_logs_what_was_loaded_and_how_long_it_took(caplog):
    caplog.set_level(logging.INFO)  # in-process, pytest's handler takes the log lines
    assert main(["check", str(MODEL), "K[a] p", "-v"]) == 0
    err = caplog.text
    assert f"loaded {MODEL}: 3 worlds" in err and "checked at every world in" in err


def test_a_formula_longer_than_the_argument_limit_is_read_from_a_file(tmp_path, capsys):
    path = tmp_path / "long.txt"
    path.write_text("# " + "x" * 140_000 + "\n~~p\n", encoding="utf-8")  # over Linux's 131,072-byte argument
    assert main(["parse", "-f", str(path), "--json"]) == 0
    assert '"modal_depth": 0' in capsys.readouterr().out
    assert main(["check", str(MODEL), "-f", str(path)]) in (0, 1)


def test_a_formula_is_read_from_stdin(capsys, monkeypatch):
    import io

    monkeypatch.setattr("sys.stdin", io.StringIO("K[a] p\n"))
    assert main(["check", str(MODEL), "-f", "-"]) == 0
    assert "w1: true" in capsys.readouterr().out


@pytest.mark.parametrize(("argv", "words"), [
    (["parse"], "give a formula, or -f FILE"),
    (["parse", "p", "-f", "x.txt"], "not both"),
    (["parse", "-f", "/no/such/formula.txt"], "No such file"),
])
def test_formula_input_errors_are_one_line(capsys, argv, words):
    assert words in _one_line_error(capsys, argv)


def test_ctrl_c_during_a_mission_ends_it_with_one_line_and_status_130():
    import signal
    import subprocess
    import sys

    process = subprocess.Popen([sys.executable, "-m", "epiplan", "sim", "run", "-v", "--no-progress", "--seed", "11",
                                "--team", "uav,uav,uav,ugv,ugv,ugv,ugv,ugv"],  # several seconds of work
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               # SIGINT as a terminal leaves it (a shell's '&' leaves it ignored, for good)
                               preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    assert process.stderr is not None
    first = process.stderr.readline()  # the first logged event: the mission is under way
    process.send_signal(signal.SIGINT)
    out, err = process.communicate(timeout=30)
    assert first and process.returncode == 130, err
    assert err.strip().splitlines()[-1] == "epiplan sim: interrupted"
    assert "Traceback" not in err
