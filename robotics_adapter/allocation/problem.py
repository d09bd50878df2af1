"""The allocation problem in plain data: robots, tasks, plan steps, a travel-time function.

Nothing here knows the simulator: a robot is an id, capabilities, a speed, the time it becomes free and
either a known position (connected, in the allocator's set ``v0``) or an ordered tuple of belief particles
(disconnected; predicted positions, most likely first).

>>> uav = Robot("uav1", {"aerial"}, position=(0.0, 0.0))
>>> ugv = Robot("ugv1", {"ground"}, speed=0.5, particles=[(4.0, 0.0), (0.0, 4.0)])
>>> door = Task("door", (3.0, 0.0), {"aerial": 1, "ground": 1}, duration=2.0)
>>> problem = AllocationProblem([uav, ugv], [door])
>>> [r.id for r in problem.connected], [r.id for r in problem.disconnected]
(['uav1'], ['ugv1'])
>>> problem.infeasibility_reasons()
()
"""

from __future__ import annotations

import math
import numbers
import typing
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from del_core.errors import ConfigError
from robotics_adapter.allocation.precedence import find_cycle

__all__ = [
    "Point",
    "TravelTime",
    "Robot",
    "Task",
    "PerformTask",
    "Gossip",
    "ReturnToBase",
    "Step",
    "AllocationProblem",
    "euclidean_travel_time",
]

Point = tuple[float, ...]
"""A position: a tuple of coordinates (usually ``(x, y)`` in metres)."""


def _point(value: Sequence[float], what: str) -> Point:
    try:
        point = tuple(float(v) for v in value)
    except (TypeError, ValueError) as exc:
        raise ConfigError(f"{what}: a position must be a sequence of numbers, got {value!r}") from exc
    if not point or not all(math.isfinite(v) for v in point):
        raise ConfigError(f"{what}: a position needs finite coordinates, got {value!r}")
    return point


