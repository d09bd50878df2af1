"""Action files and ``epiplan update`` / ``epiplan check --actions``."""

import pytest

from del_core import ModelFileError
from del_core.explicit.actions import private_announcement
from del_core.io.files import action_from_dict, action_to_dict, load_action, load_model, save_action
from epiplan.cli import main

PEEK = """
name = "peek"
events = ["saw_p", "saw_not_p"]
designated = ["saw_p", "saw_not_p"]
[precondition]
saw_p = "p"
saw_not_p = "~p"
[relations]
a = [["saw_p"], ["saw_not_p"]]
others = [["saw_p", "saw_not_p"]]
"""

COIN = """
agents = ["a", "b"]
designated = ["heads"]
[worlds]
heads = ["p"]
tails = []
[knowledge]
a = [["heads", "tails"]]
b = [["heads", "tails"]]
"""


@pytest.fixture
def files(tmp_path):
    (tmp_path / "peek.toml").write_text(PEEK)
    (tmp_path / "coin.toml").write_text(COIN)
    return tmp_path


def test_load_action(files):
    action = load_action(files / "peek.toml")
    assert action.name == "peek" and action.events == ("saw_p", "saw_not_p")
    assert str(action.precondition("saw_not_p")) == "~p" and action.relation("zed") is action.others


@pytest.mark.parametrize("suffix", [".toml", ".json"])
@pytest.mark.parametrize("soft", [False, True])
def test_action_round_trip(tmp_path, suffix, soft):
    action = private_announcement("p & q", ["a"], soft=soft)
    save_action(action, tmp_path / f"x{suffix}")
    again = load_action(tmp_path / f"x{suffix}")
    assert action_to_dict(again) == action_to_dict(action)
    assert (again.plausibility("zed") is not None) == soft


@pytest.mark.parametrize(("change", "key", "problem"), [
    ({"events": []}, "events", "must not be empty"),
    ({"designated": ["nope"]}, "designated", "unknown event 'nope'"),
    ({"precondition": {"saw_p": "p &"}}, "precondition.saw_p", "bad formula"),
    ({"precondition": {"zz": "p"}}, "precondition.zz", "unknown event"),
    ({"relations": {"a": [["saw_p"]]}}, "relations.a", "'saw_not_p' is in no block"),
    ({"relations": {"a": {"edges": [["saw_p", "x"]]}}}, "relations.a.edges[0]", "unknown event 'x'"),
    ({"postcondition": {"saw_p": {"q r": "true"}}}, "postcondition.saw_p[0]", "bad atom"),
    ({"plausibility": {"a": {"saw_p": "x", "saw_not_p": 0}}}, "plausibility.a.saw_p", "integer"),
    ({"name": "not an id"}, "name", "identifier"),
    ({"colour": "red"}, "colour", "unknown key"),
])
def test_bad_action_files(change, key, problem):
    data = {"name": "peek", "events": ["saw_p", "saw_not_p"], "designated": ["saw_p"],
            "precondition": {"saw_p": "p", "saw_not_p": "~p"},
            "relations": {"a": [["saw_p"], ["saw_not_p"]], "others": [["saw_p", "saw_not_p"]]}}
    data.update(change)
    with pytest.raises(ModelFileError) as info:
        action_from_dict(data, "peek.toml")
    assert info.value.key == key and problem in info.value.problem


def test_cli_update_writes_a_model(files, capsys):
    out = files / "after.json"
    assert main(["update", str(files / "coin.toml"), str(files / "peek.toml"), "-o", str(out)]) == 0
    assert "2 worlds" in capsys.readouterr().out
    after = load_model(out)
    assert after.holds("K[a] p & ~K[b] p & K[b] Kw[a] p")
    assert main(["update", str(files / "coin.toml"), str(files / "peek.toml"), "-o", str(out), "--contract"]) == 0


def test_cli_check_with_actions(files, capsys):
    coin, peek = str(files / "coin.toml"), str(files / "peek.toml")
    assert main(["check", coin, "[peek] (K[a] p & ~K[b] p)", "--actions", peek]) == 0
    assert main(["check", coin, "<peek:saw_not_p> true", "--actions", peek]) == 1
    capsys.readouterr()
    assert main(["check", coin, "[peek] p"]) == 2
    assert "no such action" in capsys.readouterr().err
    assert main(["check", coin, "[peek:nope] p", "--actions", peek]) == 2
    assert "no event 'nope'" in capsys.readouterr().err


def test_cli_update_impossible_action_exits_2(files, capsys):
    (files / "liar.toml").write_text('events = ["e"]\ndesignated = ["e"]\n[precondition]\ne = "~p"\n'
                                     '[relations]\nothers = [["e"]]\n')
    assert main(["update", str(files / "coin.toml"), str(files / "liar.toml"), "-o", str(files / "x.toml")]) == 2
    assert "cannot happen" in capsys.readouterr().err
