r"""Formulas back to text: canonical ASCII (``str(f)``), Unicode and LaTeX, with minimal parentheses.

Printing is iterative (an explicit stack of pieces), so any depth prints in linear time, and
``parse(to_text(f)) == f`` for every formula: ``&`` and ``|`` group to the left, ``->`` and ``<->`` to
the right, and a child is bracketed only where the grammar would otherwise read it differently. The
three notations share that layout (the same brackets in the same places); each only spells the nodes.

>>> from del_core.language.parsing import parse
>>> to_text(parse("(p & q) & r")), to_text(parse("p & (q & r)")), to_text(parse("(p -> q) -> r"))
('p & q & r', 'p & (q & r)', '(p -> q) -> r')
>>> to_unicode(parse("K[a] ~p -> true"))
'K[a] ¬p → ⊤'
>>> print(to_latex(parse("B[a]{q} p & [^^q] C[a,b] ~p")))
B_{a}^{q} p \land [\Uparrow q] C_{a,b} \lnot p
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from del_core.language import syntax as s

__all__ = ["to_text", "to_unicode", "to_latex", "Symbols", "ASCII", "UNICODE"]


@dataclass(frozen=True)
class Symbols:
    """The spelling of the connectives and constants."""

    true: str
    false: str
    not_: str
    and_: str
    or_: str
    implies: str
    iff: str


ASCII = Symbols(true="true", false="false", not_="~", and_=" & ", or_=" | ", implies=" -> ", iff=" <-> ")
UNICODE = Symbols(true="⊤", false="⊥", not_="¬", and_=" ∧ ", or_=" ∨ ", implies=" → ", iff=" ↔ ")
_LATEX = Symbols(true=r"\top", false=r"\bot", not_=r"\lnot ", and_=r" \land ", or_=r" \lor ",
                 implies=r" \rightarrow ", iff=r" \leftrightarrow ")

# Binding strength: higher binds tighter. Prefix operators and atoms are PREFIX.
_IFF, _IMPLIES, _OR, _AND, _PREFIX = 1, 2, 3, 4, 5
_LEVEL: dict[type, int] = {s.Iff: _IFF, s.Implies: _IMPLIES, s.Or: _OR, s.And: _AND}
_RIGHT_ASSOCIATIVE = frozenset({s.Iff, s.Implies})
_AGENT_PREFIX: dict[type, str] = {
    s.Knows: "K", s.Believes: "B", s.Possible: "M", s.BelievesPossible: "Bd", s.KnowsWhether: "Kw",
    s.SafeBelief: "SB",
}
_GROUP_PREFIX: dict[type, str] = {s.Everybody: "E", s.Common: "C", s.Distributed: "D", s.CommonBelief: "CB"}

Piece = str | tuple[s.Formula, bool]
"""A piece of output: text, or a sub-formula and whether it needs parentheses."""


def _level(node: s.Formula) -> int:
    return _LEVEL.get(type(node), _PREFIX)


def _connective(node: s.BinaryOperator, sym: Symbols) -> list[Piece]:
    """``left op right``, each side bracketed exactly where the grammar would read it otherwise."""
    kind = type(node)
    level = _LEVEL[kind]
    right_assoc = kind in _RIGHT_ASSOCIATIVE
    left_bracket = _level(node.left) < level or (right_assoc and _level(node.left) == level)
    right_bracket = _level(node.right) < level or (not right_assoc and _level(node.right) == level)
    op = {s.And: sym.and_, s.Or: sym.or_, s.Implies: sym.implies, s.Iff: sym.iff}[kind]
    return [(node.left, left_bracket), op, (node.right, right_bracket)]


def _operand(node: s.Formula) -> Piece:
    """The last child of a prefix operator, bracketed unless it is itself a prefix formula or an atom."""
    operand = node.children()[-1]
    return operand, _level(operand) < _PREFIX


def _action_label(node: s.ActionBox | s.ActionDiamond) -> str:
    return node.action if node.event is None else f"{node.action}:{node.event}"


def _text_pieces(node: s.Formula, sym: Symbols) -> list[Piece]:
    """How ASCII and Unicode spell one node."""
    kind = type(node)
    if kind in _LEVEL:
        assert isinstance(node, s.BinaryOperator)
        return _connective(node, sym)
    if isinstance(node, s.Atom):
        return [node.name if not node.args else f"{node.name}({', '.join(str(a) for a in node.args)})"]
    if isinstance(node, s.Top):
        return [sym.true]
    if isinstance(node, s.Bottom):
        return [sym.false]
    operand = _operand(node)
    if isinstance(node, s.Not):
        return [sym.not_, operand]
    if isinstance(node, s.ConditionalBelief):
        return [f"B[{node.agent}]{{", (node.condition, False), "} ", operand]
    if isinstance(node, s.AgentOperator):
        return [f"{_AGENT_PREFIX[kind]}[{node.agent}] ", operand]
    if isinstance(node, s.GroupOperator):
        return [f"{_GROUP_PREFIX[kind]}[{','.join(node.group)}] ", operand]
    if isinstance(node, s.Announce):
        return ["[!", (node.announced, False), "] ", operand]
    if isinstance(node, s.Upgrade):
        return ["[^^" if node.kind == "radical" else "[^", (node.upgrade, False), "] ", operand]
    if isinstance(node, s.AnnounceDual):
        return ["<!", (node.announced, False), "> ", operand]
    if isinstance(node, s.ActionBox):
        return [f"[{_action_label(node)}] ", operand]
    if isinstance(node, s.ActionDiamond):
        return [f"<{_action_label(node)}> ", operand]
    raise TypeError(f"cannot print {kind.__name__}")  # pragma: no cover - every node type is handled above


def _tex_name(name: str | int) -> str:
    r"""An identifier in math mode: one letter or digit as it is, anything longer as one italic word.

    >>> _tex_name("p"), _tex_name("ugv_1"), _tex_name(2)
    ('p', '\\mathit{ugv\\_1}', '2')
    """
    if isinstance(name, int) or (len(name) == 1 and name.isalnum()):
        return str(name)
    return r"\mathit{" + name.replace("_", r"\_") + "}"


def _tex_operator(letters: str, subscript: str) -> str:
    """``K_{a}``, ``\\mathit{CB}_{a,b}``: the operator's letters (a word in italics) and its subscript."""
    return f"{_tex_name(letters)}_{{{subscript}}}"


