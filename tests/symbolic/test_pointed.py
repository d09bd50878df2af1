"""Formulas at a state (:mod:`del_core.symbolic.pointed`) against whole BDDs, and the variable order:
pointed ``holds`` equals membership in the extension, and neither a reordering of the diagrams nor
another vocabulary order changes an answer."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.examples import dining_cryptographers as dc
from del_core.language import syntax as s
from del_core.symbolic import KnowledgeStructure
from del_core.symbolic.bdd import available_backends
from tests.symbolic.strategies import formulas, knowledge_structures

SETTINGS = settings(max_examples=30, deadline=None)


def answers(ks: KnowledgeStructure, formula: s.Formula
            ) -> tuple[set[frozenset[str]], dict[frozenset[str], bool], bool, int]:
    """Everything a structure says about a formula: its states, its value at some states (pointed),
    validity and the count."""
    pointed = {state: ks.holds(formula, state) for state in sorted(ks.states(), key=sorted)[:6]}
    return set(ks.states(formula)), pointed, ks.valid(formula), ks.extension(formula).count


@SETTINGS
@given(knowledge_structures(max_atoms=5), st.data())
def test_pointed_holds_is_the_extension_at_the_state(ks, data):
    formula = data.draw(formulas(ks.vocabulary, ks.agents, max_leaves=10))
    extension = set(ks.states(formula))  # the whole BDD, enumerated
    for state in ks.states()[:6]:
        assert ks.holds(formula, state) == (state in extension)


@SETTINGS
@given(knowledge_structures(max_atoms=5), st.data(), st.sampled_from(available_backends()))
def test_reordering_changes_no_answer(ks, data, backend):
    formula = data.draw(formulas(ks.vocabulary, ks.agents, max_leaves=8))
    ks = KnowledgeStructure(ks.vocabulary, ks.law_formula, ks.observables, backend=backend)
    before = answers(ks, formula)
    ks.manager.reorder()  # the memoised values, cubes and contexts live on
    assert answers(ks, formula) == before
    reversed_order = KnowledgeStructure(ks.vocabulary[::-1], ks.law_formula, ks.observables, backend=backend)
    assert answers(reversed_order, formula) == before


def conjunction_at_forty(terms) -> tuple[KnowledgeStructure, s.Formula]:
    return dc.structure(40, payer=1), s.conjunction([s.Not(s.Knows(dc.cryptographer(k), f))
                                                                for k, f in terms])


def test_the_dining_cryptographers_conjunction_stays_linear():
    """``~K[ck] (paid(1) <-> coin(1, k))`` for k = 2..40: the coin sits next to paid(k)."""
    ks, formula = conjunction_at_forty((k, s.Iff(dc.paid(1), dc.coin(1, k))) for k in range(2, 41))
    assert ks.holds(formula, ks.state)
    extension = ks.extension(formula)
    assert ks.manager.size(extension.bdd) < 200
    states = ks.extension(s.TOP).count  # 41 * 2^780: paid(k) & ~coin(1, k) fails it, for k = 2..40
    assert extension.count == states - 39 * (states // 41 // 2)


def test_pointed_holds_builds_no_conjunction():
    """``AND_i K[ai] (xi <-> yi)`` with every x above every y has 2^16 nodes, and the law (true) does
    not help; at a state only its 16 parts are built."""
    xs, ys = [f"x{i}" for i in range(16)], [f"y{i}" for i in range(16)]
    ks = KnowledgeStructure(xs + ys, "true", {f"a{i}": [xs[i], ys[i]] for i in range(16)})
    formula = s.conjunction([s.Knows(f"a{i}", s.Iff(s.Atom(xs[i]), s.Atom(ys[i]))) for i in range(16)])
    assert ks.holds(formula, xs + ys) and not ks.holds(formula, xs)
    assert len(ks.manager.bdd) < 2_000  # the whole BDD: 393,523 nodes in the manager


@pytest.mark.parametrize("formula, expected", [
    ("[!p] K[a] q", False),  # after p, a still considers {p} and {p, q}
    ("[!~p] K[a] q", True),  # ~p is false at {p}: vacuous
    ("[!p] K[b] p", True),
    ("<!p> K[b] p", True),
    ("<!~p> true", False),
    ("<!p> K[a] q", False),
])
def test_announcements_at_a_state(formula, expected):
    ks = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"], "b": ["q"]})
    assert ks.holds(formula, {"p"}) is expected


def test_deep_boolean_structure_at_a_state():
    ks = KnowledgeStructure(["p", "q"], "true", {"a": ["p"]})
    f: s.Formula = s.Knows("a", s.Atom("p"))
    for i in range(20_000):
        f = s.Not(f) if i % 2 else s.And(s.Atom("p"), f)
    assert ks.holds(f, {"p"}) == (frozenset({"p"}) in set(ks.states(f)))
    g: s.Formula = s.Knows("a", s.Atom("p"))
    for _ in range(3_000):
        g = s.Announce(s.Atom("p"), g)
    assert ks.holds(g, {"p"}) and ks.holds(g, {"q"})
