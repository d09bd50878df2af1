"""The strategy-agnostic interface: what a robot knows (:class:`RobotView`), what it may ask for
(:class:`Command`), and the :class:`Controller` that turns the one into the other.

The seam is structural: every step the simulator calls ``decide`` once per connected component
with the views of that component's members only (a mapping robot index -> view), so a controller
cannot read the view of a robot it is not in communication with. ``communicate`` is called once per
component of two or more robots, after the simulator has merged the members' maps and task lists.
A controller that keeps epistemic states returns a :class:`MissionLog` from ``log()``.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Protocol

import numpy as np

from robotics_adapter.allocation.choice import Allocator, Solver
from robotics_adapter.config import EpistemicConfig, RobotType
from robotics_adapter.geometry import GridSpec
from robotics_adapter.mapping import OccupancyGrid

if TYPE_CHECKING:
    from robotics_adapter.epistemic.truth import TruthRecord

__all__ = ["KnownTask", "Sighting", "RobotView", "Command", "MissionInfo", "Controller", "Event", "MissionLog",
           "BeliefTimeline", "Group", "Overlay", "ParticleView"]


@dataclass(frozen=True, slots=True)
class KnownTask:
    """A task as a robot knows it: where, what it needs, how long, when first seen, whether done, its
    name in formulas (``tau1``, ``tau2``, ... in the order the team first discovered the tasks), and the
    ids of the tasks that must be done before it."""

    id: int
    position: tuple[float, float]
    requires: Mapping[str, int]
    duration_s: float
    discovered_at_s: float
    completed: bool = False
    name: str = ""
    after: tuple[int, ...] = ()


@dataclass(frozen=True, slots=True)
class Sighting:
    """Where a robot knows a teammate was, and when (its last contact, direct or relayed)."""

    position: tuple[float, float]
    time_s: float


@dataclass(frozen=True, slots=True)
class RobotView:
    """Everything robot ``id`` knows at time ``time_s``; ``map`` is its live occupancy grid (read only)."""

    id: int
    type: str
    capabilities: frozenset[str]
    coverage_weight: float
    position: np.ndarray
    speed_mps: float
    speed_factor: float
    home: np.ndarray
    time_s: float
    map: OccupancyGrid
    tasks: Mapping[int, KnownTask]
    teammates: Mapping[int, Sighting]
    component: tuple[int, ...]
    nav_status: str
    name: str = ""
    nav_goal: np.ndarray | None = None  # the goal ``nav_status`` is about (metres), None when holding


@dataclass(frozen=True, slots=True)
class Command:
    """Drive to ``goal`` (metres, through A* and the APF), or apply ``velocity`` directly, or hold (neither)."""

    goal: tuple[float, float] | None = None
    velocity: tuple[float, float] | None = None


@dataclass(frozen=True, slots=True)
class MissionInfo:
    """What every robot knows before deployment: the map frame, the base, the team and the rules."""

    grid: GridSpec
    base_xy: np.ndarray
    base_radius_m: float
    team: tuple[str, ...]
    robot_types: Mapping[str, RobotType]
    starts: np.ndarray
    dt_s: float
    task_radius_m: float
    lidar_range_m: float
    comms_range_m: float
    names: tuple[str, ...] = ()
    epistemic: EpistemicConfig = field(default_factory=EpistemicConfig)
    motion: Any = None
    mapping: Any = None
    allocator: Allocator = Allocator.AUTO
    tasks_known: int | None = None  # how many tasks there are, when known before deployment

    def all_tasks_done(self, done: int) -> bool:
        """Whether a robot that knows ``done`` tasks done knows there is nothing left to look for (only
        when the number of tasks is known before deployment).

        >>> import dataclasses
        >>> from robotics_adapter.geometry import GridSpec
        >>> info = MissionInfo(GridSpec(2, 2, 1.0), np.zeros(2), 1.0, (), {}, np.zeros((0, 2)), 0.2, 1.0, 5.0, 10.0,
        ...                    tasks_known=1)
        >>> unknown = dataclasses.replace(info, tasks_known=None)
        >>> info.all_tasks_done(0), info.all_tasks_done(1), unknown.all_tasks_done(1)
        (False, True, False)
        """
        return self.tasks_known is not None and done >= self.tasks_known


Group = Mapping[int, RobotView]
"""The views of one connected component's members, by robot index."""


