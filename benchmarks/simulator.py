"""Simulator speed: 8 robots (3 UAVs, 5 UGVs), the paper's default world, the reference controller.

Prints, per seed and in total, the simulated seconds per wall-clock second and the share of the
wall time spent in sensing (ray casting, task sighting), mapping (log-odds updates, map merging),
planning (A*, smoothing, replanning checks), control (APF, dynamics) and the rest (controller
decisions, communication graph, bookkeeping). Target: at least 50x real time on one core.

    python benchmarks/simulator.py [--seeds 0 1 2] [--global-comms]
"""

from __future__ import annotations

import argparse
import dataclasses
import time

from robotics_adapter import ReferenceController, Scenario, Simulator

TEAM = ("uav", "uav", "uav", "ugv", "ugv", "ugv", "ugv", "ugv")
SHOWN = ("sensing", "mapping", "planning", "control")
TARGET = 50.0


def run(seed: int, scenario: Scenario) -> tuple[float, float, dict[str, float], bool]:
    """One mission: (simulated s, wall s, seconds per phase, completed)."""
    start = time.perf_counter()
    sim = Simulator(scenario, seed=seed)
    result = sim.run(ReferenceController())
    wall = time.perf_counter() - start
    return result.mission_time_s, wall, dict(sim.timings), result.completed


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2, 3, 4])
    parser.add_argument("--global-comms", action="store_true", help="everyone hears everyone")
    args = parser.parse_args(argv)
    scenario = Scenario(team=TEAM)
    if args.global_comms:
        scenario = dataclasses.replace(scenario, comms=dataclasses.replace(scenario.comms, global_=True))
    comms = "global" if args.global_comms else f"{scenario.comms.range_m:g} m"
    print(f"simulator benchmark: 8 robots ({','.join(TEAM)}), default world, comms {comms}, dt {scenario.dt_s} s")
    header = f"{'seed':>4} {'done':>5} {'sim s':>7} {'wall s':>7} {'x real':>7} " + " ".join(
        f"{name:>9}" for name in (*SHOWN, "other"))
    print(header)
    total_sim = total_wall = 0.0
    totals = dict.fromkeys(SHOWN, 0.0)
    for seed in args.seeds:
        sim_s, wall, phases, done = run(seed, scenario)
        total_sim += sim_s
        total_wall += wall
        for name in SHOWN:
            totals[name] += phases[name]
        shares = [phases[name] / wall for name in SHOWN]
        print(f"{seed:>4} {'yes' if done else 'no':>5} {sim_s:7.1f} {wall:7.2f} {sim_s / wall:7.1f} "
              + " ".join(f"{s:9.1%}" for s in (*shares, 1 - sum(shares))))
    shares = [totals[name] / total_wall for name in SHOWN]
    print(f"{'all':>4} {'':>5} {total_sim:7.1f} {total_wall:7.2f} {total_sim / total_wall:7.1f} "
          + " ".join(f"{s:9.1%}" for s in (*shares, 1 - sum(shares))))
    ratio = total_sim / total_wall
    print(f"target >= {TARGET:g}x real time: {'met' if ratio >= TARGET else 'missed'} ({ratio:.1f}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
