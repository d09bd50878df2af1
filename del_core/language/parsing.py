"""Formula text to :class:`~del_core.language.syntax.Formula`, with errors in human words.

The LALR parser of ``grammars/formula.lark`` is loaded from the tables generated into
:mod:`del_core.language.parser_tables` (Lark's standalone runtime: Lark itself is not imported, nor the grammar
built, at run time) and builds AST nodes directly while it reduces (a Lark ``transformer`` on an LALR
parser), so no recursive tree walk is ever needed and 100,000-deep formulas parse safely. Equal
sub-formulas of one parse are shared (hash-consed), which makes later memoised traversals cheap.

>>> str(parse("K_a p & [ ! p ] q"))
'K[a] p & [!p] q'
>>> parse("p &")
Traceback (most recent call last):
...
del_core.errors.FormulaSyntaxError: line 1, column 4: unexpected end of input; expected a formula
p &
   ^
"""

from __future__ import annotations

import functools
import threading
from importlib import resources
from pathlib import Path
from typing import Any

from del_core.errors import FormulaSyntaxError
from del_core.language import parser_tables
from del_core.language import syntax as s
from del_core.language.parser_tables import Lark, LarkError, Token, Transformer, UnexpectedInput
from del_core.language.syntax_errors import TokenWords, locate, snippet

__all__ = ["parse", "parse_atom", "grammar_text", "as_formula"]

GRAMMAR_FILE = "formula.lark"

# Human words for the grammar's terminals.
_TOKEN_WORDS: dict[str, str] = {
    "_KNOWS": "'K['",
    "_BELIEVES": "'B['",
    "_POSSIBLE": "'M['",
    "_BELIEVES_POSSIBLE": "'Bd['",
    "_KNOWS_WHETHER": "'Kw['",
    "_EVERYBODY": "'E['",
    "_COMMON": "'C['",
    "_DISTRIBUTED": "'D['",
    "_COMMON_BELIEF": "'CB['",
    "_SAFE_BELIEF": "'SB['",
    "_LBRACE": "'{'",
    "_RADICAL": "'^^'",
    "_CONSERVATIVE": "'^'",
    "_RBRACE": "'}'",
    "KNOWS_SUB": "'K_agent'",
    "BELIEVES_SUB": "'B_agent'",
    "_TRUE": "'true'",
    "_FALSE": "'false'",
    "_NOT": "'~'",
    "_AND": "'&'",
    "_OR": "'|'",
    "_IMPLIES": "'->'",
    "_IFF": "'<->'",
    "_LPAR": "'('",
    "_RPAR": "')'",
    "_LSQB": "'['",
    "_RSQB": "']'",
    "_LANGLE": "'<'",
    "_RANGLE": "'>'",
    "_BANG": "'!'",
    "_COLON": "':'",
    "_COMMA": "','",
    "NAME": "a name",
    "INT": "an integer",
    "$END": "end of input",
}
# Terminals that can start a formula: reported together as "a formula".
_FORMULA_START = frozenset({
    "_KNOWS", "_BELIEVES", "_POSSIBLE", "_BELIEVES_POSSIBLE", "_KNOWS_WHETHER", "_EVERYBODY", "_COMMON",
    "_DISTRIBUTED", "_COMMON_BELIEF", "_SAFE_BELIEF", "KNOWS_SUB", "BELIEVES_SUB", "_TRUE", "_FALSE", "_NOT", "_LPAR",
    "_LSQB", "_LANGLE", "NAME",
})
_BINARY = frozenset({"_AND", "_OR", "_IMPLIES", "_IFF"})
_DESCRIBE = TokenWords(_TOKEN_WORDS, groups=((_FORMULA_START, "a formula"), (_BINARY, "an operator (& | -> <->)")))


def grammar_text() -> str:
    """The formula grammar, from the installed package or, in a source checkout, ``grammars/``."""
    packaged = resources.files("del_core").joinpath("grammars", GRAMMAR_FILE)
    if packaged.is_file():
        return packaged.read_text(encoding="utf-8")
    return (Path(__file__).resolve().parents[2] / "grammars" / GRAMMAR_FILE).read_text(encoding="utf-8")