@dataclass(frozen=True, slots=True)
class Event:
    """One step of a mission's epistemic story: at ``time_s`` the states of ``robots`` changed by ``action``
    (``lose_contact``, ``perceive``, ``announce``, ``assign``, ``reset`` or ``allocate``); ``text`` is the formula
    perceived or announced, the facts assigned (``atom := true, ...``) or the plan."""

    time_s: float
    robots: tuple[str, ...]
    action: str
    text: str

    def to_dict(self) -> dict[str, Any]:
        return {"time_s": round(self.time_s, 3), "robots": list(self.robots), "action": self.action,
                "text": self.text}


class BeliefTimeline(Protocol):
    """Each robot's epistemic state over time."""

    def holds(self, robot: str, time_s: float, formula: Any) -> bool:
        """Whether ``formula`` holds in ``robot``'s state after every event with ``time <= time_s``."""
        ...


@dataclass(frozen=True, slots=True)
class ParticleView:
    """One robot's particles on a frame: ``particles`` ``(N, N_b, 2)`` of its last common epoch (row j:
    robot j's particles; its own row are its empathy particles, what the others believe of it), and
    ``follows[j]``, the particle (1-based) it believes robot j follows (its own entry: the one it
    steers by; None: lost, or stopped). Particles before ``follows[j]`` are ruled out."""

    particles: np.ndarray
    follows: tuple[int | None, ...]


@dataclass(frozen=True, slots=True)
class Overlay:
    """What a controller wants drawn on a frame: particles ``(N, N_b, 2)`` of the common belief (None
    while everyone is connected), the meeting place, each robot's status, one line per robot of who it
    believes is where (e.g. ``uav1: ugv2@2 ugv1@1``), and each robot's own :class:`ParticleView`
    (None while it is connected to everyone)."""

    particles: np.ndarray | None
    meeting: np.ndarray | None
    statuses: tuple[str, ...]
    beliefs: tuple[str, ...]
    views: tuple[ParticleView | None, ...] = ()


@dataclass(slots=True)
class MissionLog:
    """What an epistemic controller leaves behind: the event list and the belief timeline."""

    events: list[Event] = field(default_factory=list)
    beliefs: BeliefTimeline | None = None
    truth: TruthRecord | None = None  # each robot's own status and track over time


class Controller(ABC):
    """A strategy: decides each robot's :class:`Command` from what that robot knows."""

    name = "controller"

    def reset(self, info: MissionInfo) -> None:  # noqa: B027 - optional hook
        """Called once at the start of a mission."""

    def communicate(self, time_s: float, group: Group) -> None:  # noqa: B027
        """Called once per connected component (two or more robots) per step: exchange messages."""

    @abstractmethod
    def decide(self, time_s: float, group: Group) -> Mapping[int, Command]:
        """One command for each member of the connected component ``group`` (and for no one else)."""

    def log(self) -> MissionLog | None:
        """The epistemic story of the mission so far (None: this controller keeps no beliefs)."""
        return None

    def plans_by_solver(self) -> Mapping[Solver, int]:
        """How many plans each allocation solver has made so far (empty: this controller allocates nothing)."""
        return {}

    def overlay(self) -> Overlay | None:
        """What to draw on top of the next frame (None: nothing)."""
        return None


def component_views(views: Sequence[RobotView]) -> list[Group]:
    """Split a list of views into the groups ``decide`` receives (by ``component``).

    Used by callers that drive :meth:`Simulator.step` themselves.
    """
    groups: dict[tuple[int, ...], dict[int, RobotView]] = {}
    for view in views:
        groups.setdefault(view.component, {})[view.id] = view
    return [groups[key] for key in sorted(groups)]
