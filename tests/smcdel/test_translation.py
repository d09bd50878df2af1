"""SMCDEL formulas in epiplan's language: each construct against epiplan's own parse of the equivalent
formula, the atom naming, and, on random structures and formulas, agreement with SMCDEL's own semantics
(written out directly in ``explicit.smcdel_eval``) through both of epiplan's engines."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core import parse
from del_core.language import syntax as s
from del_core.smcdel import (
    Translator,
    UnsupportedSmcdelError,
    atom_name,
    atom_number,
    parse_smcdel,
    parse_smcdel_formula,
    to_epiplan,
    translate_file,
)
from tests.smcdel.explicit import ExplicitStructure, reference_states, smcdel_eval
from tests.smcdel.test_parsing import smcdel_formulas

try:
    from del_core.symbolic import KnowledgeStructure
except ImportError:  # pragma: no cover - the symbolic backend is built alongside
    KnowledgeStructure = None


@pytest.mark.parametrize(("smcdel", "epiplan"), [
    ("Top", "true"), ("Bot", "false"), ("~ 1", "~p1"), ("0", "p0"), ("007", "p7"),
    ("1 & 2", "p1 & p2"), ("1 | 2 | 3", "p1 | p2 | p3"), ("1 -> 2 -> 3", "(p1 -> p2) -> p3"),
    ("1 iff 2", "p1 <-> p2"), ("AND (1, 2, 3)", "p1 & p2 & p3"), ("OR (1)", "p1"),
    ("XOR (1, 2)", "~(p1 <-> p2)"), ("XOR (1, 2, 3)", "~(~(p1 <-> p2) <-> p3)"),
    ("ONEOF (1, 2, 3)", "(p1 | p2 | p3) & ~(p1 & p2) & ~(p1 & p3) & ~(p2 & p3)"),
    ("Forall 1 1 | 2", "(true | p2) & (false | p2)"),
    ("Exists 1,2 1 & 2", "(true & true | false & true) | (true & false | false & false)"),
    ("alice knows that 1", "K[alice] p1"), ("K alice 1 & 2", "K[alice] (p1 & p2)"),
    ("alice knows whether 1", "Kw[alice] p1"), ("Kw alice 1", "Kw[alice] p1"),
    ("alice knows whether (1, 2)", "Kw[alice] p1 & Kw[alice] p2"),
    ("alice, bob comknow that 1", "C[alice,bob] p1"),
    ("(alice, bob) comknow whether 1", "C[alice,bob] p1 | C[alice,bob] ~p1"),
    ("alice, bob distknow that 1", "D[alice,bob] p1"),
    ("(bob, alice) distknow whether 1", "D[bob,alice] p1 | D[bob,alice] ~p1"),
    ("[! 1] 2", "[!p1] p2"), ("< ! 1 > 2", "<!p1> p2"),
    ("[?! 1] 2", "(p1 -> [!p1] p2) & (~p1 -> [!~p1] p2)"),
    ("<?! 1> 2", "(p1 -> <!p1> p2) & (~p1 -> <!~p1> p2)"),
    ("alice knows that (2 & 3) & ~ alice knows whether 1", "K[alice] (p2 & p3) & ~Kw[alice] p1"),
])
def test_each_construct_against_epiplans_parse(smcdel, epiplan):
    assert to_epiplan(parse_smcdel_formula(smcdel)) == parse(epiplan)


@pytest.mark.parametrize(("smcdel", "epiplan", "event"), [
    ("[alice ! 1] 2", "[smcdel_announce_1:yes] p2", "yes"),
    ("[alice ?! 1] 2", "[smcdel_announce_1] p2", None),
    ("<alice ! 1> 2", "<smcdel_announce_1:yes> p2", "yes"),
    ("<alice ?! 1> 2", "<smcdel_announce_1> p2", None),
])
def test_group_announcements_are_semi_private_announcements(smcdel, epiplan, event):
    translator = Translator()
    assert translator.formula(parse_smcdel_formula(smcdel)) == parse(epiplan)
    (name, action), = translator.actions.items()
    assert name == "smcdel_announce_1"
    assert set(action.events) == {"yes", "no"} and set(action.designated) == {"yes", "no"}
    assert action.precondition("yes") == parse("p1") and action.precondition("no") == parse("~p1")


def test_one_action_per_distinct_group_and_formula():
    translator = Translator()
    translator.formula(parse_smcdel_formula("[a ! 1] [a ?! 1] <b ! 1> [a ! 2] Top"))
    assert list(translator.actions) == [f"smcdel_announce_{k}" for k in (1, 2, 3)]
    with pytest.raises(UnsupportedSmcdelError, match="Translator"):
        to_epiplan(parse_smcdel_formula("[a ! 1] Top"))


def test_atoms_are_p_and_their_number_and_round_trip_through_epiplans_text():
    assert [atom_name(n) for n in (0, 1, 42)] == ["p0", "p1", "p42"]
    assert atom_number("p42") == 42 and atom_number(s.Atom("p0")) == 0
    with pytest.raises(ValueError):
        atom_number("q1")
    f = to_epiplan(parse_smcdel_formula("AND (0, 1, 12) -> alice knows that 12"))
    assert parse(str(f)) == f


def test_a_modality_under_a_quantifier_is_refused_with_its_place():
    with pytest.raises(UnsupportedSmcdelError, match=r"Forall over a formula with modalities \(line 1, column 10\)"):
        to_epiplan(parse_smcdel_formula("Forall 1 alice knows that 1"))


def test_a_whole_file_in_epiplans_terms():
    parsed = parse_smcdel("VARS 2, 1 LAW ONEOF (1, 2) OBS b: 2, 2 a: 1 TRUE? {1} a knows that ~2 WHERE? Top")
    translated = translate_file(parsed)
    assert translated.vocabulary == ["p2", "p1"]
    assert translated.law == parse("(p1 | p2) & ~(p1 & p2)")
    assert translated.observables == {"b": ["p2", "p2"], "a": ["p1"]}
    assert [(q.kind, str(q.formula), q.state) for q in translated.queries] == [
        ("TRUE?", "K[a] ~p2", frozenset({"p1"})), ("WHERE?", "true", None)]


def test_deep_formulas_translate_without_recursion():
    f = to_epiplan(parse_smcdel_formula("~ (" * 5_000 + "alice knows that 1" + ")" * 5_000))
    depth = 0
    while isinstance(f, s.Not):
        f, depth = f.operand, depth + 1
    assert depth == 5_000 and f == parse("K[a] p1".replace("a]", "alice]"))


# -- agreement with SMCDEL's semantics on random structures ---------------------------------------------

AGENTS = ("alice", "bob")


@st.composite
def scenes(draw):
    vocabulary = (1, 2, 3)
    boolean = smcdel_formulas(4, modal=False, atoms=vocabulary)
    law = draw(boolean.filter(lambda f: bool(reference_states(vocabulary, f))))
    observables = {a: tuple(sorted(draw(st.sets(st.sampled_from(vocabulary), max_size=2)))) for a in AGENTS}
    formula = draw(smcdel_formulas(6, agents=AGENTS, atoms=vocabulary))
    return vocabulary, law, observables, formula


def _file(vocabulary, law, observables):
    from tests.smcdel.test_parsing import to_smcdel_text

    obs = " ".join(f"{a}: {','.join(map(str, atoms))}" for a, atoms in observables.items())
    return parse_smcdel(f"VARS {','.join(map(str, vocabulary))} LAW {to_smcdel_text(law)} OBS {obs}")


@settings(max_examples=100, deadline=None)
@given(scenes())
def test_translation_agrees_with_smcdels_semantics(scene):
    vocabulary, law, observables, formula = scene
    states = reference_states(vocabulary, law)
    obs = {a: frozenset(atoms) for a, atoms in observables.items()}
    parsed = _file(vocabulary, law, observables)
    translated = translate_file(parsed)
    translator = Translator()
    epiplan_formula = translator.formula(formula)
    engines = [ExplicitStructure(translated.vocabulary, translated.law, translated.observables)]
    if KnowledgeStructure is not None:
        engines.append(KnowledgeStructure(translated.vocabulary, translated.law, translated.observables))
    for state in states:
        expected = smcdel_eval((vocabulary, states, obs, state), formula)
        for engine in engines:
            got = engine.holds(epiplan_formula, {atom_name(n) for n in state}, actions=translator.actions)
            assert got == expected, (type(engine).__name__, sorted(state), str(formula), str(epiplan_formula))
