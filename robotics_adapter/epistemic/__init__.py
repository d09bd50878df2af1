"""Epistemic layer of the robot team: the team's situation as one pointed del_core model, each robot's
state its view of it (``team``), the readings of ``K`` (``readings``), the world's record (``truth``),
the factivity audit (``audit``), the common belief's particles (``common``) and travel times (``travel``)."""

from del_core.explicit.factored import MAX_PRODUCT_WORLDS, product_model
from robotics_adapter.epistemic.atoms import STATUSES, Status
from robotics_adapter.epistemic.common import CommonEpoch, PlanLeg
from robotics_adapter.epistemic.readings import MissionKnowledge, Reading
from robotics_adapter.epistemic.team import TeamModel, TeamSnapshot
from robotics_adapter.epistemic.travel import GridTravelTimes
from robotics_adapter.epistemic.vocabulary import GroundingError, UnknownAtomError

__all__ = ["STATUSES", "Status", "MAX_PRODUCT_WORLDS", "product_model", "TeamModel", "TeamSnapshot",
           "MissionKnowledge", "Reading", "GroundingError", "UnknownAtomError", "CommonEpoch", "PlanLeg",
           "GridTravelTimes"]
