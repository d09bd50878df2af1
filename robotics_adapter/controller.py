"""The strategy-agnostic interface: what a robot knows (:class:`RobotView`), what it may ask for
(:class:`Command`), and the :class:`Controller` that turns the one into the other.

The simulator hands each robot's view to the controller every step; a controller must decide for
robot ``i`` from ``views[i]`` alone, plus the views of robots in ``views[i].component`` (they are in
communication, so anything they know they can tell). ``communicate`` is the hook called once per
connected component per step, after the simulator has merged the members' maps and task lists.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from robotics_adapter.config import RobotType
from robotics_adapter.geometry import GridSpec
from robotics_adapter.mapping import OccupancyGrid

__all__ = ["KnownTask", "Sighting", "RobotView", "Command", "MissionInfo", "Controller"]


@dataclass(frozen=True, slots=True)
class KnownTask:
    """A task as a robot knows it: where, what it needs, how long, when first seen, and whether done."""

    id: int
    position: tuple[float, float]
    requires: Mapping[str, int]
    duration_s: float
    discovered_at_s: float
    completed: bool = False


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


class Controller(ABC):
    """A strategy: decides each robot's :class:`Command` from what that robot knows."""

    name = "controller"

    def reset(self, info: MissionInfo) -> None:  # noqa: B027 - optional hook
        """Called once at the start of a mission."""

    def communicate(self, time_s: float, members: tuple[int, ...], views: Sequence[RobotView]) -> None:  # noqa: B027
        """Called once per connected component (two or more robots) per step: exchange messages."""

    @abstractmethod
    def decide(self, time_s: float, views: Sequence[RobotView]) -> list[Command]:
        """One command per robot, in robot order."""
