"""Product-update speed and output size, with and without bisimulation contraction.

Run: ``python benchmarks/updates.py [--max-n 14]``.

1. Muddy children (all muddy): the father's public announcement, then every "nobody knows" round,
   each as a product update with an action model.
2. A chain of 10 private announcements among 4 agents (each to a rotating pair of agents), starting
   from an S5 model of 3 atoms that nobody knows.
"""

from __future__ import annotations

import argparse
import itertools
import time

from del_core import ModelBuilder
from del_core.examples import muddy_children
from del_core.explicit.actions import private_announcement, public_announcement
from del_core.explicit.update import product_update


def muddy_rows(max_n: int) -> None:
    print("muddy children: father + (n-1) 'nobody knows' updates")
    print(f"{'n':>3} {'worlds in':>10} {'contract':>8} {'total s':>8} {'per update ms':>13} {'final worlds':>12}")
    for n in range(4, max_n + 1, 2):
        for contract in (False, True):
            model = muddy_children.model(n, range(1, n + 1))
            start = time.perf_counter()
            model = product_update(model, public_announcement(muddy_children.father_announcement(n)), contract=contract)
            nobody = public_announcement(muddy_children.nobody_knows(n))
            for _ in range(n - 1):
                model = product_update(model, nobody, contract=contract)
            total = time.perf_counter() - start
            assert model.holds(" & ".join(f"K[c{i}] m{i}" for i in range(1, n + 1)))
            print(f"{n:>3} {2**n:>10} {str(contract):>8} {total:>8.3f} {1000 * total / n:>13.2f} {model.size:>12}",
                  flush=True)


def private_chain_rows(length: int = 10) -> None:
    agents = ["a", "b", "c", "d"]
    builder = ModelBuilder(agents)
    names = []
    for values in itertools.product([0, 1], repeat=3):
        name = "w" + "".join(map(str, values))
        names.append(name)
        builder.world(name, *[atom for atom, v in zip(("p", "q", "r"), values, strict=True) if v])
    for agent in agents:
        builder.partition(agent, [names])
    start_model = builder.designate("w111").build()
    facts = ["p", "q", "r", "p & q", "q | r", "p -> r", "~(p & r) | q", "r", "p <-> q", "q"]
    print(f"\nchain of {length} private announcements among 4 agents (each to a rotating pair)")
    print(f"{'step':>4} {'worlds (plain)':>14} {'ms (plain)':>10} {'worlds (contracted)':>19} {'ms (contracted)':>15}")
    plain, small = start_model, start_model
    for step in range(length):
        group = [agents[step % 4], agents[(step + 1) % 4]]
        action = private_announcement(facts[step % len(facts)], group)
        t0 = time.perf_counter()
        plain = product_update(plain, action)
        t1 = time.perf_counter()
        small = product_update(small, action, contract=True)
        t2 = time.perf_counter()
        print(f"{step + 1:>4} {plain.size:>14} {1000 * (t1 - t0):>10.1f} {small.size:>19} {1000 * (t2 - t1):>15.1f}",
              flush=True)
    assert plain.holds("K[a] p") == small.holds("K[a] p")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--max-n", type=int, default=14)
    parser.add_argument("--chain", type=int, default=10)
    args = parser.parse_args()
    muddy_rows(args.max_n)
    private_chain_rows(args.chain)


if __name__ == "__main__":
    main()