def _latex_pieces(node: s.Formula) -> list[Piece]:
    """How LaTeX spells one node (``\\Uparrow``, ``B_{a}^{psi}``, ``\\langle !psi \\rangle``...)."""
    match node:
        case s.BinaryOperator():
            return _connective(node, _LATEX)
        case s.Atom(name=name, args=args):
            arguments = f"({', '.join(_tex_name(a) for a in args)})" if args else ""
            return [_tex_name(name) + arguments]
        case s.Top():
            return [_LATEX.true]
        case s.Bottom():
            return [_LATEX.false]
        case s.Not():
            return [_LATEX.not_, _operand(node)]
        case s.ConditionalBelief(agent=agent, condition=condition):
            return [_tex_operator("B", _tex_name(agent)) + "^{", (condition, False), "} ", _operand(node)]
        case s.AgentOperator(agent=agent):
            return [_tex_operator(_AGENT_PREFIX[type(node)], _tex_name(agent)) + " ", _operand(node)]
        case s.GroupOperator(group=group):
            members = ",".join(_tex_name(a) for a in group)
            return [_tex_operator(_GROUP_PREFIX[type(node)], members) + " ", _operand(node)]
        case s.Announce(announced=announced):
            return ["[!", (announced, False), "] ", _operand(node)]
        case s.AnnounceDual(announced=announced):
            return [r"\langle !", (announced, False), r" \rangle ", _operand(node)]
        case s.Upgrade(kind=kind, upgrade=upgrade):
            return [r"[\Uparrow " if kind == "radical" else r"[\uparrow ", (upgrade, False), "] ", _operand(node)]
        case s.ActionBox(action=action, event=event) | s.ActionDiamond(action=action, event=event):
            label = _tex_name(action) + ("" if event is None else ":" + _tex_name(event))
            if isinstance(node, s.ActionBox):
                return [f"[{label}] ", _operand(node)]
            return [rf"\langle {label} \rangle ", _operand(node)]
    raise TypeError(f"cannot print {type(node).__name__}")  # pragma: no cover - every node type is handled above


def _render(formula: s.Formula, pieces: Callable[[s.Formula], list[Piece]]) -> str:
    """Lay the formula out from each node's pieces, with an explicit stack (no recursion)."""
    out: list[str] = []
    stack: list[Piece] = [(formula, False)]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        node, bracket = item
        if bracket:
            out.append("(")
            stack.append(")")
        stack.extend(reversed(pieces(node)))
    return "".join(out)


def to_text(formula: s.Formula) -> str:
    """Canonical ASCII text (what ``str(formula)`` returns)."""
    return _render(formula, lambda node: _text_pieces(node, ASCII))


def to_unicode(formula: s.Formula) -> str:
    """Text with logical symbols (¬ ∧ ∨ → ↔ ⊤ ⊥); the parser reads it back too."""
    return _render(formula, lambda node: _text_pieces(node, UNICODE))


def to_latex(formula: s.Formula) -> str:
    r"""LaTeX math (for ``$...$``): ``\lnot \land \lor \rightarrow \leftrightarrow \top \bot``, ``K_{a}``,
    ``B_{a}^{psi}``, ``\mathit{SB}_{a}``, ``C_{a,b}``, ``[!psi]``, ``[\Uparrow psi]``, ``[\uparrow psi]``,
    ``\langle act \rangle``; names longer than a letter in ``\mathit``; brackets as in :func:`to_text`.

    >>> from del_core.language.parsing import parse
    >>> print(to_latex(parse("~K[uav1] track(ugv1, 2) -> <!p> SB[a] (q | r)")))
    \lnot K_{\mathit{uav1}} \mathit{track}(\mathit{ugv1}, 2) \rightarrow \langle !p \rangle \mathit{SB}_{a} (q \lor r)
    """
    return _render(formula, _latex_pieces)
