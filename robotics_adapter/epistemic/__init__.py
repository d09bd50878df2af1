"""Epistemic layer of the robot team: each robot's beliefs grounded in del_core models."""

from robotics_adapter.epistemic.grounding import (
    MAX_PRODUCT_WORLDS,
    STATUSES,
    EpistemicState,
    GroundingError,
    UnknownAtomError,
    product_model,
)

__all__ = ["STATUSES", "MAX_PRODUCT_WORLDS", "EpistemicState", "GroundingError", "UnknownAtomError", "product_model"]
