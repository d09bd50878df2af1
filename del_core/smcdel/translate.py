"""SMCDEL formulas to epiplan formulas, and SMCDEL files to epiplan's knowledge-structure data.

Atoms: SMCDEL's atom ``n`` (a non-negative integer) is epiplan's atom ``p<n>`` (``1`` is ``p1``,
``0`` is ``p0``; ``007`` is read as 7, as SMCDEL reads it). ``p<n>`` is an ordinary epiplan name, so the
epiplan printer and parser round-trip it; agents keep their names.

Operators (each translation is equivalent to SMCDEL's semantics on S5 knowledge structures):

==============================  =========================================================================
SMCDEL                          epiplan
==============================  =========================================================================
``Top``, ``Bot``, ``~``         ``true``, ``false``, ``~``
``f & g``, ``AND (f, g, h)``    ``f & g``, ``f & g & h`` (left grouped); ``|`` and ``OR`` likewise
``f -> g``, ``f iff g``         ``f -> g``, ``f <-> g``
``XOR (f, g, h)``               ``~(~(f <-> g) <-> h)`` (an odd number hold)
``ONEOF (f, g, h)``             ``(f | g | h) & ~(f & g) & ~(f & h) & ~(g & h)`` (exactly one holds)
``Forall 1 f``, ``Exists 1 f``  ``f[1:=true] & f[1:=false]``, ``... | ...`` (boolean ``f`` only)
``i knows that f``, ``K i f``   ``K[i] f``; ``knows whether`` / ``Kw`` is ``Kw[i] f``
``i knows whether (f, g)``      ``Kw[i] f & Kw[i] g``
``i,j comknow that f``          ``C[i,j] f``; ``comknow whether`` is ``C[i,j] f | C[i,j] ~f``
``i,j distknow that f``         ``D[i,j] f``; ``distknow whether`` is ``D[i,j] f | D[i,j] ~f``
``[! f] g``, ``<! f> g``        ``[!f] g``, ``<!f> g``
``[?! f] g``                    ``(f -> [!f] g) & (~f -> [!~f] g)``; ``<?! f> g`` with ``<!..>``
``[i,j ! f] g``                 ``[A:yes] g``, A the semi-private announcement of f to i and j
``[i,j ?! f] g``                ``[A] g``; ``<i,j ! f> g`` is ``<A:yes> g``, ``<i,j ?! f> g`` is ``<A> g``
==============================  =========================================================================

A group announcement is SMCDEL's ``announce``: a fresh atom equal to f that only the group observes;
:func:`del_core.explicit.actions.semi_private_announcement` is the same update (the group tells ``yes`` from
``no``; the others know that it learnt whether f). Each distinct (group, f) gets one action,
``smcdel_announce_1``, ``smcdel_announce_2``..., collected in :attr:`Translator.actions`.

Boolean quantifiers are expanded by substitution, which is what SMCDEL's explicit semantics does and
what its BDD quantification means for a boolean operand; SMCDEL's symbolic checker quantifies the BDD
of a modal operand, which no epiplan formula expresses, so a modality under ``Forall``/``Exists`` is
refused (:class:`UnsupportedSmcdelError`).

Every walk is iterative, so formulas of any depth translate.

>>> from del_core.smcdel.parsing import parse_smcdel_formula
>>> str(to_epiplan(parse_smcdel_formula("alice knows that (2 & 3) & ~ alice knows whether 1")))
'K[alice] (p2 & p3) & ~Kw[alice] p1'
>>> str(to_epiplan(parse_smcdel_formula("[?! 1] (a,b) comknow whether 2")))
'(p1 -> [!p1] (C[a,b] p2 | C[a,b] ~p2)) & (~p1 -> [!~p1] (C[a,b] p2 | C[a,b] ~p2))'
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from del_core.errors import EpiplanError
from del_core.explicit.actions import semi_private_announcement
from del_core.language import syntax as s
from del_core.smcdel import syntax as m

if TYPE_CHECKING:
    from del_core.smcdel.parsing import Query, QueryKind, SmcdelFile

__all__ = [
    "ATOM_PREFIX", "atom_name", "atom_of", "atom_number", "Translator", "to_epiplan", "EpiplanQuery",
    "EpiplanStructure", "translate_file", "UnsupportedSmcdelError",
]

ATOM_PREFIX = "p"
_ATOM_NAME = re.compile(r"p([0-9]+)\Z")


class UnsupportedSmcdelError(EpiplanError, ValueError):
    """An SMCDEL construct that has no equivalent epiplan formula (a modality under a quantifier)."""


def atom_name(number: int) -> str:
    """The epiplan name of SMCDEL's atom ``number``: ``p<number>``.

    >>> atom_name(3), atom_number("p3")
    ('p3', 3)
    """
    return f"{ATOM_PREFIX}{int(number)}"


def atom_of(number: int) -> s.Atom:
    """The epiplan atom of SMCDEL's atom ``number``."""
    return s.Atom(atom_name(number))


