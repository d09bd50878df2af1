"""The abstract syntax of epistemic formulas: immutable, hashable, structurally equal nodes.

Nodes are frozen slotted dataclasses with tuple-valued fields. Each node computes its hash once, at
construction, from its children's stored hashes, and equality and printing walk iteratively, so a
formula 100,000 levels deep is as safe as a small one. Constructors never simplify: what you build is
what you get. Syntax knows nothing about models.

>>> p, q = Atom("p"), Atom("q")
>>> f = Knows("a", p & ~q)
>>> f == Knows("a", And(p, Not(q))), hash(f) == hash(Knows("a", And(p, Not(q))))
(True, True)
>>> sorted(agents_of(f)), size(f), modal_depth(f)
(['a'], 5, 1)
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, TypeVar

from del_core.errors import InvalidFormulaError
from del_core.language.nodes import Node

__all__ = [
    "Formula",
    "Top",
    "Bottom",
    "Atom",
    "Not",
    "And",
    "Or",
    "Implies",
    "Iff",
    "Knows",
    "Believes",
    "Possible",
    "BelievesPossible",
    "ConditionalBelief",
    "SafeBelief",
    "Upgrade",
    "KnowsWhether",
    "knowledge_as_belief",
    "Everybody",
    "Common",
    "Distributed",
    "CommonBelief",
    "Announce",
    "AnnounceDual",
    "ActionBox",
    "ActionDiamond",
    "AgentOperator",
    "GroupOperator",
    "BinaryOperator",
    "TOP",
    "BOTTOM",
    "conjunction",
    "disjunction",
    "walk",
    "fold",
    "subformulas",
    "atoms_of",
    "agents_of",
    "actions_of",
    "size",
    "modal_depth",
    "substitute",
    "share",
]

Arg = str | int
T = TypeVar("T")

_IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_OPERATOR_FORM = re.compile(r"[KB]_[A-Za-z_]")
KEYWORDS = frozenset({"true", "false", "not", "and", "or"})


def _check_name(name: object, what: str) -> None:
    if not isinstance(name, str) or not _IDENTIFIER.match(name):
        raise InvalidFormulaError(f"{what} must be an identifier [A-Za-z_][A-Za-z0-9_]*, got {name!r}")


def is_operator_form(name: str) -> bool:
    """Whether a name is read as the operator ``K_agent`` or ``B_agent``."""
    return bool(_OPERATOR_FORM.match(name))


def _check_atom(name: object, args: object) -> None:
    _check_name(name, "an atom name")
    assert isinstance(name, str)
    if name in KEYWORDS or _OPERATOR_FORM.match(name):
        raise InvalidFormulaError(f"{name!r} is an operator word and cannot name an atom")
    if not isinstance(args, tuple):
        raise InvalidFormulaError(f"atom arguments must be a tuple, got {type(args).__name__}")
    for arg in args:
        if isinstance(arg, bool) or not isinstance(arg, int | str):
            raise InvalidFormulaError(f"atom argument {arg!r} must be an identifier or an integer")
        if isinstance(arg, str):
            _check_name(arg, "an atom argument")


class Formula(Node):
    """Base of every formula node (hashing and equality at any depth: :class:`~del_core.language.nodes.Node`).

    Python operators build formulas: ``f & g``, ``f | g``, ``~f``, ``f >> g`` (implication).
    """

    __slots__ = ()

    # -- structure ------------------------------------------------------------------------------
    def children(self) -> tuple[Formula, ...]:
        """The direct sub-formulas, left to right."""
        return ()

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        """A node like this one with other direct sub-formulas (same order as :meth:`children`)."""
        if children:
            raise ValueError(f"{type(self).__name__} has no sub-formulas")
        return self

    def _validate(self) -> None:
        """Reject data the language cannot write (bad names); never simplifies."""
        for child in self.children():
            if not isinstance(child, Formula):
                raise InvalidFormulaError(f"{type(self).__name__} needs formulas, got {type(child).__name__}")

    def __post_init__(self) -> None:
        if type(self) in _BASES:
            raise TypeError(f"{type(self).__name__} is a base class; build one of its subclasses")
        self._validate()
        self._seal()

    # -- value semantics (hash and equality: Node's) --------------------------------------------
    def __reduce__(self) -> tuple[Any, ...]:
        # Pickle and copy as a flat table of the distinct nodes, children first: safe at any depth.
        if not self.children():  # a leaf (an atom, mostly): its one-row table without the walk
            return (_rebuild, (((type(self), self._label(), ()),),))
        nodes = list(walk(self))
        index = {node: i for i, node in enumerate(nodes)}
        table = tuple((type(n), n._label(), tuple(index[c] for c in n.children())) for n in nodes)
        return (_rebuild, (table,))

    @classmethod
    def _from_parts(cls, label: tuple[Any, ...], children: tuple[Formula, ...]) -> Formula:
        """The node with this label and these children (the inverse of ``_label`` and ``children``)."""
        return cls(*label, *children)

    # -- text: the notations live in del_core.language.printing, which imports this module ---------------
    def __str__(self) -> str:
        from del_core.language.printing import to_text  # printing dispatches on these classes: it sits above syntax

        return to_text(self)

    def to_latex(self) -> str:
        r"""The formula in LaTeX math (see :func:`del_core.language.printing.to_latex`).

        >>> Knows("a", Atom("p") >> Bottom()).to_latex()
        'K_{a} (p \\rightarrow \\bot)'
        """
        from del_core.language.printing import to_latex  # printing dispatches on these classes: it sits above syntax

        return to_latex(self)

    def _repr_latex_(self) -> str:
        """The LaTeX picture of the formula, for Jupyter."""
        return f"${self.to_latex()}$"

    def __repr__(self) -> str:
        return f"{type(self).__name__}<{self}>"

    # -- operator sugar -------------------------------------------------------------------------
    def __and__(self, other: Formula) -> And:
        return And(self, other)

    def __or__(self, other: Formula) -> Or:
        return Or(self, other)

    def __invert__(self) -> Not:
        return Not(self)

    def __rshift__(self, other: Formula) -> Implies:
        return Implies(self, other)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Top(Formula):
    """The constant ``true``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Bottom(Formula):
    """The constant ``false``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Atom(Formula):
    """A ground atom: a proposition ``p`` or a predicate ``status(ugv1, exploring)``.

    >>> str(Atom("track", ("ugv2", 2)))
    'track(ugv2, 2)'
    """

    name: str
    args: tuple[Arg, ...] = field(default=())

    def _validate(self) -> None:
        _check_atom(self.name, self.args)

    def _label(self) -> tuple[Any, ...]:
        return (self.name, self.args)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Not(Formula):
    """Negation ``~f``."""

    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        (operand,) = children
        return Not(operand)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class BinaryOperator(Formula):
    """Base of the binary connectives (``left``, ``right``)."""

    left: Formula
    right: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.left, self.right)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        left, right = children
        return type(self)(left, right)  # type: ignore[call-arg]


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class And(BinaryOperator):
    """Conjunction ``f & g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Or(BinaryOperator):
    """Disjunction ``f | g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Implies(BinaryOperator):
    """Implication ``f -> g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Iff(BinaryOperator):
    """Equivalence ``f <-> g``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class AgentOperator(Formula):
    """Base of the one-agent modalities (``agent``, ``operand``)."""

    agent: str
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        (operand,) = children
        return type(self)(self.agent, operand)  # type: ignore[call-arg]

    def _validate(self) -> None:
        _check_name(self.agent, "an agent name")
        Formula._validate(self)

    def _label(self) -> tuple[Any, ...]:
        return (self.agent,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Knows(AgentOperator):
    """``K[a] f``: f holds in every world agent a considers possible."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Believes(AgentOperator):
    """``B[a] f``: f holds in the most plausible worlds agent a considers possible."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class ConditionalBelief(AgentOperator):
    """``B[a]{c} f``: f holds in the most plausible worlds among those agent a considers possible where c
    holds (vacuously true when there is none); ``B[a] f`` is ``B[a]{true} f``.

    >>> str(ConditionalBelief("a", Atom("p"), Atom("q")))
    'B[a]{q} p'
    """

    condition: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.condition, self.operand)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        condition, operand = children
        return ConditionalBelief(self.agent, operand, condition)

    @classmethod
    def _from_parts(cls, label: tuple[Any, ...], children: tuple[Formula, ...]) -> Formula:
        (agent,), (condition, operand) = label, children
        return cls(agent, operand, condition)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class SafeBelief(AgentOperator):
    """``SB[a] f``: f holds in every world agent a considers possible and ranks at least as plausible
    as the actual one (Baltag and Smets' safe belief, the Box of the plausibility order)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Possible(AgentOperator):
    """``M[a] f``, the dual of knowledge: ``~K[a] ~f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class BelievesPossible(AgentOperator):
    """``Bd[a] f``, the dual of belief: ``~B[a] ~f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class KnowsWhether(AgentOperator):
    """``Kw[a] f``: ``K[a] f | K[a] ~f``."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class GroupOperator(Formula):
    """Base of the group modalities (``group``: a tuple of agents as written, ``operand``)."""

    group: tuple[str, ...]
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        (operand,) = children
        return type(self)(self.group, operand)  # type: ignore[call-arg]

    def _validate(self) -> None:
        if not isinstance(self.group, tuple) or not self.group:
            raise InvalidFormulaError(f"a group must be a non-empty tuple of agents, got {self.group!r}")
        for agent in self.group:
            _check_name(agent, "an agent name")
        Formula._validate(self)

    def _label(self) -> tuple[Any, ...]:
        return (self.group,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Everybody(GroupOperator):
    """``E[a,b] f``: every agent of the group knows f."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Common(GroupOperator):
    """``C[a,b] f``: f is common knowledge in the group."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Distributed(GroupOperator):
    """``D[a,b] f``: f is distributed knowledge (intersection of the group's relations)."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class CommonBelief(GroupOperator):
    """``CB[a,b] f``: f is common belief in the group."""


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Announce(Formula):
    """``[!announced] operand``: after every truthful public announcement of ``announced``, operand."""

    announced: Formula
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.announced, self.operand)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        announced, operand = children
        return Announce(announced, operand)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class Upgrade(Formula):
    """``[^^psi] f`` (``kind="radical"``, Unicode ``[⇑psi]``) or ``[^psi] f`` (``"conservative"``,
    ``[↑psi]``): f holds after every agent's plausibility is upgraded with psi (see
    :mod:`del_core.explicit.upgrades`); knowledge is unchanged and an upgrade can always happen.

    >>> str(Upgrade("radical", Atom("p"), Believes("a", Atom("p"))))
    '[^^p] B[a] p'
    """

    kind: str
    upgrade: Formula
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.upgrade, self.operand)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        upgrade, operand = children
        return Upgrade(self.kind, upgrade, operand)

    def _validate(self) -> None:
        if self.kind not in ("radical", "conservative"):
            raise InvalidFormulaError(f"an upgrade is 'radical' or 'conservative', got {self.kind!r}")
        Formula._validate(self)

    def _label(self) -> tuple[Any, ...]:
        return (self.kind,)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class AnnounceDual(Formula):
    """``<!announced> operand``: announced is true and, after announcing it, operand."""

    announced: Formula
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.announced, self.operand)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        announced, operand = children
        return AnnounceDual(announced, operand)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class ActionBox(Formula):
    """``[act] f`` or ``[act:e] f``: after every execution of the named action (event), f."""

    action: str
    event: str | None
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        (operand,) = children
        return ActionBox(self.action, self.event, operand)

    def _validate(self) -> None:
        _check_name(self.action, "an action name")
        if self.event is not None:
            _check_name(self.event, "an event name")
        Formula._validate(self)

    def _label(self) -> tuple[Any, ...]:
        return (self.action, self.event)


