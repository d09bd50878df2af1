"""Formulas back to text: canonical ASCII (``str(f)``) and Unicode, with minimal parentheses.

Printing is iterative (an explicit stack of pieces), so any depth prints in linear time, and
``parse(to_text(f)) == f`` for every formula: ``&`` and ``|`` group to the left, ``->`` and ``<->`` to
the right, and a child is bracketed only where the grammar would otherwise read it differently.

>>> from del_core.parsing import parse
>>> to_text(parse("(p & q) & r")), to_text(parse("p & (q & r)")), to_text(parse("(p -> q) -> r"))
('p & q & r', 'p & (q & r)', '(p -> q) -> r')
>>> to_unicode(parse("K[a] ~p -> true"))
'K[a] ¬p → ⊤'
"""

from __future__ import annotations

from dataclasses import dataclass

from del_core import syntax as s

__all__ = ["to_text", "to_unicode", "Symbols", "ASCII", "UNICODE"]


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

# Binding strength: higher binds tighter. Prefix operators and atoms are PREFIX.
_IFF, _IMPLIES, _OR, _AND, _PREFIX = 1, 2, 3, 4, 5
_LEVEL: dict[type, int] = {s.Iff: _IFF, s.Implies: _IMPLIES, s.Or: _OR, s.And: _AND}
_RIGHT_ASSOCIATIVE = frozenset({s.Iff, s.Implies})
_AGENT_PREFIX: dict[type, str] = {
    s.Knows: "K", s.Believes: "B", s.Possible: "M", s.BelievesPossible: "Bd", s.KnowsWhether: "Kw",
    s.SafeBelief: "SB",
}
_GROUP_PREFIX: dict[type, str] = {s.Everybody: "E", s.Common: "C", s.Distributed: "D", s.CommonBelief: "CB"}


def _level(node: s.Formula) -> int:
    return _LEVEL.get(type(node), _PREFIX)


def _action_label(node: s.ActionBox | s.ActionDiamond) -> str:
    return node.action if node.event is None else f"{node.action}:{node.event}"


def _render(formula: s.Formula, sym: Symbols) -> str:
    out: list[str] = []
    # Work items: a str to emit, or (node, needs_parentheses).
    stack: list[str | tuple[s.Formula, bool]] = [(formula, False)]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            out.append(item)
            continue
        node, bracket = item
        if bracket:
            out.append("(")
            stack.append(")")
        pieces: list[str | tuple[s.Formula, bool]]
        kind = type(node)
        if kind in _LEVEL:
            assert isinstance(node, s.BinaryOperator)
            level = _LEVEL[kind]
            right_assoc = kind in _RIGHT_ASSOCIATIVE
            left_bracket = _level(node.left) < level or (right_assoc and _level(node.left) == level)
            right_bracket = _level(node.right) < level or (not right_assoc and _level(node.right) == level)
            op = {s.And: sym.and_, s.Or: sym.or_, s.Implies: sym.implies, s.Iff: sym.iff}[type(node)]
            pieces = [(node.left, left_bracket), op, (node.right, right_bracket)]
        elif isinstance(node, s.Atom):
            text = node.name if not node.args else f"{node.name}({', '.join(str(a) for a in node.args)})"
            pieces = [text]
        elif isinstance(node, s.Top):
            pieces = [sym.true]
        elif isinstance(node, s.Bottom):
            pieces = [sym.false]
        else:
            operand = node.children()[-1]
            operand_piece = (operand, _level(operand) < _PREFIX)
            if isinstance(node, s.Not):
                pieces = [sym.not_, operand_piece]
            elif isinstance(node, s.ConditionalBelief):
                pieces = [f"B[{node.agent}]{{", (node.condition, False), "} ", operand_piece]
            elif isinstance(node, s.AgentOperator):
                pieces = [f"{_AGENT_PREFIX[kind]}[{node.agent}] ", operand_piece]
            elif isinstance(node, s.GroupOperator):
                pieces = [f"{_GROUP_PREFIX[kind]}[{','.join(node.group)}] ", operand_piece]
            elif isinstance(node, s.Announce):
                pieces = ["[!", (node.announced, False), "] ", operand_piece]
            elif isinstance(node, s.Upgrade):
                pieces = ["[^^" if node.kind == "radical" else "[^", (node.upgrade, False), "] ", operand_piece]
            elif isinstance(node, s.AnnounceDual):
                pieces = ["<!", (node.announced, False), "> ", operand_piece]
            elif isinstance(node, s.ActionBox):
                pieces = [f"[{_action_label(node)}] ", operand_piece]
            elif isinstance(node, s.ActionDiamond):
                pieces = [f"<{_action_label(node)}> ", operand_piece]
            else:  # pragma: no cover - every node type is handled above
                raise TypeError(f"cannot print {kind.__name__}")
        stack.extend(reversed(pieces))
    return "".join(out)


def to_text(formula: s.Formula) -> str:
    """Canonical ASCII text (what ``str(formula)`` returns)."""
    return _render(formula, ASCII)


def to_unicode(formula: s.Formula) -> str:
    """Text with logical symbols (¬ ∧ ∨ → ↔ ⊤ ⊥); the parser reads it back too."""
    return _render(formula, UNICODE)
