"""Lower bounds on a mission's work time: no team, however it plans, finishes its work sooner.

The work is done when every task is done and a share ``covered`` of the free cells is known. Three
floors, each ignoring obstacles on the way (straight lines are never longer) and every fault:

* **area**: the free area over the team's swath rate, the sum over robots of 2 x LiDAR range x top
  speed (the map cannot be swept faster);
* **reach**: a cell is known only once a robot came within LiDAR range of it, so the fastest robot,
  leaving the base at once, must at least bring the ``covered`` share of the free cells within range;
* **tasks**: each task needs, for each capability it requires, a robot of that capability within the
  task's radius for the task's duration: the nearest such robot's straight run from the base at its
  top speed, plus the duration.

:func:`work_bounds` gives all three; the largest is the mission's work bound.

>>> import numpy as np
>>> from robotics_adapter.geometry import GridSpec
>>> from robotics_adapter.tasks import MissionTask
>>> free = np.ones((10, 40), dtype=bool)   # a 40 m x 10 m strip, the base at its left end
>>> task = MissionTask(0, (35.0, 5.0), {"ground": 1}, 4.0)   # a UGV must drive 34 m at 2 m/s
>>> b = work_bounds(GridSpec(10, 40, 1.0), free, np.array([0.0, 5.0]), [6.0, 2.0], 5.0, covered=0.95,
...                 tasks=[task], capabilities=[["aerial"], ["ground"]], task_radius_m=1.0)
>>> round(b.area_s, 2), round(b.reach_s, 2), round(b.tasks_s, 2), round(b.work_s, 2)
(5.0, 5.46, 21.0, 21.0)
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from robotics_adapter.geometry import GridSpec
from robotics_adapter.tasks import MissionTask

__all__ = ["WorkBounds", "work_bounds"]


@dataclass(frozen=True, slots=True)
class WorkBounds:
    """The three floors of a mission's work time, in seconds (see the module's docstring)."""

    area_s: float
    reach_s: float
    tasks_s: float

    @property
    def work_s(self) -> float:
        """The largest floor: the work time no team can beat."""
        return max(self.area_s, self.reach_s, self.tasks_s)


def work_bounds(grid: GridSpec, free: np.ndarray, base_xy: np.ndarray, speeds_mps: Sequence[float],
                lidar_range_m: float, *, covered: float, tasks: Iterable[MissionTask] = (),
                capabilities: Sequence[Iterable[str]] = (), task_radius_m: float = 0.0) -> WorkBounds:
    """The floors for a team of robots with top speeds ``speeds_mps`` (and, per robot, ``capabilities``)
    leaving ``base_xy`` on the true map ``free``, with the true ``tasks``."""
    rows, cols = np.nonzero(free)
    area = len(rows) * grid.cell_m ** 2
    area_s = area / (2.0 * lidar_range_m * float(sum(speeds_mps)))
    fastest = max(speeds_mps)
    gap = np.maximum(np.hypot(*(grid.centers(rows, cols) - base_xy).T) - lidar_range_m, 0.0)
    needed = int(np.ceil(covered * len(gap) - 1e-9))
    reach_s = float(np.sort(gap)[needed - 1]) / fastest if needed > 0 else 0.0
    return WorkBounds(area_s, reach_s, _tasks_s(tasks, base_xy, speeds_mps, capabilities, task_radius_m))


def _tasks_s(tasks: Iterable[MissionTask], base_xy: np.ndarray, speeds_mps: Sequence[float],
             capabilities: Sequence[Iterable[str]], radius_m: float) -> float:
    tasks = list(tasks)
    if not tasks:
        return 0.0
    fastest: dict[str, float] = {}  # per capability, its fastest robot
    for speed, caps in zip(speeds_mps, capabilities, strict=True):
        for cap in caps:
            fastest[cap] = max(fastest.get(cap, 0.0), speed)
    floor = 0.0
    for task in tasks:
        if not all(fastest.get(cap, 0.0) > 0 for cap in task.requires):
            continue  # nobody can staff it: no floor from it
        run = max(float(np.hypot(*(np.asarray(task.position) - base_xy))) - radius_m, 0.0)
        floor = max(floor, run / min(fastest[cap] for cap in task.requires) + task.duration_s)
    return floor
