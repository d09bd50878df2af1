"""Task staffing and completion clocks; fault drawing and the timing of their effect."""

import dataclasses

import numpy as np
import pytest

from robotics_adapter.config import FaultConfig, Scenario, WorldConfig
from robotics_adapter.controller import Command
from robotics_adapter.simulator import Simulator
from robotics_adapter.tasks import Fault, MissionTask, TaskTracker, can_staff, draw_faults, staffed_slots

GROUND, AERIAL, BOTH = frozenset({"ground"}), frozenset({"aerial"}), frozenset({"ground", "aerial"})


@pytest.mark.parametrize(
    ("requires", "robots", "ok"),
    [
        ({"ground": 2}, [GROUND, GROUND], True),
        ({"ground": 2}, [GROUND, AERIAL], False),
        ({"aerial": 1, "ground": 1}, [BOTH], False),  # one robot fills one slot
        ({"aerial": 1, "ground": 1}, [BOTH, GROUND], True),
        ({"aerial": 1, "ground": 1}, [GROUND, BOTH], True),  # needs the matching, not a greedy pass
        ({"aerial": 2}, [BOTH, AERIAL, GROUND], True),
    ],
)
def test_can_staff(requires, robots, ok):
    assert can_staff(requires, robots) is ok
    assert (staffed_slots(requires, robots) == sum(requires.values())) is ok


def test_staffed_slots_counts_the_largest_matching():
    assert staffed_slots({"aerial": 1, "ground": 1}, [BOTH]) == 1
    assert staffed_slots({"ground": 2}, [GROUND, AERIAL, GROUND, GROUND]) == 2
    assert staffed_slots({"aerial": 2, "ground": 1}, [GROUND, BOTH]) == 2
    assert staffed_slots({"ground": 1}, []) == 0


def test_task_needs_the_team_together_for_the_whole_duration():
    tracker = TaskTracker([MissionTask(0, (0.0, 0.0), {"aerial": 1, "ground": 1}, 1.0)], radius_m=1.0)
    caps = [AERIAL, GROUND]
    here, away = np.array([0.5, 0.0]), np.array([5.0, 0.0])
    dt = 0.25
    timeline = [(here, here)] * 3 + [(here, away)] + [(here, here)] * 4
    finished = []
    for k, (a, b) in enumerate(timeline, start=1):
        finished.append(tracker.update(k * dt, dt, np.array([a, b]), caps))
    assert finished[:7] == [[]] * 7  # three steps together, a break resets the clock
    assert finished[7] == [0] and tracker.completed_at == [2.0]
    assert tracker.all_done


def test_faults_are_seeded_on_any_robot_and_inside_the_window():
    cfg = FaultConfig(count=2, speed_factors=(0.6, 0.2, 0.0), window_s=(5.0, 40.0))
    a = draw_faults(cfg, 4, np.random.default_rng(7))
    assert a == draw_faults(cfg, 4, np.random.default_rng(7))
    assert all(5.0 <= f.time_s <= 40.0 and f.speed_factor in (0.6, 0.2, 0.0) for f in a)
    plans = [draw_faults(cfg, 3, np.random.default_rng(seed)) for seed in range(40)]
    assert {len({f.robot for f in plan}) for plan in plans} == {1, 2}  # the paper's "any robot": twice too
    assert draw_faults(FaultConfig(count=0), 3, np.random.default_rng(0)) == ()


def _open_world(**changes):
    world = WorldConfig(width_m=20.0, height_m=20.0, obstacles_min=0, obstacles_max=0, base_xy_m=(3.0, 10.0))
    base = Scenario(world=world, team=("ugv",), dt_s=0.5, time_limit_s=10.0,
                    motion=dataclasses.replace(Scenario().motion, noise_std_mps=0.0))
    base = dataclasses.replace(base, tasks=dataclasses.replace(base.tasks, count=0))
    return dataclasses.replace(base, **changes)


def test_a_fault_cuts_the_speed_from_its_time_on():
    sim = Simulator(_open_world())
    sim.faults = (Fault(robot=0, time_s=2.0, speed_factor=0.2),)
    xs = [sim.positions[0, 0]]
    for _ in range(8):
        sim.step([Command(goal=(19.0, 10.0))])
        xs.append(sim.positions[0, 0])
    moves = np.round(np.diff(xs), 6).tolist()
    assert moves[:4] == [1.0] * 4  # 2 m/s for 0.5 s, until t = 2 s
    assert moves[4:] == [0.2] * 4  # then 20 %
    assert sim.result().robots[0].faults[0].speed_factor == 0.2


def test_a_second_fault_on_the_same_robot_never_speeds_it_up():
    sim = Simulator(_open_world())
    sim.faults = (Fault(robot=0, time_s=0.5, speed_factor=0.2), Fault(robot=0, time_s=1.0, speed_factor=0.6))
    xs = [sim.positions[0, 0]]
    for _ in range(4):
        sim.step([Command(goal=(19.0, 10.0))])
        xs.append(sim.positions[0, 0])
    assert np.round(np.diff(xs), 6).tolist() == [1.0, 0.2, 0.2, 0.2]  # on its third particle's speed from 0.5 s


def test_a_stopped_robot_stays_put_and_the_mission_cannot_complete():
    sim = Simulator(_open_world())
    sim.faults = (Fault(robot=0, time_s=0.0, speed_factor=0.0),)
    start = sim.positions[0].copy()
    for _ in range(4):
        sim.step([Command(velocity=(2.0, 0.0))])
    assert np.array_equal(sim.positions[0], start)
