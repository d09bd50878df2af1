"""Looking for teammates at their particles: ``perceive(i, ~track(j, b))`` where j is not, and the
place a teammate is believed to work at instead (a plan announced at a local meeting)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from del_core.language.syntax import Not
from robotics_adapter.allocation import Gossip
from robotics_adapter.controller import Group
from robotics_adapter.epistemic.atoms import Status, track
from robotics_adapter.methods.proposed.mind import Mind
from robotics_adapter.methods.proposed.tracks import set_on_track

if TYPE_CHECKING:
    from robotics_adapter.methods.proposed.controller import EpistemicController

__all__ = ["search", "task_site"]


def search(ctrl: EpistemicController, time_s: float, m: Mind, group: Group) -> bool:
    """Look for teammates at their particles; return whether one turned out lost."""
    epoch = m.epoch
    view = group[m.index]
    if epoch is None or m.status == Status.FAILED:
        return False
    lost = False
    for j in range(m.n):
        if j in group:
            m.away.pop(j, None)
            continue
        b = m.search_index(j)
        if b is None:
            continue
        away = task_site(ctrl, time_s, m, j)
        if away is not None:  # on its task: look there, and only there
            if float(np.hypot(*(view.position - away))) <= ctrl._perceive_radius:
                m.away.pop(j)  # not at its task: back to its particles
                lost |= any(isinstance(s, Gossip) and s.robot == ctrl.info.names[j] for s in m.plan)
            continue
        p = epoch.particle(j, b - 1)
        if float(np.hypot(*(view.position - p))) <= ctrl._perceive_radius:
            fact = Not(track(ctrl.info.names[j], b))
            sought = ctrl.minds[j]
            if sought.on_track == b:  # out of range of m, so more than the margin from its particle
                set_on_track(ctrl, time_s, sought, None, [sought])
            ctrl.knowledge.perceive(m.name, fact)
            ctrl._event(time_s, [m], "perceive", str(fact))
            if m.search_index(j) is None:
                lost = True
            elif any(isinstance(s, Gossip) and s.robot == ctrl.info.names[j] for s in m.plan):
                lost = True  # re-plan with the next particle
    return lost


def task_site(ctrl: EpistemicController, time_s: float, m: Mind, j: int) -> np.ndarray | None:
    """Where teammate j is believed to be because of the plan it left a meeting with (None: at its
    particles): until its task is known done or the time it needs has passed."""
    found = m.away.get(j)
    if found is None:
        return None
    until, xy = found
    if time_s > until:
        m.away.pop(j)
        return None
    return xy
