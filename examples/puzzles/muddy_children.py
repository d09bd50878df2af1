"""Muddy children, told step by step with action models.

n children play outside; k of them get mud on their foreheads. Each sees the others' foreheads but not
its own. The father says "at least one of you is muddy", then asks again and again "do you know whether
you are muddy?". Nobody says yes until round k, when exactly the muddy children say yes.

Run: ``python examples/puzzles/muddy_children.py [n] [muddy children, e.g. 1 3 4]``
"""

from __future__ import annotations

import argparse
import sys

from del_core.examples import muddy_children
from del_core.explicit.actions import public_announcement
from del_core.explicit.update import product_update


def _arguments(argv: list[str] | None) -> argparse.Namespace:
    """``[n] [muddy ...]``: ``--help`` prints the usage, a bad number is a usage error (exit 2)."""
    parser = argparse.ArgumentParser(description="Muddy children, told step by step with action models.")
    parser.add_argument("n", type=int, nargs="?", default=4, help="number of children (default 4)")
    parser.add_argument("muddy", type=int, nargs="*", help="the muddy children, 1-based (default 1 2 3)")
    return parser.parse_args(sys.argv[1:] if argv is None else argv)


def main(argv: list[str] | None = None) -> list[str]:
    args = _arguments(argv)
    n = args.n
    muddy = args.muddy or [1, 2, 3]
    children = [f"c{i}" for i in range(1, n + 1)]
    model = muddy_children.model(n, muddy)
    lines = [f"{n} children, muddy: {', '.join(f'c{i}' for i in muddy)}; {model.size} possible worlds."]
    model = product_update(model, public_announcement(muddy_children.father_announcement(n)))
    lines.append(f"Father: at least one of you is muddy. ({model.size} worlds left)")
    for round_ in range(1, n + 1):
        knowing = [c for i, c in enumerate(children, 1) if model.holds(f"Kw[{c}] m{i}")]
        if knowing:
            lines.append(f"Round {round_}: {', '.join(knowing)} know whether they are muddy.")
            break
        lines.append(f"Round {round_}: nobody knows.")
        model = product_update(model, public_announcement(muddy_children.nobody_knows(n)), contract=True)
    answer = sorted(knowing) == sorted(f"c{i}" for i in muddy)
    lines.append(f"Answer: the muddy children know after {round_ - 1} rounds of 'nobody knows' "
                 f"({'as the theory says' if answer and round_ == len(muddy) else 'unexpected!'}).")
    print("\n".join(lines))
    return lines


if __name__ == "__main__":
    main()
