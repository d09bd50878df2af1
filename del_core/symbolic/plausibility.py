"""Plausibility orders on belief structures: each agent's ranks as a short list of BDDs, one per rank.

An agent's order is a tuple of *levels* ``(L_0, L_1, ..., L_k)``, disjoint sets of states (BDDs over
the state variables), most plausible first: a state's rank is the index of its level, as a rank
vector gives each world an integer on an explicit plausibility model (Baltag and Smets; lower is more
plausible). Every operator is a relational product over the double vocabulary
(:mod:`del_core.symbolic.doubling`), one or two per level, with no third copy of the variables:

* the most plausible successors (what ``B[a]`` follows) are ``OR_k first_k(x) & R(x, x') & L_k(x')``,
  where ``first_k`` are the states whose least level with a successor on the law is k;
* "at least as plausible" within the relation (what ``SB[a]`` follows) is
  ``R(x, x') & OR_k L_k(x) & L_0..k(x')``;
* a radical upgrade by psi splits every level, psi-states first (``L_k & psi`` for all k, then
  ``L_k & ~psi``); a conservative one puts the best psi-states of each information cell first;
* the action-priority product orders pairs by the event's rank, then the state's.

Levels empty on the law are dropped, so an order never has more levels than states.

>>> from del_core.symbolic.bdd import Manager
>>> m = Manager()
>>> frame = DoubleFrame.declare(m, 1)
>>> p = m.var(frame.variables[0])
>>> order = (p, ~p)  # the p-state first
>>> most_plausible(m, frame, m.true, m.true, order) == frame.prime(p)
True
>>> radical(m, m.true, order, ~p) == (~p, p)
True
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.doubling import DoubleFrame, preimage
from del_core.symbolic.errors import SymbolicError

__all__ = ["Order", "from_ranks", "most_plausible", "at_least_as_plausible", "radical", "conservative",
           "prioritised", "rank_of"]

Order = tuple[Node, ...]


def _nonempty(m: Manager, law: Node, levels: Sequence[Node]) -> Order:
    return tuple(level for level in levels if (level & law) != m.false)


def from_ranks(m: Manager, states: Sequence[Node], ranks: Sequence[int]) -> Order:
    """The order giving ``states[i]`` (disjoint BDDs) the rank ``ranks[i]``: a level per distinct rank.

    >>> m = Manager()
    >>> x, = m.new_variables(1)
    >>> from_ranks(m, [m.var(x), ~m.var(x)], [3, 1]) == (~m.var(x), m.var(x))
    True
    """
    levels: dict[int, Node] = {}
    for state, rank in zip(states, ranks, strict=True):
        levels[rank] = levels.get(rank, m.false) | state
    return tuple(levels[r] for r in sorted(levels))


def _first(m: Manager, frame: DoubleFrame, relation: Node, law: Node, order: Order) -> list[Node]:
    """Per level k, the states whose least level holding an R-successor on ``law`` is k."""
    undecided = m.true
    found = []
    for level in order:
        reach = preimage(m, frame, relation, law & level)
        found.append(undecided & reach)
        undecided &= ~reach
    return found


def most_plausible(m: Manager, frame: DoubleFrame, relation: Node, law: Node, order: Order) -> Node:
    """The relation from each state to its most plausible R-successors on ``law`` (a state with none
    has none): the belief relation of a ranked agent."""
    result = m.false
    for first, level in zip(_first(m, frame, relation, law, order), order, strict=True):
        if first != m.false:
            result |= first & relation & frame.prime(law & level)
    return result


def at_least_as_plausible(m: Manager, frame: DoubleFrame, relation: Node, order: Order) -> Node:
    """``R(x, x')`` where x' is at least as plausible as x (its level is not later): safe belief's relation."""
    result = m.false
    upto = m.false
    for level in order:
        upto |= level
        result |= level & frame.prime(upto)
    return relation & result


def radical(m: Manager, law: Node, order: Order, psi: Node) -> Order:
    """``[^^psi]``: every psi-state before every other, each group in its old order."""
    return _nonempty(m, law, [level & psi for level in order] + [level & ~psi for level in order])


def conservative(m: Manager, frame: DoubleFrame, relation: Node, law: Node, order: Order, psi: Node) -> Order:
    """``[^psi]``: the most plausible psi-states of each cell (``relation`` is an equivalence) first,
    everything else in its old order."""
    top = m.false
    for first, level in zip(_first(m, frame, relation, law & psi, order), order, strict=True):
        top |= first & level & psi
    return _nonempty(m, law, [top] + [level & ~top for level in order])


def prioritised(m: Manager, law: Node, events: Sequence[Node], order: Order, rename: Mapping[str, str]) -> Order:
    """The action-priority order of a product: ``events`` are the event classes (BDDs over the event
    variables) most plausible first; pairs are ordered by their event's class, then by their old
    state's level (``order``, renamed to the copies of changed atoms by ``rename``)."""
    old = [m.rename(level, dict(rename)) for level in order]
    return _nonempty(m, law, [event & level for event in events for level in old])


def rank_of(m: Manager, order: Order, true: frozenset[str]) -> int:
    """The rank (level index) of the state making exactly the variables ``true`` true."""
    for k, level in enumerate(order):
        if m.value_at(level, true):
            return k
    raise SymbolicError("a state is in no level of a plausibility order")  # pragma: no cover - orders cover the law
