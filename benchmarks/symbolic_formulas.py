"""Formulas with large boolean structure on knowledge structures: at the actual state (pointed: the
connectives read off the state, BDDs only for modal parts) and as whole BDDs (``extension``).

Run: ``python benchmarks/symbolic_formulas.py [--repeat 3] [--backend cudd|autoref] [--quick]``.

Each time is the check alone on a fresh structure (built before the clock starts, so no value is
memoised), best of ``--repeat`` runs, wall clock. Every row stands beside its single-formula time
(``one s``: the first conjunct, or leaf, alone at the state). The rows:

* dining cryptographers, n = 40, payer 1: the conjunction of ``~K[ck] (paid(1) <-> coin(1, k))`` for
  k = 2..m+1 and of the mirrored ``~K[ck] (paid(n) <-> coin(k, n))``; ``extension`` is the whole BDD
  (its node count shown);
* muddy children, n = 60, all muddy: the whole story (:func:`~del_core.symbolic.puzzles.muddy_story`)
  at the actual state, beside ``~Kw[c1] m1``;
* random formulas on the dining cryptographers (n = 40): a random tree of m modal leaves (``K``,
  ``M``, ``Kw`` of a random agent on a random literal pair, under ``~``, ``&``, ``|``, ``->``, ``<->``),
  seeded ``numpy.random.default_rng``.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from del_core.examples import dining_cryptographers as dc
from del_core.examples import muddy_children
from del_core.language import syntax as s
from del_core.symbolic import KnowledgeStructure
from del_core.symbolic.bdd import backend_name

Build = Callable[[], KnowledgeStructure]


def best(repeat: int, build: Build, check: Callable[[KnowledgeStructure], Any]) -> tuple[float, Any]:
    """The best wall time of ``check`` on a fresh structure, and its answer."""
    times, answer = [], None
    for _ in range(repeat):
        ks = build()
        start = time.perf_counter()
        answer = check(ks)
        times.append(time.perf_counter() - start)
    return min(times), answer


def at_state(formula: s.Formula) -> Callable[[KnowledgeStructure], bool]:
    return lambda ks: ks.holds(formula, ks.state)


def extension_size(formula: s.Formula) -> Callable[[KnowledgeStructure], int]:
    """The extension's BDD, built: its node count."""
    return lambda ks: ks.manager.size(ks.extension(formula).bdd)


def unknown(pairs: Sequence[tuple[int, s.Formula]]) -> list[s.Formula]:
    """``~K[ck] f`` for each ``(k, f)``."""
    return [s.Not(s.Knows(dc.cryptographer(k), f)) for k, f in pairs]


def payer_family(m: int) -> list[s.Formula]:
    return unknown([(k, s.Iff(dc.paid(1), dc.coin(1, k))) for k in range(2, m + 2)])


def mirrored_family(n: int, m: int) -> list[s.Formula]:
    return unknown([(k, s.Iff(dc.paid(n), dc.coin(k, n))) for k in range(2, m + 2)])


def random_leaf(rng: np.random.Generator, atoms: Sequence[s.Atom], agents: Sequence[str]) -> s.Formula:
    """``K``, ``M`` or ``Kw`` of a random agent on a random pair of literals joined by ``&`` or ``<->``."""
    a, b = (atoms[i] for i in rng.choice(len(atoms), 2, replace=False))
    left, right = (x if rng.random() < 0.5 else s.Not(x) for x in (a, b))
    body = s.And(left, right) if rng.random() < 0.5 else s.Iff(left, right)
    agent = agents[int(rng.integers(len(agents)))]
    return [s.Knows, s.Possible, s.KnowsWhether][int(rng.integers(3))](agent, body)


def random_formula(rng: np.random.Generator, leaves: list[s.Formula]) -> s.Formula:
    """A random tree over the leaves: pairs joined by random connectives until one is left, some negated."""
    layer = list(leaves)
    joins = [s.And, s.Or, s.Implies, s.Iff]
    while len(layer) > 1:
        i = int(rng.integers(len(layer) - 1))
        joined = joins[int(rng.integers(len(joins)))](layer[i], layer[i + 1])
        layer[i:i + 2] = [s.Not(joined) if rng.random() < 0.25 else joined]
    return layer[0]


def random_family(ks: KnowledgeStructure, m: int, seed: int = 7) -> list[s.Formula]:
    """The leaves of the random formula of size m (the first leaf alone is the single formula)."""
    rng = np.random.default_rng(seed)
    return [random_leaf(rng, ks.vocabulary, ks.agents) for _ in range(m)]


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per row; the best time is printed")
    parser.add_argument("--backend", choices=["cudd", "autoref"], default=None)
    parser.add_argument("--quick", action="store_true", help="small structures only (a smoke test)")
    args = parser.parse_args(argv)
    backend, repeat = args.backend, args.repeat
    dc_n, muddy_n, random_n = (10, 10, 6) if args.quick else (40, 60, 40)
    print(f"BDD backend: dd.{backend_name(backend)}; best of {repeat} runs, wall clock, seconds (check only)")
    print(f"{'family':<34} {'m':>5} {'holds s':>9} {'one s':>9} {'extension s':>12} {'nodes':>7}  answer")
    muddy_children.structure(3).holds("m1", [])  # warm up imports and the parser

    def row(name: str, m: int, build: Build, one: s.Formula, whole: s.Formula) -> None:
        holds_s, answer = best(repeat, build, at_state(whole))
        one_s, _ = best(repeat, build, at_state(one))
        extension_s, nodes = best(repeat, build, extension_size(whole))
        print(f"{name:<34} {m:>5} {holds_s:>9.4f} {one_s:>9.4f} {extension_s:>12.4f} {nodes:>7}  {answer}",
              flush=True)

    def dining(n: int) -> Build:
        return lambda: dc.structure(n, payer=1, backend=backend)

    top = dc_n - 1
    for m in sorted({1, min(20, top), top}):
        parts = payer_family(m)
        row(f"DC n={dc_n} ~K[ck] (paid(1)<->coin(1,k))", m, dining(dc_n), parts[0], s.conjunction(parts))
    for m in sorted({1, min(16, top - 1), top - 1}):  # k = 2..n-1
        parts = mirrored_family(dc_n, m)
        row(f"DC n={dc_n} ~K[ck] (paid(n)<->coin(k,n))", m, dining(dc_n), parts[0], s.conjunction(parts))
    everyone = range(1, muddy_n + 1)
    one = s.Not(s.KnowsWhether(muddy_children.child(1), muddy_children.muddy_atom(1)))
    row(f"muddy children n={muddy_n} story", muddy_n,
        lambda: muddy_children.structure(muddy_n, everyone, backend=backend), one,
        muddy_children.story(muddy_n, everyone))
    sample = dining(random_n)()
    for m in (1, 4, 16, 64, 256, 1024):
        leaves = random_family(sample, m)
        formula = random_formula(np.random.default_rng(m), leaves)
        row(f"random on DC n={random_n}", m, dining(random_n), leaves[0], formula)


if __name__ == "__main__":
    main()
