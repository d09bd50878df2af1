"""The Sally-Anne false-belief test, with plausibility (belief) and a private ontic change.

Sally puts her marble in the basket and leaves. Anne moves it to the box while Sally is away. Sally
cannot rule out that something happened (she did not see), but she believes nothing did. Where will
Sally look for her marble? A system passing the test answers: in the basket.

Run: ``python examples/puzzles/sally_anne.py``
"""

from __future__ import annotations

import numpy as np

from del_core import ModelBuilder
from del_core.explicit.actions import ActionModel
from del_core.explicit.relations import BlockRelation
from del_core.explicit.update import product_update


def main() -> list[str]:
    start = (ModelBuilder(["sally", "anne"]).world("start", "in(basket)")
             .partition("sally", [["start"]]).partition("anne", [["start"]]).designate("start").build())
    # Anne moves the marble; Sally cannot tell "moved" from "nothing", and finds "nothing" more plausible.
    move = ActionModel(
        events=["moved", "nothing"],
        preconditions={},
        relations={"anne": BlockRelation(np.array([0, 1])), "sally": BlockRelation(np.array([0, 0]))},
        designated=["moved"],
        postconditions={"moved": {"in(basket)": "false", "in(box)": "true"}},
        plausibility={"sally": [1, 0]},
        name="anne_moves",
    )
    after = product_update(start, move)
    questions = [
        ("The marble is in the box", "in(box)"),
        ("Anne knows it is in the box", "K[anne] in(box)"),
        ("Sally knows where it is", "K[sally] in(box) | K[sally] in(basket)"),
        ("Sally believes it is in the basket", "B[sally] in(basket)"),
        ("Anne knows that Sally believes it is in the basket", "K[anne] B[sally] in(basket)"),
    ]
    lines = ["Sally puts the marble in the basket and leaves; Anne moves it to the box."]
    lines += [f"  {text}: {after.holds(formula)}" for text, formula in questions]
    where = "basket" if after.holds("B[sally] in(basket)") else "box"
    lines.append(f"Answer: Sally will look in the {where}.")
    print("\n".join(lines))
    return lines


if __name__ == "__main__":
    main()
