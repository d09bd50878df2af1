"""Benchmark of the allocator: optimality gap by size class against a proven optimum, what each part of
the search buys, and run time as the team and task count double.

    python benchmarks/allocation.py [--instances 60] [--big 20] [--exact-limit 10] [--seeds 2] [--quick]

Instances are :func:`~robotics_adapter.allocation.instances.mission_problem`: drawn like the problems a
mission hands the allocator (a random UAV/UGV make-up with both types, tasks needing {aerial 1, ground 1},
{ground 2}, {aerial 2} or one robot, and in 60% of them one or two disconnected robots with 2 or 3
belief particles); never padded with one-robot or one-task cases. Size classes: 2-3 robots x 2-5 tasks,
3-4 x 4-6, and 5 x 8. The optimum comes from the exact branch and bound
(:func:`~robotics_adapter.allocation.branch_bound.solve_branch_bound`, at most ``--exact-limit`` seconds);
instances it does not prove in time are counted apart and their gap is bounded against its lower bound.
Gaps are reported for all instances and for those with and without disconnected robots, over ``--seeds``
allocator seeds per instance.

Table 2 compares the parts of the search on the 3-4 x 4-6 class: the paper's plain GA (Algorithm 1 warm
start, roulette selection, one-point crossover, point mutation), plus one local-search descent when it
stalls, with iterated kicks (all under the evaluation budget), and the default, whose first population
also holds the beam search's plan. Table 3: run time of ``allocate`` at 8 x 10, 16 x 20, 32 x 40 and
64 x 80 (median and p95 over ``--repeats`` instances). Table 4: the exact solvers on the 5 x 8 class:
the branch and bound, and the CP-SAT model with ``--cpsat-limit`` seconds on 2 workers (when OR-Tools is
installed).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from robotics_adapter.allocation import GAConfig, allocate
from robotics_adapter.allocation.branch_bound import solve_branch_bound
from robotics_adapter.allocation.cpsat import cpsat_available, solve_cpsat
from robotics_adapter.allocation.instances import mission_problem

CLASSES: dict[str, tuple[tuple[int, int], tuple[int, int]]] = {  # robots (lo, hi), tasks (lo, hi)
    "2-3 x 2-5": ((2, 3), (2, 5)),
    "3-4 x 4-6": ((3, 4), (4, 6)),
    "5 x 8": ((5, 5), (8, 8)),
}
TIMING_SIZES = ((8, 10), (16, 20), (32, 40), (64, 80))
PARTS = {
    "plain GA (paper)": GAConfig(local_search=False, restarts=0, stall=30, beam=0),
    "GA + one descent": GAConfig(kicks=0, stall=30, beam=0),
    "GA + descent + kicks": GAConfig(beam=0),
    "default (+ beam warm start)": GAConfig(),
}


def instances(size_class: str, count: int, seed: int = 2026) -> list:
    (r_lo, r_hi), (t_lo, t_hi) = CLASSES[size_class]
    rng = np.random.default_rng([seed, r_lo, t_lo])
    return [mission_problem(rng, int(rng.integers(r_lo, r_hi + 1)), int(rng.integers(t_lo, t_hi + 1)))
            for _ in range(count)]


def optima(problems: list, limit_s: float) -> list[tuple[float, float, bool]]:
    """(best cost, lower bound, proven) per problem, by the branch and bound started from the default
    allocator's plan."""
    found = []
    for problem in problems:
        result = solve_branch_bound(problem, time_limit_s=limit_s, initial=allocate(problem, seed=0))
        found.append((result.allocation.cost, result.bound, result.proven))
    return found


def exact_table(count: int, limit_s: float, cpsat_limit_s: float) -> str:
    """Table 4: how fast each exact solver proves the 5 x 8 optima."""
    problems = instances("5 x 8", count)
    lines = [f"Table 4: exact solvers on {count} instances of 5 x 8 (with gossip in "
             f"{sum(bool(p.disconnected) for p in problems)})",
             f"{'':<28}{'proven':>8}{'median s':>10}{'p95 s':>8}{'max s':>8}"]
    solvers = {"branch and bound": lambda p, start: solve_branch_bound(p, time_limit_s=limit_s, initial=start)}
    if cpsat_available():
        solvers[f"CP-SAT (2 workers, {cpsat_limit_s:g} s)"] = lambda p, start: solve_cpsat(
            p, time_limit_s=cpsat_limit_s, workers=2, initial=start)
    for label, solve in solvers.items():
        times, proven = [], 0
        for problem in problems:
            start = allocate(problem, seed=0)
            began = time.perf_counter()
            proven += solve(problem, start).proven
            times.append(time.perf_counter() - began)
        lines.append(f"{label:<28}{f'{proven}/{count}':>8}{statistics.median(times):10.2f}"
                     f"{np.percentile(times, 95):8.2f}{max(times):8.2f}")
    return "\n".join(lines)


def _gaps(problems: list, exact: list, config: GAConfig, seeds: int) -> tuple[list[float], list[bool], list[float]]:
    gaps, disconnected, times = [], [], []
    for problem, (best, bound, proven) in zip(problems, exact, strict=True):
        reference = best if proven else bound
        for seed in range(seeds):
            start = time.perf_counter()
            cost = allocate(problem, seed=seed, config=config).cost
            times.append(time.perf_counter() - start)
            gaps.append(max(0.0, (cost - reference) / reference) * 100 if reference > 0 else 0.0)
            disconnected.append(bool(problem.disconnected))
    return gaps, disconnected, times


