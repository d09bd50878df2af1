"""Radical and conservative upgrades: knowledge is kept, plausibility changes as the definitions say."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import ModelError
from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import EdgeRelation
from del_core.explicit.update import conservative_upgrade, radical_upgrade
from del_core.language import syntax as s
from tests import reference
from tests.strategies import ATOMS, formulas, kripke_models

factual = st.recursive(st.sampled_from(ATOMS[:3]), lambda kids: st.one_of(
    kids.map(s.Not), st.builds(s.And, kids, kids), st.builds(s.Or, kids, kids)), max_leaves=4)
partition_models = kripke_models(max_worlds=7, kind="partition")
upgrades = st.sampled_from([radical_upgrade, conservative_upgrade])


def _old_ranks(model: KripkeModel, agent: str) -> np.ndarray:
    ranks = model.plausibility(agent)
    return np.zeros(model.size, dtype=np.int64) if ranks is None else ranks


@settings(max_examples=80, deadline=None)
@given(partition_models, factual, upgrades)
def test_knowledge_is_kept_and_ranks_stay_dense(model, psi, upgrade):
    after = upgrade(model, psi)
    psi_true = model.truth_vector(psi)
    for agent in model.agents:
        assert after.knowledge(agent) is model.knowledge(agent)
        ranks, cells = after.plausibility(agent), model.knowledge(agent).labels
        for cell in np.unique(cells):
            in_cell = sorted(set(ranks[cells == cell].tolist()))
            assert in_cell == list(range(len(in_cell)))  # dense: 0..k
    assert (after.truth_vector(s.Knows("a", psi)) == model.truth_vector(s.Knows("a", psi))).all()
    assert (after.truth(ATOMS[0]) == model.truth(ATOMS[0])).all() and psi_true.shape == (model.size,)


@settings(max_examples=80, deadline=None)
@given(partition_models, factual, factual, upgrades)
def test_both_upgrades_make_belief_the_old_conditional_belief(model, psi, f, upgrade):
    """Where psi is possible, B[a] f after the upgrade is B[a]{psi} f before (the most plausible worlds of
    a cell become its most plausible psi-worlds); where it is not, beliefs are as before."""
    after = upgrade(model, psi)
    for agent in model.agents:
        possible = model.truth_vector(s.Possible(agent, psi))
        ranked = s.ConditionalBelief(agent, f, psi) if model.plausibility(agent) is not None else None
        before = model.truth_vector(ranked if ranked is not None else s.Knows(agent, s.Implies(psi, f)))
        now = after.truth_vector(s.Believes(agent, f))
        assert (now[possible] == before[possible]).all()


@settings(max_examples=80, deadline=None)
@given(partition_models, factual)
def test_the_orders_after_each_upgrade(model, psi):
    truth = model.truth_vector(psi)
    radical, conservative = radical_upgrade(model, psi), conservative_upgrade(model, psi)
    for agent in model.agents:
        cells, old = model.knowledge(agent).labels, _old_ranks(model, agent)
        r, c = radical.plausibility(agent), conservative.plausibility(agent)
        for w in range(model.size):
            for v in range(model.size):
                if cells[w] != cells[v]:
                    continue
                if truth[w] and not truth[v]:
                    assert r[w] < r[v]  # radical: every psi-world before every other
                if truth[w] == truth[v]:
                    assert (old[w] < old[v]) == (r[w] < r[v])  # each group keeps its order
                best = min((old[x] for x in np.flatnonzero((cells == cells[w]) & truth)), default=None)
                top_w = truth[w] and old[w] == best
                top_v = truth[v] and old[v] == best
                if top_w and not top_v:
                    assert c[w] < c[v]  # conservative: the best psi-worlds first
                if not top_w and not top_v:
                    assert (old[w] < old[v]) == (c[w] < c[v])  # the rest keeps its order


def test_an_agent_without_information_cells_cannot_be_upgraded():
    m = KripkeModel(["w", "v"], ["a"], {ATOMS[0]: np.array([True, False])},
                    {"a": EdgeRelation.from_pairs(np.array([0]), np.array([1]), 2)}, [0])
    with pytest.raises(ModelError, match="'a'"):
        radical_upgrade(m, "p")


@settings(max_examples=150, deadline=None)
@given(partition_models, formulas(max_leaves=8, upgrades=True))
def test_the_checker_agrees_with_the_naive_reference_on_upgrades(model, formula):
    fast = set(np.flatnonzero(model.truth_vector(formula)).tolist())
    assert fast == reference.extension(model, formula)


def test_upgrade_operators_parse_print_and_hand_derived_truths():
    from del_core import ModelBuilder, parse

    m = (ModelBuilder(["a"]).world("w", "p").world("v").world("u", "q").partition("a", [["w", "v", "u"]])
         .designate("w").build())
    assert str(parse("[⇑p] B[a] p")) == "[^^p] B[a] p" and str(parse("[↑p] p")) == "[^p] p"
    assert m.holds("~B[a] p & [^^p] (B[a] p & ~K[a] p)")       # a soft change: no knowledge gained
    assert m.holds("[^^p][^^q] B[a] q & [^^q][^^p] B[a] p")     # the last radical upgrade wins
    assert m.holds("[^^p][^q] (B[a] q & B[a]{p} p)")            # conservative: only the best q-world moves up
    assert m.holds("[^p] B[a] p") and not m.holds("[^q] B[a] p")
