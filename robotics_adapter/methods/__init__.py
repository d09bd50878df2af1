"""The team strategies selectable by name: ``proposed``, ``ideal``, ``flock`` and ``reference``.

A method is a controller and the communication it assumes: ``ideal`` is the proposed controller (same
planner, coverage and GA) with communication across the whole world, so the team is always connected
and no particles are needed; ``flock`` keeps the team connected by moving together.

>>> sorted(METHODS)
['flock', 'ideal', 'proposed', 'reference']
>>> make_controller("ideal").name, METHODS["ideal"].global_comms
('proposed', True)
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from del_core.errors import ConfigError
from robotics_adapter.config import Scenario
from robotics_adapter.controller import Controller
from robotics_adapter.methods.flock import FlockController
from robotics_adapter.methods.proposed import EpistemicController, Mind
from robotics_adapter.reference import ReferenceController

__all__ = ["METHODS", "Method", "make_controller", "method_scenario", "EpistemicController", "FlockController",
           "Mind"]


@dataclass(frozen=True, slots=True)
class Method:
    """A named strategy: how to make its controller, and whether it assumes communication everywhere."""

    name: str
    controller: Callable[[], Controller]
    global_comms: bool = False

    def scenario(self, scenario: Scenario) -> Scenario:
        """``scenario`` as this method runs it (global communication switched on for ``ideal``)."""
        if not self.global_comms:
            return scenario
        return dataclasses.replace(scenario, comms=dataclasses.replace(scenario.comms, global_=True))


METHODS: dict[str, Method] = {m.name: m for m in (
    Method("proposed", EpistemicController),
    Method("ideal", EpistemicController, global_comms=True),
    Method("flock", FlockController),
    Method("reference", ReferenceController),
)}


def _method(name: str) -> Method:
    try:
        return METHODS[name]
    except KeyError:
        raise ConfigError(f"unknown method {name!r} (known: {', '.join(sorted(METHODS))})") from None


def make_controller(method: str) -> Controller:
    """A fresh controller for a method name; :class:`ConfigError` naming the known ones otherwise."""
    return _method(method).controller()


def method_scenario(method: str, scenario: Scenario) -> Scenario:
    """The scenario as ``method`` runs it (see :class:`Method`)."""
    return _method(method).scenario(scenario)
