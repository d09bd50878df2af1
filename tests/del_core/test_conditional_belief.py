"""Conditional belief ``B[a]{c} f`` and safe belief ``SB[a] f`` (Baltag and Smets): a hand-derived
model, the textbook validities, and the reductions when an agent has no plausibility ranks."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import BlockRelation
from del_core.language import syntax as s
from del_core.language.parsing import parse
from tests.strategies import ATOMS, kripke_models, static_formulas

p, q = s.Atom("p"), s.Atom("q")


def ladder() -> KripkeModel:
    """One information cell, w0 (p, q) most plausible, then w1 (q), then w2 (p)."""
    return KripkeModel(["w0", "w1", "w2"], ["a"], {p: np.array([1, 0, 1], bool), q: np.array([1, 1, 0], bool)},
                       {"a": BlockRelation(np.zeros(3, dtype=np.int64))}, [0, 1, 2], {"a": np.array([0, 1, 2])})


def test_a_hand_derived_ladder():
    m = ladder()
    truth = {f: m.truth_vector(f).tolist() for f in
             ["B[a]{~q} p", "B[a]{~p} q", "B[a]{~p} ~q", "B[a]{p & ~q} false", "B[a]{false} false", "SB[a] p",
              "SB[a] q", "SB[a] (p | q)"]}
    assert truth["B[a]{~q} p"] == [True] * 3           # the only ~q world, w2, has p
    assert truth["B[a]{~p} q"] == [True] * 3           # the only ~p world, w1, has q
    assert truth["B[a]{~p} ~q"] == [False] * 3
    assert truth["B[a]{p & ~q} false"] == [False] * 3  # w2 is a p & ~q world: the belief is refuted
    assert truth["B[a]{false} false"] == [True] * 3    # vacuous: no world satisfies the condition
    assert truth["SB[a] p"] == [True, False, False]    # w1 (~p) is at least as plausible as w1 and w2
    assert truth["SB[a] q"] == [True, True, False]
    assert truth["SB[a] (p | q)"] == [True] * 3


def test_printing_and_parsing_round_trip():
    for text in ["B[a]{q} p", "B[a]{q & r} (p | s)", "SB[a] p", "K[a] B[b]{~p} SB[a] q", "B[a]{B[b]{p} q} r"]:
        f = parse(text)
        assert str(f) == text and parse(str(f)) == f
    assert parse("B[a]{q} p") == s.ConditionalBelief("a", p, q)
    assert parse("SB") == s.Atom("SB")  # an operator word only before "["


factual = st.recursive(st.sampled_from(ATOMS[:3]), lambda kids: st.one_of(
    kids.map(s.Not), st.builds(s.And, kids, kids), st.builds(s.Or, kids, kids)), max_leaves=4)

plausibility_models = kripke_models(max_worlds=6, kind="partition", beliefs=False).map(
    lambda m: KripkeModel(list(m.worlds), m.agents, {a: m.truth(a) for a in m.atoms},
                          {a: m.knowledge(a) for a in m.agents}, list(m.designated_indices),
                          {a: (np.arange(m.size) * 7 + len(a)) % 3 for a in m.agents}))


@settings(max_examples=80, deadline=None)
@given(plausibility_models, static_formulas(max_leaves=4), factual, factual, st.sampled_from(["a", "b"]))
def test_knowledge_implies_safe_belief_implies_belief(model, f, g, c, agent):
    k, sb, b = s.Knows(agent, f), s.SafeBelief(agent, f), s.Believes(agent, f)
    assert model.truth_vector(s.Implies(k, sb)).all()
    assert model.truth_vector(s.Implies(sb, b)).all()
    # B[a] f is B[a]{true} f; for a factual g, believing g on condition c is believing g once c is
    # announced (at a c-world), the reduction law of [!c] B[a] g
    assert (model.truth_vector(b) == model.truth_vector(s.ConditionalBelief(agent, f, s.TOP))).all()
    after = s.Iff(s.ConditionalBelief(agent, g, c), s.Announce(c, s.Believes(agent, g)))
    assert model.truth_vector(s.Implies(c, after)).all()


@settings(max_examples=60, deadline=None)
@given(kripke_models(max_worlds=6, beliefs=False), static_formulas(max_leaves=4), static_formulas(max_leaves=4),
       st.sampled_from(["a", "b"]))
def test_without_ranks_they_reduce_to_knowledge(model, f, c, agent):
    assert (model.truth_vector(s.ConditionalBelief(agent, f, c))
            == model.truth_vector(s.Knows(agent, s.Implies(c, f)))).all()
    assert (model.truth_vector(s.SafeBelief(agent, f)) == model.truth_vector(s.Knows(agent, f))).all()


def test_atoms_and_agents_of_the_new_operators():
    f = parse("B[a]{q} SB[b] p")
    assert s.agents_of(f) == {"a", "b"} and s.atoms_of(f) == {p, q}
    assert s.modal_depth(f) == 2
