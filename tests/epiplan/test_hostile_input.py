"""Hostile input to the command line: one-line errors with exit status 2, never a traceback (issue 25)."""

from __future__ import annotations

from pathlib import Path

import pytest

from del_core.documents import MAX_NESTING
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
