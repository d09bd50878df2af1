"""Parser and printer: the language table, precedence, round trips and error reports."""

import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from del_core import FormulaSyntaxError, parse, parse_atom, to_text, to_unicode
from del_core.language import syntax as s
from tests.strategies import ACTIONS, formulas

p, q, r = s.Atom("p"), s.Atom("q"), s.Atom("r")


@pytest.mark.parametrize(("text", "expected"), [
    ("p", p),
    ("muddy1", s.Atom("muddy1")),
    ("status(ugv1, exploring)", s.Atom("status", ("ugv1", "exploring"))),
    ("track(ugv2, 2)", s.Atom("track", ("ugv2", 2))),
    ("true", s.TOP), ("⊤", s.TOP), ("false", s.BOTTOM), ("⊥", s.BOTTOM),
    ("~p", ~p), ("not p", ~p), ("¬p", ~p),
    ("p & q", p & q), ("p and q", p & q), ("p ∧ q", p & q),
    ("p | q", p | q), ("p or q", p | q), ("p ∨ q", p | q),
    ("p -> q", p >> q), ("p → q", p >> q), ("p <-> q", s.Iff(p, q)), ("p ↔ q", s.Iff(p, q)),
    ("K[a] p", s.Knows("a", p)), ("K_a p", s.Knows("a", p)),
    ("B[a] p", s.Believes("a", p)), ("B_robot1 p", s.Believes("robot1", p)),
    ("M[a] p", s.Possible("a", p)), ("Bd[a] p", s.BelievesPossible("a", p)),
    ("Kw[a] p", s.KnowsWhether("a", p)),
    ("E[a,b] p", s.Everybody(("a", "b"), p)), ("C[a, b] p", s.Common(("a", "b"), p)),
    ("D[a,b] p", s.Distributed(("a", "b"), p)), ("CB[a,b] p", s.CommonBelief(("a", "b"), p)),
    ("[!p] q", s.Announce(p, q)), ("[ ! p ] q", s.Announce(p, q)), ("<!p> q", s.AnnounceDual(p, q)),
    ("[act] q", s.ActionBox("act", None, q)), ("[act:e1] q", s.ActionBox("act", "e1", q)),
    ("<act> q", s.ActionDiamond("act", None, q)), ("< act : e1 > q", s.ActionDiamond("act", "e1", q)),
    ("C", s.Atom("C")), ("K & E", s.Atom("K") & s.Atom("E")), ("K_1", s.Atom("K_1")),
    ("Kx[a] p", None), ("andy | notp", s.Atom("andy") | s.Atom("notp")),
    ("p # a comment\n & q", p & q), ("K\n[a]\tp", s.Knows("a", p)), ("K # c\n [a] p", s.Knows("a", p)),
])
def test_language_table(text, expected):
    if expected is None:
        with pytest.raises(FormulaSyntaxError):
            parse(text)
    else:
        assert parse(text) == expected


@pytest.mark.parametrize(("text", "grouped"), [
    ("~p & q", "(~p) & q"),
    ("K[a] p & q", "(K[a] p) & q"),
    ("[!p] q & r", "([!p] q) & r"),
    ("p & q | r", "(p & q) | r"),
    ("p | q & r", "p | (q & r)"),
    ("p | q -> r", "(p | q) -> r"),
    ("p -> q <-> r", "(p -> q) <-> r"),
    ("p -> q -> r", "p -> (q -> r)"),
    ("p <-> q <-> r", "p <-> (q <-> r)"),
    ("p & q & r", "(p & q) & r"),
    ("p | q | r", "(p | q) | r"),
    ("<!p -> q> r -> s", "(<!(p -> q)> r) -> s"),
    ("~K[a] ~p", "~(K[a] (~p))"),
])
def test_precedence_and_grouping(text, grouped):
    assert parse(text) == parse(grouped)


@pytest.mark.parametrize(("text", "canonical"), [
    ("(p & q) & r", "p & q & r"), ("p & (q & r)", "p & (q & r)"),
    ("(p -> q) -> r", "(p -> q) -> r"), ("p -> (q -> r)", "p -> q -> r"),
    ("~(p | q)", "~(p | q)"), ("K_a (p)", "K[a] p"), ("[ !(p & q) ] ( r )", "[!p & q] r"),
    ("C[a , b]p", "C[a,b] p"), ("((p))", "p"), ("p ∧ ¬q", "p & ~q"),
])
def test_canonical_printing(text, canonical):
    assert str(parse(text)) == canonical