def atom_number(atom: s.Atom | str) -> int:
    """SMCDEL's number of an epiplan atom ``p<n>`` (raises ``ValueError`` for any other atom)."""
    name = atom if isinstance(atom, str) else (atom.name if not atom.args else str(atom))
    match = _ATOM_NAME.match(name)
    if match is None:
        raise ValueError(f"{name!r} is not the epiplan name of an SMCDEL atom (p<n>)")
    return int(match.group(1))


def _whether(op: type[s.GroupOperator], group: tuple[str, ...], f: s.Formula) -> s.Formula:
    return s.Or(op(group, f), op(group, s.Not(f)))


def _xor(fs: tuple[s.Formula, ...]) -> s.Formula:
    if not fs:
        return s.BOTTOM
    acc = fs[0]
    for f in fs[1:]:
        acc = s.Not(s.Iff(acc, f))
    return acc


def _one_of(fs: tuple[s.Formula, ...]) -> s.Formula:
    exclusions = [s.Not(s.And(fs[i], fs[j])) for i in range(len(fs)) for j in range(i + 1, len(fs))]
    return s.conjunction([s.disjunction(list(fs)), *exclusions])


def _quantified(atoms: tuple[int, ...], f: s.Formula, universal: bool) -> s.Formula:
    join = s.And if universal else s.Or
    for p in atoms:  # SMCDEL: foldl singleForall f ps
        atom = atom_of(p)
        f = join(s.substitute(f, {atom: s.TOP}), s.substitute(f, {atom: s.BOTTOM}))
    return f


class Translator:
    """Translates SMCDEL formulas, collecting one action model per distinct group announcement.

    >>> from del_core.smcdel.parsing import parse_smcdel_formula
    >>> t = Translator()
    >>> str(t.formula(parse_smcdel_formula("[alice ! 1] alice knows that 1")))
    '[smcdel_announce_1:yes] K[alice] p1'
    >>> list(t.actions)
    ['smcdel_announce_1']
    """

    def __init__(self) -> None:
        self.actions: dict[str, Any] = {}  # name -> del_core ActionModel
        self._names: dict[tuple[tuple[str, ...], s.Formula], str] = {}

    def _action(self, group: tuple[str, ...], announced: s.Formula) -> str:
        key = (group, announced)
        name = self._names.get(key)
        if name is None:
            name = f"smcdel_announce_{len(self._names) + 1}"
            self._names[key] = name
            self.actions[name] = semi_private_announcement(announced, group, name=name)
        return name

    def formula(self, form: m.Form) -> s.Formula:
        """The epiplan formula of an SMCDEL formula (children first, with an explicit stack)."""
        done: dict[int, s.Formula] = {}
        stack: list[tuple[m.Form, bool]] = [(form, False)]
        while stack:
            node, expanded = stack.pop()
            if id(node) in done:
                continue
            if not expanded:
                stack.append((node, True))
                stack.extend((c, False) for c in reversed(node.children()) if id(c) not in done)
                continue
            done[id(node)] = self._node(node, tuple(done[id(c)] for c in node.children()))
        return s.share(done[id(form)])

    def _node(self, node: m.Form, kids: tuple[s.Formula, ...]) -> s.Formula:
        match node:
            case m.Top():
                return s.TOP
            case m.Bot():
                return s.BOTTOM
            case m.Prp(number=n):
                return atom_of(n)
            case m.Neg():
                return s.Not(kids[0])
            case m.Conj():
                return s.conjunction(list(kids))
            case m.Disj():
                return s.disjunction(list(kids))
            case m.Xor():
                return _xor(kids)
            case m.OneOf():
                return _one_of(kids)
            case m.Impl():
                return s.Implies(kids[0], kids[1])
            case m.Equi():
                return s.Iff(kids[0], kids[1])
            case m.Forall(atoms=ps) | m.Exists(atoms=ps):
                modal = m.modal_nodes(node.children()[0])
                if modal:
                    where = getattr(modal[0], "pos", None)
                    at = f" (line {where[0]}, column {where[1]})" if where else ""
                    raise UnsupportedSmcdelError(
                        f"{type(node).__name__} over a formula with modalities{at} is not supported: SMCDEL "
                        "quantifies the formula's BDD there, which no epiplan formula expresses")
                return _quantified(ps, kids[0], isinstance(node, m.Forall))
            case m.K(agent=i):
                return s.Knows(i, kids[0])
            case m.Kw(agent=i):
                return s.KnowsWhether(i, kids[0])
            case m.Ck(agents=group):
                return s.Common(group, kids[0])
            case m.Ckw(agents=group):
                return _whether(s.Common, group, kids[0])
            case m.Dk(agents=group):
                return s.Distributed(group, kids[0])
            case m.Dkw(agents=group):
                return _whether(s.Distributed, group, kids[0])
            case m.PubAnnounce():
                return s.Announce(kids[0], kids[1])
            case m.PubAnnounceDia():
                return s.AnnounceDual(kids[0], kids[1])
            case m.PubAnnounceW():
                f, g = kids
                return s.And(s.Implies(f, s.Announce(f, g)), s.Implies(s.Not(f), s.Announce(s.Not(f), g)))
            case m.PubAnnounceWDia():
                f, g = kids
                return s.And(s.Implies(f, s.AnnounceDual(f, g)),
                             s.Implies(s.Not(f), s.AnnounceDual(s.Not(f), g)))
            case m.Announce(agents=group):
                return s.ActionBox(self._action(group, kids[0]), "yes", kids[1])
            case m.AnnounceW(agents=group):
                return s.ActionBox(self._action(group, kids[0]), None, kids[1])
            case m.AnnounceDia(agents=group):
                return s.ActionDiamond(self._action(group, kids[0]), "yes", kids[1])
            case m.AnnounceWDia(agents=group):
                return s.ActionDiamond(self._action(group, kids[0]), None, kids[1])
        raise TypeError(f"cannot translate {type(node).__name__}")  # pragma: no cover


