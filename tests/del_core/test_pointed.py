"""Pointed S5 plausibility models: views are factive, the first-order form keeps every agent's first-order
knowledge and belief, and the private events that keep knowledge S5 (soft private announcements and
assignments, private upgrades, lose_sight) keep knowledge true and beliefs as textbook."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.errors import ActionError, ModelError
from del_core.explicit.actions import lose_sight, private_announcement, private_assignment, private_upgrade
from del_core.explicit.models import KripkeModel
from del_core.explicit.pointed import agent_view, first_order_form
from del_core.explicit.relations import BlockRelation
from del_core.language.syntax import BOTTOM, TOP, Atom, Believes, Knows, Not, knowledge_as_belief
from tests.strategies import AGENTS, formulas, s5_models

ATOMS = (Atom("p"), Atom("q"))


def boolean(max_leaves: int) -> st.SearchStrategy:
    """Formulas of the atoms with the connectives only."""
    leaves = st.sampled_from([*ATOMS, TOP, BOTTOM])
    return st.recursive(leaves, lambda kids: st.one_of(kids.map(Not), st.tuples(kids, kids).map(lambda t: t[0] & t[1]),
                                                        st.tuples(kids, kids).map(lambda t: t[0] | t[1])),
                        max_leaves=max_leaves)


@st.composite
def pointed_models(draw: st.DrawFn) -> KripkeModel:
    """Random S5 models with ranks for every agent and one actual world."""
    m = draw(s5_models(max_worlds=6, atoms=ATOMS))
    ranks = {a: np.array(draw(st.lists(st.integers(0, 2), min_size=m.size, max_size=m.size))) for a in AGENTS}
    actual = draw(st.integers(0, m.size - 1))
    return KripkeModel(m.worlds, m.agents, m.valuation, {a: m.knowledge(a) for a in AGENTS}, [actual], ranks)


def _first_order(model: KripkeModel, agent: str, f) -> tuple[bool, bool]:
    view = agent_view(model, agent)
    return view.holds(Knows(agent, f)), view.holds(Believes(agent, f))


@settings(max_examples=25, deadline=None)
@given(model=pointed_models(), f=formulas(atoms=ATOMS, max_leaves=6), agent=st.sampled_from(AGENTS))
def test_knowledge_in_a_view_is_true_at_the_actual_world_and_in_the_others_views(model, f, agent):
    actual = int(model.designated_indices[0])
    if agent_view(model, agent).holds(Knows(agent, f)):
        assert model.truth_vector(f)[actual]
    for other in AGENTS:
        if agent_view(model, agent).holds(Knows(agent, Knows(other, f))):
            assert agent_view(model, other).holds(Knows(other, f))
        if agent_view(model, agent).holds(Knows(agent, Not(Believes(other, f)))):
            assert not agent_view(model, other).holds(Believes(other, f))


@settings(max_examples=25, deadline=None)
@given(model=pointed_models(), f=boolean(5))
def test_the_first_order_form_keeps_what_every_agent_knows_and_believes_of_the_atoms(model, f):
    flat = first_order_form(model)
    assert flat.designated_indices.size == 1
    assert all(isinstance(flat.knowledge(a), BlockRelation) and flat.knowledge(a).is_partition() for a in AGENTS)
    assert flat.truth_vector(f)[flat.designated_indices[0]] == model.truth_vector(f)[model.designated_indices[0]]
    for agent in AGENTS:
        assert _first_order(flat, agent, f) == _first_order(model, agent, f)


EVENTS = st.sampled_from(["announce", "assign", "upgrade", "lose_sight"])


def _event(kind: str, group: list[str], f):
    if kind == "announce":
        return private_announcement(f, group, soft=True)
    if kind == "assign":
        return private_assignment({Atom("p"): f}, group, soft=True)
    if kind == "upgrade":
        return private_upgrade(f, group)
    rest = [a for a in AGENTS if a not in group]
    return lose_sight(group, [{Atom("p"): TOP}, {Atom("p"): BOTTOM}], keepers=rest[:1])


@settings(max_examples=25, deadline=None)
@given(model=pointed_models(), kinds=st.lists(EVENTS, min_size=1, max_size=3),
       group=st.lists(st.sampled_from(AGENTS), min_size=1, max_size=2, unique=True),
       f=boolean(3), g=formulas(atoms=ATOMS, max_leaves=5))
def test_private_events_keep_knowledge_s5_and_true(model, kinds, group, f, g):
    for kind in kinds:
        action = _event(kind, group, f)
        actual = int(model.designated_indices[0])
        if kind == "announce" and not model.truth_vector(f)[actual]:
            continue  # only true facts are announced
        model = model.update(action)
        assert model.designated_indices.size == 1
        assert all(model.knowledge(a).is_partition() for a in AGENTS)
    actual = int(model.designated_indices[0])
    for agent in AGENTS:
        if agent_view(model, agent).holds(Knows(agent, g)):
            assert model.truth_vector(g)[actual]


@settings(max_examples=25, deadline=None)
@given(model=pointed_models(), f=boolean(4),
       group=st.lists(st.sampled_from(AGENTS), min_size=1, max_size=2, unique=True))
def test_a_private_upgrade_is_a_radical_upgrade_for_the_group_and_nothing_for_the_others(model, f, group):
    after = model.update(private_upgrade(f, group))
    for agent in AGENTS:
        before_k = agent_view(model, agent).holds(Knows(agent, f))
        assert agent_view(after, agent).holds(Knows(agent, f)) == before_k  # nobody learns anything hard
        view = agent_view(model, agent)
        if agent not in group:
            assert agent_view(after, agent).holds(Believes(agent, f)) == view.holds(Believes(agent, f))
        elif view.holds(Not(Knows(agent, Not(f)))):  # some f-world in the cell: now believed
            assert agent_view(after, agent).holds(Believes(agent, f))


def test_lose_sight_leaves_the_world_as_it_was_and_the_watchers_unsure():
    one = BlockRelation(np.zeros(1, dtype=np.int64))
    m = KripkeModel(["w"], AGENTS, {Atom("p"): np.array([True])}, {a: one for a in AGENTS}, [0])
    lost = m.update(lose_sight(["a"], [{Atom("p"): BOTTOM}, {Atom("p"): TOP}], keepers=["b"]))
    assert lost.holds("p")
    assert agent_view(lost, "a").holds("~K[a] p & B[a] ~p")      # the first outcome is the most plausible
    assert agent_view(lost, "b").holds("K[b] p & K[b] ~K[a] p")
    assert agent_view(lost, "c").holds("K[c] p & B[c] K[a] p & ~K[c] K[a] p")  # c did not notice
    with pytest.raises(ActionError, match="cannot both watch and keep"):
        lose_sight(["a"], [{Atom("p"): TOP}], keepers=["a"])


def test_knowledge_read_as_belief():
    f = knowledge_as_belief(Knows("a", Not(Knows("b", Atom("p")))))
    assert str(f) == "B[a] ~B[b] p"
    from del_core.language.parsing import parse
    assert str(knowledge_as_belief(parse("E[a,b] p & Kw[a] q & M[a] r & D[a,b] p"))) == \
        "B[a] p & B[b] p & (B[a] q | B[a] ~q) & Bd[a] r & D[a,b] p"


def test_views_need_a_pointed_s5_model():
    m = KripkeModel(["x", "y"], ["a"], {}, {"a": BlockRelation(np.zeros(2, dtype=np.int64))}, [0, 1])
    with pytest.raises(ModelError, match="one designated world"):
        agent_view(m, "a")
