"""Parse and print throughput for random formulas of about 100 nodes.

Run: ``python benchmarks/parsing.py [--count N] [--seed S]``. Prints formulas per second.
"""

from __future__ import annotations

import argparse
import random
import time

from del_core import parse
from del_core.language import syntax as s

AGENTS = ("a", "b", "c")
ATOMS = tuple(s.Atom(n) for n in ("p", "q", "r", "muddy1")) + (s.Atom("status", ("ugv1", "exploring")),)


def random_formula(rng: random.Random, nodes: int) -> s.Formula:
    """A random formula with exactly ``nodes`` nodes, built iteratively (no recursion)."""
    if nodes <= 1:
        return rng.choice(ATOMS)
    unary = [s.Not, lambda f: s.Knows(rng.choice(AGENTS), f), lambda f: s.Believes(rng.choice(AGENTS), f),
             lambda f: s.Common(tuple(rng.sample(AGENTS, 2)), f)]
    binary = [s.And, s.Or, s.Implies, s.Iff, s.Announce]
    if nodes == 2 or rng.random() < 0.35:
        return rng.choice(unary)(random_formula(rng, nodes - 1))
    left = rng.randint(1, nodes - 2)
    return rng.choice(binary)(random_formula(rng, left), random_formula(rng, nodes - 1 - left))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--count", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    rng = random.Random(args.seed)
    formulas = [random_formula(rng, 100) for _ in range(args.count)]
    texts = [str(f) for f in formulas]
    parse(texts[0])  # build the parser once, outside the timing
    start = time.perf_counter()
    parsed = [parse(t) for t in texts]
    parse_s = time.perf_counter() - start
    start = time.perf_counter()
    printed = [str(f) for f in parsed]
    print_s = time.perf_counter() - start
    assert parsed == formulas and printed == texts
    mean_chars = sum(map(len, texts)) / len(texts)
    print(f"{'formulas':>10} {'nodes':>6} {'chars':>6} {'parse/s':>10} {'print/s':>10}")
    print(f"{args.count:>10} {100:>6} {mean_chars:>6.0f} {args.count / parse_s:>10.0f} {args.count / print_s:>10.0f}")


if __name__ == "__main__":
    main()
