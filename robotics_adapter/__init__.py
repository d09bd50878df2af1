"""Grounding epistemic logic in a heterogeneous UAV/UGV team: simulator, beliefs, allocation, gossip."""

from robotics_adapter import allocation as _allocation
from robotics_adapter.allocation import *  # noqa: F403  (re-exported public API)
from robotics_adapter.comms import comm_adjacency, components
from robotics_adapter.config import (
    CommsConfig,
    EpistemicConfig,
    FaultConfig,
    MappingConfig,
    MotionConfig,
    RobotType,
    Scenario,
    SensingConfig,
    TaskConfig,
    WorldConfig,
    load_scenario,
    robot_names,
    scenario_from_dict,
)
from robotics_adapter.controller import Command, Controller, KnownTask, MissionInfo, RobotView, Sighting
from robotics_adapter.coverage import frontier_goal, frontier_utility, meeting_point, weighted_voronoi
from robotics_adapter.geometry import GridSpec
from robotics_adapter.mapping import OccupancyGrid, TeamMaps, frontier_mask
from robotics_adapter.methods import METHODS, EpistemicController, make_controller
from robotics_adapter.missions import run_mission
from robotics_adapter.navigation import Navigator
from robotics_adapter.planning import astar, smooth_path
from robotics_adapter.reference import ReferenceController
from robotics_adapter.results import MissionResult
from robotics_adapter.sensing import cast_rays, visible
from robotics_adapter.simulator import Frame, Simulator, StepResult
from robotics_adapter.tasks import Fault, MissionTask
from robotics_adapter.world import World, generate_world

__all__: list[str] = list(_allocation.__all__)  # Robot, Task, AllocationProblem, allocate, ...
__all__ += [
    "Scenario", "WorldConfig", "RobotType", "SensingConfig", "MappingConfig", "CommsConfig", "TaskConfig",
    "FaultConfig", "MotionConfig", "load_scenario", "scenario_from_dict",
    "World", "generate_world", "GridSpec", "MissionTask", "Fault",
    "cast_rays", "visible", "OccupancyGrid", "TeamMaps", "frontier_mask",
    "weighted_voronoi", "frontier_utility", "frontier_goal", "meeting_point",
    "astar", "smooth_path", "Navigator", "comm_adjacency", "components",
    "Controller", "Command", "RobotView", "KnownTask", "Sighting", "MissionInfo", "ReferenceController",
    "Simulator", "StepResult", "Frame", "run_mission", "MissionResult",
    "METHODS", "EpistemicController", "make_controller", "robot_names", "EpistemicConfig",
]
