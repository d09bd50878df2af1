"""A law known only as a BDD, written back as a formula (for files and printing).

Each BDD node ``ite(x, high, low)`` becomes ``(x & high) | (~x & low)``, simplified where a branch is
constant; equal nodes become one formula object, so the formula is as large as the BDD as a DAG. Its
text repeats shared parts, so it is refused above ``max_size`` printed nodes.

The structure's :meth:`~del_core.symbolic.structure.KnowledgeStructure.formula_of` gives this module its
manager and which atom each BDD variable holds.
"""

from __future__ import annotations

from collections.abc import Mapping

from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.errors import StructureSizeError

__all__ = ["bdd_formula"]


def bdd_formula(manager: Manager, u: Node, atoms: Mapping[str, s.Atom], *, max_size: int = 200_000) -> s.Formula:
    """The formula of a BDD of ``manager`` whose variables hold ``atoms`` (``{variable: atom}``),
    built iteratively.

    >>> m = Manager()
    >>> x, y = m.new_variables(2)
    >>> str(bdd_formula(m, m.var(x).equiv(m.var(y)), {x: s.Atom("p"), y: s.Atom("q")}))
    'p & q | ~p & ~q'
    """
    def write(node: Node, low: tuple[s.Formula, int], high: tuple[s.Formula, int]) -> tuple[s.Formula, int]:
        """(the node's formula, its printed size)."""
        atom = atoms.get(node.var)
        if atom is None:  # pragma: no cover - a law only mentions vocabulary variables
            raise StructureSizeError(f"variable {node.var} is not a vocabulary atom")
        (f_low, size_low), (f_high, size_high) = low, high
        if f_high is s.TOP and f_low is s.BOTTOM:
            result: s.Formula = atom
        elif f_high is s.BOTTOM and f_low is s.TOP:
            result = s.Not(atom)
        elif f_low is s.BOTTOM:
            result = s.And(atom, f_high)
        elif f_high is s.BOTTOM:
            result = s.And(s.Not(atom), f_low)
        elif f_low is s.TOP:
            result = s.Or(s.Not(atom), f_high)
        elif f_high is s.TOP:
            result = s.Or(atom, f_low)
        else:
            result = s.Or(s.And(atom, f_high), s.And(s.Not(atom), f_low))
        if size_low + size_high + 4 > max_size:
            raise StructureSizeError(f"the law written as a formula would have more than {max_size} nodes")
        return result, size_low + size_high + 4

    return manager.fold(u, (s.BOTTOM, 1), (s.TOP, 1), write)[0]
