"""The command line on belief-structure files: check (answers, --state, --json, --explain), show, and
errors naming the key (exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from del_core.errors import ModelFileError
from del_core.symbolic.belief import BeliefStructure
from del_core.symbolic.files import belief_structure_from_dict, load_any_structure
from epiplan.cli import main

SALLY = Path(__file__).parents[2] / "examples" / "structures" / "sally_anne.toml"


@pytest.mark.parametrize(("formula", "status"), [
    ("B[sally] basket & ~K[sally] basket & K[anne] B[sally] basket", 0),  # the false belief, as Anne knows
    ("B[sally] K[anne] basket", 0),  # Sally believes Anne knows the marble is in the basket
    ("B[child] ~basket & ~K[child] ~basket & B[child]{basket} basket & ~SB[child] basket", 0),  # plausibility
    ("B[sally] ~basket", 1),
    ("K[anne] basket", 1),
])
def test_check_on_the_false_belief_story(formula, status, capsys):
    assert main(["check", str(SALLY), formula]) == status
    assert capsys.readouterr().out.startswith(f"at state {{}}: {'true' if status == 0 else 'false'}")


def test_state_json_and_explain(capsys):
    assert main(["check", str(SALLY), "K[anne] basket", "--state", "basket", "--json"]) == 0
    answer = json.loads(capsys.readouterr().out)
    assert answer["worlds"] == {"{basket}": True} and answer["extension"] == ["{basket}"] and answer["states"] == 2
    assert main(["check", str(SALLY), "B[sally] ~basket", "--explain"]) == 1
    assert "B[sally] ~basket is false at {}" in capsys.readouterr().out


def test_show(capsys):
    assert main(["show", str(SALLY), "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["states"] == 2 and info["state"] == [] and info["belief"] == {"sally": "KD45", "child": "plausibility"}
    assert main(["show", str(SALLY)]) == 0
    assert capsys.readouterr().out.startswith("belief structure: 2 states, 3 agents, 1 atoms")


def test_the_file_reads_as_the_structure_built_in_python():
    built = BeliefStructure(["basket"], "true", {"sally": "true", "anne": "basket <-> basket_", "child": "true"},
                            beliefs={"sally": "basket_"}, plausibility={"child": ["~basket"]}, state=[])
    read = load_any_structure(SALLY)
    assert isinstance(read, BeliefStructure)
    for f in ("B[sally] basket", "K[sally] basket", "B[child] ~basket", "K[anne] ~basket",
              "CB[sally,child] ~K[anne] basket"):
        assert read.holds_at(f, [[], ["basket"]]) == built.holds_at(f, [[], ["basket"]]), f


AGENTS = {"a": {"relation": "p_"}}


@pytest.mark.parametrize(("data", "key", "problem"), [
    ({"vocabulary": ["p"], "agents": AGENTS, "observables": {}}, "observables", "unknown key"),
    ({"agents": AGENTS}, "vocabulary", "missing key"),
    ({"vocabulary": "p", "agents": AGENTS}, "vocabulary", "list of atoms"),
    ({"vocabulary": ["p", "p"], "agents": AGENTS}, "vocabulary", "listed twice"),
    ({"vocabulary": ["p"], "law": "K[a] p", "agents": AGENTS}, "law", "boolean formula"),
    ({"vocabulary": ["p"], "law": "p &", "agents": AGENTS}, "law", "bad formula"),
    ({"vocabulary": ["p"], "law": "q", "agents": AGENTS}, "law", "not in the vocabulary"),
    ({"vocabulary": ["p"], "agents": {}}, "agents", "table of agents"),
    ({"vocabulary": ["p"], "agents": {"a": "p_"}}, "agents.a", "must be a table"),
    ({"vocabulary": ["p"], "agents": {"a": {}}}, "agents.a.relation", "missing key"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": "p_", "observes": []}}}, "agents.a.observes", "unknown key"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": "q_"}}}, "agents.a.relation", "not in the vocabulary"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": 1}}}, "agents.a.relation", "must be text"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": "p_", "belief": "B[a] p"}}}, "agents.a.belief", "boolean"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": "p_", "belief": "p_", "plausibility": []}}}, "agents.a",
     "not both"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": "p_", "plausibility": "p"}}}, "agents.a.plausibility",
     "list of formulas"),
    ({"vocabulary": ["p"], "agents": {"a": {"relation": "p_", "plausibility": ["p_"]}}}, "agents.a.plausibility",
     "not in the vocabulary"),
    ({"vocabulary": ["p"], "state": ["q"], "agents": AGENTS}, "state", "not in the vocabulary"),
    ({"vocabulary": ["p"], "law": "p", "state": [], "agents": AGENTS}, "state", "does not satisfy the law"),
])
def test_errors_name_the_key(data, key, problem):
    with pytest.raises(ModelFileError) as caught:
        belief_structure_from_dict(data, "f.toml")
    assert caught.value.key == key and problem in caught.value.problem, str(caught.value)


def test_a_bad_file_exits_2_with_one_line(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text('vocabulary = ["p"]\n[agents.a]\nrelation = "p_ &"\n')
    assert main(["check", str(bad), "B[a] p"]) == 2
    first = capsys.readouterr().err.splitlines()[0]  # (a formula's error then shows where, as for a law)
    assert "key 'agents.a.relation': bad formula: line 1, column 5" in first and "Traceback" not in first
