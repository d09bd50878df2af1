"""The example scripts run and tell the right ending (no plotting, no files)."""

import importlib.util
from pathlib import Path

import pytest

PUZZLES = Path(__file__).resolve().parent.parent / "examples" / "puzzles"


def load(name):
    spec = importlib.util.spec_from_file_location(name, PUZZLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize(("argv", "ending"), [
    ([], "after 2 rounds of 'nobody knows' (as the theory says)"),
    (["5", "2", "4"], "after 1 rounds of 'nobody knows' (as the theory says)"),
    (["3", "1", "2", "3"], "after 2 rounds of 'nobody knows' (as the theory says)"),
])
def test_muddy_children(argv, ending, capsys):
    lines = load("muddy_children").main(argv)
    assert lines[-1].endswith(ending + ".")


def test_sally_anne(capsys):
    lines = load("sally_anne").main()
    assert lines[-1] == "Answer: Sally will look in the basket."
    assert "  Sally knows where it is: False" in lines


def test_consecutive_numbers(capsys):
    lines = load("consecutive_numbers").main()
    assert lines[-1] == "Answer: both know both numbers: True."


@pytest.mark.parametrize("payer", ["a", "b", "c", "none"])
def test_dining_cryptographers(payer, capsys):
    lines = load("dining_cryptographers").main([payer])
    assert lines[4] == "Common knowledge whether a cryptographer paid: True"
    assert all(line.endswith("False") for line in lines[5:])


def test_muddy_children_through_the_command_line(tmp_path, capsys):
    from epiplan.cli import main

    model, father, nobody = (str(PUZZLES / f) for f in ("muddy3.toml", "father.toml", "nobody_knows.toml"))
    assert main(["update", model, father, "-o", str(tmp_path / "m1.toml")]) == 0
    assert main(["update", str(tmp_path / "m1.toml"), nobody, "-o", str(tmp_path / "m2.toml")]) == 0
    assert main(["check", str(tmp_path / "m2.toml"), "K[c1] m1 & K[c2] m2 & ~Kw[c3] m3"]) == 0
    assert main(["check", model, "[father] (K[c1] m1 | K[c2] m2)", "--actions", father]) == 1
    assert main(["check", model, "[father][nobody_knows] (K[c1] m1 & K[c2] m2)",
                 "--actions", father, "--actions", nobody]) == 0