def test_unicode_printer():
    f = parse("~p & q | r -> true <-> false")
    assert to_unicode(f) == "¬p ∧ q ∨ r → ⊤ ↔ ⊥"
    assert parse(to_unicode(f)) == f


@given(formulas(actions=ACTIONS))
def test_round_trip(f):
    assert parse(str(f)) == f
    assert parse(to_unicode(f)) == f
    assert str(parse(str(f))) == str(f)


@given(formulas(max_leaves=6), formulas(max_leaves=6))
def test_printer_brackets_exactly_what_precedence_needs(f, g):
    for node in (s.And(f, g), s.Or(f, g), s.Implies(f, g), s.Iff(f, g), s.Not(f), s.Knows("a", f)):
        assert parse(to_text(node)) == node


def test_parse_atom_normalises_spacing():
    assert parse_atom("status(ugv1,exploring)") == parse_atom("status( ugv1 , exploring )")
    with pytest.raises(FormulaSyntaxError):
        parse_atom("p & q")


# -- errors -----------------------------------------------------------------------------------------

@pytest.mark.parametrize(("text", "line", "column", "found", "expected"), [
    ("", 1, 1, "end of input", ("a formula",)),
    ("p &", 1, 4, "end of input", ("a formula",)),
    ("(p", 1, 3, "end of input", ("')'",)),
    ("p)", 1, 2, "')'", ("end of input",)),
    ("K[a p", 1, 5, "'p'", ("']'",)),
    ("K[] p", 1, 3, "']'", ("a name",)),
    ("p q", 1, 3, "'q'", ("an operator (& | -> <->)", "'('", "end of input")),
    ("@", 1, 1, "'@'", ("a formula",)),
    ("p &\n  & q", 2, 3, "'&'", ("a formula",)),
    ("[!p q", 1, 5, "'q'", ("an operator (& | -> <->)", "'('", "']'")),
    ("f(1,)", 1, 5, "')'", ("a name", "an integer")),
    ("# nothing", 1, 10, "end of input", ("a formula",)),
    ("K[a,b] p", 1, 4, "','", ("']'",)),
    ("p &&", 1, 4, "'&'", ("a formula",)),
])
def test_error_table(text, line, column, found, expected):
    with pytest.raises(FormulaSyntaxError) as info:
        parse(text)
    err = info.value
    assert (err.line, err.column, err.found, err.expected) == (line, column, found, expected)
    assert f"line {line}, column {column}" in str(err)
    assert err.snippet.splitlines()[-1] == " " * (column - 1) + "^"
    assert "__ANON" not in str(err) and "_AND" not in str(err)


def test_error_is_a_value_error_and_an_epiplan_error():
    from del_core import EpiplanError

    with pytest.raises(ValueError):
        parse("(")
    with pytest.raises(EpiplanError):
        parse("(")


@pytest.mark.parametrize("value", [b"p & q", bytearray(b"K[a] p")])
def test_bytes_are_decoded(value):
    assert parse(value) == parse(value.decode())


@pytest.mark.parametrize("value", [b"\xff\xfe", 42, None])
def test_non_text_gives_syntax_error(value):
    with pytest.raises(FormulaSyntaxError):
        parse(value)


@given(st.text(max_size=40))
def test_random_text_only_raises_syntax_errors(text):
    try:
        f = parse(text)
    except FormulaSyntaxError as err:
        assert err.line >= 1 and err.column >= 1
    else:
        assert parse(str(f)) == f


@given(st.binary(max_size=40))
def test_random_bytes_only_raise_syntax_errors(data):
    try:
        parse(data)
    except FormulaSyntaxError:
        pass


_TOKENS = ["p", "q", "K", "[", "]", "(", ")", "a", ",", "&", "|", "->", "<->", "~", "!", "<", ">", ":",
           "C[a,b]", "K_a", "true", "1", " ", "\n", "#x\n"]


def test_random_token_soup_only_raises_syntax_errors():
    rng = random.Random(7)
    for _ in range(2000):
        text = "".join(rng.choice(_TOKENS) for _ in range(rng.randint(0, 12)))
        try:
            f = parse(text)
        except FormulaSyntaxError:
            continue
        assert parse(str(f)) == f


