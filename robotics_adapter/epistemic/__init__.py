"""Epistemic layer of the robot team: each robot's beliefs grounded in del_core models."""

from robotics_adapter.epistemic.common import CommonEpoch, PlanLeg
from robotics_adapter.epistemic.grounding import (
    MAX_PRODUCT_WORLDS,
    STATUSES,
    EpistemicState,
    GroundingError,
    UnknownAtomError,
    product_model,
)
from robotics_adapter.epistemic.travel import GridTravelTimes

__all__ = ["STATUSES", "MAX_PRODUCT_WORLDS", "EpistemicState", "GroundingError", "UnknownAtomError", "product_model",
           "CommonEpoch", "PlanLeg", "GridTravelTimes"]
