"""A law known only as a BDD, written back as a formula (for files and printing).

Each BDD node ``ite(x, high, low)`` becomes ``(x & high) | (~x & low)``, simplified where a branch is
constant; equal nodes become one formula object, so the formula is as large as the BDD as a DAG. Its
text repeats shared parts, so it is refused above ``max_size`` printed nodes.

The structure's :meth:`~del_core.symbolic.structure.KnowledgeStructure.formula_of` gives this module its
manager and which atom each BDD variable holds.
"""

from __future__ import annotations

from collections.abc import Mapping

from del_core import syntax as s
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
    m = manager
    done: dict[Node, s.Formula] = {m.true: s.TOP, m.false: s.BOTTOM}
    printed: dict[Node, int] = {m.true: 1, m.false: 1}
    stack = [u]
    while stack:
        node = stack[-1]
        if node in done:
            stack.pop()
            continue
        low, high = m.cofactors(node)
        missing = [c for c in (low, high) if c not in done]
        if missing:
            stack.extend(missing)
            continue
        atom = atoms.get(node.var)
        if atom is None:  # pragma: no cover - a law only mentions vocabulary variables
            raise StructureSizeError(f"variable {node.var} is not a vocabulary atom")
        f_low, f_high = done[low], done[high]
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
        printed[node] = printed[low] + printed[high] + 4
        if printed[node] > max_size:
            raise StructureSizeError(f"the law written as a formula would have more than {max_size} nodes")
        done[node] = result
        stack.pop()
    return done[u]