class _MisplacedKeyword(Exception):
    """Raised inside the parser when a keyword stands where an atom would; carries the token."""

    def __init__(self, token: Token) -> None:
        super().__init__(str(token))
        self.token = token


class _Builder(Transformer):  # type: ignore[type-arg]
    """Turns each reduction into an AST node; equal nodes of one parse are shared."""

    def __init__(self) -> None:
        super().__init__(visit_tokens=False)
        self.pool: dict[s.Formula, s.Formula] = {}

    def _share(self, node: s.Formula) -> s.Formula:
        return self.pool.setdefault(node, node)

    # leaves
    def atom(self, items: list[Any]) -> s.Formula:
        name = items[0]
        if str(name) in s.KEYWORDS or s.is_operator_form(str(name)):  # the lexer read an operator word as a name
            raise _MisplacedKeyword(name)
        args = tuple(items[1]) if len(items) > 1 else ()
        return self._share(s.Atom(str(name), args))

    def arguments(self, items: list[Token]) -> tuple[s.Arg, ...]:
        return tuple(int(t) if t.type == "INT" else str(t) for t in items)

    def top(self, _items: list[Any]) -> s.Formula:
        return s.TOP

    def bottom(self, _items: list[Any]) -> s.Formula:
        return s.BOTTOM

    def agent(self, items: list[Token]) -> str:
        return str(items[0])

    def group(self, items: list[Token]) -> tuple[str, ...]:
        return tuple(str(t) for t in items)

    def action(self, items: list[Token]) -> tuple[str, str | None]:
        return str(items[0]), (str(items[1]) if len(items) > 1 else None)

    # connectives
    def not_(self, items: list[Any]) -> s.Formula:
        return self._share(s.Not(items[0]))

    def and_(self, items: list[Any]) -> s.Formula:
        return self._share(s.And(items[0], items[1]))

    def or_(self, items: list[Any]) -> s.Formula:
        return self._share(s.Or(items[0], items[1]))

    def implies(self, items: list[Any]) -> s.Formula:
        return self._share(s.Implies(items[0], items[1]))

    def iff(self, items: list[Any]) -> s.Formula:
        return self._share(s.Iff(items[0], items[1]))

    # modalities
    def knows(self, items: list[Any]) -> s.Formula:
        return self._share(s.Knows(items[0], items[1]))

    def knows_sub(self, items: list[Any]) -> s.Formula:
        return self._share(s.Knows(str(items[0])[2:], items[1]))

    def believes(self, items: list[Any]) -> s.Formula:
        return self._share(s.Believes(items[0], items[1]))

    def radical(self, items: list[Any]) -> s.Formula:
        return self._share(s.Upgrade("radical", items[0], items[1]))

    def conservative(self, items: list[Any]) -> s.Formula:
        return self._share(s.Upgrade("conservative", items[0], items[1]))

    def conditional_belief(self, items: list[Any]) -> s.Formula:
        return self._share(s.ConditionalBelief(items[0], items[2], items[1]))

    def safe_belief(self, items: list[Any]) -> s.Formula:
        return self._share(s.SafeBelief(items[0], items[1]))

    def believes_sub(self, items: list[Any]) -> s.Formula:
        return self._share(s.Believes(str(items[0])[2:], items[1]))

    def possible(self, items: list[Any]) -> s.Formula:
        return self._share(s.Possible(items[0], items[1]))

    def believes_possible(self, items: list[Any]) -> s.Formula:
        return self._share(s.BelievesPossible(items[0], items[1]))

    def knows_whether(self, items: list[Any]) -> s.Formula:
        return self._share(s.KnowsWhether(items[0], items[1]))

    def everybody(self, items: list[Any]) -> s.Formula:
        return self._share(s.Everybody(items[0], items[1]))

    def common(self, items: list[Any]) -> s.Formula:
        return self._share(s.Common(items[0], items[1]))

    def distributed(self, items: list[Any]) -> s.Formula:
        return self._share(s.Distributed(items[0], items[1]))

    def common_belief(self, items: list[Any]) -> s.Formula:
        return self._share(s.CommonBelief(items[0], items[1]))

    def announce(self, items: list[Any]) -> s.Formula:
        return self._share(s.Announce(items[0], items[1]))

    def announce_dual(self, items: list[Any]) -> s.Formula:
        return self._share(s.AnnounceDual(items[0], items[1]))

    def action_box(self, items: list[Any]) -> s.Formula:
        (name, event), operand = items
        return self._share(s.ActionBox(name, event, operand))

    def action_diamond(self, items: list[Any]) -> s.Formula:
        (name, event), operand = items
        return self._share(s.ActionDiamond(name, event, operand))


