"""LaTeX output of formulas: every node type, the text printer's brackets, any depth, Jupyter."""

from __future__ import annotations

import pytest
from hypothesis import given

from del_core import parse, to_latex, to_text
from del_core.language import syntax as s
from tests.strategies import formulas

p, q = s.Atom("p"), s.Atom("q")

EXPECTED = [
    (s.TOP, r"\top"),
    (s.BOTTOM, r"\bot"),
    (p, "p"),
    (s.Atom("muddy1"), r"\mathit{muddy1}"),
    (s.Atom("status", ("ugv1", "exploring")), r"\mathit{status}(\mathit{ugv1}, \mathit{exploring})"),
    (s.Atom("track", ("u", 2)), r"\mathit{track}(u, 2)"),
    (s.Atom("seen_by", ("uav_1", "_")), r"\mathit{seen\_by}(\mathit{uav\_1}, \mathit{\_})"),
    (s.Not(p), r"\lnot p"),
    (s.And(p, q), r"p \land q"),
    (s.Or(p, q), r"p \lor q"),
    (s.Implies(p, q), r"p \rightarrow q"),
    (s.Iff(p, q), r"p \leftrightarrow q"),
    (s.Knows("a", p), "K_{a} p"),
    (s.Knows("uav1", p), r"K_{\mathit{uav1}} p"),
    (s.Believes("a", p), "B_{a} p"),
    (s.Possible("a", p), "M_{a} p"),
    (s.BelievesPossible("a", p), r"\mathit{Bd}_{a} p"),
    (s.ConditionalBelief("a", p, q), "B_{a}^{q} p"),
    (s.SafeBelief("a", p), r"\mathit{SB}_{a} p"),
    (s.KnowsWhether("a", p), r"\mathit{Kw}_{a} p"),
    (s.Everybody(("a", "b"), p), "E_{a,b} p"),
    (s.Common(("a", "uav1"), p), r"C_{a,\mathit{uav1}} p"),
    (s.Distributed(("a", "b"), p), "D_{a,b} p"),
    (s.CommonBelief(("a", "b"), p), r"\mathit{CB}_{a,b} p"),
    (s.Announce(p, q), "[!p] q"),
    (s.AnnounceDual(p, q), r"\langle !p \rangle q"),
    (s.Upgrade("radical", p, q), r"[\Uparrow p] q"),
    (s.Upgrade("conservative", p, q), r"[\uparrow p] q"),
    (s.ActionBox("peek", None, q), r"[\mathit{peek}] q"),
    (s.ActionBox("peek", "e", q), r"[\mathit{peek}:e] q"),
    (s.ActionDiamond("peek", None, q), r"\langle \mathit{peek} \rangle q"),
    (s.ActionDiamond("act", "e1", q), r"\langle \mathit{act}:\mathit{e1} \rangle q"),
]


@pytest.mark.parametrize(("formula", "latex"), EXPECTED, ids=[str(f) for f, _ in EXPECTED])
def test_every_node_type_has_its_latex(formula, latex):
    assert to_latex(formula) == latex
    assert formula.to_latex() == latex


def test_every_node_type_is_in_the_table():
    covered = {type(f) for f, _ in EXPECTED}
    concrete = {getattr(s, name) for name in s.__all__ if isinstance(getattr(s, name), type)}
    concrete -= {s.Formula, s.AgentOperator, s.GroupOperator, s.BinaryOperator}
    assert covered == concrete


@pytest.mark.parametrize(("text", "latex"), [
    ("~(p & q)", r"\lnot (p \land q)"),
    ("(p & q) & r", r"p \land q \land r"),
    ("p & (q & r)", r"p \land (q \land r)"),
    ("(p -> q) -> r", r"(p \rightarrow q) \rightarrow r"),
    ("p -> q -> r", r"p \rightarrow q \rightarrow r"),
    ("p | q & r <-> ~p", r"p \lor q \land r \leftrightarrow \lnot p"),
    ("K[a] (p -> q)", r"K_{a} (p \rightarrow q)"),
    ("B[a]{q & r} ~p", r"B_{a}^{q \land r} \lnot p"),
    ("[!p | q] [^^q -> p] <act> (p & true)",
     r"[!p \lor q] [\Uparrow q \rightarrow p] \langle \mathit{act} \rangle (p \land \top)"),
])
def test_brackets_stand_where_the_text_printer_puts_them(text, latex):
    assert to_latex(parse(text)) == latex


def _parentheses(text: str) -> list[str]:
    return [c for c in text if c in "()"]


def _braces_balance(text: str) -> bool:
    depth = 0
    for c in text:
        depth += {"{": 1, "}": -1}.get(c, 0)
        if depth < 0:
            return False
    return depth == 0


@given(formulas(actions=("act",), upgrades=True, max_leaves=16))
def test_latex_never_fails_balances_its_braces_and_brackets_like_the_text(formula):
    latex = to_latex(formula)
    assert _braces_balance(latex)
    assert _parentheses(latex) == _parentheses(to_text(formula))


def test_deep_formulas_print_without_recursion():
    depth = 10_000  # (ten times the recursion limit; deep text is parse's test, tests/del_core/test_parsing.py)
    negations: s.Formula = p
    chain: s.Formula = p  # right-nested: no brackets
    left: s.Formula = p
    nested: s.Formula = p
    for _ in range(depth - 1):
        negations, chain = s.Not(negations), s.Implies(p, chain)
    assert to_latex(s.Not(negations)) == r"\lnot " * depth + "p"
    assert to_latex(chain) == r" \rightarrow ".join(["p"] * depth)
    for _ in range(depth):
        left = s.Implies(left, q)  # left-nested: a bracket per level
        nested = s.Knows("a", s.Upgrade("radical", q, nested))
    assert to_latex(left).count("(") == depth - 1
    assert to_latex(nested) == r"K_{a} [\Uparrow q] " * depth + "p"
    assert _braces_balance(to_latex(nested))


def test_jupyter_shows_formulas_as_math():
    assert parse("K[a] ~p")._repr_latex_() == r"$K_{a} \lnot p$"
