"""The dining cryptographers: did one of us pay, or the agency? Nobody learns who.

Three cryptographers a, b, c; at most one paid. Each neighbouring pair flips a coin only the two see.
Everyone announces whether the two coins they see agree, lying if they paid. An odd number of
"differ" means one of them paid; a cryptographer who did not pay cannot tell which of the others did.

Run: ``python examples/puzzles/dining_cryptographers.py [payer: a, b, c or none]``
"""

from __future__ import annotations

import itertools
import sys

from del_core import ModelBuilder
from del_core.explicit.actions import announce_whether
from del_core.explicit.update import product_update

CRYPTOGRAPHERS = ("a", "b", "c")
COINS = {"a": ("ab", "ca"), "b": ("ab", "bc"), "c": ("bc", "ca")}  # the coins each one sees


def build(payer: str):
    builder = ModelBuilder(CRYPTOGRAPHERS)
    cells: dict[str, dict[tuple, list[str]]] = {x: {} for x in CRYPTOGRAPHERS}
    for who, coins in itertools.product(("none", *CRYPTOGRAPHERS), itertools.product([0, 1], repeat=3)):
        flips = dict(zip(("ab", "bc", "ca"), coins, strict=True))
        name = f"{who}_{''.join(map(str, coins))}"
        atoms = [f"paid({who})"] if who != "none" else []
        atoms += [f"heads({c})" for c, v in flips.items() if v]
        builder.world(name, *atoms)
        for x in CRYPTOGRAPHERS:  # x knows whether x paid and sees its two coins
            view = (who == x, *(flips[c] for c in COINS[x]))
            cells[x].setdefault(view, []).append(name)
    for x in CRYPTOGRAPHERS:
        builder.partition(x, list(cells[x].values()))
    return builder.designate(f"{payer}_011").build()


def says_differ(x: str) -> str:
    first, second = COINS[x]
    return f"((heads({first}) <-> ~heads({second})) <-> ~paid({x}))"


def main(argv: list[str] | None = None) -> list[str]:
    args = sys.argv[1:] if argv is None else argv
    payer = args[0] if args else "b"
    model = build(payer)
    lines = [f"Payer: {payer}. Coins ab=0, bc=1, ca=1. {model.size} possible worlds."]
    for x in CRYPTOGRAPHERS:
        model = product_update(model, announce_whether(says_differ(x)))
        lines.append(f"{x} says the coins it sees {'differ' if model.holds(says_differ(x)) else 'agree'}.")
    someone = "paid(a) | paid(b) | paid(c)"
    common = model.holds(f"C[a,b,c] ({someone}) | C[a,b,c] ~({someone})")
    lines.append(f"Common knowledge whether a cryptographer paid: {common}")
    for x in CRYPTOGRAPHERS:
        others = [y for y in CRYPTOGRAPHERS if y != x]
        knows_who = model.holds(" | ".join(f"K[{x}] paid({y})" for y in others))
        lines.append(f"  {x} knows which other one paid: {knows_who}")
    print("\n".join(lines))
    return lines


if __name__ == "__main__":
    main()
