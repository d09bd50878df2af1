"""Where a Lark parse went wrong, in words: the line, column, token found, what was expected, and a
snippet with a caret. Shared by the formula parser (:mod:`del_core.language.parsing`) and the SMCDEL reader
(:mod:`del_core.smcdel.parsing`); each grammar names its own tokens.

>>> print(snippet("K[a] & q", 1, 6))
K[a] & q
     ^
>>> with_expected("unexpected '&'", ("a formula", "'('"))
"unexpected '&'; expected a formula or '('"
>>> words = TokenWords({"_AND": "'&'"}, groups=((frozenset({"NAME", "_LPAR"}), "a formula"),))
>>> words({"NAME", "_LPAR", "_AND", "_RPAR"})
('a formula', "'&'", 'rpar')
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Set
from dataclasses import dataclass
from typing import NamedTuple

from del_core.language.parser_tables import LarkError, UnexpectedCharacters, UnexpectedInput, UnexpectedToken

__all__ = ["Located", "TokenWords", "locate", "snippet", "end_position", "with_expected"]

SNIPPET_WIDTH = 72


class Located(NamedTuple):
    """A parse error, placed and described."""

    reason: str  # what went wrong, with what was expected
    line: int
    column: int
    found: str
    expected: tuple[str, ...]
    snippet: str


@dataclass(frozen=True, slots=True)
class TokenWords:
    """A grammar's expected tokens in words: each group of ``groups`` that is expected whole is said as
    its phrase (in the order given), every other token as its word in ``words`` (else its name, lower
    case, without underscores), sorted."""

    words: Mapping[str, str]
    groups: tuple[tuple[frozenset[str], str], ...] = ()

    def __call__(self, names: Set[str]) -> tuple[str, ...]:
        left = set(names)
        said: list[str] = []
        for group, phrase in self.groups:
            if group <= left:
                left -= group
                said.append(phrase)
        said.extend(sorted(self.words.get(n, n.strip("_").lower()) for n in left))
        return tuple(said)


def snippet(text: str, line: int, column: int) -> str:
    """The line of ``text`` around ``column`` (at most ``SNIPPET_WIDTH`` characters) and a caret under it."""
    lines = text.split("\n")  # Lark counts lines by \n only; other breaks show as '?'
    source = lines[line - 1] if 0 < line <= len(lines) else ""
    start = max(0, column - 1 - SNIPPET_WIDTH // 2)
    shown = "".join(c if c.isprintable() else " " if c == "\t" else "?" for c in source[start:start + SNIPPET_WIDTH])
    prefix = "..." if start else ""
    suffix = "..." if start + SNIPPET_WIDTH < len(source) else ""
    caret = " " * (len(prefix) + column - 1 - start) + "^"
    return f"{prefix}{shown}{suffix}\n{caret}"


def end_position(text: str) -> tuple[int, int]:
    """The (line, column) just after the last character of ``text``."""
    return text.count("\n") + 1, len(text) - (text.rfind("\n") + 1) + 1


def with_expected(reason: str, expected: tuple[str, ...]) -> str:
    """``reason; expected a, b or c`` (just ``reason`` when nothing is expected)."""
    if not expected:
        return reason
    return reason + "; expected " + (expected[0] if len(expected) == 1 else
                                     ", ".join(expected[:-1]) + " or " + expected[-1])


def _acceptable(error: UnexpectedInput, fallback: Set[str]) -> Set[str]:
    """The tokens the parser really accepts here (LALR tables alone over-approximate)."""
    interactive = getattr(error, "interactive_parser", None)
    if interactive is None:
        return fallback
    try:
        return interactive.accepts()
    except LarkError:  # pragma: no cover - defensive: keep the table's approximation
        return fallback


def locate(error: UnexpectedInput, text: str, describe: Callable[[Set[str]], tuple[str, ...]]) -> Located:
    """Place and describe a Lark error on ``text``; ``describe`` turns token names into words."""
    if isinstance(error, UnexpectedCharacters):
        line, column = error.line, error.column
        pos = error.pos_in_stream
        found = repr(text[pos]) if pos is not None and 0 <= pos < len(text) else "end of input"
        expected = describe(_acceptable(error, error.allowed or set()))
        reason = f"unexpected character {found}"
    elif isinstance(error, UnexpectedToken) and error.token.type != "$END":
        line, column = error.line, error.column
        found = repr(str(error.token))
        expected = describe(_acceptable(error, error.expected))
        reason = f"unexpected {found}"
    else:  # end of input (UnexpectedEOF, or UnexpectedToken on $END)
        line, column = end_position(text)
        found = "end of input"
        expected = describe(_acceptable(error, getattr(error, "expected", None) or set()))
        reason = "unexpected end of input"
    return Located(with_expected(reason, expected), line, column, found, expected, snippet(text, line, column))
