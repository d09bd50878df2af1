"""The product ``F x X`` of a context with a knowledge transformer, on BDDs, and ``[X] f`` read back.

For a context ``F = (V, theta, O)`` and a transformer ``X = (V+, theta+, O+)`` (see
:mod:`del_core.symbolic.transformers`), the event atoms get fresh pool variables (:func:`event_frame`)
and ``F x X`` has the law ``theta & ||theta+||``, the observables ``O_i + O+_i`` and, for each atom p
that the action changes, a copy holding its old value: the old law and the agents' observations are
renamed to the copies and ``p <-> ||theta-(p)||`` (read on the old values) joins the law
(:func:`knowledge_product`). ``[X] f`` is then ``forall V+ ((theta+ & D) -> ||f||_(F x X))``, read on
the old values by composing each changed atom with its new value (:func:`action_value`).

The BDDs of the event law and of the changes come from the caller (the evaluator,
:class:`del_core.symbolic.translate.Evaluator`, which reads them in the event frame), so this module
evaluates no formula and sits below the evaluator, as :mod:`del_core.explicit.product` sits below the checker.
"""

from __future__ import annotations

from collections.abc import Mapping

from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.errors import VocabularyError
from del_core.symbolic.frames import Frame
from del_core.symbolic.transformers import KnowledgeTransformer

__all__ = ["Product", "event_frame", "knowledge_product", "event_cube", "action_value"]


class Product:
    """``F x X`` in one context: the new frame, law and ranked agents; the event law and designated
    events as BDDs, the event variables, and the substitution that reads new values as functions of
    the old ones."""

    __slots__ = ("frame", "law", "ranked", "event_law", "hidden", "compose", "designated", "copies")

    def __init__(self, frame: Frame, law: Node, ranked: Mapping[str, str], event_law: Node, hidden: frozenset[str],
                 compose: dict[str, Node], designated: Node, copies: list[tuple[s.Atom, str]]) -> None:
        self.frame = frame
        self.law = law
        self.ranked = dict(ranked)
        self.event_law = event_law
        self.hidden = hidden
        self.compose = compose
        self.designated = designated
        self.copies = copies  # (changed atom, the variable holding its old value)


def event_frame(manager: Manager, t: KnowledgeTransformer, frame: Frame) -> Frame:
    """The frame in which the event law and changes are read: ``frame`` with the event atoms mapped to
    fresh pool variables (unobserved, unquantified: modalities never range over them)."""
    clash = [a for a in t.event_atoms if a in frame.atoms]
    if clash:
        raise VocabularyError(f"action {t.name!r}: event atom {str(clash[0])!r} is also a vocabulary atom")
    names = manager.pooled(frame.pool, len(t.event_atoms))
    atoms = {**frame.atoms, **dict(zip(t.event_atoms, names, strict=True))}
    return Frame(atoms, frame.variables, frame.observed, frame.pool + len(names))


def knowledge_product(manager: Manager, t: KnowledgeTransformer, frame: Frame, law: Node,
                      ranked: Mapping[str, str], events: Frame, event_law: Node,
                      changes: Mapping[s.Atom, Node]) -> Product:
    """``F x X`` for the context ``(frame, law, ranked)``; ``events`` is its :func:`event_frame`,
    ``event_law`` and ``changes`` (``{atom: its new value}``) the BDDs of ``t``'s event law and changes
    read there."""
    m = manager
    hidden = [events.atoms[a] for a in t.event_atoms]
    changed = list(t.changes)
    for atom in changed:
        if atom not in frame.atoms:
            raise VocabularyError(f"action {t.name!r} changes atom {str(atom)!r}, which is not in the vocabulary")
    copies = m.pooled(events.pool, len(changed))
    rename = {frame.atoms[a]: c for a, c in zip(changed, copies, strict=True)}
    new_law = m.rename(law & event_law, rename)
    for atom in changed:
        new_law &= m.var(frame.atoms[atom]).equiv(m.rename(changes[atom], rename))
    observed = {}
    for agent, seen in frame.observed.items():
        events_seen = {events.atoms[a] for a in t.observed_by(agent)}
        observed[agent] = frozenset(rename.get(v, v) for v in seen) | events_seen
    variables = frame.variables | frozenset(hidden) | frozenset(copies)
    new_frame = Frame(frame.atoms, variables, observed, events.pool + len(copies), frame.atoms_key)
    new_ranked = dict(ranked)
    new_ranked.update({a: t.name for a in frame.observed if t.is_ranked(a)})
    compose: dict[str, Node] = {}
    for atom, copy in zip(changed, copies, strict=True):
        compose[frame.atoms[atom]] = changes[atom]
        compose[copy] = m.var(frame.atoms[atom])
    if t.designated is None:
        designated = m.true
    else:
        designated = m.false
        for event in t.designated:
            designated |= event_cube(m, t, events, event)
    return Product(new_frame, new_law, new_ranked, event_law, frozenset(hidden), compose, designated,
                   list(zip(changed, copies, strict=True)))


def event_cube(manager: Manager, t: KnowledgeTransformer, events: Frame, event: str) -> Node:
    """The event state named ``event`` as a cube over the event variables of ``events``."""
    state = t.event_state(event)
    return manager.cube({events.atoms[a]: a in state for a in t.event_atoms})


def action_value(manager: Manager, prod: Product, after: Node, chosen: Node, *, box: bool) -> Node:
    """``[X] f`` (``box``) or ``<X> f`` from ``after = ||f||`` in the product, over the event states
    ``chosen`` (the designated ones, or one named event's cube)."""
    if prod.compose:
        after = manager.bdd.let(prod.compose, after)
    happened = prod.event_law & chosen
    if box:
        return manager.box(happened, after, prod.hidden)
    return manager.and_exists(happened, after, prod.hidden)
