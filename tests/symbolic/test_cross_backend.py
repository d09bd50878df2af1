"""The symbolic backend against the explicit checker: on random S5 models and knowledge structures and
random formulas (every supported operator, announcements and S5 actions included), ``ks.holds`` equals
the explicit answer at every state, through ``to_model()`` and through ``from_model``."""

from __future__ import annotations

import os

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.language import syntax as s
from del_core.symbolic import KnowledgeStructure
from del_core.symbolic.conversion import world_name
from tests.symbolic.strategies import action_sets, formulas, knowledge_structures, s5_models

CI = bool(os.environ.get("CI"))
EXAMPLES = int(os.environ.get("SYMBOLIC_EXAMPLES", "40" if CI else "120"))
"""Examples of each agreement property below: under CI a third as many, each larger (SIZES)."""
SIZES = ({"min_atoms": 3, "leaves": 9, "worlds": 10, "action_leaves": 7} if CI else
         {"min_atoms": 1, "leaves": 7, "worlds": 7, "action_leaves": 5})
"""The fewest atoms of a structure, the most leaves of a formula, the most worlds of a model and the most
leaves of the formula after an action (under CI: no structure of 1 or 2 atoms, larger formulas and models)."""
SETTINGS = settings(max_examples=EXAMPLES, deadline=None)


def symbolic_extension(ks: KnowledgeStructure, formula, actions=None) -> set[frozenset[str]]:
    return set(ks.states(formula, actions=actions))


@SETTINGS
@given(knowledge_structures(min_atoms=SIZES["min_atoms"]), st.data())
def test_structure_agrees_with_its_explicit_model(ks, data):
    atoms = ks.vocabulary
    agents = ks.agents
    actions = data.draw(action_sets(atoms, agents))
    formula = data.draw(formulas(atoms, agents, max_leaves=SIZES["leaves"], actions=("act", "pub", "semi"),
                                 events=tuple(actions["act"].events)))
    model = ks.to_model()
    assert model.size == len(ks)
    order = {str(a): i for i, a in enumerate(atoms)}
    explicit = {model.worlds[i] for i in np.flatnonzero(model.truth_vector(formula, actions=actions))}
    symbolic = {world_name(state, order) for state in symbolic_extension(ks, formula, actions)}
    assert symbolic == explicit
    state = ks.states()[0]
    assert ks.holds(formula, state, actions=actions) == (world_name(state, order) in explicit)
    assert ks.holds(formula, actions=actions) == (len(explicit) == model.size)
    assert ks.extension(formula, actions=actions).count == len(explicit)


@SETTINGS
@given(s5_models(max_worlds=SIZES["worlds"]), st.data())
def test_model_agrees_with_its_structure(model, data):
    ks, states = KnowledgeStructure.from_model_states(model)
    assert len(ks) == model.size and len(set(states)) == model.size
    atoms = tuple(sorted(model.atoms, key=str))
    agents = model.agents
    if not atoms:
        atoms = ()
    leaves = atoms or None
    actions = data.draw(action_sets(atoms, agents)) if leaves else None
    names = ("act", "pub", "semi") if leaves else ()
    formula = data.draw(formulas(atoms or (), agents, max_leaves=SIZES["leaves"], actions=names,
                                 events=tuple(actions["act"].events) if actions else ())
                        if leaves else st.just(s.TOP))
    truth = model.truth_vector(formula, actions=actions)
    symbolic = symbolic_extension(ks, formula, actions)
    for w, state in enumerate(states):
        assert (state in symbolic) == bool(truth[w]), (model.worlds[w], sorted(state))
    assert ks.holds(formula, states[0], actions=actions) == bool(truth[0])


@settings(max_examples=30, deadline=None)
@given(knowledge_structures(max_atoms=5))
def test_round_trip_structure_model_structure(ks):
    model = ks.to_model()
    again, states = KnowledgeStructure.from_model_states(model)
    assert len(again) == len(ks)
    # the round trip keeps the vocabulary when every observation is of atoms
    assert set(map(str, again.vocabulary)) >= set(map(str, ks.vocabulary))


@SETTINGS
@given(knowledge_structures(min_atoms=SIZES["min_atoms"], max_atoms=5), st.data())
def test_actions_agree_with_the_product_update(ks, data):
    """Every formula starts with an action modality (of the random S5 action, with factual change)."""
    atoms, agents = ks.vocabulary, ks.agents
    actions = data.draw(action_sets(atoms, agents))
    inner = data.draw(formulas(atoms, agents, max_leaves=SIZES["action_leaves"], actions=("act", "pub", "semi"),
                               events=tuple(actions["act"].events)))
    event = data.draw(st.one_of(st.none(), st.sampled_from(actions["act"].events)))
    kind = data.draw(st.sampled_from([s.ActionBox, s.ActionDiamond]))
    formula = kind("act", event, inner)
    model = ks.to_model()
    order = {str(a): i for i, a in enumerate(atoms)}
    explicit = {model.worlds[i] for i in np.flatnonzero(model.truth_vector(formula, actions=actions))}
    assert {world_name(state, order) for state in symbolic_extension(ks, formula, actions)} == explicit


@settings(max_examples=25, deadline=None)
@given(knowledge_structures(max_atoms=5), st.data())
def test_the_two_bdd_backends_agree(ks, data):
    """dd.autoref (pure Python, the fallback when CUDD is missing) answers as the default backend."""
    atoms, agents = ks.vocabulary, ks.agents
    actions = data.draw(action_sets(atoms, agents))
    formula = data.draw(formulas(atoms, agents, max_leaves=6, actions=("act", "pub", "semi"),
                                 events=tuple(actions["act"].events)))
    pure = KnowledgeStructure(atoms, ks.law_formula, ks.observables, backend="autoref")
    assert pure.backend == "autoref"
    assert pure.states(formula, actions=actions) == ks.states(formula, actions=actions)
