"""Invariants of the proposed method on random missions, checked step by step (design note, section 7).

* particles depend only on the epoch's snapshot: an epoch rebuilt independently from the same snapshot
  predicts the same particles, exactly (so p_ii,b = p_ji,b for every j);
* the common meeting place is one every common-belief particle can drive to;
* a robot's search index for a teammate only increases between two meetings of the pair;
* ``perceive(i, ~track(j, b))`` never fires while j is within ``perception_margin_m`` of its particle b;
* every component of the team model stays small;
* each robot knows its own status and track, and the tasks it heard of, as the controller has them;
* what every robot knows is true, of the world and of the others' states (:mod:`~robotics_adapter.epistemic.audit`);
* the simulator hands the controller only the views of one connected group.
"""

from __future__ import annotations

import dataclasses
import re

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from robotics_adapter.config import CommsConfig, Scenario, TaskConfig, WorldConfig
from robotics_adapter.epistemic.audit import audit
from robotics_adapter.epistemic.common import CommonEpoch
from robotics_adapter.epistemic.team import FLATTEN_ABOVE
from robotics_adapter.methods.proposed import EpistemicController
from robotics_adapter.missions import run_mission
from robotics_adapter.planning import joined
from robotics_adapter.simulator import Simulator

_TRACK = re.compile(r"~track\((\w+), (\d+)\)")


def _scenario(team: tuple[str, ...], faults: int) -> Scenario:
    base = Scenario(world=WorldConfig(width_m=30, height_m=30, obstacles_min=1, obstacles_max=3,
                                      obstacle_radius_m=(1.5, 3.0), base_xy_m=(4.0, 4.0)),
                    team=team, time_limit_s=60.0, tasks=TaskConfig(count=1, min_base_distance_m=8.0,
                                                                  requirements=({"ground": 1},)),
                    comms=CommsConfig(range_m=8.0))
    return dataclasses.replace(base, faults=dataclasses.replace(base.faults, count=faults, window_s=(2.0, 20.0)))


def _run_checked(scenario: Scenario, seed: int) -> tuple[Simulator, EpistemicController]:
    sim = Simulator(scenario, seed=seed)
    ctrl = EpistemicController()
    ctrl.reset(sim.info)
    sim.hooks = [ctrl.communicate]
    names = sim.names
    tol = scenario.epistemic.perception_margin_m
    nb = scenario.epistemic.particles
    last_index: dict[tuple[int, int], int] = {}
    seen_events = 0
    views = sim.views()
    rebuilt = False
    while True:
        commands = sim.decisions(ctrl, views)
        for event in ctrl.events[seen_events:]:
            match = _TRACK.fullmatch(event.text)
            if event.action == "perceive" and match:
                j = names.index(match.group(1))
                b = int(match.group(2))
                epoch = ctrl.minds[names.index(event.robots[0])].epoch
                assert epoch is not None
                gap = float(np.hypot(*(sim.positions[j] - epoch.particle(j, b - 1))))
                assert gap > tol, f"{event}: {names[j]} was {gap:.2f} m from its particle {b}"
        seen_events = len(ctrl.events)
        assert max(ctrl.knowledge.sizes().values()) <= FLATTEN_ABOVE
        for mind in ctrl.minds:
            # the mind's working fields never disagree with what its epistemic state says
            me, know = mind.name, ctrl.knowledge.holds
            assert know(me, f"K[{me}] status({me}, {mind.status})"), (sim.time_s, me, mind.status)
            on = [f"track({me}, {mind.on_track})"] if mind.on_track is not None else \
                [f"~track({me}, {b})" for b in range(1, nb + 1)]
            assert all(know(me, f"K[{me}] {x}") for x in on), (sim.time_s, me, mind.on_track)
            for tau in mind.tasks:
                assert know(me, f"K[{me}] present({tau})")
                assert know(me, f"K[{me}] done({tau})") == (tau in mind.done), (sim.time_s, me, tau)
            for j in range(len(names)):
                if j == mind.index:
                    continue
                if mind.epoch is None or j in mind.group:
                    last_index.pop((mind.index, j), None)
                    continue
                b = mind.search_index(j)
                b = nb + 1 if b is None else b
                assert b >= last_index.get((mind.index, j), 1)
                last_index[(mind.index, j)] = b
        epoch = next((m.epoch for m in ctrl.minds if m.epoch is not None), None)
        if epoch is not None and epoch.meeting is not None:  # every particle can get to the meeting place
            to = sim.info.grid.to_cell(epoch.meeting)
            for c in epoch.c:
                assert joined(epoch.map.occupied, sim.info.grid.to_cell(c), to), (sim.time_s, c, epoch.meeting)
        if epoch is not None and not rebuilt and epoch.time_s - epoch.t0 > 5.0:
            snapshot = ctrl._snapshot
            assert snapshot is not None and snapshot[0] == epoch.t0
            twin = CommonEpoch.from_snapshot(sim.info, *snapshot)
            twin.advance_to(epoch.time_s)
            assert np.array_equal(twin.particles(), epoch.particles())
            rebuilt = True
        outcome = sim.step(commands)
        views = outcome.views
        if outcome.terminated or outcome.truncated:
            return sim, ctrl


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), team=st.sampled_from([("uav", "ugv"), ("uav", "ugv", "ugv"), ("ugv", "ugv")]),
       faults=st.integers(0, 1))
def test_invariants_hold_on_every_step_of_random_missions(seed: int, team: tuple[str, ...], faults: int) -> None:
    _run_checked(_scenario(team, faults), seed)


@settings(max_examples=3, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 10_000), team=st.sampled_from([("uav", "ugv", "ugv"), ("uav", "uav", "ugv", "ugv")]),
       faults=st.integers(0, 2), picks=st.lists(st.floats(0.0, 1.0), min_size=3, max_size=3))
def test_what_robots_know_is_true_of_the_world_and_of_each_other(seed: int, team: tuple[str, ...], faults: int,
                                                                 picks: list[float]) -> None:
    """Factivity on random missions at random times: ``K[i] X`` only if X is so (the world's record), and
    ``K[i] K[k] X`` / ``B[k]`` / ``~K[k]`` / ``~B[k]`` only if k's own state agrees; no two robots know
    contradicting literals."""
    scenario = dataclasses.replace(_scenario(team, faults), time_limit_s=80.0)
    result = run_mission(scenario, "proposed", seed=seed)
    report = audit(result, [p * result.mission_time_s for p in picks])
    assert report.checks > 0 and report.failures == []


def test_a_team_that_starts_out_of_range_explores_from_the_briefing_and_knows_only_truths() -> None:
    """With a communication range below the robots' start spacing nobody is ever connected at the
    start: the common belief starts from the briefing (starts, top speeds, an unknown map), each robot
    loses contact at once, and what they know stays true."""
    scenario = dataclasses.replace(_scenario(("uav", "ugv", "ugv"), 0), comms=CommsConfig(range_m=0.5))
    result = run_mission(scenario, "proposed", seed=1)
    first = [e for e in result.events if e.time_s == 0.0]
    assert {e.action for e in first} == {"lose_contact"} and len(first) == 3
    report = audit(result, [0.0, result.mission_time_s / 2, result.mission_time_s])
    assert report.checks > 0 and report.failures == []
    _run_checked(scenario, 1)  # and every step's invariants
