"""The fast checker against the naive reference, validities, announcement reduction axioms, puzzles."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core import ModelError, UnknownAgentError, UnknownWorldError, parse
from del_core.examples import consecutive_numbers, muddy_children, three_cards
from del_core.explicit.models import KripkeModel, ModelBuilder
from del_core.explicit.relations import BlockRelation, EdgeRelation
from del_core.language import syntax as s
from tests import reference
from tests.strategies import formulas, kripke_models, s5_models

A = ("a", "b", "c")
p, q, r = s.Atom("p"), s.Atom("q"), s.Atom("r")


def valid(model, formula):
    return bool(model.truth_vector(formula).all())


@given(kripke_models(), formulas(max_leaves=8))
def test_fast_checker_agrees_with_naive_reference(model, formula):
    fast = set(np.flatnonzero(model.truth_vector(formula)).tolist())
    assert fast == reference.extension(model, formula)


@given(s5_models(), formulas(max_leaves=8))
def test_agreement_on_s5_models(model, formula):
    fast = set(np.flatnonzero(model.truth_vector(formula)).tolist())
    assert fast == reference.extension(model, formula)


# -- validities ---------------------------------------------------------------------------------------

@given(kripke_models(), formulas(max_leaves=4), formulas(max_leaves=4), st.sampled_from(A))
def test_k_axiom_and_dualities_on_any_frame(model, f, g, a):
    assert valid(model, s.Implies(s.Knows(a, f >> g), s.Knows(a, f) >> s.Knows(a, g)))
    assert valid(model, s.Iff(s.Possible(a, f), ~s.Knows(a, ~f)))
    assert valid(model, s.Iff(s.BelievesPossible(a, f), ~s.Believes(a, ~f)))
    assert valid(model, s.Iff(s.KnowsWhether(a, f), s.Knows(a, f) | s.Knows(a, ~f)))
    assert valid(model, s.Iff(s.Distributed((a,), f), s.Knows(a, f)))
    assert valid(model, s.Iff(s.Everybody(("a", "b"), f), s.Knows("a", f) & s.Knows("b", f)))
    # necessitation: a validity of the model's worlds is known everywhere
    assert valid(model, s.Knows(a, s.TOP))


@given(s5_models(), formulas(max_leaves=5), st.sampled_from(A))
def test_t_4_5_on_s5_models(model, f, a):
    assert valid(model, s.Knows(a, f) >> f)
    assert valid(model, s.Knows(a, f) >> s.Knows(a, s.Knows(a, f)))
    assert valid(model, ~s.Knows(a, f) >> s.Knows(a, ~s.Knows(a, f)))


@given(kripke_models(), formulas(max_leaves=5), st.sampled_from(A))
def test_d_axiom_on_serial_relations(model, f, a):
    if model.frame_properties(a).serial:
        assert valid(model, s.Knows(a, f) >> s.Possible(a, f))


@given(kripke_models(), formulas(max_leaves=5), formulas(max_leaves=4))
def test_common_knowledge_fixpoint_and_induction(model, f, g):
    group = ("a", "b")
    c = s.Common(group, f)
    assert valid(model, s.Iff(c, s.Everybody(group, f & c)))
    # induction: C(f -> E f) -> (E f -> C f)
    assert valid(model, s.Implies(s.Common(group, f >> s.Everybody(group, f)), s.Everybody(group, f) >> c))
    # and its companion: C(g -> E g) & E g & C(g -> f) -> C f
    assert valid(model, s.Implies(s.Common(group, g >> s.Everybody(group, g)) & s.Everybody(group, g)
                                  & s.Common(group, g >> f), c))
    cb = s.CommonBelief(group, f)
    assert valid(model, s.Iff(cb, s.Believes("a", f & cb) & s.Believes("b", f & cb)))


@given(s5_models(), formulas(max_leaves=4))
def test_distributed_knowledge_is_at_least_individual_knowledge(model, f):
    assert valid(model, s.Knows("a", f) >> s.Distributed(("a", "b"), f))


# -- public announcements ----------------------------------------------------------------------------

@given(kripke_models(), formulas(max_leaves=4), formulas(max_leaves=4), formulas(max_leaves=4),
       st.sampled_from(A), st.sampled_from([p, q, s.Atom("status", ("ugv1", "exploring"))]))
def test_announcement_reduction_axioms(model, rr, f, g, a, atom):
    ann = lambda x: s.Announce(rr, x)  # noqa: E731
    assert valid(model, s.Iff(ann(atom), rr >> atom))
    assert valid(model, s.Iff(ann(~f), rr >> ~ann(f)))
    assert valid(model, s.Iff(ann(f & g), ann(f) & ann(g)))
    assert valid(model, s.Iff(ann(s.Knows(a, f)), rr >> s.Knows(a, ann(f))))
    assert valid(model, s.Iff(s.AnnounceDual(rr, f), rr & ann(f)))


@given(kripke_models(), formulas(max_leaves=3), formulas(max_leaves=3), formulas(max_leaves=3))
def test_announcement_composition(model, f, g, h):
    left = s.Announce(f, s.Announce(g, h))
    right = s.Announce(f & s.Announce(f, g), h)
    assert valid(model, s.Iff(left, right))


def test_moore_sentence_is_unsuccessful():
    m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
    moore = parse("p & ~K[a] p")
    assert m.holds(moore)
    assert m.holds(s.Announce(moore, ~moore))


def test_announcing_a_falsehood_everywhere_is_vacuous():
    m = three_cards.model()
    assert m.valid("[!false] false") and not m.satisfiable("<!false> true")
    assert m.valid("[!has(a, 0) & has(a, 1)] K[b] false")


# -- API ---------------------------------------------------------------------------------------------

def basic():
    return (ModelBuilder(["a", "b"]).world("w1", "p", "status(ugv1, exploring)").world("w2", "p").world("w3")
            .partition("a", [["w1", "w2"], ["w3"]])
            .edges("b", [("w1", "w2"), ("w2", "w2"), ("w3", "w3"), ("w1", "w1")])
            .ranks("a", {"w1": 0, "w2": 1, "w3": 0}).designate("w1").build())


def test_api_extension_holds_valid_satisfiable():
    m = basic()
    assert m.extension("K[a] p") == {"w1", "w2"}
    assert m.holds("K[a] p") and m.holds("K[a] p", world="w2") and not m.holds("K[a] p", world="w3")
    assert m.holds("p", world=["w1", "w2"]) and not m.holds("p", world=["w1", "w3"])
    assert m.holds("B[a] status(ugv1, exploring)") and not m.holds("K[a] status(ugv1,exploring)")
    assert m.extension("K[b] p") == {"w1", "w2"}
    assert not m.valid("p") and m.satisfiable("p") and m.valid("p | ~p") and not m.satisfiable("p & ~p")
    assert m.holds(s.Knows("a", p))


def test_atom_absent_from_valuation_is_false_and_unknown_agent_is_an_error():
    m = basic()
    assert m.extension("never_mentioned(x)") == frozenset()
    with pytest.raises(UnknownAgentError, match="'z'"):
        m.holds("K[z] p")
    with pytest.raises(UnknownWorldError):
        m.holds("p", world="w9")


def test_belief_from_ranks_conditions_on_the_information_cell():
    m = basic()
    # a's cell at w1 is {w1, w2}; w1 is more plausible, so a believes status(...) there.
    assert m.extension("B[a] status(ugv1, exploring)") == {"w1", "w2"}
    # after learning ~status(...), the most plausible remaining world of the cell is w2.
    assert m.holds("[!~status(ugv1, exploring)] B[a] ~status(ugv1, exploring)", world="w2")


def test_explicit_belief_relation_kd45():
    m = (ModelBuilder(["a"]).world("w1", "p").world("w2")
         .partition("a", [["w1", "w2"]]).belief_edges("a", [("w1", "w2"), ("w2", "w2")]).designate("w1").build())
    assert m.holds("p & B[a] ~p & ~K[a] ~p")
    assert m.frame_properties("a", belief=True).logic == "KD45"
    # Announcing p, which a disbelieved: a's belief relation loses every edge (documented KD45 behaviour).
    assert m.holds("[!p] B[a] false")


def test_deep_formula_checks_without_recursion():
    m = three_cards.model()
    f = parse("has(a, 0)")
    for _ in range(10_000):  # (ten times the recursion limit)
        f = s.Not(f)
    assert m.holds(f) is True  # an even number of negations
    g = parse("has(a, 0)")
    for _ in range(10_000):  # (ten times the recursion limit; each level is an announcement context)
        g = s.Announce(s.TOP, s.Knows("a", g))
    assert m.holds(g)


def test_frame_properties_and_logic_names():
    m = basic()
    assert m.frame_properties("a").logic == "S5"
    props = m.frame_properties("b")
    assert props.reflexive and props.transitive and not props.symmetric and props.logic == "S4"
    assert EdgeRelation.from_pairs([0, 1], [1, 1], 2).frame_properties().logic == "KD45"
    assert EdgeRelation.from_pairs([0], [1], 2).frame_properties().logic == "K"
    assert BlockRelation(np.array([0, 0, 1]), np.array([True, False, True])).frame_properties().logic == "KD45"


def test_restrict_and_generated_submodel():
    m = (ModelBuilder(["a", "b"]).world("w1", "p").world("w2").world("w3", "q").world("w4")
         .partition("a", [["w1", "w2"], ["w3"], ["w4"]]).edges("b", [("w2", "w3"), ("w4", "w4")])
         .designate("w1").build())
    g = m.generated_submodel()
    assert set(g.worlds) == {"w1", "w2", "w3"} and g.designated == ("w1",)
    sub = m.restrict(["w1", "w3"])
    assert list(sub.worlds) == ["w1", "w3"] and sub.extension("M[a] ~p") == {"w3"}
    with pytest.raises(ModelError):
        m.restrict([])


def test_networkx_export():
    g = basic().to_networkx()
    assert set(g.nodes) == {"w1", "w2", "w3"}
    assert g.nodes["w1"]["designated"] and g.nodes["w1"]["atoms"] == ["p", "status(ugv1, exploring)"]
    assert g.has_edge("w1", "w2", key="knowledge:a") and g.has_edge("w1", "w2", key="knowledge:b")
    assert not g.has_edge("w2", "w1", key="knowledge:b")
    assert g.has_edge("w2", "w1", key="belief:a")


def test_model_validation_errors():
    with pytest.raises(ModelError):
        KripkeModel([], ["a"], {}, {}, [])
    with pytest.raises(ModelError, match="no knowledge"):
        KripkeModel(["w"], ["a"], {}, {}, [0])
    with pytest.raises(UnknownAgentError):
        KripkeModel(["w"], ["a"], {}, {"a": BlockRelation(np.zeros(1)), "z": BlockRelation(np.zeros(1))}, [0])


# -- puzzles -----------------------------------------------------------------------------------------

@pytest.mark.parametrize(("n", "k"), [(1, 1), (2, 1), (2, 2), (3, 2), (4, 3), (5, 5), (6, 2), (7, 4)])
def test_muddy_children_know_after_exactly_k_minus_1_rounds(n, k):
    muddy = list(range(1, k + 1))
    m = muddy_children.model(n, muddy)
    know = muddy_children.children_know(muddy)
    clean = [i for i in range(1, n + 1) if i not in muddy]
    clean_know = s.conjunction([s.Knows(f"c{i}", ~s.Atom(f"m{i}")) for i in clean])
    state: s.Formula
    for rounds in range(k):
        # after the father and `rounds` rounds of "nobody knows": the muddy children know iff rounds == k-1
        inner: s.Formula = know
        for _ in range(rounds):
            inner = s.Announce(muddy_children.nobody_knows(n), inner)
        state = s.Announce(muddy_children.father_announcement(n), inner)
        assert m.holds(state) == (rounds == k - 1)
    assert m.holds(muddy_children.story(n, muddy))
    # once the muddy children have said so, the clean children know too
    if clean:
        last = clean_know
        chain = s.Announce(s.Not(muddy_children.nobody_knows(n)), last)
        for _ in range(k - 1):
            chain = s.Announce(muddy_children.nobody_knows(n), chain)
        assert m.holds(s.Announce(muddy_children.father_announcement(n), chain))


def test_without_the_father_nobody_ever_learns():
    m = muddy_children.model(3, [1, 2])
    nobody = muddy_children.nobody_knows(3)
    f = s.Announce(nobody, s.Announce(nobody, muddy_children.children_know([1, 2])))
    assert not m.holds(f)


def test_consecutive_numbers_story():
    m = consecutive_numbers.model(10, (2, 3))
    a_knows, b_knows = consecutive_numbers.knows_number("a", "b", 10), consecutive_numbers.knows_number("b", "a", 10)
    story = s.Announce(~a_knows, s.Announce(~b_knows, a_knows & s.Announce(a_knows, b_knows)))
    assert m.holds(~a_knows & ~b_knows) and m.holds(story)
    # and at (4, 3) a does not learn b's number from the same two announcements
    assert not m.holds(s.Announce(~a_knows, s.Announce(~b_knows, a_knows)), world="4_3")


def test_three_cards():
    m = three_cards.model()
    assert m.holds("K[a] has(a, 0) & ~K[a] has(b, 1) & K[a] (has(b, 1) | has(b, 2))")
    assert m.holds("C[a,b,c] (has(a, 0) | has(a, 1) | has(a, 2))")
    assert m.holds("[!has(a,0) | has(b,0)] K[c] has(a,0)") is False
    assert m.holds("[!~has(b, 2)] K[a] has(b, 1)")