_BUILDER = _Builder()
_LOCK = threading.Lock()


@functools.cache
def _parser() -> Lark:
    """The one LALR parser; it builds AST nodes while reducing (no recursive tree pass)."""
    return parser_tables.load(parser_tables.FORMULA, transformer=_BUILDER)


def _translate(error: UnexpectedInput, text: str) -> FormulaSyntaxError:
    found = locate(error, text, _DESCRIBE)
    return FormulaSyntaxError(found.reason, line=found.line, column=found.column, found=found.found,
                              expected=found.expected, snippet=found.snippet)


def _coerce_text(text: object) -> str:
    if isinstance(text, str):
        return text
    if isinstance(text, bytes | bytearray):
        try:
            return bytes(text).decode("utf-8")
        except UnicodeDecodeError as exc:
            raise FormulaSyntaxError(f"formula bytes are not UTF-8 text ({exc.reason})", line=1,
                                     column=exc.start + 1, found=repr(bytes(text)[exc.start:exc.end])) from None
    raise FormulaSyntaxError(f"a formula must be text, not {type(text).__name__}", line=1, column=1,
                             found=type(text).__name__, expected=("formula text",))


def _run(text: object, start: str) -> Any:
    source = _coerce_text(text)
    parser = _parser()
    with _LOCK:  # the shared builder's pool belongs to one parse at a time
        _BUILDER.pool = {}
        try:
            return parser.parse(source, start=start)
        except UnexpectedInput as exc:
            raise _translate(exc, source) from None
        except _MisplacedKeyword as exc:
            line, column = exc.token.line or 1, exc.token.column or 1
            expected = ("a formula",) if start == "start" else ("a name",)
            raise FormulaSyntaxError(f"unexpected operator word {str(exc.token)!r}; expected {expected[0]}", line=line,
                                     column=column, found=repr(str(exc.token)), expected=expected,
                                     snippet=snippet(source, line, column)) from None
        except LarkError as exc:  # any other parser failure is still the user's input
            raise FormulaSyntaxError(f"cannot parse formula: {exc}", line=1, column=1,
                                     found=source[:1]) from None
        finally:
            _BUILDER.pool = {}


def parse(text: str | bytes) -> s.Formula:
    """Parse formula text (see the README for the language) into a :class:`~del_core.language.syntax.Formula`.

    Raises :class:`~del_core.errors.FormulaSyntaxError`, and nothing else, on bad input.

    Short texts are remembered (formulas are immutable), so a program asking the same question again
    and again parses it once.

    >>> str(parse("p -> q -> r")), str(parse("(p -> q) -> r"))
    ('p -> q -> r', '(p -> q) -> r')
    """
    if isinstance(text, str) and len(text) <= _CACHED_TEXT:
        return _parse_cached(text)
    return _run(text, "start")


_CACHED_TEXT = 400


@functools.lru_cache(maxsize=8192)
def _parse_cached(text: str) -> s.Formula:
    return _run(text, "start")


def parse_atom(text: str) -> s.Atom:
    """Parse one ground atom (``p`` or ``status(ugv1, exploring)``) with the grammar's atom rule.

    >>> parse_atom("track(ugv2,2)")
    Atom<track(ugv2, 2)>
    """
    result = _run(text, "atom")
    if not isinstance(result, s.Atom):  # pragma: no cover - the atom rule only builds atoms
        raise FormulaSyntaxError("not an atom", line=1, column=1, found=str(text))
    return result


def as_formula(value: s.Formula | str) -> s.Formula:
    """A formula unchanged, or formula text parsed."""
    return value if isinstance(value, s.Formula) else parse(value)