def _row(label: str, gaps: list[float]) -> str:
    if not gaps:
        return f"{label:<28}{'-':>9}"
    g = np.array(gaps)
    return (f"{label:<28}{len(g):>5}{np.median(g):8.2f}%{np.percentile(g, 95):8.2f}%{g.max():8.2f}%"
            f"{np.mean(g < 0.01) * 100:8.0f}%")


def gap_table(count: int, big: int = 0, limit_s: float = 10.0, seeds: int = 2) -> str:
    """Table 1: gap of ``allocate`` at its defaults against the proven optimum, per size class."""
    lines = ["Table 1: allocate() gap to the optimum (branch and bound), per size class; n = instances x seeds",
             f"{'':<28}{'n':>5}{'median':>9}{'p95':>9}{'worst':>9}{'optimal':>9}"]
    for size_class in CLASSES:
        number = big if size_class == "5 x 8" else count
        if not number:
            continue
        problems = instances(size_class, number)
        start = time.perf_counter()
        exact = optima(problems, limit_s)
        proven = sum(p for _, _, p in exact)
        spent = time.perf_counter() - start
        kept = [(p, e) for p, e in zip(problems, exact, strict=True) if e[2]]
        gaps, disconnected, _ = _gaps([p for p, _ in kept], [e for _, e in kept], GAConfig(), seeds)
        lines.append(f"{size_class}: optimum proven for {proven} of {number} "
                     f"(exact {spent / number:.1f} s per instance, limit {limit_s:g} s)")
        lines.append(_row("  all proven", gaps))
        lines.append(_row("  all connected", [g for g, d in zip(gaps, disconnected, strict=True) if not d]))
        lines.append(_row("  with disconnected robots", [g for g, d in zip(gaps, disconnected, strict=True) if d]))
        open_ = [(p, e) for p, e in zip(problems, exact, strict=True) if not e[2]]
        if open_:
            bounded, _, _ = _gaps([p for p, _ in open_], [e for _, e in open_], GAConfig(), seeds)
            lines.append(_row("  unproven: gap <= (vs bound)", bounded))
    return "\n".join(lines)


def parts_table(count: int, limit_s: float, seeds: int) -> str:
    """Table 2: what each part of the search buys, on the 3-4 x 4-6 class (proven optima only)."""
    problems = instances("3-4 x 4-6", count, seed=7)
    exact = optima(problems, limit_s)
    kept = [(p, e) for p, e in zip(problems, exact, strict=True) if e[2]]
    lines = [f"Table 2: parts of the search, 3-4 x 4-6, {len(kept)} proven instances x {seeds} seeds",
             f"{'':<28}{'n':>5}{'median':>9}{'p95':>9}{'worst':>9}{'optimal':>9}{'time med':>10}{'p95':>8}"]
    for label, config in PARTS.items():
        gaps, _, times = _gaps([p for p, _ in kept], [e for _, e in kept], config, seeds)
        t = np.array(times) * 1000
        lines.append(_row(label, gaps) + f"{np.median(t):8.0f}ms{np.percentile(t, 95):6.0f}ms")
    return "\n".join(lines)


def timing_table(repeats: int, sizes: tuple[tuple[int, int], ...] = TIMING_SIZES) -> str:
    """Table 3: run time of ``allocate`` (default settings) as robots and tasks double."""
    lines = [f"Table 3: allocate() run time, median (p95) over {repeats} instances",
             f"{'robots x tasks':<16}{'median ms':>12}{'p95 ms':>10}{'x previous':>12}"]
    previous = None
    for n, m in sizes:
        times = []
        for r in range(repeats if n <= 32 else max(1, repeats // 3)):
            problem = mission_problem(1000 * n + r, n, m)
            start = time.perf_counter()
            allocate(problem, seed=r)
            times.append(1000 * (time.perf_counter() - start))
        median = statistics.median(times)
        growth = f"{median / previous:11.1f}x" if previous else f"{'':>12}"
        lines.append(f"{f'{n} x {m}':<16}{median:12.0f}{np.percentile(times, 95):10.0f}{growth}")
        previous = median
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--instances", type=int, default=60, help="instances per small and middle class")
    parser.add_argument("--big", type=int, default=20, help="5 x 8 instances")
    parser.add_argument("--exact-limit", type=float, default=60.0, help="branch-and-bound seconds per instance")
    parser.add_argument("--cpsat-limit", type=float, default=10.0, help="CP-SAT seconds per instance (Table 4)")
    parser.add_argument("--seeds", type=int, default=2, help="allocator seeds per instance")
    parser.add_argument("--repeats", type=int, default=6, help="instances per timing row")
    parser.add_argument("--quick", action="store_true", help="a few instances of each, for a smoke run")
    args = parser.parse_args(argv)
    if args.quick:
        args.instances, args.big, args.repeats, args.seeds, args.exact_limit, args.cpsat_limit = 6, 2, 2, 1, 5.0, 1.0
    print(gap_table(args.instances, args.big, args.exact_limit, args.seeds), flush=True)
    print()
    print(parts_table(args.instances, args.exact_limit, args.seeds), flush=True)
    print()
    print(timing_table(args.repeats, TIMING_SIZES if not args.quick else TIMING_SIZES[:2]), flush=True)
    print()
    print(exact_table(args.big, args.exact_limit, args.cpsat_limit))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
