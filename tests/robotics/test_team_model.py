"""The team model: events keep every robot's knowledge true, untruthful events and unknown atoms are
refused in one line, and the paper's reading reads ``K`` as belief on the same model."""

from __future__ import annotations

import pytest

from del_core.errors import UnknownAgentError
from robotics_adapter.epistemic.readings import MissionKnowledge
from robotics_adapter.epistemic.team import FLATTEN_ABOVE, TeamModel
from robotics_adapter.epistemic.vocabulary import GroundingError, UnknownAtomError

ROBOTS = ("uav1", "ugv1", "ugv2")


def _apart() -> TeamModel:
    team = TeamModel(ROBOTS)
    team.lose_contact()
    return team


def test_the_paper_search_reads_soundly():
    team = _apart()
    team.assign(["ugv2"], ["track(ugv2, 2)"])              # ugv2 slows down, uav1 is not told
    team.perceive("uav1", "~track(ugv2, 1)")
    assert team.holds("uav1", "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & ~K[uav1] track(ugv2, 2)")
    assert team.holds("uav1", "B[uav1] B[ugv1] track(ugv2, 1)")  # no news reached ugv1: belief, not knowledge
    assert team.holds("ugv2", "B[ugv2] B[uav1] track(ugv2, 1) & ~K[ugv2] B[uav1] track(ugv2, 1)")
    team.assign(["ugv1", "ugv2"], ["status(ugv1, tasking)"])  # ugv2 was with ugv1 when it took a task
    team.meet(["uav1", "ugv2"], ["status(ugv2, exploring)", "track(ugv2, 2)"], ["status(ugv1, tasking)"])
    assert team.holds("uav1", "C[uav1,ugv2] track(ugv2, 2)")
    assert team.holds("uav1", "B[uav1] status(ugv1, tasking) & ~K[uav1] status(ugv1, tasking)")  # heard
    team.part(["uav1"], {"ugv2": 2})
    assert team.holds("uav1", "B[uav1] track(ugv2, 2) & ~K[uav1] track(ugv2, 2)")
    assert team.holds("ugv2", "K[ugv2] track(ugv2, 2) & ~K[ugv2] K[uav1] track(ugv2, 2)")


def test_a_task_nobody_mentioned_may_be_found_or_done_for_all_anyone_knows():
    team = _apart()
    assert team.holds("ugv1", "B[ugv1] ~done(tau2) & ~K[ugv1] ~done(tau2) & ~K[ugv1] ~present(tau2)")
    team.discover(["uav1"], ["tau1"])                        # an ontic change: tau1 now names a task
    assert team.truth("present(tau1)") and team.holds("uav1", "K[uav1] present(tau1)")
    assert team.holds("ugv1", "~K[ugv1] present(tau1)")
    team.discover(["ugv1"], ["tau1"])                        # found again by someone else: an observation
    assert team.holds("ugv1", "K[ugv1] present(tau1)")


def test_untruthful_events_and_unknown_atoms_are_refused_in_one_line():
    team = _apart()
    with pytest.raises(GroundingError, match="untruthful event: uav1 perceives ~track\\(ugv2, 1\\)"):
        team.perceive("uav1", "~track(ugv2, 1)")             # ugv2 is on its first particle
    with pytest.raises(GroundingError, match="contradictory facts"):
        team.assign(["ugv1"], ["track(ugv1, 1)", "track(ugv1, 2)"])
    with pytest.raises(UnknownAtomError, match="unknown atom flying\\(uav1\\)"):
        team.holds("uav1", "K[uav1] flying(uav1)")
    with pytest.raises(UnknownAgentError, match="ugv9"):
        team.assign(["ugv9"], ["done(tau1)"])
    with pytest.raises(GroundingError, match="a fact must be a literal"):
        team.perceive("uav1", "present(tau1) & done(tau1)")
    with pytest.raises(GroundingError, match="cannot lose sight of itself"):
        team.part(["uav1"], {"uav1": 1})


def test_components_stay_small_under_many_private_events():
    team = _apart()
    for k in range(40):
        robot = ROBOTS[k % 3]
        team.assign([robot], [f"status({robot}, {'tasking' if k % 2 else 'exploring'})"])
        team.upgrade([ROBOTS[(k + 1) % 3]], [f"status({robot}, returning)"])
    assert max(team.sizes().values()) <= FLATTEN_ABOVE
    assert team.holds("uav1", "K[uav1] status(uav1, tasking) | K[uav1] status(uav1, exploring)")


def test_the_paper_reading_reads_knowledge_as_belief():
    sound, paper = MissionKnowledge("sound", ROBOTS, 3), MissionKnowledge("paper", ROBOTS, 3)
    for k in (sound, paper):
        k.lose_contact()
        k.record(1.0)
    question = "K[uav1] track(ugv2, 1)"
    assert not sound.holds_at("uav1", 1.0, question) and paper.holds_at("uav1", 1.0, question)
