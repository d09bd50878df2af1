"""Random allocation problems of a UAV/UGV team, shared by the benchmark, tests and examples.

>>> p = random_problem(0, n_robots=3, n_tasks=4)
>>> len(p.robots), len(p.tasks), p.infeasibility_reasons()
(3, 4, ())
"""

from __future__ import annotations

import numpy as np

from robotics_adapter.allocation.genetic import as_generator
from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task

__all__ = ["random_problem", "mission_problem"]


def _spot(rng: np.random.Generator, size: float) -> tuple[float, float]:
    x, y = np.round(rng.uniform(0, size, 2), 2)
    return float(x), float(y)


_NEEDS = ({"aerial": 1}, {"ground": 1}, {"aerial": 1, "ground": 1}, {"ground": 2})


def random_problem(
    seed: int | np.random.Generator | None,
    n_robots: int,
    n_tasks: int,
    *,
    size: float = 20.0,
    disconnected: float = 0.3,
    max_particles: int = 2,
    return_to_base: bool = False,
) -> AllocationProblem:
    """A random feasible problem in a ``size`` x ``size`` square.

    Robots alternate aerial (speed 2) and ground (speed 1), the first one connected; each other robot is
    disconnected with probability ``disconnected`` and then has 1..``max_particles`` particles. Tasks need
    one UAV, one UGV, one of each, or two UGVs (only kinds the team can do), last 0..5 s, and robots become
    free within 3 s.
    """
    rng = as_generator(seed)
    robots = []
    for i in range(n_robots):
        aerial = i % 2 == 0
        rid, caps, speed = (f"uav{i}", {"aerial"}, 2.0) if aerial else (f"ugv{i}", {"ground"}, 1.0)
        free = float(np.round(rng.uniform(0, 3), 2))
        if i > 0 and rng.random() < disconnected:
            k = int(rng.integers(1, max_particles + 1))
            parts = [_spot(rng, size) for _ in range(k)]
            robots.append(Robot(rid, caps, speed=speed, free_at=free, particles=parts))
        else:
            robots.append(Robot(rid, caps, speed=speed, free_at=free, position=_spot(rng, size)))
    n_ground = sum("ground" in r.capabilities for r in robots)
    n_aerial = len(robots) - n_ground
    kinds = [need for need in _NEEDS if need.get("ground", 0) <= n_ground and need.get("aerial", 0) <= n_aerial]
    tasks = [
        Task(
            f"t{t}",
            _spot(rng, size),
            kinds[int(rng.integers(len(kinds)))],
            duration=float(np.round(rng.uniform(0, 5), 2)),
        )
        for t in range(n_tasks)
    ]
    return AllocationProblem(robots, tasks, base=(0.0, 0.0), return_to_base=return_to_base)


_MISSION_NEEDS = ({"aerial": 1, "ground": 1}, {"ground": 2}, {"aerial": 2}, {"aerial": 1}, {"ground": 1})


def mission_problem(
    seed: int | np.random.Generator | None,
    n_robots: int,
    n_tasks: int,
    *,
    size: float = 20.0,
    p_disconnected: float = 0.6,
    return_to_base: bool = False,
) -> AllocationProblem:
    """A problem shaped like the ones a mission hands the allocator (the benchmark's instances).

    A random UAV/UGV make-up with at least one of each (when ``n_robots >= 2``); speeds 1-3 m/s, free
    within 3 s. The allocator (robot 0) is connected; with probability ``p_disconnected`` one or two
    other robots are disconnected, with 2 or 3 belief particles each. Tasks need one aerial and one
    ground robot, two ground, two aerial, or one of either (kinds the team can staff, the first three
    twice as likely), and last 1-5 s.

    >>> p = mission_problem(0, 4, 5)
    >>> len(p.robots), len(p.tasks), p.infeasibility_reasons()
    (4, 5, ())
    """
    rng = as_generator(seed)
    kinds = ["aerial", "ground"] + [str(k) for k in rng.choice(["aerial", "ground"], size=max(0, n_robots - 2))]
    kinds = [kinds[k] for k in rng.permutation(n_robots)] if n_robots >= 2 else ["ground"]
    lost: set[int] = set()
    if n_robots > 1 and rng.random() < p_disconnected:
        count = min(n_robots - 1, int(rng.integers(1, 3)))
        lost = {int(k) + 1 for k in rng.choice(n_robots - 1, size=count, replace=False)}
    robots = []
    for i, kind in enumerate(kinds):
        rid = f"{'uav' if kind == 'aerial' else 'ugv'}{i}"
        speed, free = float(np.round(rng.uniform(1, 3), 3)), float(np.round(rng.uniform(0, 3), 3))
        if i in lost:
            parts = [_spot(rng, size) for _ in range(int(rng.integers(2, 4)))]
            robots.append(Robot(rid, {kind}, speed=speed, free_at=free, particles=parts))
        else:
            robots.append(Robot(rid, {kind}, speed=speed, free_at=free, position=_spot(rng, size)))
    have = {k: kinds.count(k) for k in ("aerial", "ground")}
    needs = [need for need in _MISSION_NEEDS if all(have[k] >= v for k, v in need.items())]
    weights = np.array([2.0 if sum(need.values()) > 1 else 1.0 for need in needs])
    tasks = []
    for t in range(n_tasks):
        need = needs[int(rng.choice(len(needs), p=weights / weights.sum()))]
        tasks.append(Task(f"t{t}", _spot(rng, size), need, duration=float(np.round(rng.uniform(1, 5), 3))))
    return AllocationProblem(robots, tasks, base=(0.0, 0.0), return_to_base=return_to_base)
