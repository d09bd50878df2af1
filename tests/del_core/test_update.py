"""Product update, the standard actions, dynamic modalities, bisimulation and composition."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core import ActionError, ModelBuilder, parse
from del_core.examples import muddy_children
from del_core.explicit.actions import (
    ActionModel,
    announce,
    announce_whether,
    compose,
    perceive,
    private_announcement,
    private_assignment,
    public_announcement,
    public_assignment,
    semi_private_announcement,
    trivial_action,
)
from del_core.explicit.bisimulation import (
    bisimilar,
    bisimulation_classes,
    bisimulation_contraction,
    distinguishing_formula,
)
from del_core.explicit.relations import BlockRelation
from del_core.explicit.update import product_update
from del_core.language import syntax as s
from tests import reference
from tests.strategies import ATOMS, action_models, formulas, kripke_models, s5_models

A = ("a", "b", "c")
p, q = s.Atom("p"), s.Atom("q")


def valid(model, formula, actions=None):
    return bool(model.truth_vector(formula, actions=actions).all())


# -- dynamic modalities against the naive definitions --------------------------------------------------

@given(kripke_models(max_worlds=4), action_models(), formulas(max_leaves=5, actions=("act",), events=("e0",)))
def test_action_modalities_agree_with_naive_product_update(model, action, formula):
    fast = set(np.flatnonzero(model.truth_vector(formula, actions={"act": action})).tolist())
    naive = reference.NaiveModel.of(model)
    rule = reference.action_rule(action)
    assert fast == {w for w in naive.worlds if reference.holds(naive, w, formula, rule)}


# -- reduction axioms ----------------------------------------------------------------------------------

@given(kripke_models(max_worlds=4), action_models(), formulas(max_leaves=3), st.sampled_from(A), st.data())
def test_action_model_reduction_axioms(model, action, f, a, data):
    acts = {"act": action}
    e = data.draw(st.sampled_from(action.events))
    pre = action.precondition(e)
    box = lambda x, ev=e: s.ActionBox("act", ev, x)  # noqa: E731
    for atom in ATOMS[:3]:
        post = action.postcondition(e).get(atom, atom)
        assert valid(model, s.Iff(box(atom), pre >> post), acts)
    assert valid(model, s.Iff(box(~f), pre >> ~box(f)), acts)
    src, dst = action.relation(a).pairs()
    i = action.event_index(e)
    options = [action.events[j] for k, j in zip(src.tolist(), dst.tolist(), strict=True) if k == i]
    knows = s.conjunction([s.Knows(a, box(f, ev=g)) for g in options])
    assert valid(model, s.Iff(box(s.Knows(a, f)), pre >> knows), acts)


@given(kripke_models(max_worlds=5), formulas(max_leaves=4), formulas(max_leaves=4))
def test_bang_equals_the_public_announcement_action(model, phi, psi):
    acts = {"pa": public_announcement(phi)}
    assert np.array_equal(model.truth_vector(s.Announce(phi, psi)),
                          model.truth_vector(s.ActionBox("pa", None, psi), actions=acts))
    assert np.array_equal(model.truth_vector(s.AnnounceDual(phi, psi)),
                          model.truth_vector(s.ActionDiamond("pa", None, psi), actions=acts))


# -- structural properties -----------------------------------------------------------------------------

@given(kripke_models(max_worlds=5))
def test_trivial_action_gives_a_bisimilar_model(model):
    updated = product_update(model, trivial_action())
    for world in model.designated:
        assert bisimilar(model, world, updated, world)


@given(s5_models(max_worlds=5), action_models(kind="partition", ranks=False))
def test_s5_updated_with_s5_stays_s5(model, action):
    try:
        updated = product_update(model, action)
    except ActionError:
        return  # the action cannot happen at the designated worlds
    for agent in model.agents:
        assert updated.frame_properties(agent).logic == "S5"


@given(kripke_models(max_worlds=6), formulas(max_leaves=6))
def test_contraction_preserves_truth_and_is_idempotent(model, formula):
    ids = bisimulation_classes(model, equal_ranks=True)  # the contraction's classes (finer with ranks off partitions)
    small = bisimulation_contraction(model)
    vector = model.truth_vector(formula)
    small_vector = small.truth_vector(formula)
    assert np.array_equal(vector, small_vector[ids])
    assert bisimulation_contraction(small).size == small.size


@given(kripke_models(max_worlds=4, beliefs=False), kripke_models(max_worlds=4, beliefs=False),
       formulas(max_leaves=6))
def test_bisimilar_points_agree_and_distinguishing_formulas_distinguish(m1, m2, formula):
    w1, w2 = m1.worlds[0], m2.worlds[0]
    f = distinguishing_formula(m1, w1, m2, w2)
    if f is None:
        assert bisimilar(m1, w1, m2, w2)
        assert m1.holds(formula, world=w1) == m2.holds(formula, world=w2)
    else:
        assert not bisimilar(m1, w1, m2, w2)
        assert m1.holds(f, world=w1) and not m2.holds(f, world=w2)


@given(kripke_models(max_worlds=4), action_models(name="first"), action_models(name="second"),
       formulas(max_leaves=5))
def test_sequential_updates_agree_with_the_composed_action(model, first, second, formula):
    composed = compose(first, second, name="both")
    acts = {"first": first, "second": second, "both": composed}
    sequential = model.truth_vector(s.ActionBox("first", None, s.ActionBox("second", None, formula)), actions=acts)
    at_once = model.truth_vector(s.ActionBox("both", None, formula), actions=acts)
    assert np.array_equal(sequential, at_once)


# -- classic cases ------------------------------------------------------------------------------------------

def two_worlds():
    return ModelBuilder(["a", "b"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]) \
        .partition("b", [["w1", "w2"]]).designate("w1").build()


def test_moore_sentence_is_false_after_it_is_announced():
    m = two_worlds()
    moore = parse("p & ~K[a] p")
    after = product_update(m, public_announcement(moore))
    assert m.holds(moore) and not after.holds(moore) and after.holds("K[a] p")


def test_public_announcement_of_a_disbelieved_fact_empties_kd45_belief():
    # a knows nothing but wrongly believes ~p; announcing p leaves a with no belief-accessible world:
    # B[a] false holds afterwards (KD45 seriality is lost), which is the documented behaviour.
    m = (ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]])
         .belief_edges("a", [("w1", "w2"), ("w2", "w2")]).designate("w1").build())
    after = product_update(m, public_announcement("p"))
    assert m.holds("B[a] ~p") and after.holds("B[a] false") and after.holds("K[a] p")
    assert not after.frame_properties("a", belief=True).serial


def test_plausibility_revision_by_announcement_and_soft_information():
    m = (ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]])
         .ranks("a", {"w1": 1, "w2": 0}).designate("w1").build())
    assert m.holds("B[a] ~p & ~K[a] ~p")
    assert product_update(m, public_announcement("p")).holds("B[a] p & K[a] p")
    # a "lexicographic upgrade" with p: events told apart by plausibility, not by knowledge
    upgrade = ActionModel(["yes", "no"], {"yes": "p", "no": "~p"}, {"a": BlockRelation(np.zeros(2))}, ["yes", "no"],
                          plausibility={"a": [0, 1]})
    after = product_update(m, upgrade)
    assert after.holds("B[a] p & ~K[a] p")


def test_private_announcement_others_believe_nothing_happened():
    m = two_worlds()
    after = product_update(m, private_announcement("p", ["a"]))
    assert after.holds("K[a] p & ~K[b] p & ~K[b] K[a] p & B[b] ~K[a] p")


def test_soft_private_announcement_keeps_knowledge_s5_and_moves_belief():
    m = two_worlds()
    after = product_update(m, private_announcement("p", ["a"], soft=True))
    assert after.frame_properties("b").logic == "S5"
    assert after.holds("K[a] p & ~K[b] p & B[b] ~K[a] p & M[b] K[a] p & ~K[b] ~K[a] p")
    seen = product_update(m, perceive("a", "p", soft=True))
    assert seen.holds("K[a] p & K[a] ~K[b] p & B[b] ~K[a] p")


def test_semi_private_announcement_others_know_that_the_group_knows_whether():
    m = two_worlds()
    after = product_update(m, semi_private_announcement("p", ["a"]))
    assert after.holds("K[a] p & ~K[b] p & K[b] Kw[a] p & C[a,b] Kw[a] p")


def test_announce_whether_and_assignments():
    m = two_worlds()
    assert product_update(m, announce_whether("p")).holds("C[a,b] p")
    flipped = product_update(m, public_assignment({"p": "~p", "q": "p"}))
    assert flipped.holds("~p & q & C[a,b] (p <-> ~q)")
    secret = product_update(m, private_assignment({"p": "false"}, ["a"]))
    assert secret.holds("~p & K[a] ~p & M[b] p & ~K[b] ~p")


def test_the_papers_perceive_and_announce_actions():
    # Two robots; ugv1's status is unknown to uav1 until it perceives it, then the team announces.
    m = (ModelBuilder(["uav1", "ugv1"])
         .world("x", "status(ugv1, exploring)").world("t", "status(ugv1, task)")
         .partition("uav1", [["x", "t"]]).partition("ugv1", [["x"], ["t"]]).designate("t").build())
    seen = product_update(m, perceive("uav1", "status(ugv1, task)"))
    assert seen.holds("K[uav1] status(ugv1, task) & ~K[ugv1] K[uav1] status(ugv1, task)")
    shared = product_update(m, announce(["uav1", "ugv1"], ["status(ugv1, task)"]))
    assert shared.holds("C[uav1,ugv1] status(ugv1, task)")
    team = ModelBuilder(["a", "b", "c"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]) \
        .partition("b", [["w1", "w2"]]).partition("c", [["w1", "w2"]]).designate("w1").build()
    told = product_update(team, announce(["a", "b"], ["p"]))
    assert told.holds("C[a,b] p & ~K[c] p & B[c] ~K[a] p | C[a,b] p & ~K[c] p")
    assert told.holds("~K[c] K[a] p")


def test_muddy_children_step_by_step_with_action_models():
    n, muddy = 4, [1, 2, 3]
    m = muddy_children.model(n, muddy)
    m = product_update(m, public_announcement("m1 | m2 | m3 | m4"))
    nobody = " & ".join(f"~Kw[c{i}] m{i}" for i in range(1, n + 1))
    for _ in range(len(muddy) - 1):
        assert not m.holds("K[c1] m1")
        m = product_update(m, public_announcement(nobody), contract=True)
    assert m.holds("K[c1] m1 & K[c2] m2 & K[c3] m3 & ~Kw[c4] m4")


def test_update_errors():
    m = two_worlds()
    with pytest.raises(ActionError, match="cannot happen"):
        product_update(m, public_announcement("~p"))
    lonely = ActionModel(["e"], {}, {"a": BlockRelation(np.zeros(1))}, ["e"])
    with pytest.raises(ActionError, match="no relation for agent"):
        product_update(m, lonely)
    with pytest.raises(ActionError, match="no such action"):
        m.holds("[nope] p")
    with pytest.raises(ActionError, match="no event"):
        m.holds("[pa:zz] p", actions={"pa": public_announcement("p")})


def test_contract_option_and_names():
    m = muddy_children.model(3, [1, 2])
    big = product_update(m, private_announcement("m1", ["c2"]))
    small = product_update(m, private_announcement("m1", ["c2"]), contract=True)
    assert small.size < big.size
    for f in ["K[c2] m1", "K[c3] K[c2] m1", "C[c1,c3] m2", "B[c3] ~K[c2] m1"]:
        assert small.holds(f) == big.holds(f)
    assert "110:e" in big.worlds
