"""Grounding epistemic logic in a heterogeneous UAV/UGV team: simulator, beliefs, allocation, gossip."""

from robotics_adapter import allocation as _allocation
from robotics_adapter.allocation import *  # noqa: F403  (re-exported public API)

__all__: list[str] = list(_allocation.__all__)
