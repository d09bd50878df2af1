"""Precedence between tasks: the "comes after" relation must have no cycle.

A task's ``after`` names the tasks that must be done before it starts. Both the scenario file and the
allocation problem reject a relation with a cycle, naming it.

>>> find_cycle({"tau2": ["tau1"], "tau3": ["tau2"]})
()
>>> find_cycle({"tau1": ["tau3"], "tau2": ["tau1"], "tau3": ["tau2"]})
('tau1', 'tau3', 'tau2', 'tau1')
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

__all__ = ["find_cycle"]


def find_cycle(after: Mapping[str, Iterable[str]]) -> tuple[str, ...]:
    """A cycle of ``after`` (task -> the tasks it comes after) as its tasks with the first repeated last,
    or ``()`` when there is none. Depth first, iteratively; tasks in the order given."""
    edges = {task: tuple(before) for task, before in after.items()}
    state: dict[str, int] = {}  # 1: on the current path, 2: finished
    for root in edges:
        if root in state:
            continue
        path, stack = [root], [iter(edges.get(root, ()))]
        state[root] = 1
        while stack:
            nxt = next(stack[-1], None)
            if nxt is None:
                state[path.pop()] = 2
                stack.pop()
            elif state.get(nxt) == 1:
                return (*path[path.index(nxt):], nxt)
            elif nxt not in state:
                state[nxt] = 1
                path.append(nxt)
                stack.append(iter(edges.get(nxt, ())))
    return ()
