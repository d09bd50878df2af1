"""``render`` and ``show`` on every file in examples/ (models, actions, structures, SMCDEL), ``render --formula``,
the BDD pictures, and ``check --json``/``--explain`` on knowledge structures."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from del_core.symbolic import KnowledgeStructure
from epiplan.cli import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
INPUTS = sorted([*EXAMPLES.glob("models/*.toml"), *EXAMPLES.glob("puzzles/*.toml"),
                 *EXAMPLES.glob("structures/*.toml"), *EXAMPLES.glob("smcdel/*.smcdel.txt")])
MUDDY = EXAMPLES / "structures" / "muddy3.toml"
DINERS = EXAMPLES / "smcdel" / "dining_cryptographers.smcdel.txt"


def test_every_kind_of_example_is_covered():
    kinds = {path.parent.name for path in INPUTS}
    assert kinds == {"models", "puzzles", "structures", "smcdel"} and len(INPUTS) >= 15


@pytest.mark.parametrize("path", INPUTS, ids=lambda p: f"{p.parent.name}/{p.name}")
def test_render_and_show_every_example(path, tmp_path, capsys):
    out = tmp_path / "picture.png"
    assert main(["render", str(path), "-o", str(out)]) == 0
    assert capsys.readouterr().out.startswith(f"wrote {out}")
    with Image.open(out) as image:
        assert image.format == "PNG"
        assert 100 <= min(image.size) and max(image.size) <= 6000, image.size
        low, high = image.convert("L").getextrema()
        assert high - low > 100  # something drawn, not a blank page
    assert main(["show", str(path), "--json"]) == 0
    assert json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("path", [MUDDY, DINERS], ids=["structure", "smcdel"])
def test_structures_also_draw_as_svg_and_dot(path, tmp_path):
    assert main(["render", str(path), "-o", str(tmp_path / "p.svg")]) == 0
    svg = (tmp_path / "p.svg").read_text(encoding="utf-8")
    assert "<svg" in svg and len(svg) > 2000
    assert main(["render", str(path), "-o", str(tmp_path / "p.dot"), "--bdd"]) == 0
    assert (tmp_path / "p.dot").read_text(encoding="utf-8").startswith("digraph bdd {")


def test_a_small_structure_is_drawn_as_its_model_with_the_formula_worlds_shaded(tmp_path, capsys):
    out = tmp_path / "m.dot"
    assert main(["render", str(MUDDY), "-o", str(out), "--formula", "K[c1] m2 & ~Kw[c1] m1"]) == 0
    assert "the explicit model of 8 states" in capsys.readouterr().out
    dot = out.read_text(encoding="utf-8")
    shaded = [line.split('label="')[1].split("\\n")[0] for line in dot.splitlines() if "#b9e6c3" in line]
    assert sorted(shaded) == ["{m1,m2,m3}", "{m1,m2}", "{m2,m3}", "{m2}"]  # where c1 sees m2 but not m1
    assert "shaded: K[c1] m2 & ~Kw[c1] m1 holds (4 of 8 worlds)" in dot


def test_render_formula_shades_an_explicit_model(tmp_path):
    model = EXAMPLES / "puzzles" / "muddy3.toml"
    assert main(["render", str(model), "-o", str(tmp_path / "m.dot"), "--formula", "m1"]) == 0
    assert (tmp_path / "m.dot").read_text(encoding="utf-8").count("#b9e6c3") == 4


def test_bdd_pictures_of_the_law_and_of_where_a_formula_holds(tmp_path, capsys):
    out = tmp_path / "b.dot"
    assert main(["render", str(DINERS), "-o", str(out), "--formula", "K[anna] p1"]) == 0
    assert "the BDDs of 32 states" in capsys.readouterr().out  # past 16 states: the BDDs
    dot = out.read_text(encoding="utf-8")
    assert 'r0 [label="law"' in dot and 'r1 [label="law & K[anna] p1"' in dot
    assert "p1  (seen by anna)" in dot and "tested by no node" not in dot.split("dashed")[0]


def test_the_bdd_of_a_structure_as_data():
    ks = KnowledgeStructure(["p", "q"], "p <-> q", {"a": ["p"], "b": ["p", "q"]})
    d = ks.diagram()
    assert [(n.atom, n.level) for n in d.nodes] == [("p", 0), ("q", 1), ("q", 1)]  # no complement edges
    assert d.levels == (("p", ("a", "b")), ("q", ("b",)))
    assert "<svg" in ks._repr_svg_()  # Jupyter: 2 states, drawn as the explicit model
    big = KnowledgeStructure([f"x{i}" for i in range(20)], "x0 | x19", {"a": ["x0"]})
    assert "node-0" in big._repr_svg_()  # 2^20 states: the law's BDD


def test_a_bdd_too_large_to_draw_is_a_one_line_error(tmp_path, capsys):
    n = 9  # (a1 & b1) | ... | (an & bn) with every a before every b: 2^n nodes
    atoms = [f"a{i}" for i in range(n)] + [f"b{i}" for i in range(n)]
    law = " | ".join(f"(a{i} & b{i})" for i in range(n))
    (tmp_path / "big.toml").write_text(f"vocabulary = {json.dumps(atoms)}\nlaw = {json.dumps(law)}\n")
    assert main(["render", str(tmp_path / "big.toml"), "-o", str(tmp_path / "b.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "more than 200 nodes" in err and not (tmp_path / "b.png").exists()


@pytest.mark.parametrize(("argv", "message"), [
    (["render", str(MUDDY), "--formula", "K[c1", "-o", "x.png"], "line 1, column"),
    (["render", str(EXAMPLES / "puzzles" / "peek.toml"), "--formula", "p", "-o", "x.png"], "not the events"),
    (["render", str(EXAMPLES / "models" / "basic.toml"), "--bdd", "-o", "x.png"], "--bdd draws knowledge"),
    (["render", str(MUDDY), "--formula", "K[zed] m1", "-o", "x.png"], "zed"),
    (["check", str(MUDDY), "m1", "--world", "w"], "--state"),
])
def test_bad_picture_input_is_one_line_and_exit_2(argv, message, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err  # one line (for a formula, then the text and a caret under the column)
    assert err.startswith(f"epiplan {argv[0]}: error: ") and message in err and "Traceback" not in err, err
    assert err.count("\n") == (3 if "column" in message else 1)
    assert not (tmp_path / "x.png").exists()


def test_check_json_on_a_structure(capsys):
    assert main(["check", str(MUDDY), "K[c1] m2 & ~Kw[c1] m1", "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["holds"] is True and answer["worlds"] == {"{m1,m2}": True}
    assert answer["extension_size"] == 4 and answer["states"] == 8 and "{m2}" in answer["extension"]
    assert main(["check", str(MUDDY), "K[c1] m1", "--json", "--state", "m1"]) == 1
    assert json.loads(capsys.readouterr().out)["worlds"] == {"{m1}": False}


def test_check_explain_on_a_structure_reads_the_explicit_model(tmp_path, capsys):
    assert main(["check", str(MUDDY), "K[c1] m1", "--explain"]) == 1
    out = capsys.readouterr().out
    assert "K[c1] m1 is false at {m1,m2}: c1 considers {m2} possible" in out and "m1 is false at {m2}" in out
    (tmp_path / "ks.toml").write_text('vocabulary = ["p", "q"]\nlaw = "p | q"\n[observables]\na = ["p"]\n')
    assert main(["check", str(tmp_path / "ks.toml"), "K[a] p", "--explain", "--json"]) == 1  # no state: validity
    answer = json.loads(capsys.readouterr().out)
    (tree,) = answer["explanations"]  # at the first state where it fails
    assert answer["worlds"] == {} and tree["world"] == "{q}" and not tree["holds"]
    assert main(["check", str(MUDDY), "K[c3] m1", "--explain-true"]) == 0
    assert "K[c3] m1 is true at {m1,m2}" in capsys.readouterr().out


def test_show_a_structure_and_an_smcdel_file(capsys):
    assert main(["show", str(MUDDY)]) == 0
    out = capsys.readouterr().out
    assert out.startswith("knowledge structure: 8 states, 3 agents, 3 atoms")
    assert "knowledge c1: S5, observes m2, m3" in out and "state: m1, m2" in out
    assert main(["show", str(DINERS), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["states"] == 32 and info["observables"]["anna"] == ["p1", "p4", "p5"] and info["state"] is None
