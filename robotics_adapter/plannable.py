"""The known tasks a team can plan now, as allocation tasks carrying their precedence.

A task waits out of the plan while one of the tasks it comes after is unknown to the planner (not yet
discovered, or not heard of): nobody knows where that one is. A predecessor known to be done is dropped;
one in the plan becomes the allocation task's ``after``; one known but left out of this plan (promised to
absent robots) is dropped too, and the world still holds the task until it is done.

>>> from robotics_adapter.controller import KnownTask
>>> door = KnownTask(0, (1.0, 1.0), {"ground": 1}, 2.0, 0.0, name="tau1")
>>> lift = KnownTask(1, (5.0, 5.0), {"ground": 2}, 3.0, 4.0, name="tau2", after=(0,))
>>> [(t.id, t.after) for t in plannable([door, lift], [door, lift])]
[('tau1', ()), ('tau2', ('tau1',))]
>>> [t.id for t in plannable([lift], [lift])]  # the door is not known yet
[]
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from robotics_adapter.allocation import Task
from robotics_adapter.controller import KnownTask

__all__ = ["plannable"]


def plannable(open_tasks: Sequence[KnownTask], known: Iterable[KnownTask]) -> list[Task]:
    """Allocation tasks for ``open_tasks`` (those to plan) given every task the planner ``known`` knows of."""
    ids = {t.id for t in known}
    planned = {t.id: t.name for t in open_tasks}
    return [Task(t.name, t.position, dict(t.requires), duration=t.duration_s,
                 after=[planned[s] for s in t.after if s in planned])
            for t in open_tasks if all(s in ids for s in t.after)]
