"""A robot's own track: faults change the particle it steers by, and ``track(i, b)`` is true while it
explores by particle b within the perception margin of it (the group sees each change)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from robotics_adapter.controller import Group, RobotView
from robotics_adapter.epistemic.atoms import on_particle
from robotics_adapter.methods.proposed.mind import Mind
from robotics_adapter.methods.proposed.plans import (
    assignment_text,
)

if TYPE_CHECKING:
    from robotics_adapter.methods.proposed.controller import EpistemicController

__all__ = ["note_faults", "refresh_tracks", "set_on_track"]


def note_faults(ctrl: EpistemicController, time_s: float, mind: Mind, view: RobotView) -> bool:
    """Take a change of the robot's speed factor (a fault) into its mind; return whether there was one."""
    if view.speed_factor == mind.factor:
        return False
    mind.factor = view.speed_factor
    factors = ctrl.info.epistemic.speed_factors
    feasible = [b + 1 for b, f in enumerate(factors) if f <= mind.factor + 1e-9]
    mind.track = feasible[0] if feasible and mind.factor > 0 else None
    if mind.factor <= 0:
        mind.plan = []
    return True


def refresh_tracks(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group) -> None:
    """The truth of ``track``: a robot is on particle b while it steers by b and is within the
    perception margin of it (connected to everyone, the particles are the robots themselves). The
    group sees a member's change."""
    epoch = minds[0].epoch
    margin = ctrl.info.epistemic.perception_margin_m
    for m in minds:
        on = m.track
        if on is not None and epoch is not None:
            gap = float(np.hypot(*(group[m.index].position - epoch.particle(m.index, on - 1))))
            on = on if m.steering and gap <= margin else None
        if on != m.on_track:
            set_on_track(ctrl, time_s, m, on, minds)


def set_on_track(ctrl: EpistemicController, time_s: float, m: Mind, on: int | None, witnesses: list[Mind]) -> None:
    m.on_track = on
    facts = on_particle(m.name, on, m.nb)
    ctrl.knowledge.assign([x.name for x in witnesses], facts)
    ctrl._event(time_s, witnesses, "assign", assignment_text(facts))
    ctrl.truth.note(time_s, m.name, m.status, m.on_track)