@dataclass(frozen=True, slots=True, eq=False, repr=False)
class ActionDiamond(Formula):
    """``<act> f`` or ``<act:e> f``: some execution of the named action (event) is possible and then f."""

    action: str
    event: str | None
    operand: Formula

    def children(self) -> tuple[Formula, ...]:
        return (self.operand,)

    def with_children(self, children: tuple[Formula, ...]) -> Formula:
        (operand,) = children
        return ActionDiamond(self.action, self.event, operand)

    def _validate(self) -> None:
        _check_name(self.action, "an action name")
        if self.event is not None:
            _check_name(self.event, "an event name")
        Formula._validate(self)

    def _label(self) -> tuple[Any, ...]:
        return (self.action, self.event)


_BASES = (BinaryOperator, AgentOperator, GroupOperator)
TOP = Top()
BOTTOM = Bottom()


def _rebuild(table: tuple[tuple[type[Formula], tuple[Any, ...], tuple[int, ...]], ...]) -> Formula:
    """The formula of a ``Formula.__reduce__`` table (the root is the last row)."""
    built: list[Formula] = []
    for kind, label, children in table:
        built.append(kind._from_parts(label, tuple(built[i] for i in children)))
    return built[-1]


def conjunction(formulas: list[Formula] | tuple[Formula, ...]) -> Formula:
    """``f1 & f2 & ...`` grouped to the left; ``true`` for no formulas."""
    result: Formula | None = None
    for f in formulas:
        result = f if result is None else And(result, f)
    return TOP if result is None else result


