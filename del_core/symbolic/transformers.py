"""Knowledge transformers: SMCDEL's symbolic action models, and S5 action models turned into them.

A knowledge transformer ``X = (V+, theta+, O+_1..O+_n)`` (van Benthem, van Eijck, Gattinger and Su,
2015, sec. 5) adds fresh *event atoms* ``V+`` to a structure ``F = (V, theta, O)``; ``theta+`` (the
event law, a formula over ``V`` and ``V+``) says which events can happen in which states, and agent i
observes the event atoms ``O+_i``. The product is

    F x X = (V + V+, theta & ||theta+||_F, O_i + O+_i)

and ``[X, x] f`` holds at s iff ``s + x`` satisfies ``theta+`` only if ``F x X, s + x |= f``. With
factual change (postconditions, SMCDEL's ``theta-``), each changed atom p gets a copy p' holding its old
value: the old law and the agents' observations are renamed to the copies, and ``p <-> theta-(p)``
(read on the old values) joins the law.

:func:`from_action` turns an S5 action model (:class:`~del_core.explicit.events.ActionStructure`) into a transformer:
the event's index is written in ``ceil(log2 m)`` event atoms ``_ev(action, k)``; an agent whose event
partition is the identity observes those atoms, an agent who cannot tell any event apart observes
none, and every other partition gets its own atoms (the index of the agent's block, fixed per event by
the event law) that the agents with that partition observe. The event law is
``OR_e (code(e) & pre(e))`` and a changed atom's postcondition ``OR_e (code(e) & post_e(p))``; the
states of ``F x X`` are then exactly the pairs ``(s, e)`` with ``s |= pre(e)``, related for agent i
iff ``s ~_i t`` and ``e ~_i f``: the product update ``M x A``.

An action is refused (:class:`~del_core.symbolic.errors.NonS5ActionError`) when an agent's event
relation is not an equivalence relation (the textbook private announcement, whose outsiders believe
that nothing happened, is KD45; ``private_announcement(..., soft=True)`` is its S5 form). Event
plausibility ranks change what ``B`` means after the action; they are kept as a mark, and ``B``, ``Bd``
or ``CB`` of a ranked agent after such an action is refused, while ``K`` is answered.

A transformer is data (atoms and formulas): the product ``F x X`` on BDDs is
:mod:`del_core.symbolic.product`, and :mod:`del_core.symbolic.translate` reads ``[X] f`` with it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any

from del_core.errors import ActionError
from del_core.language import syntax as s
from del_core.language.parsing import as_formula, parse_atom
from del_core.symbolic.errors import NonS5ActionError, VocabularyError

if TYPE_CHECKING:
    from del_core.explicit.events import ActionStructure

__all__ = ["KnowledgeTransformer", "from_action", "as_transformer", "public_announcement_transformer"]


def _as_atom(value: s.Atom | str) -> s.Atom:
    return value if isinstance(value, s.Atom) else parse_atom(value)


class KnowledgeTransformer:
    """A knowledge transformer (see the module docstring).

    Parameters
    ----------
    event_atoms: the fresh atoms ``V+`` (atom text or :class:`~del_core.language.syntax.Atom`).
    event_law: ``theta+``, a formula over the vocabulary and the event atoms; modalities may only stand
        over parts without event atoms (they are read in the structure before the event).
    observables: ``{agent: [event atoms]}``.
    events: ``{name: [event atoms true]}``, the named event states (``[act:name] f``).
    designated: the event names ``[act] f`` ranges over (default: every event state the law allows).
    changes: ``{atom: formula}``, factual change: the atom's new value, read before the event (over the
        vocabulary and the event atoms).
    others: the event atoms observed by every agent not in ``observables`` (``None``: such agents are
        an error).
    ranked: agents whose belief differs from knowledge after the event (``"others"``: those using
        ``others``); ``B`` of such an agent afterwards is refused.
    name: the name ``[name] f`` refers to.
    """

    def __init__(self, event_atoms: Iterable[s.Atom | str], event_law: s.Formula | str,
                 observables: Mapping[str, Iterable[s.Atom | str]], *,
                 events: Mapping[str, Iterable[s.Atom | str]] | None = None,
                 designated: Iterable[str] | None = None,
                 changes: Mapping[Any, s.Formula | str] | None = None,
                 others: Iterable[s.Atom | str] | None = None,
                 ranked: Iterable[str] = (), name: str = "transformer",
                 requires: Mapping[str, KnowledgeTransformer] | None = None) -> None:
        self.name = name
        self.event_atoms = tuple(_as_atom(a) for a in event_atoms)
        if len(set(self.event_atoms)) != len(self.event_atoms):
            raise VocabularyError(f"transformer {name!r}: duplicate event atoms")
        known = set(self.event_atoms)

        def atoms(values: Iterable[s.Atom | str], where: str) -> frozenset[s.Atom]:
            found = frozenset(_as_atom(v) for v in values)
            for atom in sorted(found - known, key=str):
                raise VocabularyError(f"transformer {name!r}: {where} names {str(atom)!r}, which is not an event atom")
            return found

        self.event_law = as_formula(event_law)
        self.observables = {agent: atoms(v, f"the observables of {agent!r}") for agent, v in observables.items()}
        self.others = None if others is None else atoms(others, "'others'")
        self.events = {e: atoms(v, f"event {e!r}") for e, v in (events or {}).items()}
        self.designated = None if designated is None else tuple(designated)
        for event in self.designated or ():
            self.event_state(event)
        self.changes = {_as_atom(a): as_formula(f) for a, f in (changes or {}).items()}
        self.ranked = frozenset(ranked)
        self.requires: dict[str, KnowledgeTransformer] = dict(requires or {})
        for node in s.walk(self.event_law):
            if isinstance(node, s.Atom | s.Top | s.Bottom | s.Not | s.BinaryOperator):
                continue
            inside = s.atoms_of(node) & known
            if inside:
                raise VocabularyError(f"transformer {name!r}: the event law has a modality over event atom "
                                      f"{str(min(inside, key=str))!r}: {node}")

    def event_state(self, event: str) -> frozenset[s.Atom]:
        try:
            return self.events[event]
        except KeyError:
            raise ActionError(f"action {self.name!r} has no event {event!r} (events: "
                              f"{', '.join(self.events) or '(none named)'})") from None

    def observed_by(self, agent: str) -> frozenset[s.Atom]:
        found = self.observables.get(agent, self.others)
        if found is None:
            raise ActionError(f"action {self.name!r} has no relation for agent {agent!r} and no 'others' relation")
        return found

    def is_ranked(self, agent: str) -> bool:
        return agent in self.ranked or ("others" in self.ranked and agent not in self.observables)

    def renamed(self, mapping: Mapping[s.Atom, s.Atom]) -> KnowledgeTransformer:
        """The same transformer with event atoms renamed (``{old: new}``)."""

        def atoms(values: Iterable[s.Atom]) -> list[s.Atom]:
            return [mapping.get(a, a) for a in values]

        return KnowledgeTransformer(
            atoms(self.event_atoms), s.substitute(self.event_law, mapping),
            {agent: atoms(v) for agent, v in self.observables.items()},
            events={e: atoms(v) for e, v in self.events.items()}, designated=self.designated,
            changes={a: s.substitute(f, mapping) for a, f in self.changes.items()},
            others=None if self.others is None else atoms(self.others), ranked=self.ranked, name=self.name,
            requires=self.requires)

    def formulas(self) -> tuple[s.Formula, ...]:
        """The event law and the changes, read in the structure before the event."""
        return tuple({id(f): f for f in (self.event_law, *self.changes.values())}.values())  # (by identity)

    def __repr__(self) -> str:
        return (f"KnowledgeTransformer({self.name!r}, {len(self.event_atoms)} event atoms, "
                f"events={list(self.events)})")


# -- from action models ----------------------------------------------------------------------------------


def _partition_labels(action: ActionStructure, who: str, relation: object) -> tuple[int, ...]:
    """The block of each event (numbered in order of first appearance), or an error if not S5."""
    rel: Any = relation
    props = rel.frame_properties()
    if props.logic != "S5":
        missing = [p for p in ("reflexive", "symmetric", "transitive") if not getattr(props, p)]
        raise NonS5ActionError(f"action {action.name!r} is not S5: the event relation of {who} is not "
                               f"{' and '.join(missing)} ({props.logic}); a knowledge structure needs equivalence "
                               "relations (for a private announcement use soft=True, or a semi-private one)")
    m = len(action.events)
    best = list(range(m))
    sources, targets = rel.pairs()
    for a, b in zip(sources.tolist(), targets.tolist(), strict=True):
        best[a] = min(best[a], b)
    renumber: dict[int, int] = {}
    return tuple(renumber.setdefault(x, len(renumber)) for x in best)


def _code(atoms: list[s.Atom], value: int) -> dict[s.Atom, bool]:
    return {atom: bool(value >> k & 1) for k, atom in enumerate(atoms)}


def _cube(assignment: Mapping[s.Atom, bool]) -> s.Formula:
    return s.conjunction([a if v else s.Not(a) for a, v in assignment.items()])


def from_action(action: ActionStructure) -> KnowledgeTransformer:
    """The knowledge transformer of an S5 action model (see the module docstring).

    >>> from del_core.explicit.actions import semi_private_announcement
    >>> t = from_action(semi_private_announcement("p", ["a"]))
    >>> [str(x) for x in t.event_atoms], sorted(t.events), sorted(map(str, t.observed_by("a")))
    (['_ev(announce_semi_private, 0)'], ['no', 'yes'], ['_ev(announce_semi_private, 0)'])
    >>> sorted(t.observed_by("b"))
    []
    """
    m = len(action.events)
    name = action.name
    counter = iter(range(1 << 30))

    def fresh(k: int) -> list[s.Atom]:
        return [s.Atom("_ev", (name, next(counter))) for _ in range(k)]

    event_bits = fresh((m - 1).bit_length())
    owners: dict[str, tuple[int, ...]] = {a: _partition_labels(action, repr(a), action.relation(a))
                                          for a in action.agents}
    if action.others is not None:
        owners["others"] = _partition_labels(action, "the others", action.others)
    identity = tuple(range(m))
    total = (0,) * m
    label_bits: dict[tuple[int, ...], list[s.Atom]] = {}
    observed: dict[str, list[s.Atom]] = {}
    for who, labels in owners.items():
        if labels == identity:
            observed[who] = event_bits
        elif labels == total:
            observed[who] = []
        else:
            if labels not in label_bits:
                label_bits[labels] = fresh((max(labels)).bit_length())
            observed[who] = label_bits[labels]
    states: dict[str, dict[s.Atom, bool]] = {}
    for i, event in enumerate(action.events):
        state = _code(event_bits, i)
        for labels, bits in label_bits.items():
            state.update(_code(bits, labels[i]))
        states[event] = state
    law = s.disjunction([_cube(states[e]) & action.precondition(e) if states[e] else action.precondition(e)
                         for e in action.events])
    changes: dict[s.Atom, s.Formula] = {}
    for atom in sorted(action.assigned_atoms(), key=str):
        cases = [(states[e], action.postcondition(e).get(atom, atom)) for e in action.events]
        changes[atom] = s.disjunction([_cube(code) & value if code else value for code, value in cases])
    ranked = [a for a in action.agents if action.plausibility(a) is not None]
    if action.others is not None and action.plausibility("others") is not None:
        ranked.append("others")
    requires = {n: from_action(a) for n, a in action.requires.items()}
    return KnowledgeTransformer(
        [*event_bits, *(b for bits in label_bits.values() for b in bits)], law,
        {a: v for a, v in observed.items() if a != "others"},
        events={e: [a for a, v in states[e].items() if v] for e in action.events},
        designated=action.designated, changes=changes, others=observed.get("others"),
        ranked=ranked, name=name, requires=requires)


def as_transformer(action: ActionStructure | KnowledgeTransformer) -> KnowledgeTransformer:
    return action if isinstance(action, KnowledgeTransformer) else from_action(action)


def public_announcement_transformer(phi: s.Formula | str, name: str = "announce_public") -> KnowledgeTransformer:
    """``[!phi]`` as a transformer with no event atoms: the event law is phi."""
    return KnowledgeTransformer([], phi, {}, events={"e": []}, designated=["e"], others=[], name=name)
