"""The symbolic backend (knowledge structures on BDDs) on the classic benchmarks, with the explicit engine
beside it where that still runs.

Run: ``python benchmarks/symbolic.py [--repeat 3] [--backend cudd|autoref] [--quick]``.

Each time is the whole question, as SMCDEL's benchmarks time it: building the structure, building the
formula, and checking it (best of ``--repeat`` runs, wall clock). The rows:

* muddy children, all n muddy: the whole story (the father, n-1 rounds of "nobody knows whether",
  then they know and one round earlier they did not) at the actual state; explicit: the same formula
  on :func:`del_core.puzzles.muddy_children` (2^n worlds) up to n = 16;
* dining cryptographers, every pair sharing a coin (n(n-1)/2 coins, SMCDEL's benchmark): SMCDEL's
  formula "if I did not pay, after the XOR of the announcements I know that nobody paid, or that
  someone else did without knowing who" is valid; explicit (``to_model``) up to n = 5;
* drinking logicians: nobody knows whether all want beer, and after n-1 "I don't know" the last
  knows; explicit (``to_model``) up to n = 12;
* Sum and Product, x + y <= 100: the dialogue's states are {(4, 13)}; explicit: the same formula on
  the 2,352-world model ``to_model`` builds (timed without building it).
"""

from __future__ import annotations

import argparse
from collections.abc import Callable
from functools import partial
from typing import Any

from timing import best

from del_core.examples import dining_cryptographers as dc
from del_core.examples import drinking_logicians, muddy_children
from del_core.examples import sum_and_product as sap
from del_core.symbolic.bdd import backend_name


def muddy(n: int, backend: str | None) -> bool:
    everyone = range(1, n + 1)
    ks = muddy_children.structure(n, everyone, backend=backend)
    return ks.holds(muddy_children.story(n, everyone), ks.state)


def muddy_explicit(n: int) -> bool:
    everyone = range(1, n + 1)
    return muddy_children.model(n, everyone).holds(muddy_children.story(n, everyone))


def dining(n: int, backend: str | None) -> bool:
    return dc.structure(n, backend=backend).valid(dc.check_formula(n))


def dining_explicit(n: int) -> bool:
    model = dc.structure(n).to_model(max_states=1 << 20)
    return model.valid(dc.check_formula(n))


def drinking(n: int, backend: str | None) -> bool:
    ks = drinking_logicians.structure(n, backend=backend)
    return ks.holds(drinking_logicians.story(n), ks.state)


def drinking_explicit(n: int) -> bool:
    model = drinking_logicians.structure(n).to_model(max_states=1 << 20)
    return model.holds(drinking_logicians.story(n))


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=3, help="runs per row; the best time is printed")
    parser.add_argument("--backend", choices=["cudd", "autoref"], default=None)
    parser.add_argument("--quick", action="store_true", help="the small rows only (a smoke test)")
    args = parser.parse_args(argv)
    backend = args.backend
    repeat = args.repeat
    print(f"BDD backend: dd.{backend_name(backend)}; best of {repeat} runs, wall clock, seconds")
    print(f"{'puzzle':<24} {'n':>4} {'states':>12} {'symbolic s':>11} {'explicit s':>11}  answer")
    muddy(3, backend)  # warm up imports and the parser

    def row(name: str, n: int | str, states: int | str, symbolic: Callable[[], Any],
            explicit: Callable[[], Any] | None, show: Callable[[Any], str] = str) -> None:
        sym_s, answer = best(repeat, symbolic)
        exp_text = "-"
        if explicit is not None:
            exp_s, exp_answer = best(repeat, explicit)
            assert exp_answer == answer, (name, n, answer, exp_answer)
            exp_text = f"{exp_s:.4f}"
        print(f"{name:<24} {n!s:>4} {states!s:>12} {sym_s:>11.4f} {exp_text:>11}  {show(answer)}", flush=True)

    for n in ([10] if args.quick else [10, 16, 20, 30, 40]):
        row("muddy children", n, f"2^{n}", partial(muddy, n, backend),
            partial(muddy_explicit, n) if n <= 16 else None)
    for n in ([5, 10] if args.quick else [5, 10, 40, 90]):
        row("dining cryptographers", n, f"{n + 1}*2^{n * (n - 1) // 2}", partial(dining, n, backend),
            partial(dining_explicit, n) if n <= 5 else None)
    for n in ([12, 100] if args.quick else [12, 100, 400]):
        row("drinking logicians", n, f"2^{n}", partial(drinking, n, backend),
            partial(drinking_explicit, n) if n <= 12 else None)
    limit = 30 if args.quick else 100
    model = sap.structure(limit).to_model()
    protocol = sap.protocol(limit)

    def sap_explicit() -> list[tuple[int, int]]:
        worlds = sorted(model.extension(protocol))
        return [(sap.number(_atoms(w), "x"), sap.number(_atoms(w), "y")) for w in worlds]

    row("sum and product", limit, len(sap.pairs(limit)), lambda: sap.solutions(limit, backend=backend),
        sap_explicit)


def _atoms(world: str) -> set[str]:
    """The atoms of a world named by :func:`del_core.symbolic.conversion.world_name` (``{x(0),y(2)}``)."""
    inner = world[1:-1]
    found, depth, start = set(), 0, 0
    for i, char in enumerate(inner):
        depth += char == "("
        depth -= char == ")"
        if char == "," and depth == 0:
            found.add(inner[start:i])
            start = i + 1
    if inner:
        found.add(inner[start:])
    return found


if __name__ == "__main__":
    main()
