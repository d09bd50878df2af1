"""Belief structures and symbolic bisimulation against the explicit engine.

Every property draws a random K, KD45 or S5 model (some agents with a separate belief relation,
duplicate valuations allowed), turns it into a belief structure and asks what the explicit checker,
update and bisimulation answer. ``benchmarks/belief_structures.py`` runs the agreement on thousands
of pairs; here the suite's hypothesis profile bounds it.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import ActionError, UnknownAgentError
from del_core.examples import muddy_children
from del_core.explicit.actions import (
    compose,
    private_announcement,
    public_announcement,
    semi_private_announcement,
)
from del_core.explicit.bisimulation import bisimilar as explicit_bisimilar
from del_core.explicit.bisimulation import bisimulation_classes, bisimulation_contraction
from del_core.explicit.models import KripkeModel, ModelBuilder
from del_core.explicit.update import product_update
from del_core.symbolic import (
    BeliefStructure,
    KnowledgeStructure,
    LawError,
    PlausibilityError,
    UnsupportedOperatorError,
    VocabularyError,
    bisimilar,
    bisimulation_blocks,
    minimise,
)
from tests.strategies import formulas as all_formulas
from tests.symbolic.strategies import ATOMS, any_actions, belief_models, boolean_formulas, knowledge_structures
from tests.symbolic.strategies import formulas as s5_formulas

AGENTS = ("a", "b")
SMALL = ATOMS[:3]
# (built once: a recursive strategy is costly to build and validate)
FORMULAS = all_formulas(SMALL, AGENTS, max_leaves=10)
STATIC = all_formulas(SMALL, AGENTS, max_leaves=6, announcements=False)
WITHOUT_PLAUSIBILITY = all_formulas(SMALL, AGENTS, max_leaves=8, plausibility=False)


def _values(bs: BeliefStructure, states: list[frozenset[str]], formula, actions=None) -> list[bool]:
    return bs.holds_at(formula, states, actions)


@st.composite
def _actions(draw: st.DrawFn) -> dict:
    """A random action model of any shape (no ranks) and the three announcements of the textbook."""
    return {
        "act": draw(any_actions(SMALL, AGENTS)),
        "pub": public_announcement(draw(boolean_formulas(SMALL, 3)), name="pub"),
        "priv": private_announcement(draw(boolean_formulas(SMALL, 3)), ["a"], name="priv"),
        "semi": semi_private_announcement(draw(boolean_formulas(SMALL, 3)), ["b"], name="semi"),
    }


# -- agreement with the explicit checker ----------------------------------------------------------------

@given(belief_models(), st.data())
def test_every_formula_agrees_with_the_explicit_checker_at_every_world(model, data):
    formula = data.draw(FORMULAS)
    bs, states = BeliefStructure.from_model_states(model)
    assert _values(bs, states, formula) == model.truth_vector(formula).tolist()


@given(belief_models(), _actions(), st.data())
def test_action_sequences_agree_with_the_explicit_product_update(model, actions, data):
    first, second = data.draw(st.lists(st.sampled_from(sorted(actions)), min_size=2, max_size=2))
    inner = data.draw(STATIC)
    formula = data.draw(st.sampled_from([
        f"[{first}] [{second}] ({inner})", f"<{first}> [!p] <{second}> ({inner})", f"[act:e0] ({inner})"]))
    bs, states = BeliefStructure.from_model_states(model)
    assert _values(bs, states, formula, actions) == model.truth_vector(formula, actions).tolist()


@given(knowledge_structures(max_atoms=4), st.data())
def test_a_knowledge_structure_and_its_belief_structure_agree(ks, data):
    formula = data.draw(s5_formulas(ks.vocabulary, ks.agents, max_leaves=8))
    bs = BeliefStructure.from_knowledge(ks)
    assert bs.states(formula) == ks.states(formula)


@given(belief_models(kind="KD45"), st.data())
def test_announcements_restrict_the_law_and_the_relations(model, data):
    said = data.draw(boolean_formulas(SMALL, 3))
    bs, states = BeliefStructure.from_model_states(model)
    if not model.satisfiable(said):
        return
    after = bs.announce(said)
    explicit = model.announce(said)
    kept = [state for state, alive in zip(states, model.truth_vector(said), strict=True) if alive]
    formula = data.draw(WITHOUT_PLAUSIBILITY)
    assert _values(after, kept, formula) == explicit.truth_vector(formula).tolist()
    both = after.law & after.parts.frame.prime(after.law)
    assert all((after.relation(a) & ~both) == after.manager.false for a in AGENTS)


@given(belief_models(max_worlds=5), _actions(), st.sampled_from(["act", "priv", "semi"]))
def test_update_gives_a_structure_bisimilar_to_the_product_update(model, actions, name):
    model = model.designate([0])
    try:
        explicit = product_update(model, actions[name])
    except ActionError:  # the action cannot happen at the designated world: the structure says so too
        with pytest.raises(ActionError):
            BeliefStructure.from_model(model).update(actions[name])
        return
    after = BeliefStructure.from_model(model).update(actions[name])
    if after.state is None:  # several designated events can happen: each designated pair is some state
        assert all(any(bisimilar(after, state, explicit, w) for state in after.states()) for w in explicit.designated)
    else:
        assert bisimilar(after, None, explicit, explicit.designated[0])


@given(belief_models(max_worlds=5))
def test_to_model_gives_the_model_back_up_to_bisimulation(model):
    bs, states = BeliefStructure.from_model_states(model)
    back = bs.to_model()
    names = {state: back.worlds[i] for i, state in enumerate(bs.states())}
    for w, state in enumerate(states):
        assert explicit_bisimilar(model, model.worlds[w], back, names[state])


# -- symbolic bisimulation against the explicit one ------------------------------------------------------

@given(belief_models(max_worlds=7))
def test_the_blocks_are_the_explicit_bisimulation_classes(model):
    bs, states = BeliefStructure.from_model_states(model)
    blocks = bisimulation_blocks(bs)
    block_of = [next(k for k, b in enumerate(blocks) if bs._member(b, state)) for state in states]
    ids = bisimulation_classes(model)
    assert [[block_of[v] == block_of[w] for v in range(model.size)] for w in range(model.size)] == \
        [[bool(ids[v] == ids[w]) for v in range(model.size)] for w in range(model.size)]


@given(belief_models(max_worlds=7))
def test_minimise_is_the_explicit_contraction(model):
    model = model.designate([0])
    bs = BeliefStructure.from_model(model)
    small = minimise(bs)
    assert len(small) == bisimulation_contraction(model).size
    assert bisimilar(small, None, model, model.worlds[0])
    assert len(bisimulation_blocks(small)) == len(small)  # nothing left to merge


@given(belief_models(max_worlds=5), belief_models(max_worlds=5))
def test_bisimilarity_across_structures_is_the_explicit_one(first, second):
    expected = explicit_bisimilar(first, first.worlds[0], second, second.worlds[0]) \
        if all((first.explicit_belief(a) is None) == (second.explicit_belief(a) is None) for a in AGENTS) else None
    got = bisimilar(BeliefStructure.from_model(first.designate([0])), None, second, second.worlds[0])
    if expected is not None:
        assert got == expected


# -- examples and errors -----------------------------------------------------------------------------------

def test_a_private_peek_at_muddy_children_on_both_engines():
    story = "[peek] (K[c1] m1 & B[c2] ~K[c1] m1 & CB[c2,c3] ~K[c1] m1 & ~C[c1,c2] ~K[c1] m1)"
    peek = {"peek": private_announcement("m1", ["c1"], name="peek")}
    explicit = muddy_children.model(3, [1, 2])
    symbolic = BeliefStructure.from_knowledge(KnowledgeStructure(
        ["m1", "m2", "m3"], "true", {f"c{i}": [f"m{j}" for j in (1, 2, 3) if j != i] for i in (1, 2, 3)},
        state=["m1", "m2"]))
    assert explicit.holds(story, actions=peek) and symbolic.holds(story, actions=peek)
    after = symbolic.update(peek["peek"])
    assert len(after) == 12 and after.holds("K[c1] m1 & B[c3] ~K[c1] m1")
    assert bisimilar(after, None, explicit.update(peek["peek"]), explicit.update(peek["peek"]).designated[0])


def test_relations_are_formulas_over_the_atoms_and_their_primed_names():
    bs = BeliefStructure(["p", "q"], "p | q", {"a": "q_", "b": "p <-> p_"}, beliefs={"b": "p_"}, state=["q"])
    assert bs.holds("K[a] q & ~p & B[b] p & ~K[b] p & K[b] ~p")
    model = bs.to_model()
    assert isinstance(model, KripkeModel) and model.holds("K[a] q & B[b] p & K[b] ~p")


def test_what_belief_structures_refuse():
    with pytest.raises(VocabularyError, match="not in the vocabulary"):
        BeliefStructure(["p"], "true", {"a": "q_"})
    with pytest.raises(LawError, match="boolean"):
        BeliefStructure(["p"], "K[a] p", {"a": "true"})
    with pytest.raises(VocabularyError, match="primed name"):
        BeliefStructure(["p", "p_"], "true", {"a": "true"})
    bs = BeliefStructure(["p"], "true", {"a": "true"})
    with pytest.raises(PlausibilityError, match="not known to be an equivalence"):  # (a formula, not cells)
        bs.holds("[^^p] B[a] p")
    with pytest.raises(UnknownAgentError):
        bs.holds("K[b] p")
    with pytest.raises(UnsupportedOperatorError, match="safe belief"):
        KnowledgeStructure(["p"], "true", {"a": []}).holds("SB[a] p")


def test_composed_actions_and_factual_change():
    flip = compose(public_announcement("p", name="said"),
                   private_announcement("q", ["a"], name="told"), name="both")
    model = (ModelBuilder(AGENTS).world("w1", "p", "q").world("w2", "p").world("w3")
             .edges("a", [("w1", "w2"), ("w2", "w2"), ("w3", "w1")]).partition("b", [["w1", "w2", "w3"]]).build())
    bs, states = BeliefStructure.from_model_states(model)
    formula = "[both] (K[a] q | B[b] ~p | C[a,b] p)"
    assert _values(bs, states, formula, {"both": flip}) == model.truth_vector(formula, {"both": flip}).tolist()
    assert np.array_equal(model.truth_vector("[both] K[a] p", {"both": flip}),
                          np.array(_values(bs, states, "[both] K[a] p", {"both": flip})))
