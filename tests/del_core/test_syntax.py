"""The AST: value semantics, sugar, helpers, and safety at depth."""

import pickle

import pytest
from hypothesis import given

from del_core import InvalidFormulaError, parse
from del_core.language import syntax as s
from tests.strategies import formulas

p, q, r = s.Atom("p"), s.Atom("q"), s.Atom("r")


def test_structural_equality_and_hash():
    assert s.Knows("a", p & q) == s.Knows("a", s.And(s.Atom("p"), s.Atom("q")))
    assert hash(s.Knows("a", p & q)) == hash(s.Knows("a", s.And(p, q)))
    assert s.Knows("a", p) != s.Knows("b", p)
    assert s.Knows("a", p) != s.Believes("a", p)
    assert s.Everybody(("a", "b"), p) != s.Everybody(("b", "a"), p)  # kept as written
    assert len({p & q, s.And(p, q), q & p}) == 2


def test_nodes_are_immutable():
    f = s.Not(p)
    with pytest.raises(AttributeError):
        f.operand = q  # type: ignore[misc]


def test_operator_sugar_builds_without_simplifying():
    assert (p & q) == s.And(p, q)
    assert (p | q) == s.Or(p, q)
    assert ~~p == s.Not(s.Not(p))
    assert (p >> q) == s.Implies(p, q)
    assert s.And(s.TOP, p) != p


def test_helpers():
    f = parse("K[a] (p & B[b] status(u, 1)) | [!q] C[a,c] r")
    assert {str(a) for a in s.atoms_of(f)} == {"p", "q", "r", "status(u, 1)"}
    assert s.agents_of(f) == {"a", "b", "c"}
    assert s.size(f) == 10
    assert s.modal_depth(f) == 2
    assert s.actions_of(parse("[act:e] p & <go> q")) == {"act", "go"}


def test_substitution_is_simultaneous():
    f = parse("K[a] p & q")
    assert s.substitute(f, {p: q, q: p}) == parse("K[a] q & p")
    assert s.substitute(f, {}) is f


def test_conjunction_and_disjunction_helpers():
    assert s.conjunction([]) == s.TOP and s.disjunction([]) == s.BOTTOM
    assert s.conjunction([p, q, r]) == parse("p & q & r")
    assert s.disjunction([p, q]) == parse("p | q")


@pytest.mark.parametrize("bad", [
    lambda: s.Atom("true"), lambda: s.Atom("K_a"), lambda: s.Atom("1x"), lambda: s.Atom("p", ("x y",)),
    lambda: s.Atom("p", (True,)), lambda: s.Knows("a b", p), lambda: s.Everybody((), p),
    lambda: s.Not("p"), lambda: s.ActionBox("act", "", p),
])
def test_constructors_reject_what_the_language_cannot_write(bad):
    with pytest.raises(InvalidFormulaError):
        bad()


def test_deep_formulas_hash_compare_print_and_traverse_without_recursion():
    depth = 10_000  # (ten times the recursion limit)
    a = b = p
    for _ in range(depth):
        a, b = s.Not(a), s.Not(b)
    assert a == b and hash(a) == hash(b) and a is not b
    assert a != s.Not(a)
    assert s.size(a) == depth + 1 and s.modal_depth(a) == 0
    text = str(a)
    assert len(text) == depth + 1
    assert parse(text) == a
    assert repr(a).startswith("Not<~~~")
    assert s.substitute(a, {p: q}) != a
    m = p
    for i in range(depth):
        m = s.Knows("a", m) if i % 2 else s.Announce(q, m)
    assert s.modal_depth(m) == depth


@given(formulas())
def test_pickle_round_trip(f):
    assert pickle.loads(pickle.dumps(f)) == f


@given(formulas())
def test_walk_visits_distinct_subformulas_children_first(f):
    seen = []
    for node in s.walk(f):
        assert all(child in seen for child in node.children())
        seen.append(node)
    assert seen[-1] == f and len(seen) == len(set(seen))


@pytest.mark.parametrize("build", [lambda: s.BinaryOperator(p, q), lambda: s.AgentOperator("a", p),
                                   lambda: s.GroupOperator(("a",), p)])
def test_base_classes_are_not_formulas_of_their_own(build):
    with pytest.raises(TypeError, match="base class"):
        build()