def disjunction(formulas: list[Formula] | tuple[Formula, ...]) -> Formula:
    """``f1 | f2 | ...`` grouped to the left; ``false`` for no formulas."""
    result: Formula | None = None
    for f in formulas:
        result = f if result is None else Or(result, f)
    return BOTTOM if result is None else result


# -- iterative traversals -------------------------------------------------------------------------


def walk(formula: Formula) -> Iterator[Formula]:
    """Every distinct sub-formula once, children before parents (post-order), iteratively.

    >>> [str(f) for f in walk(Atom("p") & Atom("p"))]
    ['p', 'p & p']
    """
    seen: set[Formula] = set()
    stack: list[tuple[Formula, bool]] = [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            if node not in seen:
                seen.add(node)
                yield node
            continue
        if node in seen:
            continue
        stack.append((node, True))
        for child in reversed(node.children()):
            if child not in seen:
                stack.append((child, False))


def fold(formula: Formula, combine: Callable[[Formula, tuple[T, ...]], T]) -> T:
    """Bottom-up evaluation: ``combine(node, results_of_children)`` once per distinct sub-formula."""
    results: dict[Formula, T] = {}
    for node in walk(formula):
        results[node] = combine(node, tuple(results[c] for c in node.children()))
    return results[formula]


def subformulas(formula: Formula) -> list[Formula]:
    """The distinct sub-formulas, children before parents."""
    return list(walk(formula))


@functools.lru_cache(maxsize=4096)  # formulas are immutable: a checker asks the same ones again
def atoms_of(formula: Formula) -> frozenset[Atom]:
    """The atoms occurring in ``formula``."""
    return frozenset(f for f in walk(formula) if isinstance(f, Atom))


@functools.lru_cache(maxsize=4096)  # formulas are immutable: a checker asks the same ones again
def agents_of(formula: Formula) -> frozenset[str]:
    """The agents named by the modalities of ``formula``."""
    found: set[str] = set()
    for f in walk(formula):
        if isinstance(f, AgentOperator):
            found.add(f.agent)
        elif isinstance(f, GroupOperator):
            found.update(f.group)
    return frozenset(found)


@functools.lru_cache(maxsize=4096)  # formulas are immutable: a checker asks the same ones again
def actions_of(formula: Formula) -> frozenset[str]:
    """The action names used by ``[act]`` and ``<act>`` modalities."""
    return frozenset(f.action for f in walk(formula) if isinstance(f, ActionBox | ActionDiamond))


def size(formula: Formula) -> int:
    """The number of nodes of the formula tree (shared sub-trees counted every time they occur).

    >>> size(Atom("p") & Atom("p"))
    3
    """
    return fold(formula, lambda _node, kids: 1 + sum(kids))


_MODAL = (AgentOperator, GroupOperator, Announce, AnnounceDual, Upgrade, ActionBox, ActionDiamond)


def modal_depth(formula: Formula) -> int:
    """Nesting depth of modalities (epistemic and dynamic); ``[!f] g`` counts ``max(md f, md g) + 1``.

    >>> modal_depth(Knows("a", Believes("b", Atom("p")) & Atom("q")))
    2
    """

    def depth(node: Formula, kids: tuple[int, ...]) -> int:
        inner = max(kids, default=0)
        return inner + 1 if isinstance(node, _MODAL) else inner

    return fold(formula, depth)


def substitute(formula: Formula, mapping: Mapping[Atom, Formula]) -> Formula:
    """Replace atoms simultaneously: ``substitute(p & q, {p: q, q: p})`` is ``q & p``.

    >>> p, q = Atom("p"), Atom("q")
    >>> str(substitute(Knows("a", p) & q, {p: q, q: p}))
    'K[a] q & p'
    """

    def rebuild(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if isinstance(node, Atom):
            return mapping.get(node, node)
        if all(k is c for k, c in zip(kids, node.children(), strict=True)):
            return node
        return node.with_children(kids)

    return fold(formula, rebuild)


def knowledge_as_belief(formula: Formula) -> Formula:
    """The formula with knowledge read as belief: ``K`` as ``B``, ``M`` as ``Bd``, ``Kw[a] f`` as
    ``B[a] f | B[a] ~f``, ``E[G] f`` as every member's ``B``, ``C`` as ``CB``. On a plausibility model
    this reads ``K`` in KD45 (the most plausible worlds), as a private action whose outsiders believe
    nothing happened leaves it; ``D`` keeps the knowledge relations.

    >>> str(knowledge_as_belief(Knows("a", Believes("b", Atom("p"))) & Common(("a", "b"), Atom("q"))))
    'B[a] B[b] p & CB[a,b] q'
    """

    def rebuild(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if isinstance(node, Knows):
            return Believes(node.agent, kids[0])
        if isinstance(node, Possible):
            return BelievesPossible(node.agent, kids[0])
        if isinstance(node, KnowsWhether):
            return Or(Believes(node.agent, kids[0]), Believes(node.agent, Not(kids[0])))
        if isinstance(node, Everybody):
            return conjunction([Believes(a, kids[0]) for a in node.group])
        if isinstance(node, Common):
            return CommonBelief(node.group, kids[0])
        if all(k is c for k, c in zip(kids, node.children(), strict=True)):
            return node
        return node.with_children(kids)

    return fold(formula, rebuild)


def share(formula: Formula) -> Formula:
    """An equal formula in which equal sub-formulas are one object (hash-consing).

    Memo tables keyed by sub-formulas then hit on identity instead of comparing trees.

    >>> f = share(And(Not(Atom("p")), Not(Atom("p"))))
    >>> f.left is f.right
    True
    """
    pool: dict[Formula, Formula] = {}

    def rebuild(node: Formula, kids: tuple[Formula, ...]) -> Formula:
        if not all(k is c for k, c in zip(kids, node.children(), strict=True)):
            node = node.with_children(kids)
        return pool.setdefault(node, node)

    return fold(formula, rebuild)
