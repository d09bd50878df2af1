"""epiplan, the distribution's own name and its program: the logic API of :mod:`del_core` at the top
level, the robots as ``epiplan.robotics_adapter``, and the ``epiplan`` command (:mod:`epiplan.cli`).

Every name is imported on first use (PEP 562), so ``import epiplan`` and the command stay light.

>>> import epiplan
>>> epiplan.parse("K[a] (p -> q)")
Knows<K[a] (p -> q)>
>>> epiplan.robotics_adapter.robot_names(("uav", "ugv", "ugv"))
('uav1', 'ugv1', 'ugv2')
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

import del_core

if TYPE_CHECKING:  # what the lazy names are, for type checkers
    import robotics_adapter
    from del_core import *  # noqa: F403

__all__ = [*del_core.__all__, "robotics_adapter"]


def __getattr__(name: str) -> Any:
    if name == "robotics_adapter":
        return importlib.import_module("robotics_adapter")
    if name in del_core.__all__:
        return getattr(del_core, name)
    raise AttributeError(f"module 'epiplan' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *__all__})
