"""Knowledge structures: the API, the operators on hand-made examples, both BDD backends, every error."""

from __future__ import annotations

import pytest

from del_core.errors import ActionError, EpiplanError, UnknownAgentError
from del_core.explicit.actions import (
    private_announcement,
    public_announcement,
    public_assignment,
    semi_private_announcement,
)
from del_core.explicit.models import ModelBuilder
from del_core.language import syntax as s
from del_core.language.parsing import parse
from del_core.symbolic import (
    KnowledgeStructure,
    KnowledgeTransformer,
    LawError,
    NonS5ActionError,
    StateError,
    StructureSizeError,
    UnsupportedOperatorError,
    VocabularyError,
    from_action,
)
from del_core.symbolic.bdd import Manager, available_backends

BACKENDS = available_backends()


def coin(backend=None):
    """p: the coin shows heads; a looked at it, b did not."""
    return KnowledgeStructure(["p", "q"], "true", {"a": ["p"], "b": ["q"]}, backend=backend)


@pytest.mark.parametrize("backend", BACKENDS)
def test_operators_on_a_small_structure(backend):
    ks = coin(backend)
    assert ks.backend == backend and len(ks) == 4
    assert ks.holds("K[a] p", {"p"}) and not ks.holds("K[b] p", {"p"})
    assert ks.holds("M[b] ~p & B[a] p & Bd[b] ~p & Kw[a] p & ~Kw[b] p", {"p"})
    assert ks.holds("D[a,b] (p & q)", {"p", "q"}) and not ks.holds("E[a,b] p", {"p", "q"})
    assert ks.holds("C[a,b] (p | ~p) & ~C[a,b] p & ~CB[a] q", {"p", "q"})
    assert ks.holds("[!p] K[b] p & <!p> C[a,b] p", {"p"}) and not ks.holds("<!p> true", set())
    assert ks.holds("[!false] false") and ks.valid("p -> [!p] C[a,b] p")
    assert ks.satisfiable("p & q") and not ks.satisfiable("K[b] p & ~p")
    assert ks.states("K[a] p & K[b] q") == [frozenset({"p", "q"})]
    assert ks.states() == [frozenset(), frozenset({"p"}), frozenset({"q"}), frozenset({"p", "q"})]
    ext = ks.extension("p | q")
    assert ext.count == len(ext) == 3 and frozenset({"p"}) in ext and bool(ext)
    assert list(ext) == [frozenset({"p"}), frozenset({"q"}), frozenset({"p", "q"})]
    assert ext == ks.extension("q | p") and "states" in repr(ext)


@pytest.mark.parametrize("backend", BACKENDS)
def test_common_knowledge_is_a_greatest_fixed_point(backend):
    # a chain: a cannot tell 1 from 2, b cannot tell 2 from 3 (states are one-hot over x1, x2, x3)
    ks = KnowledgeStructure(["x1", "x2", "x3", "ya", "yb"],
                            "(x1 & ~x2 & ~x3 & ya & yb) | (~x1 & x2 & ~x3 & ya & ~yb) | (~x1 & ~x2 & x3 & ~ya & ~yb)",
                            {"a": ["ya"], "b": ["yb"]}, backend=backend)
    state1 = {"x1", "ya", "yb"}
    assert ks.holds("E[a,b] ~x3", state1)  # b: state 1 alone; a: 1 or 2
    assert ks.holds("K[a] ~x3 & K[b] ~x3", state1) and not ks.holds("C[a,b] ~x3", state1)
    assert ks.holds("C[a,b] (x1 | x2 | x3)", state1)
    assert ks.holds("C[b] x1", state1) and ks.holds("C[a] (x1 | x2)", state1)


def test_predicates_and_state_order():
    ks = KnowledgeStructure(["muddy(1)", "muddy(2)", "status(ugv1, exploring)"], "muddy(1) | muddy(2)",
                            {"c1": ["muddy(2)"], "c2": ["muddy(1)"]})
    assert ks.holds("~K[c1] muddy(1)", {"muddy(1)", "muddy(2)"})
    assert ks.holds("[!~muddy(2)] K[c1] muddy(1)")
    assert [str(a) for a in ks.vocabulary] == ["muddy(1)", "muddy(2)", "status(ugv1, exploring)"]
    assert ks.observables == {"c1": (s.Atom("muddy", (2,)),), "c2": (s.Atom("muddy", (1,)),)}
    assert ks.holds("muddy(1)", [s.Atom("muddy", (1,))])
    assert len(ks.states()) == 6


