"""``epiplan check``, ``show`` and ``render`` on model files."""

import json
from pathlib import Path

import pytest

from epiplan.cli import main
from tests.strategies import BASIC_MODEL

MODEL = BASIC_MODEL.read_text()


@pytest.fixture
def model_file(tmp_path):
    path = tmp_path / "model.toml"
    path.write_text(MODEL)
    return str(path)


def test_check_true_exits_0(model_file, capsys):
    assert main(["check", model_file, "K[a] p"]) == 0
    out = capsys.readouterr().out
    assert "w1: true" in out and "extension (2 of 3): w1, w2" in out


def test_check_false_exits_1(model_file, capsys):
    assert main(["check", model_file, "K[a] p", "--world", "w1", "--world", "w3"]) == 1
    out = capsys.readouterr().out
    assert "w1: true" in out and "w3: false" in out


def test_check_json(model_file, capsys):
    assert main(["check", model_file, "B[a] status(ugv1,exploring)", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == {"formula": "B[a] status(ugv1, exploring)", "holds": True, "worlds": {"w1": True},
                    "extension": ["w1", "w2"]}


@pytest.mark.parametrize(("argv", "message"), [
    (["K[z] p"], "unknown agent"),
    (["K[a p"], "line 1, column 5"),
    (["p", "--world", "w9"], "unknown world 'w9'"),
])
def test_check_bad_input_exits_2(model_file, capsys, argv, message):
    assert main(["check", model_file, *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err


def test_check_bad_model_file_exits_2(tmp_path, capsys):
    path = tmp_path / "m.toml"
    path.write_text(MODEL.replace('a = [["w1", "w2"], ["w3"]]', 'a = [["w1", "w2"], ["w2", "w3"]]'))
    assert main(["check", str(path), "p"]) == 2
    err = capsys.readouterr().err
    assert "key 'knowledge.a'" in err and "'w2' is in two blocks" in err
    assert main(["check", str(tmp_path / "nope.toml"), "p"]) == 2


def test_show(model_file, capsys):
    assert main(["show", model_file]) == 0
    out = capsys.readouterr().out
    assert "3 worlds, 2 agents, 2 atoms" in out and "knowledge a: S5" in out and "knowledge b: S4" in out
    assert main(["show", model_file, "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["knowledge"]["b"]["logic"] == "S4" and data["belief"]["a"]["logic"] == "KD45"


def test_render_dot(model_file, tmp_path):
    out = tmp_path / "m.dot"
    assert main(["render", model_file, "-o", str(out)]) == 0
    text = out.read_text()
    assert text.startswith("digraph kripke") and "peripheries=2" in text and 'label="a"' in text


def test_render_bad_suffix(model_file, tmp_path, capsys):
    assert main(["render", model_file, "-o", str(tmp_path / "m.gif")]) == 2
    assert "use .png, .svg or .dot" in capsys.readouterr().err


def test_render_png(model_file, tmp_path):
    out = tmp_path / "m.png"
    assert main(["render", model_file, "-o", str(out)]) == 0
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "puzzles"


def test_update_with_upgrades_and_several_actions(tmp_path, capsys):
    out = tmp_path / "up.toml"
    assert main(["update", str(EXAMPLES / "coin.toml"), "--upgrade", "^^~p", "-o", str(out)]) == 0
    assert main(["check", str(out), "B[a] ~p & B[b] ~p & ~K[a] ~p"]) == 0  # a soft change: belief only
    assert main(["update", str(EXAMPLES / "coin.toml"), "--upgrade", "^^~p", "--upgrade", "^p", "-o", str(out)]) == 0
    assert main(["check", str(out), "B[a] p"]) == 0  # the later upgrade wins
    both = tmp_path / "both.toml"
    assert main(["update", str(EXAMPLES / "coin.toml"), str(EXAMPLES / "peek.toml"), str(EXAMPLES / "peek.toml"),
                 "-o", str(both)]) == 0
    capsys.readouterr()
    for argv in (["--upgrade", "p"], ["--upgrade", "^^p &"], []):
        assert main(["update", str(EXAMPLES / "coin.toml"), *argv, "-o", str(out)]) == 2
    assert "expected ^^FORMULA" in capsys.readouterr().err


def test_check_notes_an_atom_the_model_never_mentions(model_file, capsys):
    assert main(["check", model_file, "zzz | K[a] p"]) == 0
    err = capsys.readouterr().err
    assert "atom zzz occurs in no world" in err
    main(["check", model_file, "K[a] p"])
    assert "occurs in no world" not in capsys.readouterr().err


def test_show_summarises_an_action_file(capsys):
    assert main(["show", str(EXAMPLES / "peek.toml")]) == 0
    text = capsys.readouterr().out
    assert "action peek: 2 events, designated saw_p, saw_not_p" in text and "saw_p: pre p" in text
    assert main(["show", str(EXAMPLES / "peek.toml"), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["events"]["saw_not_p"]["pre"] == "~p" and info["relations"]["a"]["logic"] == "S5"


def test_render_draws_an_action_file(tmp_path, capsys):
    png, dot = tmp_path / "peek.png", tmp_path / "peek.dot"
    assert main(["render", str(EXAMPLES / "peek.toml"), "-o", str(png)]) == 0
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert main(["render", str(EXAMPLES / "peek.toml"), "-o", str(dot)]) == 0
    text = dot.read_text()
    assert 'label="saw_p\\npre p", peripheries=2' in text and 'label="others"' in text


def test_models_and_actions_draw_themselves_in_notebooks():
    from del_core.io.files import load_action, load_model

    assert "<svg" in load_model(str(BASIC_MODEL))._repr_svg_()
    assert "<svg" in load_action(EXAMPLES / "peek.toml")._repr_svg_()
