"""Do the two readings of ``K`` give the same missions? Proposed missions of the sweep's kind, run in
the ``sound`` and the ``paper`` reading, compared byte for byte (results JSON: trajectories' distances,
events and their times, tasks, coverage).

The missions are the sweep's (:class:`robotics_adapter.sweep.plan.SweepSpec`: random teams of the given
sizes with both types, random worlds, tasks and faults), with its seed.

    python benchmarks/readings_agree.py [--teams 2,3,5,8] [--worlds 5] [--faults 0,1,2] [--seed 0]
"""

from __future__ import annotations

import argparse
import dataclasses
import time

from robotics_adapter.missions import run_mission
from robotics_adapter.sweep.plan import SWEEP_TIME_LIMIT_S, SweepSpec, sweep_scenario


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--teams", default="2,3,5,8")
    parser.add_argument("--worlds", type=int, default=5)
    parser.add_argument("--faults", default="0,1,2")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    spec = SweepSpec(teams=tuple(int(x) for x in args.teams.split(",")), worlds=args.worlds,
                     faults=tuple(int(x) for x in args.faults.split(",")), methods=("proposed",), seed=args.seed)
    base = dataclasses.replace(spec.base, time_limit_s=SWEEP_TIME_LIMIT_S)
    same = differ = 0
    t0 = time.perf_counter()
    for key in spec.keys():
        scenario = sweep_scenario(base, args.seed, key)
        sound = run_mission(scenario, "proposed", knowledge="sound").to_json(reproducible=True)
        paper = run_mission(scenario, "proposed", knowledge="paper").to_json(reproducible=True)
        if sound == paper:
            same += 1
        else:
            differ += 1
            print(f"differ: {key}")
    print(f"{same + differ} missions ({args.teams} robots, {args.worlds} worlds, faults {args.faults}, seed "
          f"{args.seed}): {same} identical, {differ} different, {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
