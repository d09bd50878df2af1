"""Tasks (position, required capabilities as counts, duration) and faults (a speed cut at a time).

A task is done once robots able to fill every required slot stay *simultaneously* within its radius
``r_c`` for its whole duration; leaving resets the clock. A task that comes after others (``after``)
makes no progress until they are all done.

>>> can_staff({"ground": 2}, [{"ground"}, {"aerial"}])
False
>>> can_staff({"aerial": 1, "ground": 1}, [{"ground"}, {"aerial"}])
True
"""

from __future__ import annotations

import typing
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from robotics_adapter.config import FaultConfig

__all__ = ["MissionTask", "Fault", "TaskTracker", "can_staff", "staffed_slots", "draw_faults", "plan_faults"]


@dataclass(frozen=True, slots=True)
class MissionTask:
    """A stationary task ``(x, y, R, delta)``; ``requires`` maps capability to robot count; ``after``: the
    ids of the tasks that must be done before it."""

    id: int
    position: tuple[float, float]
    requires: Mapping[str, int]
    duration_s: float
    after: tuple[int, ...] = ()


@dataclass(frozen=True, slots=True)
class Fault:
    """From ``time_s`` on, robot ``robot`` moves at ``speed_factor`` times its top speed (0 = stopped)."""

    robot: int
    time_s: float
    speed_factor: float


def can_staff(requires: Mapping[str, int], capabilities: Iterable[Iterable[str]]) -> bool:
    """Whether the robots (each a capability set, each filling one slot) cover every required slot.

    A bipartite matching of slots to robots by augmenting paths (Kuhn's algorithm).
    """
    return staffed_slots(requires, capabilities) == sum(requires.values())


def staffed_slots(requires: Mapping[str, int], capabilities: Iterable[Iterable[str]]) -> int:
    """How many of the required slots the robots can fill at once (a maximum matching).

    >>> staffed_slots({"aerial": 1, "ground": 1}, [{"aerial", "ground"}])
    1
    """
    slots = [cap for cap, n in sorted(requires.items()) for _ in range(n)]
    robots = [frozenset(c) for c in capabilities]
    owner: dict[int, int] = {}  # robot -> slot

    def augment(slot: int, seen: set[int]) -> bool:
        for r, caps in enumerate(robots):
            if slots[slot] in caps and r not in seen:
                seen.add(r)
                if r not in owner or augment(owner[r], seen):
                    owner[r] = slot
                    return True
        return False

    return sum(augment(s, set()) for s in range(len(slots)))


class TaskTracker:
    """Ground truth of task progress: completion clocks and completion times.

    >>> t = TaskTracker([MissionTask(0, (0.0, 0.0), {"ground": 1}, 1.0)], radius_m=1.0)
    >>> caps = [frozenset({"ground"})]
    >>> [t.update(s * 0.5, 0.5, np.array([[0.2, 0.0]]), caps) for s in range(1, 4)]
    [[], [0], []]
    >>> t.completed_at
    [1.0]
    """

    def __init__(self, tasks: Sequence[MissionTask], radius_m: float) -> None:
        self.tasks = tuple(tasks)
        self.radius_m = radius_m
        self.progress_s = [0.0] * len(self.tasks)
        self.completed_at: list[float | None] = [None] * len(self.tasks)
        xy = np.array([t.position for t in self.tasks], dtype=float).reshape(-1, 2)
        self._x, self._y = xy[:, 0, None].copy(), xy[:, 1, None].copy()  # (columns: one row per task)

    @property
    def all_done(self) -> bool:
        return all(c is not None for c in self.completed_at)

    def update(self, t: float, dt: float, positions: np.ndarray, capabilities: Sequence[frozenset[str]]) -> list[int]:
        """Advance every open task's clock by ``dt`` if staffed at time ``t``; return ids finished now."""
        if not self.tasks:
            return []
        near = self._near(positions)
        done: list[int] = []
        ended = [c is not None for c in self.completed_at]  # before this step: a successor starts after it
        for k, task in enumerate(self.tasks):
            if ended[k]:
                continue
            if task.after and not all(ended[s] for s in task.after):
                continue  # its predecessors are not all done: nothing can start it yet
            present = [capabilities[r] for r, inside in enumerate(near[k]) if inside]
            if present and can_staff(task.requires, present):
                self.progress_s[k] += dt
                if self.progress_s[k] >= task.duration_s - 1e-9:
                    self.completed_at[k] = t
                    done.append(task.id)
            else:
                self.progress_s[k] = 0.0
        return done

    def _near(self, positions: np.ndarray) -> list[list[bool]]:
        """Row ``k``: which robots (positions ``(R, 2)``) are within the radius of task ``k``."""
        positions = np.asarray(positions, dtype=float)
        gap_x, gap_y = positions[:, 0] - self._x, positions[:, 1] - self._y
        return typing.cast(list[list[bool]], (np.hypot(gap_x, gap_y) <= self.radius_m).tolist())


def draw_faults(config: FaultConfig, n_robots: int, rng: np.random.Generator) -> tuple[Fault, ...]:
    """``config.count`` faults on any robots (the paper's "any robot at any time": one robot may fail
    twice, and then runs at the lower factor) at uniform times in ``config.window_s``.

    >>> faults = draw_faults(FaultConfig(count=2), 3, np.random.default_rng(1))
    >>> [(f.robot, f.speed_factor) for f in faults], all(5 <= f.time_s <= 60 for f in faults)
    ([(1, 0.2), (1, 0.2)], True)
    """
    if config.placed:
        raise ValueError("placed faults name robots: use placed_faults(config, names)")
    robots = rng.integers(n_robots, size=config.count)
    times = rng.uniform(*config.window_s, size=config.count)
    factors = rng.choice(np.asarray(config.speed_factors, dtype=float), size=config.count)
    faults = [Fault(int(r), round(float(s), 2), float(f)) for r, s, f in zip(robots, times, factors, strict=True)]
    return tuple(sorted(faults, key=lambda f: (f.time_s, f.robot)))


def plan_faults(config: FaultConfig, names: Sequence[str], rng: np.random.Generator) -> tuple[Fault, ...]:
    """The mission's fault schedule: the ``placed`` faults (robots by name) if any, else :func:`draw_faults`.

    >>> from robotics_adapter.config import PlacedFault
    >>> plan_faults(FaultConfig(placed=(PlacedFault("ugv2", 4.0, 0.6),)), ["uav1", "ugv1", "ugv2"], None)
    (Fault(robot=2, time_s=4.0, speed_factor=0.6),)
    """
    if config.placed:
        index = {name: k for k, name in enumerate(names)}
        faults = [Fault(index[f.robot], float(f.time_s), float(f.factor)) for f in config.placed]
        return tuple(sorted(faults, key=lambda f: (f.time_s, f.robot)))
    assert rng is not None
    return draw_faults(config, len(names), rng)
