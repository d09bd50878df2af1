"""epiplan, the distribution's own name: the logic API of :mod:`del_core` at the top level, and the
robots as ``epiplan.robotics_adapter`` (imported on first use, so ``import epiplan`` stays light).

>>> import epiplan
>>> epiplan.parse("K[a] (p -> q)")
Knows<K[a] (p -> q)>
>>> epiplan.robotics_adapter.robot_names(("uav", "ugv", "ugv"))
('uav1', 'ugv1', 'ugv2')
"""

from __future__ import annotations

import importlib
from typing import Any

from del_core import *  # noqa: F403 - the logic API, re-exported
from del_core import __all__ as _logic

__all__ = [*_logic, "robotics_adapter"]  # noqa: F405 - robotics_adapter comes from __getattr__


def __getattr__(name: str) -> Any:
    if name == "robotics_adapter":
        return importlib.import_module("robotics_adapter")
    raise AttributeError(f"module 'epiplan' has no attribute {name!r}")
