"""The SMCDEL file grammar: structure of the typed result, precedence as SMCDEL's Parse.y gives it,
the lexer's longest-match rules, every example file, deep nesting, and a print/parse round trip."""

from __future__ import annotations

import functools
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from del_core.smcdel import load_smcdel, parse_smcdel, parse_smcdel_formula, pp_form
from del_core.smcdel import syntax as m

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "smcdel"
EXAMPLE_FILES = sorted(EXAMPLES.glob("*.smcdel.txt"))
P1, P2, P3 = m.Prp(1), m.Prp(2), m.Prp(3)


def test_the_readme_example_parses_into_vocabulary_law_observables_and_queries():
    parsed = load_smcdel(EXAMPLES / "muddy_readme.smcdel.txt")
    assert parsed.vocabulary == (1, 2, 3)
    assert parsed.law == m.Top()
    assert dict(parsed.observables) == {"alice": (2, 3), "bob": (1, 3), "carol": (1, 2)}
    assert parsed.agents == ("alice", "bob", "carol")
    assert [q.kind for q in parsed.queries] == ["WHERE?", "VALID?"]
    where = parsed.queries[0]
    assert where.formula == m.PubAnnounce(m.Disj((m.Disj((P1, P2)), P3)), m.Kw("alice", P1))
    assert (where.line, where.column) == (7, 1)
    assert parsed.path.endswith("muddy_readme.smcdel.txt")


@pytest.mark.parametrize("path", EXAMPLE_FILES, ids=lambda p: p.name)
def test_every_example_file_parses(path):
    parsed = load_smcdel(path)
    assert parsed.vocabulary and parsed.observables and parsed.queries


def test_a_file_may_have_no_queries_and_an_agent_may_observe_nothing():
    parsed = parse_smcdel("VARS 1 LAW Top OBS alice: 1 bob:")
    assert dict(parsed.observables) == {"alice": (1,), "bob": ()}
    assert parsed.queries == ()


def test_true_queries_keep_their_state_as_written():
    parsed = parse_smcdel("VARS 1,2,3 LAW Top OBS a: 1 TRUE? {3,1} Top TRUE? {} Bot TRUE? { } Top")
    assert [q.state for q in parsed.queries] == [(3, 1), (), ()]
    assert str(parsed.queries[0]) == "TRUE? {3,1} T"


def test_vars_drops_duplicates_and_reads_leading_zeros_like_haskell():
    assert parse_smcdel("VARS 3, 1, 3, 007 LAW Top OBS a: 7").vocabulary == (3, 1, 7)


# -- precedence: what Happy makes of Parse.y's declarations --------------------------------------------

@pytest.mark.parametrize(("text", "expected"), [
    # '->' and 'iff' share the loosest level and group to the left
    ("1 -> 2 -> 3", m.Impl(m.Impl(P1, P2), P3)),
    ("1 iff 2 -> 3", m.Impl(m.Equi(P1, P2), P3)),
    ("1 -> 2 iff 3", m.Equi(m.Impl(P1, P2), P3)),
    # '&' and '|' share the next level and group to the left (the later %nonassoc is dead)
    ("1 & 2 & 3", m.Conj((m.Conj((P1, P2)), P3))),
    ("1 | 2 & 3", m.Conj((m.Disj((P1, P2)), P3))),
    ("1 & 2 | 3", m.Disj((m.Conj((P1, P2)), P3))),
    ("1 & 2 -> 3 | 1", m.Impl(m.Conj((P1, P2)), m.Disj((P3, P1)))),
    # tight prefix operators
    ("~ 1 & 2", m.Conj((m.Neg(P1), P2))),
    ("alice knows that 1 & 2", m.Conj((m.K("alice", P1), P2))),
    ("~ alice knows whether 1 -> 2", m.Impl(m.Neg(m.Kw("alice", P1)), P2)),
    ("a,b comknow that 1 | 2", m.Disj((m.Ck(("a", "b"), P1), P2))),
    ("(a, b) comknow whether 1 & 2", m.Conj((m.Ckw(("a", "b"), P1), P2))),
    ("a distknow that 1 iff 2", m.Equi(m.Dk(("a",), P1), P2)),
    ("[! 1] 2 & 3", m.Conj((m.PubAnnounce(P1, P2), P3))),
    ("<! 1> 2 -> 3", m.Impl(m.PubAnnounceDia(P1, P2), P3)),
    ("[?! 1 & 2] 3 | 1", m.Disj((m.PubAnnounceW(m.Conj((P1, P2)), P3), P1))),
    ("[a, b ! 1] 2 & 3", m.Conj((m.Announce(("a", "b"), P1, P2), P3))),
    ("<a ?! 1> 2 & 3", m.Conj((m.AnnounceWDia(("a",), P1, P2), P3))),
    ("[! 1] alice knows that 2 & 3", m.Conj((m.PubAnnounce(P1, m.K("alice", P2)), P3))),
    # loose prefix operators: their operand runs to the right
    ("K alice 1 & 2", m.K("alice", m.Conj((P1, P2)))),
    ("1 & K alice 2 -> 3", m.Conj((P1, m.K("alice", m.Impl(P2, P3))))),
    ("~ Kw alice 1 | 2", m.Neg(m.Kw("alice", m.Disj((P1, P2))))),
    ("Forall 1,2 1 | 2", m.Forall((1, 2), m.Disj((P1, P2)))),
    ("Exists 3 3 & 1", m.Exists((3,), m.Conj((P3, P1)))),
    ("AND (K a 1 & 2, 3)", m.Conj((m.K("a", m.Conj((P1, P2))), P3))),
    # n-ary helpers and knows whether a list
    ("AND (1)", m.Conj((P1,))),
    ("OR (1, 2, 3)", m.Disj((P1, P2, P3))),
    ("XOR (1, 2)", m.Xor((P1, P2))),
    ("ONEOF (1, 2, 3)", m.OneOf((P1, P2, P3))),
    ("alice knows whether (1, 2)", m.Conj((m.Kw("alice", P1), m.Kw("alice", P2)))),
    ("alice knows whether (1)", m.Kw("alice", P1)),
    ("alice knows whether (1) & 2", m.Conj((m.Kw("alice", P1), P2))),
    ("alice knows whether (bob, carol) comknow that 1", m.Kw("alice", m.Ck(("bob", "carol"), P1))),
])
def test_precedence(text, expected):
    assert parse_smcdel_formula(text) == expected


