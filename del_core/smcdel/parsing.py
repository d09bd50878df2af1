"""SMCDEL input files (``VARS``, ``LAW``, ``OBS`` and the queries) to a typed :class:`SmcdelFile`.

The grammar is ``grammars/smcdel.lark``, written for epiplan from the format SMCDEL's ``Lex.x`` and
``Parse.y`` define. Parse.y is an ambiguous grammar made definite by Happy's precedence declarations;
what they amount to (Happy takes a rule's precedence from its last terminal and a token's from its
first declaration, so the later ``%nonassoc '&' '|'`` changes nothing) is written out as grammar
levels there:

* ``->`` and ``iff`` share the loosest level, ``&`` and ``|`` the next, and both levels group to
  the left: ``1 -> 2 -> 3`` is ``(1 -> 2) -> 3`` and ``1 | 2 & 3`` is ``(1 | 2) & 3``;
* ``~``, ``i knows that``, ``i knows whether``, ``i,j comknow that/whether``, the announcements
  ``[! f]``, ``[?! f]``, ``<! f>``, ``<?! f>`` and their group forms ``[i,j ! f]``... bind tighter than
  every binary operator: ``alice knows that 1 & 2`` is ``(alice knows that 1) & 2``;
* ``K i f``, ``Kw i f``, ``Forall 1,2 f`` and ``Exists 1,2 f`` have no precedence, Happy shifts, and
  their operand runs as far right as it can: ``K alice 1 & 2`` is ``K alice (1 & 2)``.

The LALR parser is built once and builds :mod:`del_core.smcdel.syntax` nodes while it reduces (no
recursive tree pass), so nesting depth is unbounded. After parsing, the checks of SMCDEL's
``Sanity`` module run (atoms in ``VARS``, agents in ``OBS``) together with the ones SMCDEL leaves to a
crash (a modality in the ``LAW``, an agent declared twice).

Errors: :class:`SmcdelSyntaxError` (a :class:`~del_core.errors.FormulaSyntaxError`: line, column,
the token found, the tokens expected, a caret snippet) and :class:`SmcdelFileError` (a
:class:`~del_core.errors.ModelFileError`: file, section, line, column, problem).

>>> f = parse_smcdel_formula("alice knows that (2 & 3) & ~ alice knows whether 1")
>>> str(f)
'(K alice (2 & 3) & ~Kw alice 1)'
>>> parse_smcdel_formula("1 &")
Traceback (most recent call last):
...
del_core.smcdel.parsing.SmcdelSyntaxError: line 1, column 4: unexpected end of input; expected a formula
1 &
   ^
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Literal

from del_core.errors import FormulaSyntaxError, ModelFileError
from del_core.language import parser_tables
from del_core.language.parser_tables import Lark, LarkError, Token, Transformer, UnexpectedInput
from del_core.language.syntax_errors import TokenWords, locate, snippet
from del_core.smcdel import syntax as m

__all__ = [
    "SmcdelFile", "Query", "QueryKind", "SmcdelSyntaxError", "SmcdelFileError", "parse_smcdel", "load_smcdel",
    "parse_smcdel_formula", "grammar_text",
]

GRAMMAR_FILE = "smcdel.lark"
QueryKind = Literal["TRUE?", "VALID?", "WHERE?", "UPDATE!"]
Pos = tuple[int, int]


# -- errors ------------------------------------------------------------------------------------------


class SmcdelSyntaxError(FormulaSyntaxError):
    """An SMCDEL file or formula does not follow the grammar; ``path`` names the file ("" for text)."""

    def __init__(self, message: str, *, line: int, column: int, found: str, expected: tuple[str, ...] = (),
                 snippet: str = "", path: str = "") -> None:
        self.path = path
        super().__init__(message, line=line, column=column, found=found, expected=expected, snippet=snippet)

    def _render(self) -> str:
        text = super()._render()
        return f"{self.path}: {text}" if self.path else text


class SmcdelFileError(ModelFileError):
    """An SMCDEL file parses but makes no sense: an atom outside ``VARS``, an agent outside ``OBS``, a
    modality in the ``LAW``... ``key`` is the section (``LAW``, ``OBS``, ``TRUE?``...)."""

    def __init__(self, path: str, key: str, problem: str, *, line: int | None = None,
                 column: int | None = None) -> None:
        self.line = line
        self.column = column
        where = f"line {line}, column {column}: " if line is not None else ""
        super().__init__(path, key, where + problem)


# -- the typed result --------------------------------------------------------------------------------


@dataclass(frozen=True)
class Query:
    """One query: ``TRUE? {1,2} f`` (``state`` the atoms as written), ``VALID? f``, ``WHERE? f``, or
    ``UPDATE! f`` (newer SMCDEL: announce f publicly; the later queries ask the updated structure)."""

    kind: QueryKind
    formula: m.Form
    state: tuple[int, ...] | None = None
    line: int = 0
    column: int = 0

    def __str__(self) -> str:
        if self.kind == "TRUE?":
            state = ",".join(map(str, self.state or ()))
            return f"TRUE? {{{state}}} {m.pp_form(self.formula)}"
        return f"{self.kind} {m.pp_form(self.formula)}"


@dataclass(frozen=True)
class SmcdelFile:
    """A parsed SMCDEL file: the knowledge structure and the queries, in file order.

    ``vocabulary`` keeps the order of ``VARS`` (duplicates dropped); ``observables`` maps each agent,
    in ``OBS`` order, to the atoms it observes, as written.
    """

    vocabulary: tuple[int, ...]
    law: m.Form
    observables: Mapping[str, tuple[int, ...]]
    queries: tuple[Query, ...] = ()
    path: str = ""

    @property
    def agents(self) -> tuple[str, ...]:
        """The agents, in ``OBS`` order."""
        return tuple(self.observables)


# -- building nodes while parsing ------------------------------------------------------------------


@dataclass(frozen=True)
class _Tuple:
    """``(f, g, ...)``: only meaningful right after ``knows whether``."""

    operands: tuple[m.Form, ...]
    pos: Pos


@dataclass(frozen=True)
class _Prefix:
    """A parsed prefix operator waiting for its operand."""

    kind: str
    agents: tuple[str, ...]
    announced: m.Form | None
    pos: Pos


class _TupleMisplaced(Exception):
    def __init__(self, pos: Pos) -> None:
        super().__init__("misplaced formula list")
        self.pos = pos


def _pos(token: Token) -> Pos:
    return (token.line or 1, token.column or 1)


def _form(value: Any) -> m.Form:
    if isinstance(value, _Tuple):
        raise _TupleMisplaced(value.pos)
    assert isinstance(value, m.Form)
    return value


_GROUP_NODES: dict[str, type[m.Form]] = {
    "CKNOWTHAT": m.Ck, "CKNOWWHETHER": m.Ckw, "DKNOWTHAT": m.Dk, "DKNOWWHETHER": m.Dkw,
}
_PUBLIC_NODES: dict[str, type[m.Form]] = {
    "announce": m.PubAnnounce, "announce_whether": m.PubAnnounceW, "announce_dia": m.PubAnnounceDia,
    "announce_whether_dia": m.PubAnnounceWDia,
}
_PRIVATE_NODES: dict[str, type[m.Form]] = {
    "announce": m.Announce, "announce_whether": m.AnnounceW, "announce_dia": m.AnnounceDia,
    "announce_whether_dia": m.AnnounceWDia,
}
_NARY_NODES: dict[str, type[m.Form]] = {"CON": m.Conj, "DIS": m.Disj, "XOR": m.Xor, "ONEOF": m.OneOf}
_BINARY_NODES: dict[str, Any] = {
    "AND": lambda a, b: m.Conj((a, b)), "OR": lambda a, b: m.Disj((a, b)), "IMPL": m.Impl, "IFF": m.Equi,
}


class _Builder(Transformer):  # type: ignore[type-arg]
    """One callback per reduction; each does O(1) work, so no recursion and no depth limit."""

    def __init__(self) -> None:
        super().__init__(visit_tokens=False)

    # -- the file --------------------------------------------------------------------------------
    def start(self, items: list[Any]) -> dict[str, Any]:
        vocabulary, law, obs, *jobs = items
        return {"vocabulary": vocabulary, "law": law, "obs": obs, "queries": jobs}

    def vars_decl(self, items: list[Any]) -> list[Token]:
        return list(items[0])

    def law_decl(self, items: list[Any]) -> m.Form:
        return _form(items[0])

    def obs_decl(self, items: list[Any]) -> list[tuple[Token, list[Token]]]:
        return list(items)

    def obs_line(self, items: list[Any]) -> tuple[Token, list[Token]]:
        return items[0], list(items[1])

    def obs_line_empty(self, items: list[Any]) -> tuple[Token, list[Token]]:
        return items[0], []

    def int_list(self, items: list[Token]) -> list[Token]:
        return list(items)

    def state(self, items: list[Any]) -> tuple[Token, list[Token]]:
        return items[0], (list(items[1]) if len(items) > 1 else [])

    def true_query(self, items: list[Any]) -> tuple[Any, ...]:
        keyword, (_brace, atoms), formula = items
        return ("TRUE?", _pos(keyword), atoms, _form(formula))

    def valid_query(self, items: list[Any]) -> tuple[Any, ...]:
        return ("VALID?", _pos(items[0]), None, _form(items[1]))

    def where_query(self, items: list[Any]) -> tuple[Any, ...]:
        return ("WHERE?", _pos(items[0]), None, _form(items[1]))

    def update_query(self, items: list[Any]) -> tuple[Any, ...]:
        return ("UPDATE!", _pos(items[0]), None, _form(items[1]))

    # -- leaves and connectives ------------------------------------------------------------------
    def top(self, _items: list[Any]) -> m.Form:
        return m.Top()

    def bot(self, _items: list[Any]) -> m.Form:
        return m.Bot()

    def prp(self, items: list[Token]) -> m.Form:
        return m.Prp(int(items[0]), pos=_pos(items[0]))

    def paren(self, items: list[Any]) -> m.Form:
        return _form(items[1])

    def formula_tuple(self, items: list[Any]) -> _Tuple:
        return _Tuple(tuple(_form(f) for f in items[1:]), _pos(items[0]))

    def formula_list(self, items: list[Any]) -> tuple[m.Form, ...]:
        return tuple(_form(f) for f in items)

    def nary(self, items: list[Any]) -> m.Form:
        op, _lpar, operands = items
        return _NARY_NODES[op.type](operands)  # type: ignore[call-arg]

    def binary(self, items: list[Any]) -> m.Form:
        left, op, right = items
        return _BINARY_NODES[op.type](_form(left), _form(right))  # type: ignore[no-any-return]

    # -- operators whose operand runs to the right -------------------------------------------------
    def k_prefix(self, items: list[Any]) -> m.Form:
        return m.K(str(items[1]), _form(items[2]), pos=_pos(items[0]))

    def kw_prefix(self, items: list[Any]) -> m.Form:
        return m.Kw(str(items[1]), _form(items[2]), pos=_pos(items[0]))

    def forall(self, items: list[Any]) -> m.Form:
        return m.Forall(tuple(int(t) for t in items[1]), _form(items[2]), pos=_pos(items[0]))

    def exists(self, items: list[Any]) -> m.Form:
        return m.Exists(tuple(int(t) for t in items[1]), _form(items[2]), pos=_pos(items[0]))

    # -- prefix operators that bind tightly --------------------------------------------------------
    def agents(self, items: list[Token]) -> tuple[tuple[str, ...], Pos]:
        return tuple(str(t) for t in items), _pos(items[0])

    def p_not(self, items: list[Token]) -> _Prefix:
        return _Prefix("not", (), None, _pos(items[0]))

    def p_knows(self, items: list[Token]) -> _Prefix:
        return _Prefix("knows", (str(items[0]),), None, _pos(items[0]))

    def p_knows_whether(self, items: list[Token]) -> _Prefix:
        return _Prefix("knows_whether", (str(items[0]),), None, _pos(items[0]))

    def p_group(self, items: list[Any]) -> _Prefix:
        (agents, pos), keyword = items
        return _Prefix(keyword.type, agents, None, pos)

    def p_group_paren(self, items: list[Any]) -> _Prefix:
        lpar, (agents, _pos_agents), keyword = items
        return _Prefix(keyword.type, agents, None, _pos(lpar))

    def _public(self, kind: str, items: list[Any]) -> _Prefix:
        return _Prefix(kind, (), _form(items[1]), _pos(items[0]))

    def _private(self, kind: str, items: list[Any]) -> _Prefix:
        bracket, (agents, _agents_pos), announced = items
        return _Prefix("group_" + kind, agents, _form(announced), _pos(bracket))

    def p_announce(self, items: list[Any]) -> _Prefix:
        return self._public("announce", items)

    def p_announce_whether(self, items: list[Any]) -> _Prefix:
        return self._public("announce_whether", items)

    def p_announce_dia(self, items: list[Any]) -> _Prefix:
        return self._public("announce_dia", items)

    def p_announce_whether_dia(self, items: list[Any]) -> _Prefix:
        return self._public("announce_whether_dia", items)

    def p_group_announce(self, items: list[Any]) -> _Prefix:
        return self._private("announce", items)

    def p_group_announce_whether(self, items: list[Any]) -> _Prefix:
        return self._private("announce_whether", items)

    def p_group_announce_dia(self, items: list[Any]) -> _Prefix:
        return self._private("announce_dia", items)

    def p_group_announce_whether_dia(self, items: list[Any]) -> _Prefix:
        return self._private("announce_whether_dia", items)

    def apply(self, items: list[Any]) -> m.Form:
        op, operand = items
        assert isinstance(op, _Prefix)
        kind = op.kind
        if kind == "knows_whether" and isinstance(operand, _Tuple):  # SMCDEL: Conj (map (Kw i) fs)
            return m.Conj(tuple(m.Kw(op.agents[0], f, pos=op.pos) for f in operand.operands))
        f = _form(operand)
        if kind == "not":
            return m.Neg(f)
        if kind == "knows":
            return m.K(op.agents[0], f, pos=op.pos)
        if kind == "knows_whether":
            return m.Kw(op.agents[0], f, pos=op.pos)
        if kind in _GROUP_NODES:
            return _GROUP_NODES[kind](op.agents, f, pos=op.pos)  # type: ignore[call-arg]
        assert op.announced is not None
        if kind.startswith("group_"):
            return _PRIVATE_NODES[kind[6:]](op.agents, op.announced, f, pos=op.pos)  # type: ignore[call-arg]
        return _PUBLIC_NODES[kind](op.announced, f, pos=op.pos)  # type: ignore[call-arg]


@functools.cache
def grammar_text() -> str:
    """The SMCDEL grammar, from the installed package or, in a source checkout, ``grammars/``."""
    packaged = resources.files("del_core").joinpath("grammars", GRAMMAR_FILE)
    if packaged.is_file():
        return packaged.read_text(encoding="utf-8")
    return (Path(__file__).resolve().parents[2] / "grammars" / GRAMMAR_FILE).read_text(encoding="utf-8")


@functools.cache
def _parser() -> Lark:
    return parser_tables.load(parser_tables.SMCDEL, transformer=_Builder())


# -- error messages --------------------------------------------------------------------------------

_TOKEN_WORDS: dict[str, str] = {
    "_VARS": "'VARS'", "_LAW": "'LAW'", "_OBS": "'OBS'", "TRUEQ": "'TRUE?'", "VALIDQ": "'VALID?'",
    "WHEREQ": "'WHERE?'", "UPDATEQ": "'UPDATE!'", "TOP": "'Top'", "BOT": "'Bot'", "NOT": "'~'", "AND": "'&'",
    "OR": "'|'",
    "IMPL": "'->'", "IFF": "'iff'", "CON": "'AND'", "DIS": "'OR'", "XOR": "'XOR'", "ONEOF": "'ONEOF'",
    "FORALL": "'Forall'", "EXISTS": "'Exists'", "K": "'K'", "KW": "'Kw'", "KNOWSTHAT": "'knows that'",
    "KNOWSWHETHER": "'knows whether'", "CKNOWTHAT": "'comknow that'", "CKNOWWHETHER": "'comknow whether'",
    "DKNOWTHAT": "'distknow that'", "DKNOWWHETHER": "'distknow whether'", "_COLON": "':'", "_COMMA": "','",
    "LPAR": "'('", "_RPAR": "')'", "LSQB": "'['", "_RSQB": "']'", "LBRACE": "'{'", "_RBRACE": "'}'",
    "LANGLE": "'<'", "_RANGLE": "'>'", "_BANG": "'!'", "_QUEST": "'?'", "INT": "an atom (an integer)",
    "STR": "an agent name", "$END": "end of input",
}
_FORMULA_START = frozenset({"TOP", "BOT", "INT", "NOT", "LPAR", "LSQB", "LANGLE", "CON", "DIS", "XOR", "ONEOF",
                            "K", "KW", "FORALL", "EXISTS", "STR"})
_DESCRIBE = TokenWords(_TOKEN_WORDS, groups=(
    (_FORMULA_START, "a formula"),
    (frozenset({"AND", "OR", "IMPL", "IFF"}), "an operator (& | -> iff)"),
    (frozenset({"TRUEQ", "VALIDQ", "WHEREQ", "UPDATEQ"}), "a query (TRUE? VALID? WHERE? UPDATE!)"),
))


def _translate(error: UnexpectedInput, text: str, path: str) -> SmcdelSyntaxError:
    found = locate(error, text, _DESCRIBE)
    return SmcdelSyntaxError(found.reason, line=found.line, column=found.column, found=found.found,
                             expected=found.expected, snippet=found.snippet, path=path)


def _run(text: str, start: str, path: str) -> Any:
    if not isinstance(text, str):
        raise SmcdelSyntaxError(f"SMCDEL input must be text, not {type(text).__name__}", line=1, column=1,
                                found=type(text).__name__, expected=("text",), path=path)
    try:
        return _parser().parse(text, start=start)
    except UnexpectedInput as exc:
        raise _translate(exc, text, path) from None
    except _TupleMisplaced as exc:
        line, column = exc.pos
        expected = ("a formula",)
        reason = "a list of formulas (f, g, ...) can only follow 'knows whether'"
        raise SmcdelSyntaxError(reason, line=line, column=column, found="a list of formulas", expected=expected,
                                snippet=snippet(text, line, column), path=path) from None
    except LarkError as exc:  # pragma: no cover - any other parser failure is still the user's input
        raise SmcdelSyntaxError(f"cannot parse: {exc}", line=1, column=1, found=text[:1], path=path) from None


# -- public entry points ---------------------------------------------------------------------------


def parse_smcdel_formula(text: str) -> m.Form:
    """Parse one formula in SMCDEL's syntax (no ``VARS``/``OBS`` context, so no atom or agent checks).

    >>> str(parse_smcdel_formula("[ ! (1|2|3) ] alice knows whether 1"))
    '[! ((1 | 2) | 3)] Kw alice 1'
    """
    result = _run(text, "formula", "")
    if isinstance(result, _Tuple):
        line, column = result.pos
        raise SmcdelSyntaxError("a list of formulas (f, g, ...) can only follow 'knows whether'", line=line,
                                column=column, found="a list of formulas", expected=("a formula",),
                                snippet=snippet(text, line, column))
    return result  # type: ignore[no-any-return]


def parse_smcdel(text: str, path: str = "") -> SmcdelFile:
    """Parse the text of an SMCDEL file and check it (``path`` only names it in messages).

    >>> f = parse_smcdel("VARS 1,2 LAW Top OBS alice: 1 bob: 2 VALID? alice knows whether 1")
    >>> f.vocabulary, dict(f.observables), [str(q) for q in f.queries]
    ((1, 2), {'alice': (1,), 'bob': (2,)}, ['VALID? Kw alice 1'])
    """
    raw = _run(text, "start", path)
    return _checked(raw, path)


def load_smcdel(path: str | Path) -> SmcdelFile:
    """Read and parse an SMCDEL file (UTF-8)."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SmcdelFileError(str(path), "", f"not UTF-8 text (byte {exc.start})") from None
    return parse_smcdel(text, str(path))


