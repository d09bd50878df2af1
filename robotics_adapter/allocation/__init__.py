"""Epistemic task allocation and gossip: the genetic-algorithm allocator, an exact solver, the evaluator.

>>> from robotics_adapter.allocation import AllocationProblem, Robot, Task, allocate
>>> team = [Robot("uav1", ["aerial"], position=(0, 0)), Robot("ugv1", ["ground"], particles=[(6, 0)])]
>>> problem = AllocationProblem(team, [Task("door", (3, 0), {"aerial": 1, "ground": 1}, duration=2)])
>>> print(allocate(problem, seed=0))
allocation (ga): cost 22, feasible
  uav1  makespan 11: gossip ugv1 at particle 0 (arrive 6); task door (arrive 9, start 9, end 11)
  ugv1  makespan 11: task door (arrive 9, start 9, end 11)
"""

from robotics_adapter.allocation.choice import Allocator, Planner, Solver, plan
from robotics_adapter.allocation.exact import allocate_auto, solve_exact
from robotics_adapter.allocation.genetic import GAConfig, allocate, as_generator
from robotics_adapter.allocation.instances import random_problem
from robotics_adapter.allocation.objective import evaluate
from robotics_adapter.allocation.paper_ga import PAPER_GA, allocate_paper_ga
from robotics_adapter.allocation.problem import (
    AllocationProblem,
    Gossip,
    PerformTask,
    ReturnToBase,
    Robot,
    Step,
    Task,
    TravelTime,
    euclidean_travel_time,
)
from robotics_adapter.allocation.result import Allocation, RobotPlan, TimedStep

__all__ = [
    "Robot",
    "Task",
    "AllocationProblem",
    "PerformTask",
    "Gossip",
    "ReturnToBase",
    "Step",
    "TravelTime",
    "euclidean_travel_time",
    "allocate",
    "allocate_auto",
    "allocate_paper_ga",
    "PAPER_GA",
    "Allocator",
    "Solver",
    "plan",
    "Planner",
    "GAConfig",
    "as_generator",
    "solve_exact",
    "evaluate",
    "Allocation",
    "RobotPlan",
    "TimedStep",
    "random_problem",
]