def to_epiplan(form: m.Form) -> s.Formula:
    """The epiplan formula of an SMCDEL formula without group announcements (use :class:`Translator`
    when there are: they need action models)."""
    translator = Translator()
    result = translator.formula(form)
    if translator.actions:
        raise UnsupportedSmcdelError("this formula has group announcements [i ! f]: translate it with a "
                                     "Translator, whose .actions holds their action models")
    return result


@dataclass(frozen=True)
class EpiplanQuery:
    """A query in epiplan's terms; ``source`` is the SMCDEL query it came from."""

    kind: QueryKind
    formula: s.Formula
    state: frozenset[str] | None
    source: Query


@dataclass(frozen=True)
class EpiplanStructure:
    """An SMCDEL file in epiplan's terms: what :class:`del_core.symbolic.KnowledgeStructure` takes
    (``vocabulary``, ``law``, ``observables``), the queries, and the action models of the group
    announcements the queries use."""

    vocabulary: list[str]
    law: s.Formula
    observables: dict[str, list[str]]
    queries: list[EpiplanQuery] = field(default_factory=list)
    actions: Mapping[str, Any] = field(default_factory=dict)


def _state(atoms: Iterable[int]) -> frozenset[str]:
    return frozenset(atom_name(n) for n in atoms)


def translate_file(parsed: SmcdelFile) -> EpiplanStructure:
    """The whole file in epiplan's terms.

    >>> from del_core.smcdel.parsing import parse_smcdel
    >>> e = translate_file(parse_smcdel("VARS 1,2 LAW ~(1 & 2) OBS a: 1 TRUE? {1} a knows that ~2"))
    >>> e.vocabulary, str(e.law), e.observables, str(e.queries[0].formula), sorted(e.queries[0].state)
    (['p1', 'p2'], '~(p1 & p2)', {'a': ['p1']}, 'K[a] ~p2', ['p1'])
    """
    translator = Translator()
    law = translator.formula(parsed.law)
    queries = [EpiplanQuery(q.kind, translator.formula(q.formula), _state(q.state) if q.state is not None else None,
                            q) for q in parsed.queries]
    return EpiplanStructure(
        vocabulary=[atom_name(n) for n in parsed.vocabulary],
        law=law,
        observables={agent: [atom_name(n) for n in atoms] for agent, atoms in parsed.observables.items()},
        queries=queries,
        actions=dict(translator.actions),
    )
