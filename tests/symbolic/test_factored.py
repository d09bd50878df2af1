"""Products of models as one belief structure (``del_core.symbolic.factored``) against the explicit product.

Three random factors over disjoint atoms (partitions or any relations, ranks for some agents), multiplied by
:func:`del_core.explicit.factored.product_model` and by :func:`product_structure`: the structure answers what
the explicit checker answers on the product, at every world, for formulas with every operator (safe
belief and upgrades too: the structure is the product, whose ranks are the sums).
"""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.errors import ModelError
from del_core.explicit.factored import product_model
from del_core.explicit.models import KripkeModel, ModelBuilder
from del_core.language import syntax as s
from del_core.symbolic.factored import product_structure, product_structure_states
from tests.strategies import formulas, kripke_models

AGENTS = ("a", "b")
GROUPS = ((s.Atom("p"), s.Atom("q")), (s.Atom("r"),), (s.Atom("t"), s.Atom("u")))
ALL = tuple(a for group in GROUPS for a in group)


@st.composite
def factors(draw: st.DrawFn, *, kind: str | None = None) -> list[KripkeModel]:
    """Three random factors over the disjoint atom groups, without explicit belief relations."""
    found = []
    for atoms in GROUPS:
        m = draw(kripke_models(max_worlds=3, agents=AGENTS, atoms=atoms, kind=kind))
        ranks = {a: r for a in AGENTS if (r := m.plausibility(a)) is not None}
        found.append(KripkeModel(m.worlds, AGENTS, {a: m.truth(a) for a in atoms},
                                 {a: m.knowledge(a) for a in AGENTS}, m.designated_indices, ranks))
    return found


def _product_states(states: list[list[frozenset[str]]]) -> list[frozenset[str]]:
    """The state of each world of the explicit product, in its world order (first factor major)."""
    return [frozenset().union(*combo) for combo in itertools.product(*states)]


@given(factors(), formulas(ALL, AGENTS, max_leaves=8))
def test_the_structure_answers_as_the_explicit_product_at_every_world(models, formula):
    bs, states = product_structure_states(models)
    product = product_model(models)
    assert len(bs) == product.size
    assert bs.holds_at(formula, _product_states(states)) == product.truth_vector(formula).tolist()


@given(factors(kind="partition"), formulas(ALL, AGENTS, max_leaves=8, upgrades=True))
def test_upgrades_of_products_of_partitions_agree(models, formula):
    bs, states = product_structure_states(models)
    assert bs.holds_at(formula, _product_states(states)) == product_model(models).truth_vector(formula).tolist()


def test_the_actual_state_is_the_tuple_of_designated_worlds():
    a = ModelBuilder(["x"]).world("p1", "p").world("p0").partition("x", [["p1", "p0"]]).designate("p1").build()
    b = ModelBuilder(["x"]).world("q1", "q").world("q0").partition("x", [["q1"], ["q0"]]).designate("q0").build()
    assert product_structure([a, b]).state == frozenset({"p"})
    assert product_structure([a, b.designate([0, 1])]).state is None


def test_what_a_product_refuses():
    a = ModelBuilder(["x"]).world("w", "p").partition("x", [["w"]]).build()
    with pytest.raises(ModelError, match="at least one"):
        product_structure([])
    with pytest.raises(ModelError, match="disjoint atoms"):
        product_structure([a, a])
    other = ModelBuilder(["y"]).world("w", "q").partition("y", [["w"]]).build()
    with pytest.raises(ModelError, match="same agents"):
        product_structure([a, other])
    believing = ModelBuilder(["x"]).world("w", "q").partition("x", [["w"]]).belief_edges("x", [("w", "w")]).build()
    with pytest.raises(ModelError, match="explicit belief"):
        product_structure([a, believing])