@pytest.mark.parametrize("text", [
    "~" * 10_000 + "p",  # (ten times Python's recursion limit: a recursive step anywhere would fail)
    "(" * 10_000 + "p" + ")" * 10_000,
    "(" * 10_000 + "p",
    "K[a] " * 10_000 + "p",
    " & ".join(["p"] * 10_000),
    "p -> " * 10_000 + "q",
])
def test_deep_and_long_input_never_recurses(text):
    try:
        f = parse(text)
    except FormulaSyntaxError as err:
        assert err.found == "end of input"
    else:
        assert parse(str(f)) == f


# -- text generated from the grammar itself ------------------------------------------------------------

_OPERATOR_WORDS = {"_KNOWS": "K", "_BELIEVES": "B", "_POSSIBLE": "M", "_BELIEVES_POSSIBLE": "Bd",
                   "_KNOWS_WHETHER": "Kw", "_EVERYBODY": "E", "_COMMON": "C", "_DISTRIBUTED": "D",
                   "_COMMON_BELIEF": "CB", "_SAFE_BELIEF": "SB"}
_SENTENCE_TOKENS = 150  # past this many tokens every open symbol takes its shortest expansion


def _grammar_text_strategy():
    """Sentences drawn from the grammar's own rules (every rule of ``formula.lark`` can be chosen): each
    symbol expands by one of its rules that fits the depth left, tokens drawn from their patterns, with
    spaces and comments between them. (Hypothesis's ``from_lark`` draws the same sentences, but aborts
    about 99 draws in 100 on this grammar's depth, which made the test take half a minute.)"""
    import math

    from lark import Lark

    from del_core.language.parsing import grammar_text

    grammar = Lark(grammar_text(), parser="lalr", start="start")
    rules: dict[str, list[tuple]] = {}
    for rule in grammar.rules:
        rules.setdefault(rule.origin.name, []).append(tuple(rule.expansion))
    height = dict.fromkeys(rules, math.inf)  # the least depth a symbol's expansion needs
    changed = True
    while changed:
        changed = False
        for name, expansions in rules.items():
            for expansion in expansions:
                need = 1 + max((height[x.name] for x in expansion if not x.is_term), default=0)
                if need < height[name]:
                    height[name], changed = need, True

    def need(expansion: tuple) -> float:
        return 1 + max((height[x.name] for x in expansion if not x.is_term), default=0)

    # words get spaces around them (tokens are concatenated); patterns with a look-ahead are given
    tokens = {name: st.just(word + " ") for name, word in _OPERATOR_WORDS.items()} | {
        "NAME": st.sampled_from([" p ", " q ", " a ", " b ", " K ", " C ", " ugv1 ", " andy ", " x_2 "]),
        "KNOWS_SUB": st.just(" K_a "), "BELIEVES_SUB": st.just(" B_b "),
        "_TRUE": st.sampled_from([" true ", "⊤"]), "_FALSE": st.sampled_from([" false ", "⊥"]),
        "_NOT": st.sampled_from(["~", " not ", "¬"]), "_AND": st.sampled_from(["&", " and ", "∧"]),
        "_OR": st.sampled_from(["|", " or ", "∨"]),
    }
    for terminal in grammar.terminals:
        if terminal.name not in tokens:
            pattern = terminal.pattern
            tokens[terminal.name] = st.just(pattern.value) if pattern.type == "str" else \
                st.from_regex(pattern.to_regexp(), fullmatch=True)
    between = st.sampled_from(["", " ", "\n", "# note\n"])

    @st.composite
    def sentences(draw):
        out: list[str] = []
        todo = [(grammar.rules[0].origin, 16)]
        while todo:
            symbol, depth = todo.pop()
            if symbol.is_term:
                out += [draw(tokens[symbol.name]), draw(between)]
                continue
            fits = [e for e in rules[symbol.name] if need(e) <= depth]
            if len(out) > 2 * _SENTENCE_TOKENS:
                least = min(need(e) for e in fits)
                fits = [e for e in fits if need(e) == least]
            expansion = draw(st.sampled_from(fits))
            todo += [(x, depth - 1) for x in reversed(expansion)]
        return "".join(out)

    return sentences()


@settings(suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.deferred(_grammar_text_strategy))
def test_every_sentence_of_the_grammar_parses_and_round_trips(text):
    f = parse(text)
    assert parse(str(f)) == f
