"""Running a whole mission with a method chosen by name or a :class:`Controller` of your own.

>>> from robotics_adapter.config import Scenario, WorldConfig
>>> scenario = Scenario(world=WorldConfig(width_m=20, height_m=20, obstacles_min=1, obstacles_max=2),
...                     time_limit_s=20.0)
>>> result = run_mission(scenario, "reference", seed=3)
>>> result.method, result.seed, result.mission_time_s <= 20.0
('reference', 3, True)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from robotics_adapter.config import Scenario
from robotics_adapter.controller import Controller
from robotics_adapter.methods import make_controller, method_scenario
from robotics_adapter.results import MissionResult
from robotics_adapter.simulator import Simulator

__all__ = ["run_mission"]


def run_mission(scenario: Scenario, method: str | Controller = "proposed", seed: int | None = None,
                frame_every_s: float | None = None,
                progress: Callable[[float], None] | None = None, knowledge: str | None = None) -> MissionResult:
    """Run a whole mission of ``scenario`` with a method name (``"proposed"``, ``"ideal"``, ``"flock"``,
    ``"reference"``; ``ideal`` switches global communication on) or a controller. ``knowledge``
    (``"sound"`` or ``"paper"``) overrides the scenario's ``epistemic.knowledge`` reading."""
    if knowledge is not None:
        scenario = scenario.with_knowledge(knowledge)
    if isinstance(method, str):
        controller, scenario = make_controller(method), method_scenario(method, scenario)
    else:
        controller = method
    result = Simulator(scenario, seed=seed, frame_every_s=frame_every_s).run(controller, progress)
    return dataclasses.replace(result, method=method if isinstance(method, str) else controller.name)
