"""The team strategies (``Controller``s) selectable by name: ``proposed`` and ``reference``.

>>> sorted(METHODS)
['proposed', 'reference']
>>> make_controller("proposed").name
'proposed'
"""

from __future__ import annotations

from collections.abc import Callable

from del_core.errors import ConfigError
from robotics_adapter.controller import Controller
from robotics_adapter.methods.proposed import BeliefHistory, EpistemicController, Mind, PlanStep
from robotics_adapter.reference import ReferenceController

__all__ = ["METHODS", "make_controller", "EpistemicController", "Mind", "BeliefHistory", "PlanStep"]

METHODS: dict[str, Callable[[], Controller]] = {
    "proposed": EpistemicController,
    "reference": ReferenceController,
}


def make_controller(method: str) -> Controller:
    """A fresh controller for a method name; :class:`ConfigError` naming the known ones otherwise."""
    try:
        return METHODS[method]()
    except KeyError:
        raise ConfigError(f"unknown method {method!r} (known: {', '.join(sorted(METHODS))})") from None
