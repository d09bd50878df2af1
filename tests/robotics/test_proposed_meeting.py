"""Whom a robot waits for at the common meeting place, read off its epistemic state."""

from __future__ import annotations

from robotics_adapter.config import Scenario
from robotics_adapter.methods.proposed import EpistemicController
from robotics_adapter.methods.proposed.steering import expected
from robotics_adapter.simulator import Simulator


def test_the_meeting_expects_the_lost_and_those_on_particle_one_not_the_slowed_or_the_gone() -> None:
    """uav2 was announced going home; uav3 is believed on its first particle; ugv1 was found on none of
    its particles (it is away on work the common belief does not know of, and comes to the meeting like
    everybody); ugv2 was not at its first particle, so it is believed slowed, and a slowed robot goes
    home instead of to the meeting."""
    sim = Simulator(Scenario(team=("uav", "uav", "uav", "ugv", "ugv")), seed=0)
    ctrl = EpistemicController()
    ctrl.reset(sim.info)
    me = ctrl.minds[0]
    team = ctrl.knowledge
    statuses = {name: "exploring" for name in sim.info.names} | {"uav2": "returning"}
    team.reset(statuses, {name: 1 for name in sim.info.names}, (), ())
    team.lose_contact()
    team.assign(["ugv1"], [f"~track(ugv1, {b})" for b in (1, 2, 3)])  # away from its particles
    team.assign(["ugv2"], ["track(ugv2, 2)"])  # slowed
    for b in (1, 2, 3):
        team.perceive("uav1", f"~track(ugv1, {b})")
    team.perceive("uav1", "~track(ugv2, 1)")
    group = {0: sim.views()[0]}
    assert [me.search_index(j) for j in range(5)] == [1, 1, 1, None, 2]
    assert expected(ctrl, me, group) == ["uav3", "ugv1"]
    team.assign(["uav3"], ["~track(uav3, 1)", "~track(uav3, 2)", "~track(uav3, 3)"])
    team.perceive("uav1", "~track(uav3, 1)")  # uav3 was not at its first particle either: nobody else is coming
    assert expected(ctrl, me, group) == ["ugv1"]
