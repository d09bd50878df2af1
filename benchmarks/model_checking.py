"""Model-checking speed: the whole muddy-children story, and a ratio against per-world recursion.

Run: ``python benchmarks/model_checking.py [--max-n 20]``.

For each n, all n children are muddy (the longest story: the father, then n-1 rounds of "nobody
knows whether they are muddy", then "every muddy child knows", plus "they did not know one round
earlier"), checked as one formula by ``model.holds`` on a freshly built model. Peak memory is the process's
peak resident set size so far (rows run in increasing n, so it is the figure of the largest n).
"""

from __future__ import annotations

import argparse
import resource
import time
from functools import cache

from del_core.examples import muddy_children
from del_core.language import syntax as s


def story_row(n: int) -> tuple[int, float, float, float, bool]:
    muddy = range(1, n + 1)
    formula = muddy_children.story(n, muddy)
    start = time.perf_counter()
    model = muddy_children.model(n, muddy)
    built = time.perf_counter()
    result = model.holds(formula)
    done = time.perf_counter()
    peak_rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB on Linux
    return model.size, built - start, done - built, peak_rss, result


def recursive_holds(model, formula: s.Formula, world: int) -> bool:
    """A plain per-world recursive checker (S5 K and announcements only), for the speed ratio."""
    successors = {a: {} for a in model.agents}
    for agent in model.agents:
        src, dst = model.knowledge(agent).pairs()
        for x, y in zip(src.tolist(), dst.tolist(), strict=False):
            successors[agent].setdefault(x, []).append(y)

    @cache
    def holds(f: s.Formula, w: int, alive: frozenset[int]) -> bool:
        match f:
            case s.Atom():
                return bool(model.truth(f)[w])
            case s.Top():
                return True
            case s.Not(operand=g):
                return not holds(g, w, alive)
            case s.And(left=g, right=h):
                return holds(g, w, alive) and holds(h, w, alive)
            case s.Or(left=g, right=h):
                return holds(g, w, alive) or holds(h, w, alive)
            case s.Knows(agent=a, operand=g):
                return all(holds(g, v, alive) for v in successors[a][w] if v in alive)
            case s.KnowsWhether(agent=a, operand=g):
                return holds(s.Knows(a, g), w, alive) or holds(s.Knows(a, s.Not(g)), w, alive)
            case s.Announce(announced=g, operand=h):
                if not holds(g, w, alive):
                    return True
                return holds(h, w, frozenset(v for v in alive if holds(g, v, alive)))
        raise TypeError(type(f).__name__)

    return holds(formula, world, frozenset(range(model.size)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--min-n", type=int, default=4)
    parser.add_argument("--max-n", type=int, default=20)
    parser.add_argument("--ratio-n", type=int, default=8)
    args = parser.parse_args()
    print(f"{'n':>3} {'worlds':>9} {'rounds':>6} {'build s':>8} {'check s':>8} {'peak RSS MiB':>13} {'holds':>6}")
    for n in range(args.min_n, args.max_n + 1):
        worlds, build_s, check_s, peak, result = story_row(n)
        print(f"{n:>3} {worlds:>9} {n - 1:>6} {build_s:>8.4f} {check_s:>8.4f} {peak:>13.0f} {str(result):>6}",
              flush=True)
    n = args.ratio_n
    model = muddy_children.model(n, range(1, n + 1))
    formula = muddy_children.story(n, range(1, n + 1))
    start = time.perf_counter()
    fast = model.holds(formula)
    fast_s = time.perf_counter() - start
    start = time.perf_counter()
    slow = recursive_holds(model, formula, int(model.designated_indices[0]))
    slow_s = time.perf_counter() - start
    assert fast == slow
    print(f"\nn={n}: labelling {fast_s:.4f} s, per-world recursion {slow_s:.3f} s, ratio {slow_s / fast_s:.0f}x")


if __name__ == "__main__":
    main()
