"""SMCDEL files as epiplan's knowledge-structure files: the keys the symbolic backend reads, formulas in
epiplan's language, the queries as comments; the result loads and answers as the SMCDEL file does."""

from __future__ import annotations

import json
import tomllib
from pathlib import Path

import pytest

from del_core import parse
from del_core.smcdel import (
    SmcdelFileError,
    convert_smcdel_file,
    load_smcdel,
    parse_smcdel,
    structure_document,
    to_structure_file,
    translate_file,
)

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "smcdel"


def test_the_readme_example_as_a_toml_structure_file(tmp_path):
    out = tmp_path / "muddy.toml"
    convert_smcdel_file(EXAMPLES / "muddy_readme.smcdel.txt", out)
    text = out.read_text(encoding="utf-8")
    data = tomllib.loads(text)
    assert data == {"vocabulary": ["p1", "p2", "p3"], "law": "true",
                    "observables": {"alice": ["p2", "p3"], "bob": ["p1", "p3"], "carol": ["p1", "p2"]}}
    comments = [line for line in text.splitlines() if line.startswith("#")]
    assert comments[0].startswith("# Knowledge structure converted from ") and "p<n>" in comments[0]
    assert comments[2] == "#   WHERE? (the states where it holds): [!p1 | p2 | p3] Kw[alice] p1"
    assert comments[3].startswith("#   VALID? (at every state): [!p1 | p2 | p3] [!~Kw[alice] p1 & ~Kw[bob] p2")


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.smcdel.txt")), ids=lambda p: p.name)
def test_every_example_converts_and_its_structure_answers_the_same(path, tmp_path):
    symbolic = pytest.importorskip("del_core.symbolic.files")
    out = tmp_path / "structure.toml"
    convert_smcdel_file(path, out)
    ks = symbolic.load_structure(out)
    translated = translate_file(load_smcdel(path))
    assert [str(a) for a in ks.vocabulary] == translated.vocabulary
    updates = []
    for query in translated.queries:  # the file's own valid queries, asked of the loaded structure
        if query.kind == "UPDATE!":
            updates.append(query.formula)
        if query.kind == "VALID?" and not updates:
            expected = ks.holds(query.formula, None, actions=dict(translated.actions))
            assert isinstance(expected, bool)
            reference = symbolic.KnowledgeStructure(translated.vocabulary, translated.law, translated.observables)
            assert reference.holds(query.formula, None, actions=dict(translated.actions)) == expected


def test_json_holds_the_structure_alone(tmp_path):
    parsed = parse_smcdel("VARS 2,1 LAW ONEOF (1,2) OBS a: 1 b: 2, 2 VALID? a knows whether 2")
    out = tmp_path / "s.json"
    to_structure_file(parsed, out)
    data = json.loads(out.read_text(encoding="utf-8"))
    assert data == {"vocabulary": ["p2", "p1"], "law": "(p1 | p2) & ~(p1 & p2)",
                    "observables": {"a": ["p1"], "b": ["p2"]}}
    assert parse(data["law"]) == translate_file(parsed).law


def test_group_announcements_are_named_in_the_comments(tmp_path):
    parsed = parse_smcdel("VARS 1,2 LAW Top OBS a: 1 b: 2\nTRUE? {1,2} [a ! 2] a knows that 2")
    out = tmp_path / "g.toml"
    to_structure_file(parsed, out)
    text = out.read_text(encoding="utf-8")
    assert "#   TRUE? at state [p1, p2]: [smcdel_announce_1:yes] K[a] p2" in text
    assert ("#   where smcdel_announce_1 is the semi-private announcement of p2 to a "
            "(del_core.explicit.actions.semi_private_announcement)") in text


def test_agents_named_like_epiplan_keywords_still_read_back(tmp_path):
    parsed = parse_smcdel("VARS 1 LAW Top OBS and: 1 true: 1\nVALID? and knows that true knows that 1")
    assert structure_document(parsed)["observables"] == {"and": ["p1"], "true": ["p1"]}
    to_structure_file(parsed, tmp_path / "x.toml")
    assert "#   VALID? (at every state): K[and] K[true] p1" in (tmp_path / "x.toml").read_text(encoding="utf-8")


def test_unknown_file_types_are_refused(tmp_path):
    with pytest.raises(SmcdelFileError, match="unknown file type '.yaml'"):
        to_structure_file(parse_smcdel("VARS 1 LAW Top OBS a: 1"), tmp_path / "x.yaml")
