"""The product of a belief structure with an explicit action model, on BDDs: relation-based transformers.

A knowledge transformer (:mod:`del_core.symbolic.transformers`) gives each agent observed event atoms,
so it can only carry S5 event relations. On a belief structure the events' relations are BDDs like the
states' (van Benthem, van Eijck, Gattinger and Su, *Symbolic model checking for Dynamic Epistemic
Logic -- S5 and beyond*, 2017, sec. 8), so any action model is one: the event index is written in
``ceil(log2 m)`` event variables ``E`` (with primed copies ``E'``) and agent i's event relation is
``Q_i(E, E') = OR_(e Q_i f) code(e) & code'(f)``. For a structure ``(V, theta, R_i)``:

* the law becomes ``theta & OR_e (code(e) & ||pre(e)||)``: the states are the pairs (s, e) with
  ``s |= pre(e)``;
* ``R_i`` becomes ``R_i & Q_i``: ``(s, e)`` reaches ``(t, f)`` iff s reaches t and e reaches f;
* an atom p assigned by some event gets a copy c_p holding its old value: the old law and relations
  are renamed to the copies (``p -> c_p``, ``p' -> c_p'``) and ``p <-> OR_e (code(e) & post_e(p))``
  joins the law.

That is the product update ``M x A`` (:mod:`del_core.explicit.product`) pair for pair; ``[A] f`` is
``forall E ((theta+ & designated) -> ||f||_(F x A))`` read on the old values by composing each changed
atom with its new value and each copy with the atom. Belief relations are multiplied with the event
relation restricted to the most plausible events (as :func:`del_core.explicit.product.full_product` does);
an agent without one but with a plausibility order on the states or ranks on the events gets the
action-priority order (:func:`~del_core.symbolic.plausibility.prioritised`: the event's rank first,
then the old state's). An agent's relation stays an equivalence when its event relation is a partition.

The BDDs of the pre- and postconditions come from the caller (the evaluator), so this module
evaluates no formula.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from del_core.explicit.events import ActionStructure
from del_core.explicit.relations import Relation
from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.doubling import DoubleFrame
from del_core.symbolic.errors import VocabularyError
from del_core.symbolic.plausibility import Order, prioritised

__all__ = ["BeliefProduct", "event_bits", "belief_product"]


def event_bits(action: ActionStructure) -> int:
    """How many event variables number the action's events."""
    return (len(action.events) - 1).bit_length()


class BeliefProduct:
    """``F x A``: the new frame, law and relations; the event variables, the event law, the designated
    events and the substitution reading new values as functions of old ones (for ``[A] f``); the
    changed atoms with the variable of each one's copy."""

    __slots__ = ("frame", "law", "relations", "beliefs", "orders", "partitions", "events", "event_law",
                 "designated", "compose", "copies", "codes")

    def __init__(self, frame: DoubleFrame, law: Node, relations: dict[str, Node], beliefs: dict[str, Node],
                 orders: dict[str, Order], partitions: frozenset[str], events: list[str], event_law: Node,
                 designated: Node, compose: dict[str, Node], copies: list[tuple[s.Atom, str]],
                 codes: list[Node]) -> None:
        self.frame = frame
        self.law = law
        self.relations = relations
        self.beliefs = beliefs
        self.orders = orders
        self.partitions = partitions
        self.events = events
        self.event_law = event_law
        self.designated = designated
        self.compose = compose
        self.copies = copies
        self.codes = codes  # per event index: its cube over the event variables

    def value(self, manager: Manager, after: Node, chosen: Node, *, box: bool) -> Node:
        """``[A] f`` (``box``) or ``<A> f`` from ``after = ||f||`` in the product, over the events ``chosen``
        (a BDD over the event variables)."""
        if self.compose:
            after = manager.bdd.let(self.compose, after)
        happened = self.event_law & chosen
        hidden = frozenset(self.events)
        return manager.box(happened, after, hidden) if box else manager.and_exists(happened, after, hidden)


def _code(m: Manager, variables: Sequence[str], index: int) -> Node:
    return m.cube({v: bool(index >> k & 1) for k, v in enumerate(variables)})


