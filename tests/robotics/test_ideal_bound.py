"""Ideal as the upper bound it is meant to be (issue 21): with global communication the team sees a
robot slow down, re-plans and gives it a smaller share of the map; and every mission record carries
the times Table I is read in."""

from __future__ import annotations

import dataclasses

from robotics_adapter import Scenario, run_mission
from robotics_adapter.config import FaultConfig, PlacedFault


def _slowed(factor: float = 0.2) -> Scenario:
    faults = FaultConfig(placed=(PlacedFault(robot="ugv2", time_s=5.0, factor=factor),))
    return dataclasses.replace(Scenario(team=("uav", "ugv", "ugv")), faults=faults, seed=3)


def test_under_ideal_a_fault_seen_by_everyone_triggers_a_new_plan_when_tasks_are_open():
    scenario = dataclasses.replace(_slowed(0.6), faults=FaultConfig(
        placed=(PlacedFault(robot="ugv2", time_s=40.0, factor=0.6),)))
    result = run_mission(scenario, "ideal")
    discovered = [t.discovered_at_s for t in result.tasks if t.discovered_at_s is not None]
    open_at_fault = any(t.discovered_at_s is not None and t.discovered_at_s <= 40.0 and
                        (t.completed_at_s is None or t.completed_at_s > 40.2) for t in result.tasks)
    plans = [e.time_s for e in result.events if e.action == "allocate" and 40.0 <= e.time_s <= 40.0 + 2 * result.dt_s]
    assert discovered and (plans or not open_at_fault)


def test_every_record_carries_the_times_of_table_i():
    result = run_mission(Scenario(), "proposed", seed=2)
    times = result.to_dict()["times"]
    assert result.completed
    assert times["tasks_done_s"] <= times["work_s"] and times["covered_s"] <= times["work_s"]
    assert times["work_s"] <= times["home_s"] == result.to_dict()["mission_time_s"]
    assert times["covered_threshold"] == 0.95
    # the bound: a 50 m x 50 m world, 5 m LiDAR, 6 + 2 + 2 m/s: at most 2,500 / 100 = 25 s
    assert 15.0 < times["coverage_bound_s"] <= 25.0 < times["covered_s"]
    # the work bound is the largest floor, and no mission beats it
    floors = (times["coverage_bound_s"], times["reach_bound_s"], times["tasks_bound_s"])
    assert times["work_bound_s"] == max(floors) and min(floors) > 0.0
    assert times["tasks_done_s"] >= times["tasks_bound_s"] and times["work_s"] >= times["work_bound_s"]


def test_the_reach_bound_is_the_covered_share_of_the_cells_run_to_at_top_speed():
    import numpy as np

    from robotics_adapter.bounds import work_bounds
    from robotics_adapter.geometry import GridSpec

    free = np.zeros((20, 20), dtype=bool)
    free[0, :] = True  # one row of 20 cells, the base at its left end, a 1 m LiDAR, a 2 m/s robot
    grid, base = GridSpec(20, 20, 1.0), np.array([0.0, 0.5])
    half = work_bounds(grid, free, base, [2.0], 1.0, covered=0.5)
    whole = work_bounds(grid, free, base, [2.0], 1.0, covered=1.0)
    assert half.reach_s == (9.5 - 1.0) / 2.0 and whole.reach_s == (19.5 - 1.0) / 2.0
    assert half.area_s == whole.area_s == 20.0 / (2.0 * 1.0 * 2.0) and half.tasks_s == 0.0