@pytest.mark.parametrize(("text", "expected"), [
    ("Top", m.Top()), ("Bot", m.Bot()), ("Not 1", m.Neg(P1)), ("not 1", m.Neg(P1)), ("¬1", m.Neg(P1)),
    ("1 ∧ 2", m.Conj((P1, P2))), ("1 ∨ 2", m.Disj((P1, P2))), ("1 → 2", m.Impl(P1, P2)),
    ("ForAll 1 1", m.Forall((1,), P1)), ("Kw alice 1", m.Kw("alice", P1)),
    # multi-word keywords take any white space between their words
    ("alice knows\n   that 1", m.K("alice", P1)),
    # Alex takes the longest match: keywords followed by letters or digits are names
    ("Topper knows that 1", m.K("Topper", P1)), ("Kwame knows that 1", m.K("Kwame", P1)),
    ("iffy, notary comknow that 1", m.Ck(("iffy", "notary"), P1)),
    # ... but a multi-word keyword ends where its last word ends (as with Alex)
    ("alice knows that1", m.K("alice", P1)),
])
def test_lexer(text, expected):
    assert parse_smcdel_formula(text) == expected


def test_comments_run_to_the_end_of_the_line():
    assert parse_smcdel_formula("1 -- & 2\n& 3 -- the end") == m.Conj((P1, P3))


def test_the_layout_example_spreads_tokens_over_lines_and_comments():
    parsed = load_smcdel(EXAMPLES / "layout.smcdel.txt")
    assert parsed.vocabulary == (0, 7)
    assert parsed.law == m.Disj((m.Prp(0), m.Prp(7)))
    assert [str(q) for q in parsed.queries] == ["VALID? Kw a 0", "TRUE? {0} (~0->~0)", "TRUE? {7} K b 7"]


def test_update_is_a_query_kind():
    parsed = parse_smcdel("VARS 1 LAW Top OBS a: 1 UPDATE! 1 VALID? a knows that 1")
    assert [q.kind for q in parsed.queries] == ["UPDATE!", "VALID?"]


# -- depth ------------------------------------------------------------------------------------------

def test_deep_nesting_parses_prints_and_compares_without_recursion():
    depth = 10_000
    text = "~ " * depth + "(" * depth + "1" + ")" * depth
    f = parse_smcdel_formula(text)
    g = parse_smcdel_formula(text)
    assert f == g and hash(f) == hash(g)
    assert pp_form(f) == "~" * depth + "1"
    announced = parse_smcdel_formula("[! 1] " * 3_000 + "alice knows that 1")
    assert pp_form(announced).count("[! 1]") == 3_000
    long_chain = parse_smcdel_formula(" & ".join(["1"] * 5_000))
    assert pp_form(long_chain).startswith("(" * 4_999)


# -- print / parse round trip -----------------------------------------------------------------------