def _event_classes(m: Manager, codes: list[Node], ranks: list[int]) -> list[Node]:
    """The events grouped by rank, most plausible first (each group the union of its events' codes)."""
    classes: dict[int, Node] = {}
    for code, rank in zip(codes, ranks, strict=True):
        classes[rank] = classes.get(rank, m.false) | code
    return [classes[r] for r in sorted(classes)]


def _event_relation(m: Manager, relation: Relation, codes: list[Node], primed_codes: list[Node]) -> Node:
    result = m.false
    sources, targets = relation.pairs()
    for e, f in zip(sources.tolist(), targets.tolist(), strict=True):
        result |= codes[e] & primed_codes[f]
    return result


def belief_product(frame: DoubleFrame, atoms: Mapping[s.Atom, str], law: Node, relations: Mapping[str, Node],
                   beliefs: Mapping[str, Node], action: ActionStructure, pre: Sequence[Node],
                   post: Mapping[s.Atom, Sequence[Node]], orders: Mapping[str, Order] | None = None,
                   partitions: frozenset[str] = frozenset()) -> BeliefProduct:
    """``F x A`` (see the module docstring). ``pre[e]`` is the BDD of event e's precondition and
    ``post[p][e]`` the new value of p under e (p itself where e does not assign it); ``orders`` are the
    agents' plausibility orders and ``partitions`` the agents whose relation is an equivalence."""
    m = frame.manager
    changed = sorted(post, key=str)
    for atom in changed:
        if atom not in atoms:
            raise VocabularyError(f"action {action.name!r} changes atom {str(atom)!r}, which is not in the vocabulary")
    bits = event_bits(action)
    new_frame, fresh = frame.extended(bits + len(changed))
    events, copies = fresh[:bits], fresh[bits:]
    primed_events = [new_frame.primed[v] for v in events]
    codes = [_code(m, events, i) for i in range(len(action.events))]
    primed_codes = [_code(m, primed_events, i) for i in range(len(action.events))]
    rename: dict[str, str] = {}
    for atom, copy in zip(changed, copies, strict=True):
        rename[atoms[atom]] = copy
        rename[frame.primed[atoms[atom]]] = new_frame.primed[copy]
    event_law = m.false
    for code, condition in zip(codes, pre, strict=True):
        event_law |= code & condition
    new_values = {}
    for atom in changed:
        value = m.false
        for code, condition in zip(codes, post[atom], strict=True):
            value |= code & condition
        new_values[atom] = value
    new_law = m.rename(law & event_law, rename)
    for atom in changed:
        new_law &= m.var(atoms[atom]).equiv(m.rename(new_values[atom], rename))
    new_relations = {}
    new_beliefs = {}
    made: dict[tuple[int, int], Node] = {}  # agents sharing an event relation share its BDD

    def times(world_relation: Node, event_relation: Relation) -> Node:
        key = (id(event_relation), id(world_relation))
        if key not in made:
            made[key] = m.rename(world_relation, rename) & _event_relation(m, event_relation, codes, primed_codes)
        return made[key]

    new_orders = {}
    for agent, relation in relations.items():
        event_relation = action.relation(agent)
        ranks = action.plausibility(agent)
        new_relations[agent] = times(relation, event_relation)
        order = (orders or {}).get(agent)
        if agent in beliefs:
            most = event_relation if ranks is None else event_relation.most_plausible(ranks)
            new_beliefs[agent] = times(beliefs[agent], most)
        elif order is not None or ranks is not None:
            classes = [m.true] if ranks is None else _event_classes(m, codes, ranks.tolist())
            new_orders[agent] = prioritised(m, new_law, classes, order or (m.true,), rename)
    kept = frozenset(a for a in partitions if a in relations and action.relation(a).is_partition())
    compose: dict[str, Node] = {}
    for atom, copy in zip(changed, copies, strict=True):
        compose[atoms[atom]] = new_values[atom]
        compose[copy] = m.var(atoms[atom])
    designated = m.false
    for i in action.designated_indices.tolist():
        designated |= codes[i]
    return BeliefProduct(new_frame, new_law, new_relations, new_beliefs, new_orders, kept, events, event_law,
                         designated, compose, list(zip(changed, copies, strict=True)), codes)