def test_announce_returns_a_new_structure_and_keeps_the_state():
    ks = coin().with_state({"p"})
    after = ks.announce("p")
    assert len(ks) == 4 and len(after) == 2 and after.state == frozenset({"p"})
    assert after.holds("C[a,b] p") and str(after.law_formula) == "true & p"
    assert ks.announce("K[a] p").law_formula is None  # a modal announcement: the law is only a BDD
    assert ks.announce("~p").state is None  # false at the actual state: no actual state any more
    assert len(ks.announce("K[b] p")) == 0 and not ks.announce("false").satisfiable("true")


def test_extension_counts_are_exact_beyond_float_precision():
    n = 60
    atoms = [f"x{i}" for i in range(n)]
    ks = KnowledgeStructure(atoms, "true", {"a": atoms[:1]})
    assert len(ks) == 2**n and ks.extension("~x0 | ~x1").count == 3 * 2 ** (n - 2)
    m = Manager("autoref")
    m.new_variables(3)
    assert m.count(m.var("v0") | m.var("v2"), 3) == 6 and m._exact_count(m.var("v0") | m.var("v2")) == 6


@pytest.mark.parametrize("backend", BACKENDS)
def test_s5_actions_as_knowledge_transformers(backend):
    ks = coin(backend)
    actions = {"sp": semi_private_announcement("p", ["a"], name="sp"), "pa": public_announcement("p", name="pa"),
               "soft": private_announcement("p", ["a"], soft=True, name="soft"),
               "flip": public_assignment({"q": "p"}, name="flip")}
    assert ks.holds("[sp] Kw[a] p & [sp] K[b] Kw[a] p & ~[sp] Kw[b] p", {"p"}, actions=actions)
    assert ks.holds("<sp:no> K[a] ~p", set(), actions=actions) and not ks.holds("<sp:no> true", {"p"}, actions)
    assert ks.valid("[pa] C[a,b] p", actions=actions) and ks.valid("[soft] K[a] p & [soft] ~K[b] K[a] p", actions)
    assert ks.valid("[soft] M[b] K[a] p", actions)  # b thinks a might have learnt p
    # factual change: q := p is seen by everyone, but b observes q as it was, not p
    assert ks.valid("[flip] (q <-> p)", actions) and not ks.holds("[flip] K[b] q", {"p"}, actions)
    assert ks.holds("[flip] K[a] q", {"p"}, actions)


def test_observers_of_a_changed_atom_see_its_old_value():
    # p := q, where a observes p but not q: a knows what p was, not what it is now
    ks = KnowledgeStructure(["p", "q"], "true", {"a": ["p"]})
    actions = {"set": public_assignment({"p": "q"}, name="set")}
    assert not ks.holds("[set] Kw[a] p", {"q"}, actions)
    assert ks.to_model().valid("~[set] Kw[a] p", actions) and ks.valid("~[set] Kw[a] p", actions)


def test_update_adds_the_event_atoms_to_the_vocabulary():
    ks = coin()
    after = ks.update(semi_private_announcement("p", ["a"], name="sp"))
    assert [str(a) for a in after.vocabulary] == ["p", "q", "_ev(sp, 0)"]
    assert len(after) == 4 and after.valid("Kw[a] p & K[b] Kw[a] p")
    changed = ks.update(public_assignment({"q": "~q"}, name="neg"))
    assert [str(a) for a in changed.vocabulary] == ["p", "q", "_was_q"]
    assert changed.valid("q <-> ~_was_q") and changed.valid("K[b] q | K[b] ~q")
    twice = after.update(semi_private_announcement("q", ["b"], name="sp"))  # same name: atoms numbered
    assert [str(a) for a in twice.vocabulary][2:] == ["_ev(sp, 0)", "_ev(sp, 0, 1)"]
    assert len(twice) == 4 and twice.valid("Kw[a] p & Kw[b] q & ~Kw[a] q & K[a] Kw[b] q")
    model = after.to_model()
    assert model.size == 4 and model.valid("Kw[a] p")


def test_knowledge_transformers_by_hand():
    # SMCDEL's secret coin flip: a tells b whether r; c sees that it happens but not the answer
    ks = KnowledgeStructure(["r"], "true", {"a": ["r"], "b": [], "c": []})
    t = KnowledgeTransformer(["x"], "x <-> r", {"a": ["x"], "b": ["x"]}, others=[], name="tell",
                             events={"yes": ["x"], "no": []}, designated=["yes", "no"])
    assert ks.valid("[tell] (Kw[b] r & ~Kw[c] r & K[c] (Kw[b] r))", actions={"tell": t})
    assert ks.holds("<tell:yes> K[b] r", {"r"}, actions={"tell": t})
    assert "tell" in repr(t) and t.formulas()[0] == parse("x <-> r")


