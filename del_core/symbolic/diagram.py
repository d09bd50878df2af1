"""BDDs as :class:`~del_core.io.diagrams.Diagram` data, to draw them: the plain reduced ordered diagram of
each root (no complement edges, so every node means what its picture shows), nodes shared between roots.

>>> from del_core.symbolic.bdd import Manager
>>> m = Manager()
>>> p, q = m.new_variables(2)
>>> d = bdd_diagram(m, [("law", m.var(p) | m.var(q))], {p: "p", q: "q"}, {"a": (p,)})
>>> [(n.atom, n.low, n.high) for n in d.nodes], d.roots, d.levels
([('p', 1, -2), ('q', -1, -2)], (('law', 0),), (('p', ('a',)), ('q', ())))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from del_core.io.diagrams import FALSE, TRUE, Decision, Diagram
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.errors import StructureSizeError

__all__ = ["bdd_diagram", "MAX_DIAGRAM_NODES"]

MAX_DIAGRAM_NODES = 200


def bdd_diagram(manager: Manager, roots: Sequence[tuple[str, Node]], atoms: Mapping[str, str],
                observed: Mapping[str, Sequence[str]] | None, *, notes: Sequence[str] = (),
                max_nodes: int = MAX_DIAGRAM_NODES) -> Diagram:
    """The diagram of the named ``roots``, BDDs over the variables ``atoms`` maps to atom names (in the
    manager's order); ``observed`` maps each agent to the variables it observes (``None``: agents
    observe no atoms, as in a belief structure).

    Raises :class:`~del_core.symbolic.errors.StructureSizeError` past ``max_nodes`` decision nodes.
    """
    order = sorted(atoms, key=manager.bdd.level_of_var)
    level = {var: k for k, var in enumerate(order)}
    index: dict[Node, int] = {manager.false: FALSE, manager.true: TRUE}
    nodes: list[Decision] = []
    for _, root in roots:
        stack = [root]
        while stack:
            u = stack[-1]
            if u in index:
                stack.pop()
                continue
            low, high = manager.cofactors(u)
            missing = [c for c in (high, low) if c not in index]
            if missing:
                stack += missing
                continue
            if len(nodes) >= max_nodes:
                names = " and ".join(name for name, _ in roots)
                raise StructureSizeError(f"the BDD of {names} has more than {max_nodes} nodes; pictures are "
                                         f"limited to {max_nodes}")
            index[u] = len(nodes)
            nodes.append(Decision(atoms[u.var], level[u.var], index[low], index[high]))
            stack.pop()
    # number the nodes top-down (by level, then as found), as the picture reads
    found = sorted(range(len(nodes)), key=lambda k: (nodes[k].level, k))
    renumber = {old: new for new, old in enumerate(found)} | {FALSE: FALSE, TRUE: TRUE}
    decisions = tuple(Decision(n.atom, n.level, renumber[n.low], renumber[n.high]) for n in (nodes[k] for k in found))
    watchers = {var: tuple(agent for agent, seen in (observed or {}).items() if var in seen) for var in order}
    return Diagram(decisions, tuple((name, renumber[index[root]]) for name, root in roots),
                   tuple((atoms[var], watchers[var]) for var in order), tuple(notes), observed is not None)
