"""The double vocabulary of belief structures: each state variable x with a primed copy x', and
relations as BDDs over both (Clarke, Grumberg and Peled, *Model Checking*, sec. 5.2; SMCDEL's
``Symbolic.K``).

A relation R between states is the BDD of ``R(x, x')``: true when the state x (the unprimed
variables) reaches the state x' (the primed ones). The copies are declared right after their
variable (``v0, v1`` for p and p', ``v2, v3`` for q and q'), so the diagram of "x' agrees with x on
these atoms" (an S5 agent's observation) is linear, as a BDD of ``p <-> p'`` needs p and p' side by
side. Modal operators are relational products:

* ``box R f`` at x is ``forall x' (law(x') & R(x, x') -> f(x'))``, one ``and_exists`` on the negation;
* ``diamond R f`` at x is ``exists x' (R(x, x') & law(x') & f(x'))``;
* the preimage of a set of states C (the states with an R-successor in C) is ``diamond`` with law true.

>>> from del_core.symbolic.bdd import Manager
>>> m = Manager()
>>> frame = DoubleFrame.declare(m, 2)
>>> x, y = frame.variables
>>> stay = frame.same([x])  # x' = x: knows the first variable
>>> box(m, frame, stay, m.true, m.var(x)) == m.var(x)
True
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

from del_core.symbolic.bdd import Manager, Node

__all__ = ["DoubleFrame", "box", "diamond", "preimage"]


class DoubleFrame:
    """The state variables of a belief structure (in order) and the primed copy of each, in one manager.

    ``primed[x]`` is x', ``unprimed[x']`` is x. Frames are immutable: :meth:`extended` gives a frame
    with more variables (a product's event and copy variables) and keeps the old pairs.
    """

    __slots__ = ("manager", "variables", "primed", "unprimed", "_primed_set", "_unprimed_set")

    def __init__(self, manager: Manager, pairs: Iterable[tuple[str, str]]) -> None:
        self.manager = manager
        listed = list(pairs)
        self.variables: tuple[str, ...] = tuple(x for x, _ in listed)
        self.primed: dict[str, str] = dict(listed)
        self.unprimed: dict[str, str] = {p: x for x, p in listed}
        self._primed_set = frozenset(self.unprimed)
        self._unprimed_set = frozenset(self.variables)

    @classmethod
    def declare(cls, manager: Manager, count: int) -> DoubleFrame:
        """A frame of ``count`` fresh variables, each followed by its copy at the bottom of the order."""
        return cls(manager, []).extended(count)[0]

    def extended(self, count: int) -> tuple[DoubleFrame, list[str]]:
        """This frame with ``count`` fresh variables (and copies) at the bottom; and their names."""
        names = self.manager.new_variables(2 * count)
        fresh = list(zip(names[0::2], names[1::2], strict=True))
        return DoubleFrame(self.manager, [*self.primed.items(), *fresh]), [x for x, _ in fresh]

    @property
    def primed_variables(self) -> frozenset[str]:
        return self._primed_set

    @property
    def unprimed_variables(self) -> frozenset[str]:
        return self._unprimed_set

    def prime(self, u: Node) -> Node:
        """``u(x)`` as ``u(x')`` (u over unprimed variables only)."""
        return self.manager.rename(u, self.primed)

    def unprime(self, u: Node) -> Node:
        """``u(x')`` as ``u(x)`` (u over primed variables only)."""
        return self.manager.rename(u, self.unprimed)

    def same(self, variables: Iterable[str]) -> Node:
        """``AND x <-> x'`` over ``variables``: the relation of an agent who sees exactly them."""
        m = self.manager
        result = m.true
        for x in variables:
            result &= m.var(x).equiv(m.var(self.primed[x]))
        return result

    def pair(self, source: Mapping[str, bool], target: Mapping[str, bool]) -> Node:
        """The cube ``source(x) & target(x')`` of one edge (assignments to unprimed variables)."""
        cube = dict(source)
        cube.update({self.primed[x]: value for x, value in target.items()})
        return self.manager.cube(cube)


def box(m: Manager, frame: DoubleFrame, relation: Node, law: Node, truth: Node) -> Node:
    """The states all of whose R-successors on the law satisfy ``truth``."""
    bad = frame.prime(law & ~truth)
    return ~m.and_exists(relation, bad, frame.primed_variables)


def diamond(m: Manager, frame: DoubleFrame, relation: Node, law: Node, truth: Node) -> Node:
    """The states with an R-successor on the law that satisfies ``truth``."""
    return m.and_exists(relation, frame.prime(law & truth), frame.primed_variables)


def preimage(m: Manager, frame: DoubleFrame, relation: Node, states: Node) -> Node:
    """The states with an R-successor in ``states`` (a BDD over the unprimed variables)."""
    return m.and_exists(relation, frame.prime(states), frame.primed_variables)