def test_from_model_adds_atoms_for_worlds_with_equal_valuations():
    model = (ModelBuilder(["a", "b"]).world("w1", "p").world("w2", "p").world("w3")
             .partition("a", [["w1", "w2"], ["w3"]]).partition("b", [["w1"], ["w2", "w3"]]).designate("w1").build())
    ks, states = KnowledgeStructure.from_model_states(model)
    assert len(ks) == 3 and len(set(states)) == 3
    assert any(str(a).startswith("_") for a in ks.vocabulary)
    for formula in ("K[a] p", "K[b] p", "M[b] ~p", "C[a,b] p", "[!p] K[b] p", "E[a,b] p"):
        truth = model.truth_vector(formula)
        assert [ks.holds(formula, st) for st in states] == truth.tolist(), formula
    assert ks.state == states[0]
    # worlds that nothing tells apart get _world atoms
    twins = ModelBuilder(["a"]).world("u", "p").world("v", "p").partition("a", [["u", "v"]]).build()
    ks2, states2 = KnowledgeStructure.from_model_states(twins)
    assert [str(a) for a in ks2.vocabulary] == ["p", "_world(0)"] and len(set(states2)) == 2


def test_to_model_names_worlds_and_designates():
    m = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"]}).to_model()
    assert list(m.worlds) == ["{p}", "{q}", "{p,q}"] and len(m.designated) == 3
    assert m.valid("K[a] p | K[a] ~p")
    with pytest.raises(StructureSizeError, match="at most 2"):
        KnowledgeStructure(["p", "q"], "true", {}).to_model(max_states=2)
    with pytest.raises(EpiplanError, match="no state"):
        KnowledgeStructure(["p"], "false", {}).to_model()


def test_the_cudd_cache_of_cubes():
    if "cudd" not in BACKENDS:
        pytest.skip("dd.cudd does not import here")
    m = Manager("cudd")
    names = m.new_variables(3)
    u = m.var(names[0]) & m.var(names[1])
    assert m.exist(frozenset(names[:1]), u) == m.var(names[1])
    assert m.exist(frozenset(names[:1]), u) == m.var(names[1]) and len(m._cubes) == 1


# -- errors ---------------------------------------------------------------------------------------------------

@pytest.mark.parametrize(("vocabulary", "law", "observables", "error", "match"), [
    (["p"], "q", {}, VocabularyError, "law: atom 'q' is not in the vocabulary"),
    (["p"], "K[a] p", {"a": []}, LawError, "modality K\\[a\\] p"),
    (["p"], "[!p] p", {}, LawError, "modality"),
    (["p"], "p &", {}, LawError, "law: line 1"),
    (["p"], "p", {"a": ["q"]}, VocabularyError, "observables of 'a': atom 'q' is not in the vocabulary"),
    (["p"], "p", {"a": "p"}, VocabularyError, "list of atoms"),
    (["p"], "p", {"not an agent": []}, VocabularyError, "identifiers"),
    (["p"], "p", ["a"], VocabularyError, "map each agent"),
    (["p", "p"], "p", {}, VocabularyError, "listed twice"),
    (["p q"], "p", {}, VocabularyError, "'p q' is not an atom"),
    ([3], "p", {}, VocabularyError, "must be text"),
    ("p", "p", {}, VocabularyError, "not one text"),
    (["p"], "p", {"a": ["K[b] p"]}, VocabularyError, "not an atom"),
])
def test_bad_structures_are_refused_naming_the_problem(vocabulary, law, observables, error, match):
    with pytest.raises(error, match=match):
        KnowledgeStructure(vocabulary, law, observables)
    assert issubclass(error, EpiplanError)


def test_bad_queries_are_refused_naming_the_problem():
    ks = coin()
    with pytest.raises(VocabularyError, match="atom 'r', which is not in the vocabulary"):
        ks.holds("K[a] r")
    with pytest.raises(UnknownAgentError, match="unknown agent 'c'"):
        ks.holds("K[c] p")
    with pytest.raises(UnknownAgentError, match="unknown agent\\(s\\) 'z'"):
        ks.holds("C[a,z] p")
    with pytest.raises(UnsupportedOperatorError, match="conditional belief"):
        ks.holds("B[a]{q} p")
    with pytest.raises(UnsupportedOperatorError, match="safe belief"):
        ks.holds("SB[a] p")
    with pytest.raises(UnsupportedOperatorError, match="upgrades"):
        ks.holds("[^^p] K[a] p")
    with pytest.raises(StateError, match="does not satisfy the law"):
        ks.announce("p").holds("q", {"q"})
    with pytest.raises(VocabularyError, match="state: atom 'r'"):
        ks.holds("p", {"r"})
    with pytest.raises(StateError, match="not one atom"):
        ks.holds("p", "p")
    with pytest.raises(ActionError, match="no such action"):
        ks.holds("[nope] p")
    with pytest.raises(ActionError, match="has no event 'zz'"):
        ks.holds("[sp:zz] p", actions={"sp": semi_private_announcement("p", ["a"], name="sp")})


