"""Peak memory of a proposed mission against its length: the belief history must not grow with it.

The mission: 2 UAVs and 6 UGVs in the default world with one placed task that needs all six UGVs for
longer than any time limit, so the mission always runs to its limit (``--limits``, default 300, 1,500
and 3,000 s) and the robots keep exploring, gossiping and meeting until then. Each length runs in a
fresh process, which prints its own peak RSS; the table gives the peak, the events, the distinct
components in the belief history's archive and their compressed size. Target: peak under 300 MB at
3,000 s and within 20% of the 300 s peak.

    python benchmarks/memory.py [--limits 300 1500 3000] [--seed 1]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys

TARGET_MB = 300.0
FLAT = 0.20

_CHILD = """
import json, resource, sys, time
from robotics_adapter import Scenario, Simulator
from robotics_adapter.config import PlacedTask, TaskConfig
from robotics_adapter.methods.proposed import EpistemicController
limit, seed = float(sys.argv[1]), int(sys.argv[2])
task = PlacedTask(position=(40.0, 40.0), requires={"ground": 6}, duration_s=1e9)
scenario = Scenario(team=("uav",) * 2 + ("ugv",) * 6, time_limit_s=limit, tasks=TaskConfig(count=0, placed=(task,)))
start = time.perf_counter()
controller = EpistemicController()
result = Simulator(scenario, seed=seed).run(controller)
distinct, stored, raw = controller.knowledge.archive_size()
print(json.dumps({"sim_s": result.mission_time_s, "wall_s": time.perf_counter() - start,
                  "events": len(result.events), "distinct": distinct, "stored": stored, "raw": raw,
                  "rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def measure(limit: float, seed: int) -> dict[str, float]:
    """One mission of ``limit`` seconds in a fresh interpreter: its figures (see the module docstring)."""
    done = subprocess.run([sys.executable, "-c", _CHILD, str(limit), str(seed)], capture_output=True, text=True,
                          check=True)
    return json.loads(done.stdout.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--limits", type=float, nargs="+", default=[300.0, 1500.0, 3000.0])
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args(argv)
    print(f"{'limit s':>8} {'wall s':>7} {'events':>7} {'distinct':>8} {'archive MB':>10} {'raw MB':>7} "
          f"{'peak RSS MB':>11}")
    peaks = []
    for limit in args.limits:
        row = measure(limit, args.seed)
        peaks.append(row["rss_mb"])
        print(f"{limit:8.0f} {row['wall_s']:7.1f} {row['events']:7d} {row['distinct']:8d} "
              f"{row['stored'] / 1e6:10.2f} {row['raw'] / 1e6:7.2f} {row['rss_mb']:11.0f}", flush=True)
    growth = peaks[-1] / peaks[0] - 1
    print(f"target: peak < {TARGET_MB:g} MB at the longest ({'met' if peaks[-1] < TARGET_MB else 'missed'}), "
          f"within {FLAT:.0%} of the shortest ({growth:+.0%}: {'met' if growth <= FLAT else 'missed'})")


if __name__ == "__main__":
    main()
