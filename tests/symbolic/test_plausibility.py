"""Symbolic plausibility against the explicit plausibility models (Baltag and Smets).

Random models with plausibility ranks (and some agents with a belief relation or neither), formulas
with ``B``, ``B{c}``, ``SB``, ``K``, announcements and upgrades, ranked action models: the belief
structure answers what the explicit checker answers at every world. ``benchmarks/belief_structures.py
--plausibility`` runs the agreement on thousands of pairs; here the suite's hypothesis profile bounds it.
"""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import ModelError
from del_core.explicit.actions import private_upgrade
from del_core.explicit.bisimulation import bisimilar as explicit_bisimilar
from del_core.explicit.models import ModelBuilder
from del_core.explicit.update import conservative_upgrade, radical_upgrade
from del_core.language import syntax as s
from del_core.symbolic import BeliefStructure, KnowledgeStructure, PlausibilityError, bisimilar, minimise
from tests.strategies import formulas as all_formulas
from tests.strategies import kripke_models
from tests.symbolic.strategies import ATOMS, any_actions, boolean_formulas

AGENTS = ("a", "b")
SMALL = ATOMS[:3]
RANKED = kripke_models(max_worlds=5, agents=AGENTS, atoms=SMALL)  # partitions or edges; ranks, relations, neither
CELLS = kripke_models(max_worlds=5, agents=AGENTS, atoms=SMALL, kind="partition")  # what upgrades need
FORMULAS = all_formulas(SMALL, AGENTS, max_leaves=8)
UPGRADING = all_formulas(SMALL, AGENTS, max_leaves=8, upgrades=True)
STATIC = all_formulas(SMALL, AGENTS, max_leaves=5, announcements=False)


@given(RANKED, st.data())
def test_belief_conditional_and_safe_belief_agree_at_every_world(model, data):
    formula = data.draw(FORMULAS)
    bs, states = BeliefStructure.from_model_states(model)
    assert bs.holds_at(formula, states) == model.truth_vector(formula).tolist()


@given(CELLS, st.data())
def test_upgrades_inside_formulas_agree_at_every_world(model, data):
    formula = data.draw(UPGRADING)
    bs, states = BeliefStructure.from_model_states(model)
    assert bs.holds_at(formula, states) == model.truth_vector(formula).tolist()


@given(CELLS, st.lists(st.tuples(st.sampled_from(["radical", "conservative", "announce"]),
                                 boolean_formulas(SMALL, 3)), min_size=1, max_size=4), st.data())
def test_sequences_of_upgrades_and_announcements_agree(model, steps, data):
    bs, states = BeliefStructure.from_model_states(model)
    for kind, psi in steps:
        if kind == "announce":
            kept = model.truth_vector(psi)
            if not kept.any():
                continue
            model, bs = model.announce(psi), bs.announce(psi)
            states = [state for state, alive in zip(states, kept.tolist(), strict=True) if alive]
        else:
            upgrade = radical_upgrade if kind == "radical" else conservative_upgrade
            model, bs = upgrade(model, psi), bs.upgrade(psi, kind)
    formula = data.draw(STATIC)
    assert bs.holds_at(formula, states) == model.truth_vector(formula).tolist()


@given(RANKED, any_actions(SMALL, AGENTS, ranks=True), st.data())
def test_ranked_actions_give_the_action_priority_product(model, action, data):
    inner = data.draw(STATIC)
    formula = data.draw(st.sampled_from([f"[act] ({inner})", f"<act> [!p] ({inner})", f"[act:e0] ({inner})"]))
    actions = {"act": action}
    bs, states = BeliefStructure.from_model_states(model)
    assert bs.holds_at(formula, states, actions) == model.truth_vector(formula, actions).tolist()


@given(CELLS, any_actions(SMALL, AGENTS, shape="partition", ranks=True), st.data())
def test_upgrades_after_ranked_actions_agree(model, action, data):
    psi = data.draw(boolean_formulas(SMALL, 3))
    formula = s.ActionBox("act", None, s.Upgrade(data.draw(st.sampled_from(["radical", "conservative"])), psi,
                                                 data.draw(STATIC)))
    bs, states = BeliefStructure.from_model_states(model)
    assert bs.holds_at(formula, states, {"act": action}) == model.truth_vector(formula, {"act": action}).tolist()


@given(CELLS)
def test_to_model_and_minimise_keep_the_plausibility_model_up_to_bisimulation(model):
    model = model.designate([0])
    bs, states = BeliefStructure.from_model_states(model)
    back = bs.to_model()
    names = {state: back.worlds[i] for i, state in enumerate(bs.states())}
    for w, state in enumerate(states):
        assert explicit_bisimilar(model, model.worlds[w], back, names[state])
    small = minimise(bs)  # (states of a block share their global ranks: it may be larger than the contraction)
    assert bisimilar(small, None, model, model.worlds[0])


@given(CELLS, CELLS)
def test_bisimilarity_of_plausibility_models_is_the_explicit_one(first, second):
    def kind(model, agent):
        return model.plausibility(agent) is None, model.explicit_belief(agent) is None

    if any(kind(first, a) != kind(second, a) for a in AGENTS):  # the explicit engine compares like with like
        return
    expected = explicit_bisimilar(first, first.worlds[0], second, second.worlds[0])
    assert bisimilar(BeliefStructure.from_model(first.designate([0])), None, second, second.worlds[0]) == expected


def test_soft_beliefs_given_by_formulas_and_revised():
    ks = KnowledgeStructure(["m1", "m2"], "m1 | m2", {"c1": ["m2"], "c2": ["m1"]}, state=["m1", "m2"])
    bs = BeliefStructure.from_knowledge(ks, plausibility={"c1": ["~m1"], "c2": ["~m2"]})
    assert bs.holds("B[c1] ~m1 & ~K[c1] ~m1 & SB[c1] m2 & B[c1]{m1} m1 & ~SB[c2] ~m2")
    assert bs.holds("[^^m1] (B[c1] m1 & B[c2] ~m2) & [^m1 & m2] B[c2] m2")
    after = bs.upgrade("m1 & m2", "radical")
    assert after.holds("B[c1] m1 & B[c2] m2 & ~K[c1] m1") and after.plausibility("c1") is not None
    model = after.to_model()
    assert model.plausibility("c1") is not None and model.holds("B[c1] m1 & B[c2] m2")


def test_what_plausibility_refuses():
    edges = ModelBuilder(["a"]).world("w", "p").world("v").edges("a", [("w", "v")]).build()
    with pytest.raises(ModelError, match="not a partition"):
        edges.holds("[^^p] B[a] p")
    with pytest.raises(PlausibilityError, match="not known to be an equivalence"):
        BeliefStructure.from_model(edges).holds("[^^p] B[a] p")
    bs = BeliefStructure.from_knowledge(KnowledgeStructure(["p"], "true", {"a": []}))
    with pytest.raises(PlausibilityError, match="'radical' or 'conservative'"):
        bs.upgrade("p", "lexicographic")
    with pytest.raises(PlausibilityError, match="no belief relation"):
        BeliefStructure.from_states(["p"], [["p"]], {"a": [(0, 0)]}, beliefs={"a": [(0, 0)]}, plausibility={"a": [0]})
    peeked = bs.update(private_upgrade("p", ["a"]))  # ranks the events for a: an order, not an error
    assert peeked.plausibility("a") is not None
