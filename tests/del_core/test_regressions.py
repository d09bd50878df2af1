"""Regression tests for defects found in review (each states the expected behaviour).

Every test here failed on 227f8ae and passes since the review fixes (4fa995f and later).
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from del_core import ModelBuilder, parse
from del_core.errors import ActionError, FormulaSyntaxError, ModelFileError
from del_core.explicit.actions import ActionModel, public_announcement
from del_core.explicit.bisimulation import bisimilar, bisimulation_contraction, distinguishing_formula
from del_core.explicit.relations import BlockRelation
from del_core.explicit.update import product_update
from del_core.io.files import action_from_dict, action_to_dict, model_from_dict, model_to_dict


# 1. parsing.py: keywords lexed as NAME by the contextual lexer reach Atom(), whose validation raises
#    InvalidFormulaError. Issue 2: "Nothing but FormulaSyntaxError ever escapes parse, whatever the input".
@pytest.mark.parametrize("text", ["and", "or", "p & and", "K[a] or", "[!and] p", "or(x)"])
def test_keyword_in_formula_position_is_a_syntax_error(text):
    with pytest.raises(FormulaSyntaxError) as info:
        parse(text)
    assert info.value.line == 1 and info.value.column >= 1


# 2. files.py SchemaReader.atoms catches only FormulaSyntaxError; parse_atom("true") raises
#    InvalidFormulaError, so a malformed model/action file gets an error without the file and the key.
def _model(**changes):
    data = {"agents": ["a"], "designated": ["w1"], "worlds": {"w1": ["p"], "w2": []},
            "knowledge": {"a": [["w1", "w2"]]}}
    data.update(changes)
    return data


@pytest.mark.parametrize("atom", ["true", "K_a", "and"])
def test_operator_word_as_atom_in_model_file_is_a_model_file_error(atom):
    with pytest.raises(ModelFileError) as info:
        model_from_dict(_model(worlds={"w1": [atom], "w2": []}), "m.toml")
    assert "m.toml" in str(info.value) and "worlds.w1" in str(info.value)


def test_operator_word_as_assigned_atom_in_action_file_is_a_model_file_error():
    data = {"events": ["e"], "designated": ["e"], "postcondition": {"e": {"true": "p"}}, "others": [["e"]]}
    with pytest.raises(ModelFileError):
        action_from_dict(data, "a.toml")


# 3. files.py SchemaReader.ranks: a rank outside int64 (valid TOML/JSON integer) crashes with
#    OverflowError (a traceback, CLI exit 1) instead of a ModelFileError naming the key.
def test_huge_rank_is_a_model_file_error():
    with pytest.raises(ModelFileError):
        model_from_dict(_model(plausibility={"a": {"w1": 2**70, "w2": 0}}), "m.toml")


def test_huge_rank_in_action_file_is_a_model_file_error():
    data = {"events": ["e", "f"], "designated": ["e"], "others": [["e", "f"]],
            "plausibility": {"a": {"e": 2**70, "f": 0}}}
    with pytest.raises(ModelFileError):
        action_from_dict(data, "a.toml")


def test_cli_huge_rank_exits_2_without_traceback(tmp_path, capsys):
    from epiplan.cli import main

    path = tmp_path / "m.toml"
    path.write_text('agents = ["a"]\ndesignated = ["w1"]\n[worlds]\nw1 = ["p"]\nw2 = []\n[knowledge]\n'
                    'a = [["w1","w2"]]\n[plausibility]\na = { w1 = 99999999999999999999, w2 = 0 }\n')
    assert main(["check", str(path), "p"]) == 2


# 4. update.py (plausibility = er * (max wr + 1) + wr): int64 overflow for large but valid ranks breaks
#    the action-priority rule (Baltag & Smets: the event order first, then the world order).
def test_action_priority_does_not_overflow_with_large_ranks():
    m = (ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]])
         .ranks("a", {"w1": 0, "w2": 2**62}).designate("w1").build())
    soft = ActionModel(["e", "f"], {"e": "p", "f": "~p"}, {"a": BlockRelation(np.array([0, 0]))}, ["e"],
                       plausibility={"a": [4, 0]}, name="soft")
    after = product_update(m, soft)
    # the ~p event is strictly more plausible, so after the update a believes ~p
    assert after.holds("B[a] ~p")


# 5. checking.py: an action whose precondition mentions the action itself is ill-founded; the evaluator
#    loops forever (explicit stack grows without bound) instead of raising ActionError.
def test_self_referential_action_is_an_error_not_a_hang():
    code = textwrap.dedent("""
        import resource
        resource.setrlimit(resource.RLIMIT_AS, (2 << 30, 2 << 30))
        from del_core import ModelBuilder
        from del_core.explicit.actions import public_announcement
        from del_core.errors import ActionError
        m = (ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]])
             .designate("w1").build())
        try:
            m.holds("[loop] p", actions={"loop": public_announcement("[loop] p", name="loop")})
        except ActionError:
            print("ActionError")
    """)
    try:
        done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=8)
    except subprocess.TimeoutExpired:
        pytest.fail("evaluating [loop] p with a self-referential precondition hangs")
    assert done.stdout.strip() == "ActionError", done.stderr[-500:]


# 6. bisimulation.py bisimulation_contraction: quotient ranks are "classes at least as plausible among
#    my own successors", which is only a position in the cell for partitions. With edge knowledge the
#    contraction changes the truth of B (contraction must preserve every formula).
def test_contraction_preserves_belief_with_edge_knowledge_and_ranks():
    m = (ModelBuilder(["a"]).world("x").world("y", "p").world("z", "q")
         .edges("a", [("x", "y"), ("x", "z")]).ranks("a", {"x": 0, "y": 0, "z": 1}).designate("x").build())
    assert m.holds("B[a] p")
    assert bisimulation_contraction(m).holds("B[a] p")


# 7. bisimulation.py _structure: with edge knowledge, plausibility edges only compare a world with its
#    own successors, not the successors with each other, so worlds with different beliefs are called
#    bisimilar (and merged).
def test_worlds_with_different_beliefs_are_not_bisimilar():
    m = (ModelBuilder(["a"]).world("x").world("y", "p").world("z", "q").world("x2").world("y2", "p")
         .world("z2", "q").edges("a", [("x", "y"), ("x", "z"), ("x2", "y2"), ("x2", "z2")])
         .ranks("a", {"x": 5, "y": 0, "z": 1, "x2": 5, "y2": 1, "z2": 0}).designate("x").build())
    assert m.holds("B[a] p", "x") and not m.holds("B[a] p", "x2")
    assert not bisimilar(m, "x", m, "x2")
    quotient = bisimulation_contraction(m)
    assert quotient.holds("B[a] p")  # designated x: a believes p, also in the contraction


# 8. bisimulation.py distinguishing_formula: documented limit is 500 refinement rounds, but the
#    recursive `separate` hits RecursionError at ~450 rounds.
def test_distinguishing_formula_below_documented_round_limit():
    n = 460
    b = ModelBuilder(["a"])
    for i in range(n):
        b.world(f"w{i}", *(["p"] if i == n - 1 else []))
    b.edges("a", [(f"w{i}", f"w{i + 1}") for i in range(n - 1)])
    m = b.designate("w0").build()
    f = distinguishing_formula(m, "w0", m, "w1")
    assert f is not None and m.holds(f, "w0") and not m.holds(f, "w1")


# 9. actions.py action_to_dict: ranks are written only for agents with their own relation, so the
#    ranks of agents that use `others` are silently lost when an action is saved and reloaded.
def test_action_file_round_trip_keeps_ranks_of_agents_using_others():
    data = {"events": ["e", "f"], "designated": ["e"], "precondition": {"e": "p", "f": "~p"},
            "others": [["e", "f"]], "plausibility": {"a": {"e": 1, "f": 0}}}
    action = action_from_dict(data)
    again = action_from_dict(action_to_dict(action))
    assert again.plausibility("a") is not None
    assert again.plausibility("a").tolist() == [1, 0]


# 10. parsing.py _snippet uses str.splitlines (splits on \r, \f, \u2028...) while Lark counts lines by
#     '\n' only; '\r' and '\f' are whitespace in the grammar, so the caret snippet shows the wrong text.
@pytest.mark.parametrize("text", ["p &\r& q", "p &\x0c& q"])
def test_error_snippet_points_at_the_offending_token(text):
    with pytest.raises(FormulaSyntaxError) as info:
        parse(text)
    err = info.value
    source_line, caret_line = err.snippet.split("\n")[:2]
    assert source_line[caret_line.index("^")] == "&"


# 11. relations.py BlockRelation.frame_properties: symmetric is reported as "all worlds are targets",
#     but "same block and target" is symmetric whenever every block is all-target or target-free.
def test_block_relation_with_targets_symmetry():
    r = BlockRelation(np.array([0, 1]), np.array([True, False]))  # the relation {(0, 0)}
    assert r.frame_properties().symmetric is True


# 12. update.py _PairNames: product worlds are named "world:event" with no escaping, so a world "w:x"
#     with event "y" and a world "w" with event "x:y" get the same name; the product is then unusable by
#     name (index() raises) and save_model silently merges the two worlds into a file that cannot load.
def test_product_world_names_are_distinct():
    m = ModelBuilder(["a"]).world("w").world("w:x").partition("a", [["w", "w:x"]]).designate("w").build()
    try:
        act = ActionModel(["x:y", "y"], {}, {}, ["x:y"], others=BlockRelation(np.array([0, 0])), name="t")
    except ActionError:  # fixed by rejecting event names that are not identifiers (no ':' possible)
        return
    after = product_update(m, act)
    assert len(set(after.worlds)) == after.size
    assert model_from_dict(model_to_dict(after)).size == after.size


# 13. syntax.py Formula.__reduce__ pickles node by node, so pickle/copy.deepcopy of a deep formula hits
#     RecursionError (issue 2: deep input never hits RecursionError anywhere). Reducing iteratively (to a
#     flat table of the distinct nodes, children first) round-trips exactly.
def test_deep_formula_pickles_and_deep_copies():
    import copy
    import pickle

    f = parse("~" * 5000 + "K[a] p")
    assert pickle.loads(pickle.dumps(f)) == f
    assert copy.deepcopy(f) == f


# 14. render.py model_to_dot escapes world labels but not agent names (model files allow any string as
#     an agent), so an agent called 'a"b' produces invalid DOT.
def test_dot_escapes_agent_names():
    from del_core.io.render import model_to_dot

    m = model_from_dict({"agents": ['a"b'], "designated": ["w1"], "worlds": {"w1": [], "w2": []},
                         "knowledge": {'a"b': {"edges": [["w1", "w2"]]}}})
    assert 'label="a"b"' not in model_to_dot(m)


# 15. checking.py: only the actions a formula uses (directly or through other actions) are checked, so an
#     unrelated action file mentioning an agent the model lacks does not break every query.
def test_unused_actions_are_not_checked():
    m = ModelBuilder(["a"]).world("w1", "p").partition("a", [["w1"]]).designate("w1").build()
    stranger = public_announcement("K[zed] p", name="stranger")
    assert m.holds("K[a] p", actions={"stranger": stranger})


# 16. checking.py: a composed action names its first part; another action under that name is a conflict.
def test_conflicting_action_names_are_an_error():
    from del_core.explicit.actions import compose

    m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
    first, second = public_announcement("p", name="first"), public_announcement("K[a] p", name="second")
    both = compose(first, second, name="both")
    assert m.holds("[both] K[a] p", actions={"both": both})
    with pytest.raises(ActionError, match="two different actions are named 'first'"):
        m.holds("[both] p", actions={"both": both, "first": public_announcement("~p", name="first")})
