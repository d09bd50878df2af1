"""The formulas of SMCDEL's input format, as SMCDEL's own parser builds them, and SMCDEL's printer.

The node classes mirror the constructors of SMCDEL's ``Form`` type (``Top``, ``Bot``, ``PrpF``,
``Neg``, ``Conj``, ``Disj``, ``Xor``, ``Impl``, ``Equi``, ``Forall``, ``Exists``, ``K``, ``Kw``,
``Ck``, ``Ckw``, ``Dk``, ``Dkw``, ``PubAnnounce``, ``PubAnnounceW``, ``Announce``, ``AnnounceW``) so that
:func:`pp_form` prints a query the way the ``smcdel`` program does. Four diamond nodes
(``<! f> g``, ``<?! f> g`` and their group forms) and :class:`OneOf` keep what SMCDEL's parser expands
(``<! f> g`` is ``~[! f] ~g`` there; ``ONEOF`` is a conjunction of exclusions): :func:`pp_form` prints
the expansion, and the translation to epiplan (:mod:`del_core.smcdel.translate`) gets a smaller,
equivalent formula.

Nodes are immutable and hashable (:class:`del_core.language.nodes.Node`, the base of :mod:`del_core.language.syntax`'s
nodes too), and printing walks with an explicit stack, so depth is unbounded.

>>> f = Conj((K("alice", Prp(1)), Neg(Kw("bob", Prp(2)))))
>>> pp_form(f)
'(K alice 1 & ~Kw bob 2)'
>>> f == Conj((K("alice", Prp(1)), Neg(Kw("bob", Prp(2)))))
True
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from del_core.language.nodes import Node

__all__ = [
    "Form", "Top", "Bot", "Prp", "Neg", "Conj", "Disj", "Xor", "OneOf", "Impl", "Equi", "Forall", "Exists",
    "K", "Kw", "Ck", "Ckw", "Dk", "Dkw", "PubAnnounce", "PubAnnounceW", "PubAnnounceDia", "PubAnnounceWDia",
    "Announce", "AnnounceW", "AnnounceDia", "AnnounceWDia", "MODAL", "pp_form", "walk", "atoms_in", "agents_in",
    "modal_nodes",
]

Pos = tuple[int, int]  # (line, column), both 1-based


class Form(Node):
    """Base of SMCDEL formula nodes (hashing and equality at any depth: :class:`~del_core.language.nodes.Node`)."""

    __slots__ = ()

    def children(self) -> tuple[Form, ...]:
        """The direct sub-formulas, left to right."""
        return ()

    def __str__(self) -> str:
        return pp_form(self)

    def __repr__(self) -> str:
        return f"{type(self).__name__}<{pp_form(self)}>"


# The `pos` fields say where the node's first token stood in the file (for error messages); they are
# not part of equality or hashing.

@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Top(Form):
    """``Top``: true."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Bot(Form):
    """``Bot``: false."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Prp(Form):
    """An atom: SMCDEL's atoms are non-negative integers."""

    number: int
    pos: Pos | None = field(default=None, compare=False)

    def _label(self) -> tuple[Any, ...]:
        return (self.number,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Neg(Form):
    """``~ f``."""

    operand: Form

    def children(self) -> tuple[Form, ...]:
        return (self.operand,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Many(Form):
    operands: tuple[Form, ...]

    def children(self) -> tuple[Form, ...]:
        return self.operands


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Conj(_Many):
    """``f & g`` (two operands) or ``AND (f, g, ...)``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Disj(_Many):
    """``f | g`` or ``OR (f, g, ...)``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Xor(_Many):
    """``XOR (f, g, ...)``: an odd number of the operands hold."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class OneOf(_Many):
    """``ONEOF (f, g, ...)``: exactly one operand holds. SMCDEL's parser expands it into
    ``Conj [Disj fs, Conj [~(fi & fj) | fi, fj distinct entries]]``, which is how it prints."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Two(Form):
    left: Form
    right: Form

    def children(self) -> tuple[Form, ...]:
        return (self.left, self.right)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Impl(_Two):
    """``f -> g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Equi(_Two):
    """``f iff g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Quantifier(Form):
    atoms: tuple[int, ...]
    operand: Form
    pos: Pos | None = field(default=None, compare=False)

    def children(self) -> tuple[Form, ...]:
        return (self.operand,)

    def _label(self) -> tuple[Any, ...]:
        return (self.atoms,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Forall(_Quantifier):
    """``Forall 1,2 f``: boolean quantification (f for every value of the atoms)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Exists(_Quantifier):
    """``Exists 1,2 f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Agent(Form):
    agent: str
    operand: Form
    pos: Pos | None = field(default=None, compare=False)

    def children(self) -> tuple[Form, ...]:
        return (self.operand,)

    def _label(self) -> tuple[Any, ...]:
        return (self.agent,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class K(_Agent):
    """``alice knows that f`` or ``K alice f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Kw(_Agent):
    """``alice knows whether f`` or ``Kw alice f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Group(Form):
    agents: tuple[str, ...]
    operand: Form
    pos: Pos | None = field(default=None, compare=False)

    def children(self) -> tuple[Form, ...]:
        return (self.operand,)

    def _label(self) -> tuple[Any, ...]:
        return (self.agents,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Ck(_Group):
    """``alice,bob comknow that f``: common knowledge."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Ckw(_Group):
    """``alice,bob comknow whether f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Dk(_Group):
    """``alice,bob distknow that f``: distributed knowledge."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Dkw(_Group):
    """``alice,bob distknow whether f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Public(Form):
    announced: Form
    operand: Form
    pos: Pos | None = field(default=None, compare=False)

    def children(self) -> tuple[Form, ...]:
        return (self.announced, self.operand)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class PubAnnounce(_Public):
    """``[! f] g``: after the public announcement of f, g."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class PubAnnounceW(_Public):
    """``[?! f] g``: after announcing whether f, g."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class PubAnnounceDia(_Public):
    """``<! f> g``: f, and after announcing it, g (SMCDEL: ``~[! f] ~g``)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class PubAnnounceWDia(_Public):
    """``<?! f> g`` (SMCDEL: ``~[?! f] ~g``)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class _Private(Form):
    agents: tuple[str, ...]
    announced: Form
    operand: Form
    pos: Pos | None = field(default=None, compare=False)

    def children(self) -> tuple[Form, ...]:
        return (self.announced, self.operand)

    def _label(self) -> tuple[Any, ...]:
        return (self.agents,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Announce(_Private):
    """``[alice,bob ! f] g``: after the group learns f (the others learn that it learnt whether f), g."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class AnnounceW(_Private):
    """``[alice,bob ?! f] g``: after the group learns whether f, g."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class AnnounceDia(_Private):
    """``<alice,bob ! f> g`` (SMCDEL: ``~[alice, bob ! f]~g``)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class AnnounceWDia(_Private):
    """``<alice,bob ?! f> g``."""


MODAL: tuple[type, ...] = (_Agent, _Group, _Public, _Private)


# -- traversals ------------------------------------------------------------------------------------


def walk(form: Form) -> Iterator[Form]:
    """Every distinct sub-formula once, parents before children, iteratively."""
    seen: set[int] = set()
    stack = [form]
    while stack:
        node = stack.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        yield node
        stack.extend(reversed(node.children()))


def atoms_in(form: Form) -> list[Prp]:
    """The atom nodes of a formula (first occurrences, left to right), quantified atoms not included."""
    return [n for n in walk(form) if isinstance(n, Prp)]


def agents_in(form: Form) -> set[str]:
    """The agents a formula names."""
    found: set[str] = set()
    for node in walk(form):
        if isinstance(node, _Agent):
            found.add(node.agent)
        elif isinstance(node, _Group | _Private):
            found.update(node.agents)
    return found


def modal_nodes(form: Form) -> list[Form]:
    """The epistemic and dynamic nodes of a formula, outermost first."""
    return [n for n in walk(form) if isinstance(n, MODAL)]


# -- SMCDEL's printer (ppForm) ----------------------------------------------------------------------


def _show_string(text: str) -> str:
    """Haskell's ``show`` of a String: quoted, with quotes and backslashes escaped (SMCDEL's ``showSet``
    shows agent names and, inside ``XOR{...}``, whole printed sub-formulas this way)."""
    out = ['"']
    for c in text:
        if c in '"\\':
            out.append("\\" + c)
        elif " " <= c <= "~":
            out.append(c)
        else:  # not reachable from parsed files (their text is ASCII), kept for completeness
            out.append(f"\\{ord(c)}")
    out.append('"')
    return "".join(out)


class _Open:
    """Printer marker: start collecting a piece that is then shown as a Haskell string."""


class _Close:
    """Printer marker: end the piece started by the matching :class:`_Open`."""


_OPEN, _CLOSE = _Open(), _Close()
_Piece = str | Form | _Open | _Close


def pp_form(form: Form) -> str:
    r"""The formula as SMCDEL's ``ppForm`` prints it (``smcdel`` echoes every query with it).

    ``Top`` is ``T``, ``Bot`` is ``F``, every conjunction, disjunction and implication is bracketed,
    ``iff`` is ``=``, agent lists and the operands of ``XOR`` are shown as Haskell strings (SMCDEL's
    ``showSet``), and what SMCDEL's parser expands (diamonds, ``ONEOF``) is printed expanded.

    >>> pp_form(Conj((Prp(1), Prp(2)))), pp_form(Equi(Top(), Impl(Prp(1), Bot())))
    ('(1 & 2)', 'T=(1->F)')
    >>> pp_form(PubAnnounceDia(Prp(1), Ck(("a", "b"), Prp(2))))
    '~[! 1] ~Ck "a","b" 2'
    >>> print(pp_form(Xor((Prp(1), Ck(("a",), Prp(2))))))
    XOR{"1","Ck \"a\" 2"}
    """
    buffers: list[list[str]] = [[]]  # an XOR operand is printed into its own buffer, then shown
    stack: list[_Piece] = [form]
    while stack:
        item = stack.pop()
        if isinstance(item, str):
            buffers[-1].append(item)
        elif isinstance(item, _Open):
            buffers.append([])
        elif isinstance(item, _Close):
            shown = _show_string("".join(buffers.pop()))
            buffers[-1].append(shown)
        else:
            stack.extend(reversed(_pieces(item)))
    return "".join(buffers[0])


def _joined(parts: tuple[Form, ...], sep: str) -> list[_Piece]:
    pieces: list[_Piece] = []
    for i, part in enumerate(parts):
        if i:
            pieces.append(sep)
        pieces.append(part)
    return pieces


def _one_of_expansion(fs: tuple[Form, ...]) -> Form:
    # SMCDEL: oneOf fs = Conj [ Disj fs, Conj [ Neg (Conj [f1, f2]) | f1 <- fs, f2 <- fs \\ [f1] ] ]
    pairs: list[Form] = []
    for f1 in fs:
        rest = list(fs)
        rest.remove(f1)  # Haskell's (\\) drops the first equal element
        pairs.extend(Neg(Conj((f1, f2))) for f2 in rest)
    return Conj((Disj(fs), Conj(tuple(pairs))))


def _pieces(node: Form) -> list[_Piece]:
    match node:
        case Top():
            return ["T"]
        case Bot():
            return ["F"]
        case Prp(number=n):
            return [str(n)]
        case Neg(operand=f):
            return ["~", f]
        case OneOf(operands=fs):
            return [_one_of_expansion(fs)]
        case Conj(operands=fs):
            return ["(", *_joined(fs, " & "), ")"]
        case Disj(operands=fs):
            return ["(", *_joined(fs, " | "), ")"]
        case Xor(operands=fs):
            shown: list[_Piece] = ["XOR{"]
            for i, f in enumerate(fs):
                shown.extend([",", _OPEN, f, _CLOSE] if i else [_OPEN, f, _CLOSE])
            return [*shown, "}"]
        case Impl(left=f, right=g):
            return ["(", f, "->", g, ")"]
        case Equi(left=f, right=g):
            return [f, "=", g]
        case Forall(atoms=ps, operand=f):
            return ["Forall {" + ",".join(f"P {p}" for p in ps) + "}: ", f]
        case Exists(atoms=ps, operand=f):
            return ["Exists {" + ",".join(f"P {p}" for p in ps) + "}: ", f]
        case K(agent=i, operand=f):
            return [f"K {i} ", f]
        case Kw(agent=i, operand=f):
            return [f"Kw {i} ", f]
        case Ck(agents=ags, operand=f):
            return ["Ck " + ",".join(map(_show_string, ags)) + " ", f]
        case Ckw(agents=ags, operand=f):
            return ["Ckw " + ",".join(map(_show_string, ags)) + " ", f]
        case Dk(agents=ags, operand=f):
            return ["Dk " + ",".join(map(_show_string, ags)) + " ", f]
        case Dkw(agents=ags, operand=f):
            return ["Dkw " + ",".join(map(_show_string, ags)) + " ", f]
        case PubAnnounce(announced=f, operand=g):
            return ["[! ", f, "] ", g]
        case PubAnnounceW(announced=f, operand=g):
            return ["[?! ", f, "] ", g]
        case PubAnnounceDia(announced=f, operand=g):
            return ["~[! ", f, "] ~", g]
        case PubAnnounceWDia(announced=f, operand=g):
            return ["~[?! ", f, "] ~", g]
        case Announce(agents=ags, announced=f, operand=g):
            return ["[" + ", ".join(ags) + " ! ", f, "]", g]
        case AnnounceW(agents=ags, announced=f, operand=g):
            return ["[" + ", ".join(ags) + " ?! ", f, "]", g]
        case AnnounceDia(agents=ags, announced=f, operand=g):
            return ["~[" + ", ".join(ags) + " ! ", f, "]~", g]
        case AnnounceWDia(agents=ags, announced=f, operand=g):
            return ["~[" + ", ".join(ags) + " ?! ", f, "]~", g]
    raise TypeError(f"cannot print {type(node).__name__}")  # pragma: no cover - every node is handled