def _number(value: object, what: str) -> float:
    """A finite real number (not a bool), else :class:`ConfigError`."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ConfigError(f"{what} must be a finite number, got {value!r}")
    return float(value)


def _count(value: object, what: str) -> int:
    """A non-negative integer count (not a bool; an integral float such as ``2.0`` is accepted)."""
    if isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value):
        number = typing.cast(float, value)  # numbers.Real's stubs lack __ge__ and __int__
        if float(number).is_integer() and number >= 0:
            return int(number)
    raise ConfigError(f"{what} must be a non-negative whole number, got {value!r}")


@dataclass(frozen=True, slots=True)
class Robot:
    """A robot as the allocator sees it.

    Parameters
    ----------
    id : str
        Unique name.
    capabilities : iterable of str
        What it can contribute to a task, e.g. ``{"aerial"}`` or ``{"ground"}``.
    speed : float
        Used by the default travel time (distance / speed); must be positive.
    free_at : float
        Time (s from now) at which it can start its first step.
    position : point, optional
        Known position: the robot is connected (in ``v0``).
    particles : sequence of points, optional
        Belief particles of a disconnected robot, most likely first. Exactly one of ``position`` and
        ``particles`` must be given.

    Examples
    --------
    >>> Robot("ugv2", ["ground"], particles=[(5, 5), (6, 2)]).connected
    False
    """

    id: str
    capabilities: frozenset[str]
    speed: float = 1.0
    free_at: float = 0.0
    position: Point | None = None
    particles: tuple[Point, ...] = ()

    def __init__(
        self,
        id: str,
        capabilities: Iterable[str],
        *,
        speed: float = 1.0,
        free_at: float = 0.0,
        position: Sequence[float] | None = None,
        particles: Iterable[Sequence[float]] = (),
    ) -> None:
        if not isinstance(id, str) or not id:
            raise ConfigError(f"robot id must be a non-empty string, got {id!r}")
        caps = frozenset(capabilities) if not isinstance(capabilities, str) else frozenset({capabilities})
        parts = tuple(_point(p, f"robot {id!r} particle {b}") for b, p in enumerate(particles))
        if (position is None) == (not parts):
            raise ConfigError(f"robot {id!r}: give exactly one of a known position or belief particles")
        speed = _number(speed, f"robot {id!r}: speed")
        free_at = _number(free_at, f"robot {id!r}: free_at")
        if not speed > 0:
            raise ConfigError(f"robot {id!r}: speed must be positive, got {speed!r}")
        if not free_at >= 0:
            raise ConfigError(f"robot {id!r}: free_at must be a non-negative time, got {free_at!r}")
        object.__setattr__(self, "id", id)
        object.__setattr__(self, "capabilities", caps)
        object.__setattr__(self, "speed", float(speed))
        object.__setattr__(self, "free_at", float(free_at))
        object.__setattr__(self, "position", None if position is None else _point(position, f"robot {id!r}"))
        object.__setattr__(self, "particles", parts)

    @property
    def connected(self) -> bool:
        """Whether the allocator knows where the robot is (it is in ``v0``)."""
        return self.position is not None


@dataclass(frozen=True, slots=True)
class Task:
    """A discovered task: where, how many robots of each capability, how long it lasts, and which tasks
    must be done before it starts.

    ``requires`` maps a capability to a count. As in the paper's integer program, an assigned robot counts
    towards every required capability it has. ``after`` names tasks of the same problem (the paper's
    "complex tasks" with precedence relations): this task starts no earlier than they all end.

    Examples
    --------
    >>> Task("lift", (2, 3), {"ground": 2}, duration=5).requires
    (('ground', 2),)
    >>> Task("lift", (2, 3), {"ground": 2}, after=["open", "open"]).after
    ('open',)
    """

    id: str
    position: Point
    requires: tuple[tuple[str, int], ...]
    duration: float = 0.0
    after: tuple[str, ...] = ()

    def __init__(
        self, id: str, position: Sequence[float], requires: Mapping[str, int], *, duration: float = 0.0,
        after: Iterable[str] = (),
    ) -> None:
        if not isinstance(id, str) or not id:
            raise ConfigError(f"task id must be a non-empty string, got {id!r}")
        try:  # a mapping, or (capability, count) pairs such as ``Task.requires`` itself
            pairs = dict(requires).items()
        except (TypeError, ValueError):
            raise ConfigError(f"task {id!r}: requires must map capabilities to counts, got {requires!r}") from None
        counts = {str(k): _count(v, f"task {id!r}: the count of {k!r}") for k, v in pairs}
        needs = tuple(sorted((k, v) for k, v in counts.items() if v != 0))
        if not needs:
            raise ConfigError(f"task {id!r}: requires needs positive capability counts, got {requires!r}")
        duration = _number(duration, f"task {id!r}: duration")
        if not duration >= 0:
            raise ConfigError(f"task {id!r}: duration must be a non-negative time, got {duration!r}")
        before = tuple(dict.fromkeys(after)) if not isinstance(after, str) else (after,)
        if not all(isinstance(b, str) and b for b in before):
            raise ConfigError(f"task {id!r}: after must name tasks, got {after!r}")
        if id in before:
            raise ConfigError(f"task {id!r}: a task cannot come after itself")
        object.__setattr__(self, "id", id)
        object.__setattr__(self, "position", _point(position, f"task {id!r}"))
        object.__setattr__(self, "requires", needs)
        object.__setattr__(self, "duration", float(duration))
        object.__setattr__(self, "after", before)


@dataclass(frozen=True, slots=True)
class PerformTask:
    """Plan step: travel to the task, wait for the other assigned robots, stay until it ends."""

    task: str

    def __str__(self) -> str:
        return f"task {self.task}"


@dataclass(frozen=True, slots=True)
class Gossip:
    """Plan step: search robot ``robot``'s particles in order, ``0`` to ``particle``, and tell it the plan there.

    The plan assumes the robot is met at particle ``particle`` (0-based); the more likely particles before
    it are visited on the way.
    """

    robot: str
    particle: int

    def __str__(self) -> str:
        return f"gossip {self.robot} at particle {self.particle}"


@dataclass(frozen=True, slots=True)
class ReturnToBase:
    """Plan step: travel to the base; only as the last step of a plan."""

    def __str__(self) -> str:
        return "return to base"


Step = PerformTask | Gossip | ReturnToBase
TravelTime = Callable[[Robot, Point, Point], float]
"""``travel_time(robot, a, b)``: seconds for ``robot`` to go from ``a`` to ``b`` (finite, non-negative)."""


def euclidean_travel_time(robot: Robot, a: Point, b: Point) -> float:
    """Straight-line distance over speed, the default travel time.

    >>> euclidean_travel_time(Robot("r", ["ground"], speed=2.0, position=(0, 0)), (0, 0), (3, 4))
    2.5
    """
    return math.dist(a, b) / robot.speed


@dataclass(frozen=True, slots=True)
class AllocationProblem:
    """Everything the allocator needs, as plain data.

    Parameters
    ----------
    robots : sequence of Robot
        The whole team; at least one must be connected.
    tasks : sequence of Task
        The discovered tasks.
    base : point
        Where ``ReturnToBase`` steps go.
    travel_time : callable, optional
        ``travel_time(robot, a, b)``; ``None`` means :func:`euclidean_travel_time` (computed vectorised).
        The exact solver is exact for travel times obeying the triangle inequality.
    penalty : float
        Cost added per violated constraint (the paper's ``V_i``); must dwarf any makespan.
    return_to_base : bool
        Whether every plan the allocators produce ends with a ``ReturnToBase`` step.
    allocator : str, optional
        The allocating robot (a connected one); defaults to the first connected robot.

    Examples
    --------
    >>> p = AllocationProblem([Robot("a", ["aerial"], position=(0, 0))], [Task("t", (1, 0), {"ground": 1})])
    >>> p.infeasibility_reasons()
    ("task 't' needs 1 robot(s) with 'ground' but the team has 0",)
    """

    robots: tuple[Robot, ...]
    tasks: tuple[Task, ...]
    base: Point = (0.0, 0.0)
    travel_time: TravelTime | None = None
    penalty: float = 1e6
    return_to_base: bool = False
    allocator: str = ""
    _robot_index: Mapping[str, int] = field(init=False, repr=False, compare=False, hash=False)
    _task_index: Mapping[str, int] = field(init=False, repr=False, compare=False, hash=False)

    def __init__(
        self,
        robots: Iterable[Robot],
        tasks: Iterable[Task],
        *,
        base: Sequence[float] = (0.0, 0.0),
        travel_time: TravelTime | None = None,
        penalty: float = 1e6,
        return_to_base: bool = False,
        allocator: str | None = None,
    ) -> None:
        robots_t, tasks_t = tuple(robots), tuple(tasks)
        if not all(isinstance(r, Robot) for r in robots_t) or not all(isinstance(t, Task) for t in tasks_t):
            raise ConfigError("robots must be Robot objects and tasks Task objects")
        robot_index = {r.id: i for i, r in enumerate(robots_t)}
        task_index = {t.id: i for i, t in enumerate(tasks_t)}
        if len(robot_index) != len(robots_t) or len(task_index) != len(tasks_t):
            raise ConfigError("robot ids and task ids must be unique")
        for task in tasks_t:
            unknown = [b for b in task.after if b not in task_index]
            if unknown:
                raise ConfigError(f"task {task.id!r}: after names unknown task {unknown[0]!r}")
        cycle = find_cycle({t.id: t.after for t in tasks_t})
        if cycle:
            raise ConfigError(f"tasks wait for one another in a cycle: {' after '.join(cycle)}")
        connected = [r.id for r in robots_t if r.connected]
        if not connected:
            raise ConfigError("at least one robot (the allocator) must be connected")
        chosen = connected[0] if allocator is None else allocator
        if chosen not in connected:
            raise ConfigError(f"allocator {chosen!r} is not a connected robot")
        penalty = _number(penalty, "penalty")
        if not penalty > 0:
            raise ConfigError(f"penalty must be positive, got {penalty!r}")
        if travel_time is not None and not callable(travel_time):
            raise ConfigError("travel_time must be callable as travel_time(robot, a, b)")
        dims = {len(r.position) for r in robots_t if r.position is not None}
        dims |= {len(p) for r in robots_t for p in r.particles} | {len(t.position) for t in tasks_t}
        base_p = _point(base, "base")
        if dims | {len(base_p)} != {len(base_p)}:
            raise ConfigError("all positions (robots, particles, tasks, base) must have the same dimension")
        object.__setattr__(self, "robots", robots_t)
        object.__setattr__(self, "tasks", tasks_t)
        object.__setattr__(self, "base", base_p)
        object.__setattr__(self, "travel_time", travel_time)
        object.__setattr__(self, "penalty", float(penalty))
        object.__setattr__(self, "return_to_base", bool(return_to_base))
        object.__setattr__(self, "allocator", chosen)
        object.__setattr__(self, "_robot_index", robot_index)
        object.__setattr__(self, "_task_index", task_index)

    @property
    def connected(self) -> tuple[Robot, ...]:
        """The allocator's connected set ``v0``."""
        return tuple(r for r in self.robots if r.connected)

    @property
    def disconnected(self) -> tuple[Robot, ...]:
        """Robots known only through belief particles: they must be gossiped before they get work."""
        return tuple(r for r in self.robots if not r.connected)

    def robot_index(self, robot_id: str) -> int:
        """Position of a robot in ``robots``; :class:`ConfigError` if unknown."""
        try:
            return self._robot_index[robot_id]
        except KeyError:
            raise ConfigError(f"unknown robot {robot_id!r}") from None

    def task_index(self, task_id: str) -> int:
        """Position of a task in ``tasks``; :class:`ConfigError` if unknown."""
        try:
            return self._task_index[task_id]
        except KeyError:
            raise ConfigError(f"unknown task {task_id!r}") from None

    def infeasibility_reasons(self) -> tuple[str, ...]:
        """Why no allocation can satisfy every task (empty when capabilities suffice).

        Every disconnected robot has particles, so it can always be reached by gossip: the only impossibility
        is a task needing more robots of a capability than the whole team has.
        """
        reasons = []
        for task in self.tasks:
            for cap, count in task.requires:
                have = sum(cap in r.capabilities for r in self.robots)
                if have < count:
                    reasons.append(f"task {task.id!r} needs {count} robot(s) with {cap!r} but the team has {have}")
        return tuple(reasons)
