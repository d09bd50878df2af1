"""Explanations: every node's answer is the checker's, and failures name what refutes them."""

from __future__ import annotations

import json

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core import ModelBuilder
from epiplan.cli import main
from tests.strategies import BASIC_MODEL, formulas, kripke_models


@settings(max_examples=120, deadline=None)
@given(kripke_models(max_worlds=5, kind="partition"), formulas(max_leaves=6, upgrades=True), st.data())
def test_every_node_holds_what_the_checker_says(model, formula, data):
    world = data.draw(st.sampled_from(list(model.worlds)))
    tree = model.explain(formula, world)
    assert tree.holds == bool(model.truth_vector(formula)[model.index(world)])
    for node in tree.nodes():
        assert node.holds == bool(node.model.truth_vector(node.formula)[node.model.index(node.world)])


def test_failures_name_the_refuting_world_and_the_path():
    m = (ModelBuilder(["a", "b"]).world("w", "p").world("v").world("u", "p").partition("a", [["w", "u"], ["v"]])
         .partition("b", [["w"], ["u", "v"]]).designate("w").build())
    k = m.explain("K[a] p", "w")
    assert k.holds and k.note == "a considers w, u possible"
    c = m.explain("C[a,b] p", "w")
    assert not c.holds and c.note == "the path w -> u -> v" and c.because[0].world == "v"
    conj = m.explain("p & K[b] p & C[a,b] p", "w")
    assert [str(b.formula) for b in conj.because] == ["C[a,b] p"]  # the false conjunct only
    ann = m.explain("[!p] C[a,b] p", "w")
    assert ann.holds and "after it, the worlds are w, u" in ann.note


def test_check_explain_on_the_command_line(tmp_path, capsys):
    assert main(["check", str(BASIC_MODEL), "K[b] ~p", "--explain"]) == 1
    out = capsys.readouterr().out
    assert "K[b] ~p is false at w1" in out
    assert main(["check", str(BASIC_MODEL), "K[b] ~p", "--explain", "--json"]) == 1
    tree = json.loads(capsys.readouterr().out)["explanations"][0]
    assert set(tree) == {"formula", "world", "holds", "note", "because"} and tree["holds"] is False
    assert np.all([b["holds"] is False for b in tree["because"]])


@settings(max_examples=120, deadline=None)
@given(kripke_models(max_worlds=5), formulas(max_leaves=6), st.data())
def test_every_node_holds_what_the_checker_says_on_any_frame(model, formula, data):
    world = data.draw(st.sampled_from(list(model.worlds)))
    for node in model.explain(formula, world).nodes():
        assert node.holds == bool(node.model.truth_vector(node.formula)[node.model.index(node.world)])