# -- SMCDEL's sanity checks, with positions ----------------------------------------------------------

_OPERATOR_WORDS: dict[type, str] = {
    m.K: "knows that", m.Kw: "knows whether", m.Ck: "comknow that", m.Ckw: "comknow whether",
    m.Dk: "distknow that", m.Dkw: "distknow whether", m.PubAnnounce: "[! f]", m.PubAnnounceW: "[?! f]",
    m.PubAnnounceDia: "<! f>", m.PubAnnounceWDia: "<?! f>", m.Announce: "[i ! f]", m.AnnounceW: "[i ?! f]",
    m.AnnounceDia: "<i ! f>", m.AnnounceWDia: "<i ?! f>",
}


def _checked(raw: dict[str, Any], path: str) -> SmcdelFile:
    vocabulary: list[int] = []
    for token in raw["vocabulary"]:
        if int(token) not in vocabulary:
            vocabulary.append(int(token))
    known = set(vocabulary)
    shown = "VARS " + ",".join(map(str, vocabulary))

    def check_atoms(form: m.Form, key: str) -> None:
        for atom in m.atoms_in(form):
            if atom.number not in known:
                line, column = atom.pos or (None, None)
                raise SmcdelFileError(path, key, f"atom {atom.number} is not in {shown}", line=line, column=column)
        for node in m.walk(form):
            if isinstance(node, m.Forall | m.Exists):
                for p in node.atoms:
                    if p not in known:
                        line, column = node.pos or (None, None)
                        raise SmcdelFileError(path, key, f"atom {p} is not in {shown}", line=line, column=column)

    law: m.Form = raw["law"]
    for node in m.modal_nodes(law):
        line, column = getattr(node, "pos", None) or (None, None)
        raise SmcdelFileError(path, "LAW", f"the law must be a boolean formula, but it has "
                              f"'{_OPERATOR_WORDS[type(node)]}'", line=line, column=column)
    check_atoms(law, "LAW")

    observables: dict[str, tuple[int, ...]] = {}
    for agent_token, atom_tokens in raw["obs"]:
        agent = str(agent_token)
        if agent in observables:
            raise SmcdelFileError(path, "OBS", f"agent {agent!r} is declared twice", line=agent_token.line,
                                  column=agent_token.column)
        for token in atom_tokens:
            if int(token) not in known:
                raise SmcdelFileError(path, "OBS", f"atom {int(token)} observed by {agent} is not in {shown}",
                                      line=token.line, column=token.column)
        observables[agent] = tuple(int(t) for t in atom_tokens)

    queries: list[Query] = []
    for kind, (line, column), state_tokens, formula in raw["queries"]:
        check_atoms(formula, kind)
        for node in m.walk(formula):
            agents = (node.agent,) if isinstance(node, m.K | m.Kw) else getattr(node, "agents", ())
            for agent in agents:
                if agent not in observables:
                    at_line, at_column = getattr(node, "pos", None) or (None, None)
                    raise SmcdelFileError(path, kind, f"agent {agent!r} is not in OBS (agents: "
                                          f"{', '.join(observables)})", line=at_line, column=at_column)
        state: tuple[int, ...] | None = None
        if kind == "TRUE?":
            for token in state_tokens:
                if int(token) not in known:
                    raise SmcdelFileError(path, kind, f"atom {int(token)} of the state is not in {shown}",
                                          line=token.line, column=token.column)
            state = tuple(int(t) for t in state_tokens)
        queries.append(Query(kind, formula, state, line, column))
    return SmcdelFile(tuple(vocabulary), law, observables, tuple(queries), path)
