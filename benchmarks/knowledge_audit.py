"""Is what the robots know true? Proposed missions audited in both readings of ``K``.

For each mission (teams of 3, 5 and 8 robots with both types, 0 to 2 faults, several seeds, the
default 50 m x 50 m world), at sampled times (every event time when there are few, else an even
sample), :func:`robotics_adapter.epistemic.audit.audit` checks every implication ``K[i] X => X`` (X a
literal, against the world's record) and ``K[i] K[k] X => K[k] X`` (and ``B[k]``, ``~K[k]``, ``~B[k]``,
against k's own state) and that no two robots know contradicting literals. It prints the number of
checks and of failures per team size and reading: the sound reading must have none; the paper reading
is the baseline (its ``K`` is belief). It also prints the component sizes of the team model.

    python benchmarks/knowledge_audit.py [--seeds 11 12 13] [--times 12] [--teams 3 5 8] [--faults 0 1 2]
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from robotics_adapter import Scenario, run_mission
from robotics_adapter.epistemic.audit import Audit, audit

TEAMS: dict[int, tuple[str, ...]] = {
    3: ("uav", "ugv", "ugv"),
    5: ("uav",) * 2 + ("ugv",) * 3,
    8: ("uav",) * 3 + ("ugv",) * 5,
}


def _times(result_times: list[float], end: float, count: int) -> list[float]:
    events = sorted(set(result_times))
    if len(events) <= count:
        return events
    picks = np.linspace(0, len(events) - 1, count).round().astype(int)
    return [events[k] for k in picks] + [end]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[11, 12, 13])
    parser.add_argument("--teams", type=int, nargs="+", default=[3, 5, 8])
    parser.add_argument("--faults", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--times", type=int, default=12, help="sampled times per mission")
    parser.add_argument("--time-limit", type=float, default=300.0)
    args = parser.parse_args()
    print("| robots | reading | missions | checks | false K | worlds per robot component p95 / max | s |")
    print("|---|---|---|---|---|---|---|")
    for n in args.teams:
        for reading in ("sound", "paper"):
            total, missions, sizes, t0 = Audit(), 0, [], time.perf_counter()
            for faults in args.faults:
                for seed in args.seeds:
                    base = Scenario().with_team(TEAMS[n]).with_seed(seed)
                    scenario = dataclasses.replace(base, time_limit_s=args.time_limit,
                                                   faults=dataclasses.replace(base.faults, count=faults))
                    result = run_mission(scenario, "proposed", knowledge=reading)
                    times = _times([e.time_s for e in result.events], result.mission_time_s, args.times)
                    report = audit(result, times)
                    total.add(report)
                    missions += 1
                    knowledge = result.beliefs.knowledge  # type: ignore[union-attr]
                    sizes += knowledge.sizes_over_time()["robot"]
                    for when, claim, why in report.failures[:2]:
                        print(f"    e.g. {reading}, {n} robots, seed {seed}, {faults} faults, t={when:g}: "
                              f"{claim}, but {why}")
            p95, biggest = np.percentile(sizes, 95), max(sizes)
            print(f"| {n} | {reading} | {missions} | {total.checks:,} | {len(total.failures):,} | "
                  f"{p95:.0f} / {biggest} | {time.perf_counter() - t0:.0f} |", flush=True)


if __name__ == "__main__":
    main()
