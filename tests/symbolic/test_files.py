"""Knowledge-structure files and the check the command line will run on them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from del_core.errors import EpiplanError, ModelFileError
from del_core.examples import muddy_children
from del_core.language import syntax as s
from del_core.symbolic import KnowledgeStructure
from del_core.symbolic.files import (
    check_structure_file,
    is_structure_file,
    load_structure,
    save_structure,
    structure_from_dict,
    structure_to_dict,
)
from del_core.symbolic.laws import bdd_formula

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "structures" / "muddy3.toml"
GOOD = {"vocabulary": ["p", "q"], "law": "p | q", "observables": {"a": ["p"]}, "state": ["p"]}


def test_the_example_file():
    ks = load_structure(EXAMPLE)
    assert ks.state == frozenset({"m1", "m2"}) and len(ks) == 8 and is_structure_file(EXAMPLE)
    holds, text = check_structure_file(EXAMPLE, "[!m1 | m2 | m3] [!~Kw[c1] m1 & ~Kw[c2] m2 & ~Kw[c3] m3] K[c1] m1")
    assert holds and text.startswith("at state {m1, m2}: true")
    holds, text = check_structure_file(EXAMPLE, "K[c1] m1")
    assert not holds and "extension: 0 of 8 states" in text
    holds, text = check_structure_file(EXAMPLE, "K[c1] m2", state=["m2"])
    assert holds and text.startswith("at state {m2}: true") and "  {m2}" in text


def test_valid_when_the_file_has_no_state(tmp_path):
    path = tmp_path / "ks.json"
    path.write_text(json.dumps({k: v for k, v in GOOD.items() if k != "state"}))
    holds, text = check_structure_file(path, "p | q")
    assert holds and text.startswith("valid on all 3 states: true")
    assert not check_structure_file(path, "p")[0]


@pytest.mark.parametrize("suffix", [".toml", ".json"])
def test_save_and_load_round_trip(tmp_path, suffix):
    ks = structure_from_dict(GOOD)
    path = tmp_path / f"ks{suffix}"
    save_structure(ks, path)
    again = load_structure(path)
    assert again.state == ks.state and again.extension("K[a] p").count == ks.extension("K[a] p").count
    # a law known only as a BDD is written as a formula read off it
    announced = ks.announce("K[a] p")
    assert announced.law_formula is None
    save_structure(announced, path)
    assert len(load_structure(path)) == len(announced) == 2
    with pytest.raises(ModelFileError, match="unknown file type"):
        save_structure(ks, tmp_path / "ks.txt")


def test_law_formulas_read_off_bdds():
    ks = muddy_children.structure(4).announce("m1 | m2 | m3 | m4")
    again = KnowledgeStructure(ks.vocabulary, ks.formula_of(ks.law), {})
    assert len(again) == len(ks) == 15
    assert str(ks.formula_of(ks.manager.true)) == "true" and str(ks.formula_of(ks.manager.false)) == "false"
    m = ks.manager  # the function under the method takes the manager and the atom of each variable
    assert bdd_formula(m, m.true, {}) is s.TOP and bdd_formula(m, m.false, {}) is s.BOTTOM
    assert structure_to_dict(ks)["law"] == "true & (m1 | m2 | m3 | m4)"


@pytest.mark.parametrize(("change", "key", "match"), [
    ({"vocabulary": None}, "vocabulary", "list of atoms"),
    ({"vocabulary": ["p", "p"]}, "vocabulary", "twice"),
    ({"law": 3}, "law", "must be text"),
    ({"law": "p &"}, "law", "bad formula"),
    ({"law": "K[a] p"}, "law", "modality"),
    ({"law": "r"}, "law", "'r' is not in the vocabulary"),
    ({"observables": {"a": ["r"]}}, "observables.a", "'r' is not in the vocabulary"),
    ({"observables": {"a": "p"}}, "observables.a", "list of atoms"),
    ({"observables": ["a"]}, "observables", "must be a table"),
    ({"observables": {"a b": []}}, "observables", "identifiers"),
    ({"state": ["r"]}, "state", "'r' is not in the vocabulary"),
    ({"state": []}, "state", "does not satisfy the law"),
    ({"worlds": {}}, "worlds", "unknown key"),
])
def test_bad_files_name_the_key(tmp_path, change, key, match):
    data = {**GOOD, **change}
    if change.get("vocabulary", 0) is None:
        data["vocabulary"] = 3
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ModelFileError, match=match) as info:
        load_structure(path)
    assert info.value.key == key and info.value.path == str(path)


def test_unreadable_files(tmp_path):
    missing = tmp_path / "missing.toml"
    with pytest.raises(ModelFileError, match="cannot read"):
        load_structure(missing)
    bad = tmp_path / "bad.toml"
    bad.write_text("vocabulary = [")
    with pytest.raises(ModelFileError, match="invalid TOML"):
        load_structure(bad)
    (tmp_path / "list.json").write_text("[1]")
    with pytest.raises(ModelFileError, match="must be a table"):
        load_structure(tmp_path / "list.json")
    (tmp_path / "x.yaml").write_text("")
    with pytest.raises(ModelFileError, match="unknown file type"):
        load_structure(tmp_path / "x.yaml")
    (tmp_path / "bin.json").write_bytes(b"\xff\xfe")
    with pytest.raises(ModelFileError, match="UTF-8"):
        load_structure(tmp_path / "bin.json")
    (tmp_path / "novocab.json").write_text("{}")
    with pytest.raises(ModelFileError, match="missing key"):
        load_structure(tmp_path / "novocab.json")
    assert not is_structure_file(missing)
    model = tmp_path / "model.toml"
    model.write_text('agents = ["a"]\n[worlds]\nw = []\n')
    assert not is_structure_file(model)
    with pytest.raises(EpiplanError, match="line 1"):
        check_structure_file(EXAMPLE, "K[c1")