def test_non_s5_actions_are_refused():
    ks = coin()
    with pytest.raises(NonS5ActionError, match="'announce_private' is not S5: the event relation of the others"):
        ks.holds("[x] K[a] p", actions={"x": private_announcement("p", ["a"])})
    with pytest.raises(NonS5ActionError, match="plausibility ranks"):
        ks.holds("[x] B[b] p", actions={"x": private_announcement("p", ["a"], soft=True)})
    assert issubclass(NonS5ActionError, ActionError)
    with pytest.raises(ActionError, match="no relation for agent 'b'"):
        ks.holds("[x] p", actions={"x": KnowledgeTransformer([], "true", {"a": []}, events={"e": []}, name="x")})


def test_bad_transformers_are_refused():
    with pytest.raises(VocabularyError, match="not an event atom"):
        KnowledgeTransformer(["x"], "x", {"a": ["y"]})
    with pytest.raises(VocabularyError, match="modality over event atom 'x'"):
        KnowledgeTransformer(["x"], "K[a] x", {"a": ["x"]})
    with pytest.raises(VocabularyError, match="duplicate"):
        KnowledgeTransformer(["x", "x"], "x", {})
    with pytest.raises(ActionError, match="no event 'e'"):
        KnowledgeTransformer(["x"], "x", {}, designated=["e"])
    ks = KnowledgeStructure(["x"], "true", {"a": []})
    clash = KnowledgeTransformer(["x"], "x", {}, others=[], events={"e": ["x"]}, name="c")
    with pytest.raises(VocabularyError, match="also a vocabulary atom"):
        ks.holds("[c] true", actions={"c": clash})
    changes = KnowledgeTransformer([], "true", {}, others=[], changes={"zz": "true"}, name="z")
    with pytest.raises(VocabularyError, match="changes atom 'zz'"):
        ks.holds("[z] true", actions={"z": changes})


def test_from_model_refuses_non_s5_models():
    kd45 = ModelBuilder(["a"]).world("w1", "p").world("w2").edges("a", [("w1", "w2"), ("w2", "w2")]).build()
    with pytest.raises(NonS5ActionError, match="not an equivalence relation"):
        KnowledgeStructure.from_model(kd45)
    ranked = (ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]])
              .ranks("a", {"w1": 0, "w2": 1}).build())
    with pytest.raises(NonS5ActionError, match="plausibility ranks"):
        KnowledgeStructure.from_model(ranked)
    believing = (ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]])
                 .belief_edges("a", [("w1", "w1"), ("w2", "w1")]).build())
    with pytest.raises(NonS5ActionError, match="belief relation"):
        KnowledgeStructure.from_model(believing)


def test_from_action_reads_partitions():
    t = from_action(semi_private_announcement("p", ["a"], name="sp"))
    assert t.observed_by("a") == frozenset(t.event_atoms) and t.observed_by("zz") == frozenset()
    assert t.designated == ("yes", "no")


def test_deep_formulas_do_not_recurse():
    ks = coin()
    f: s.Formula = s.Atom("p")
    for i in range(20_000):
        f = s.Not(f) if i % 3 else s.Knows("a", f)
    assert ks.holds(f, {"p"}) in (True, False)
    g: s.Formula = s.TOP
    for _ in range(3_000):
        g = s.Announce(s.Atom("p"), g)
    assert ks.valid(g)


def test_from_states_builds_the_law_directly():
    ks = KnowledgeStructure.from_states(["p", "q"], [["p"], ["q"]], {"a": ["p"]}, state=["q"])
    assert len(ks) == 2 and ks.law_formula is None and ks.state == frozenset({"q"})
    assert ks.holds("K[a] ~p & K[a] q", ks.state) and ks.valid("Kw[a] q")
    with pytest.raises(StateError, match="not one atom"):
        KnowledgeStructure.from_states(["p"], ["p"], {})
    with pytest.raises(VocabularyError, match="states: atom 'r'"):
        KnowledgeStructure.from_states(["p"], [["r"]], {})
    with pytest.raises(StateError, match="does not satisfy the law"):
        KnowledgeStructure.from_states(["p"], [["p"]], {}, state=[])
