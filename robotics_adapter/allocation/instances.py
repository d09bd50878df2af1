"""Random allocation problems of a UAV/UGV team, shared by the benchmark, tests and examples.

>>> p = random_problem(0, n_robots=3, n_tasks=4)
>>> len(p.robots), len(p.tasks), p.infeasibility_reasons()
(3, 4, ())
"""

from __future__ import annotations

import numpy as np

from robotics_adapter.allocation.genetic import as_generator
from robotics_adapter.allocation.problem import AllocationProblem, Robot, Task

__all__ = ["random_problem"]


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
