"""Benchmark of the GA allocator: run time by team and task count, optimality gap against the exact solver.

Run: ``python benchmarks/allocation.py`` (``--instances N`` and ``--repeats R`` to change the sample sizes).
Prints two tables: median / 95th-percentile run time of ``allocate`` for n robots x m tasks, and the
relative gap ``(ga - exact) / exact`` over random instances with at most 3 robots and 5 tasks.
Instances come from ``random_problem``: UAVs and UGVs alternate, each robot after the first is disconnected
(1-2 belief particles) with probability 0.3 in the timing table and 0.5 in the gap table, and a quarter of
the gap instances return to base.
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from robotics_adapter import allocate, random_problem, solve_exact

ROBOTS = (2, 3, 5, 8, 16)
TASKS = (1, 2, 5, 10, 20)


def timing_table(repeats: int) -> str:
    """Median (p95) milliseconds of ``allocate`` per n robots (rows) x m tasks (columns)."""
    lines = [f"allocate() run time, ms: median (p95) over {repeats} random instances"]
    lines.append("robots\\tasks " + "".join(f"{m:>16}" for m in TASKS))
    for n in ROBOTS:
        cells = []
        for m in TASKS:
            times = []
            for r in range(repeats):
                problem = random_problem(1000 * n + 10 * m + r, n, m)
                start = time.perf_counter()
                allocate(problem, seed=r)
                times.append(1000 * (time.perf_counter() - start))
            cells.append(f"{statistics.median(times):8.1f} ({np.percentile(times, 95):5.0f})")
        lines.append(f"{n:>13}" + "".join(f"{c:>16}" for c in cells))
    return "\n".join(lines)


def gap_table(instances: int) -> str:
    """Optimality gap of the GA against :func:`solve_exact` on small random instances."""
    gaps, infeasible, gossip = [], 0, 0
    rng = np.random.default_rng(2024)
    for k in range(instances):
        n, m = int(rng.integers(1, 4)), int(rng.integers(1, 6))
        problem = random_problem(k, n, m, disconnected=0.5, return_to_base=bool(k % 4 == 0))
        exact = solve_exact(problem)
        ga = allocate(problem, seed=k)
        infeasible += not ga.feasible
        gossip += bool(problem.disconnected)
        if exact.cost > 0:
            gaps.append((ga.cost - exact.cost) / exact.cost)
        else:  # a zero optimum: any positive GA cost is an unbounded gap, not none
            gaps.append(0.0 if ga.cost <= 0 else np.inf)
    g = np.array(gaps) * 100
    lines = [
        f"optimality gap of allocate() vs solve_exact(), {instances} instances, <= 3 robots, <= 5 tasks "
        f"({gossip} with a disconnected robot)"
    ]
    lines.append(f"{'median':>10}{'p95':>10}{'worst':>10}{'best':>10}{'optimal':>10}{'infeasible':>12}")
    lines.append(
        f"{np.median(g):9.2f}%{np.percentile(g, 95):9.2f}%{g.max():9.2f}%{g.min():9.2f}%"
        f"{int(np.sum(g <= 1e-9)):>10}{infeasible:>12}"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", type=int, default=200, help="instances for the gap table")
    parser.add_argument("--repeats", type=int, default=7, help="instances per timing cell")
    args = parser.parse_args(argv)
    print(timing_table(args.repeats))
    print()
    print(gap_table(args.instances))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
