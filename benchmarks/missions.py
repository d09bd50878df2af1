"""Whole missions: simulated seconds per wall second for proposed, ideal and flock at 3, 5 and 8 robots.

The issue's mission: seed 11 on the default 50 m x 50 m world, teams uav x1 ugv x2, uav x2 ugv x3 and
uav x3 ugv x5. Prints, per method and team, the mission time, the wall time, the speed (x real time),
the wall time per robot-step, and the speed judged on the reference machine (times the calibration
factor of :mod:`calibration`, measured right before each mission: this machine's speed drifts).
Target: 8-robot proposed >= 50x real time on the reference machine; 3 and 5 robots faster; ideal and
flock no slower than proposed per robot-step.

    python benchmarks/missions.py [--seeds 11] [--teams 3 5 8] [--methods proposed ideal flock]
"""

from __future__ import annotations

import argparse
import time

from calibration import machine_factor

from robotics_adapter import Scenario
from robotics_adapter.missions import run_mission

TEAMS: dict[int, tuple[str, ...]] = {
    3: ("uav",) + ("ugv",) * 2,
    5: ("uav",) * 2 + ("ugv",) * 3,
    8: ("uav",) * 3 + ("ugv",) * 5,
}
TARGET = 50.0


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[11])
    parser.add_argument("--teams", type=int, nargs="+", default=[3, 5, 8], choices=sorted(TEAMS))
    parser.add_argument("--methods", nargs="+", default=["proposed", "ideal", "flock"])
    args = parser.parse_args(argv)
    print(f"{'method':>9} {'robots':>6} {'seed':>4} {'done':>4} {'sim s':>7} {'wall s':>7} {'x real':>7} "
          f"{'us/robot-step':>13} {'factor':>6} {'x real (ref)':>12}")
    for method in args.methods:
        for n in args.teams:
            for seed in args.seeds:
                scenario = Scenario(team=TEAMS[n])
                factor = machine_factor()
                start = time.perf_counter()
                result = run_mission(scenario, method, seed=seed)
                wall = time.perf_counter() - start
                steps = result.mission_time_s / scenario.dt_s
                speed = result.mission_time_s / wall
                print(f"{method:>9} {n:>6} {seed:>4} {'yes' if result.completed else 'no':>4} "
                      f"{result.mission_time_s:7.1f} {wall:7.2f} {speed:7.1f} {wall / (steps * n) * 1e6:13.0f} "
                      f"{factor:6.2f} {speed * factor:12.1f}", flush=True)
    print(f"target: 8-robot proposed >= {TARGET:g}x real time on the reference machine; factor = this machine's "
          "time over the reference machine's (benchmarks/calibration.py)")


if __name__ == "__main__":
    main()
