"""The command line on knowledge-structure files and SMCDEL files: check, --state, convert, exit codes."""

from __future__ import annotations

from pathlib import Path

from del_core.symbolic.files import load_structure
from epiplan.cli import main

EXAMPLES = Path(__file__).parents[2] / "examples"
MUDDY = EXAMPLES / "structures" / "muddy3.toml"
README = EXAMPLES / "smcdel" / "muddy_readme.smcdel.txt"


def test_check_on_a_structure_file_answers_at_its_state_and_lists_the_extension(capsys):
    # child 1 sees m2 but cannot know whether it is muddy itself
    assert main(["check", str(MUDDY), "K[c1] m2 & ~Kw[c1] m1"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("at state {m1, m2}: true") and "extension: 4 of 8 states" in out
    assert main(["check", str(MUDDY), "K[c1] m1"]) == 1  # nobody sees their own forehead


def test_state_option_picks_another_state(capsys):
    assert main(["check", str(MUDDY), "m3", "--state", "m3"]) == 0
    assert capsys.readouterr().out.startswith("at state {m3}: true")
    assert main(["check", str(MUDDY), "m3", "--state", "m1, m2"]) == 1


def test_the_muddy_children_story_on_the_structure(capsys):
    story = "[!m1 | m2 | m3] [!~Kw[c1] m1 & ~Kw[c2] m2 & ~Kw[c3] m3] (K[c1] m1 & K[c2] m2 & ~Kw[c3] m3)"
    assert main(["check", str(MUDDY), story]) == 0  # the two muddy children know after one round


def test_an_smcdel_file_prints_smcdels_answers_in_order(capsys):
    assert main(["check", str(README)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("At which states is") and lines[1:3] == ["[]", "[1]"]
    assert lines[4].startswith("Is ") and lines[4].endswith("valid on F?") and lines[5] == "True"


def test_convert_writes_a_structure_file_with_the_same_answers(tmp_path, capsys):
    out = tmp_path / "muddy.toml"
    assert main(["convert", str(README), "-o", str(out)]) == 0
    ks = load_structure(out)
    assert [str(a) for a in ks.vocabulary] == ["p1", "p2", "p3"]
    assert ks.states("[!p1 | p2 | p3] Kw[alice] p1") == [frozenset(), frozenset({"p1"})]


def test_bad_input_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.smcdel.txt"
    bad.write_text("VARS 1,2\nLAW AND(1\n")
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "line 3, column 1" in err and "expected" in err and "Traceback" not in err
    assert main(["check", str(README), "p"]) == 2  # an SMCDEL file carries its own queries
    assert main(["check", str(MUDDY)]) == 2  # a structure needs a formula
    assert main(["check", str(MUDDY), "K[c1] m1", "--world", "w"]) == 2  # worlds are for models: --state
    assert main(["check", str(MUDDY), "m1", "--state", "m9"]) == 2  # not in the vocabulary
    assert main(["convert", str(MUDDY), "-o", str(tmp_path / "x.toml")]) == 2
    assert "error" in capsys.readouterr().err