def to_smcdel_text(form: m.Form) -> str:
    """Fully bracketed SMCDEL syntax for a formula (test helper; recursive, small formulas only)."""
    def group(agents: tuple[str, ...]) -> str:
        return ",".join(agents)

    def t(f: m.Form) -> str:
        match f:
            case m.Top():
                return "Top"
            case m.Bot():
                return "Bot"
            case m.Prp(number=n):
                return str(n)
            case m.Neg(operand=g):
                return f"(~ {t(g)})"
            case m.Conj(operands=(a, b)):
                return f"({t(a)} & {t(b)})"
            case m.Disj(operands=(a, b)):
                return f"({t(a)} | {t(b)})"
        words = {m.Conj: "AND", m.Disj: "OR", m.Xor: "XOR", m.OneOf: "ONEOF"}
        if type(f) in words:
            return f"{words[type(f)]} ({', '.join(t(g) for g in f.children())})"
        match f:
            case m.Impl(left=a, right=b):
                return f"({t(a)} -> {t(b)})"
            case m.Equi(left=a, right=b):
                return f"({t(a)} iff {t(b)})"
            case m.Forall(atoms=ps, operand=g):
                return f"(Forall {','.join(map(str, ps))} {t(g)})"
            case m.Exists(atoms=ps, operand=g):
                return f"(Exists {','.join(map(str, ps))} {t(g)})"
            case m.K(agent=i, operand=g):
                return f"({i} knows that {t(g)})"
            case m.Kw(agent=i, operand=g):
                return f"(Kw {i} {t(g)})"
        infix = {m.Ck: "comknow that", m.Ckw: "comknow whether", m.Dk: "distknow that", m.Dkw: "distknow whether"}
        if type(f) in infix:
            return f"(({group(f.agents)}) {infix[type(f)]} {t(f.operand)})"
        brackets = {m.PubAnnounce: ("[!", "]"), m.PubAnnounceW: ("[?!", "]"), m.PubAnnounceDia: ("<!", ">"),
                    m.PubAnnounceWDia: ("<?!", ">")}
        if type(f) in brackets:
            left, right = brackets[type(f)]
            return f"({left} {t(f.announced)} {right} {t(f.operand)})"
        private = {m.Announce: ("[", "!", "]"), m.AnnounceW: ("[", "?!", "]"), m.AnnounceDia: ("<", "!", ">"),
                   m.AnnounceWDia: ("<", "?!", ">")}
        left, bang, right = private[type(f)]
        return f"({left}{group(f.agents)} {bang} {t(f.announced)}{right} {t(f.operand)})"

    return t(form)


AGENT_NAMES = ("alice", "bob", "K2", "Kwame")
ATOM_NUMBERS = (0, 1, 2, 3)


@functools.cache  # strategies are built once: building recursive strategies is what costs
def smcdel_formulas(max_leaves: int = 8, modal: bool = True, agents=AGENT_NAMES,
                    atoms=ATOM_NUMBERS) -> st.SearchStrategy[m.Form]:
    leaves = st.one_of(st.just(m.Top()), st.just(m.Bot()), st.sampled_from(atoms).map(m.Prp))
    group = st.lists(st.sampled_from(agents), min_size=1, max_size=3).map(tuple)
    agent = st.sampled_from(agents)

    def extend(children: st.SearchStrategy[m.Form]) -> st.SearchStrategy[m.Form]:
        many = st.lists(children, min_size=1, max_size=3).map(tuple)
        options = [
            children.map(m.Neg),
            st.tuples(children, children).map(m.Conj), st.tuples(children, children).map(m.Disj),
            many.map(m.Conj), many.map(m.Disj), many.map(m.Xor), many.map(m.OneOf),
            st.builds(m.Impl, children, children), st.builds(m.Equi, children, children),
        ]
        if modal:
            options += [
                st.builds(m.K, agent, children), st.builds(m.Kw, agent, children),
                *(st.builds(node, group, children) for node in (m.Ck, m.Ckw, m.Dk, m.Dkw)),
                *(st.builds(node, children, children) for node in
                  (m.PubAnnounce, m.PubAnnounceW, m.PubAnnounceDia, m.PubAnnounceWDia)),
                *(st.builds(node, group, children, children) for node in
                  (m.Announce, m.AnnounceW, m.AnnounceDia, m.AnnounceWDia)),
                st.builds(m.Forall, st.lists(st.sampled_from(atoms), min_size=1, max_size=2).map(tuple),
                          smcdel_formulas(3, modal=False, atoms=atoms)),
                st.builds(m.Exists, st.lists(st.sampled_from(atoms), min_size=1, max_size=2).map(tuple),
                          smcdel_formulas(3, modal=False, atoms=atoms)),
            ]
        return st.one_of(options)

    return st.recursive(leaves, extend, max_leaves=max_leaves)


@given(smcdel_formulas())
def test_printing_in_smcdel_syntax_and_parsing_back_is_the_identity(form):
    assert parse_smcdel_formula(to_smcdel_text(form)) == form


def test_smcdel_files_are_recognised_by_name_or_by_their_first_word(tmp_path):
    from del_core.smcdel import looks_like_smcdel

    assert all(looks_like_smcdel(p) for p in EXAMPLE_FILES)
    plain = tmp_path / "muddy.txt"
    plain.write_text("-- a comment\n\n  VARS 1 LAW Top OBS a: 1\n", encoding="utf-8")
    other = tmp_path / "notes.txt"
    other.write_text("VARIOUS notes\n", encoding="utf-8")
    assert looks_like_smcdel(plain) and not looks_like_smcdel(other)
    assert not looks_like_smcdel(tmp_path / "model.toml") and not looks_like_smcdel(tmp_path / "missing.txt")
