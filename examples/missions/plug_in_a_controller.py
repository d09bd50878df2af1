"""Plug a strategy into the simulator: a greedy controller against the reference one.

The greedy controller sends every robot to the nearest frontier cell of its own map, ignoring its
teammates (no Voronoi partition), then home; it never heads for a task, so it finishes one only by
chance. Both see exactly the same seeded world.

    python examples/missions/plug_in_a_controller.py [SCENARIO.toml] [--seed N]
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping

import numpy as np

from robotics_adapter import (
    Command,
    Controller,
    MissionInfo,
    ReferenceController,
    RobotView,
    Scenario,
    load_scenario,
    run_mission,
)


class NearestFrontier(Controller):
    """Each robot: the nearest frontier cell of its own map, or home when there is none."""

    name = "nearest-frontier"

    def reset(self, info: MissionInfo) -> None:
        self.grid = info.grid

    def decide(self, time_s: float, group: Mapping[int, RobotView]) -> dict[int, Command]:
        """Called once per connected group with the members' views only."""
        commands = {}
        for robot, view in group.items():
            cells = np.argwhere(view.map.frontiers())
            if len(cells) == 0:
                commands[robot] = Command(goal=(float(view.home[0]), float(view.home[1])))
                continue
            points = self.grid.centers(cells[:, 0], cells[:, 1])
            nearest = points[np.argmin(np.hypot(*(points - view.position).T))]
            commands[robot] = Command(goal=(float(nearest[0]), float(nearest[1])))
        return commands


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenario", nargs="?", help="scenario TOML (default: the paper's values)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    print(f"{scenario.name}, seed {args.seed}, team {','.join(scenario.team)}")
    for controller in (NearestFrontier(), ReferenceController()):
        result = run_mission(scenario, controller, seed=args.seed)
        explored = next((t for t, c in result.coverage if c >= 0.95), None)
        done = sum(t.completed_at_s is not None for t in result.tasks)
        print(f"  {controller.name:>16}: 95 % explored at {explored if explored is not None else '-'} s, "
              f"{done}/{len(result.tasks)} tasks, {'completed' if result.completed else 'not completed'} "
              f"at {result.mission_time_s:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
