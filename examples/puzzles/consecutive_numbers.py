"""Consecutive numbers: a and b are told two consecutive natural numbers, each only its own.

a has 2 and b has 3. a: "I don't know your number." b: "I don't know yours." a: "Now I know yours."
b: "Now I know yours too." Each statement is a public announcement that removes worlds.

Run: ``python examples/puzzles/consecutive_numbers.py``
"""

from __future__ import annotations

from del_core.examples import consecutive_numbers
from del_core.explicit.actions import public_announcement
from del_core.explicit.update import product_update
from del_core.language.syntax import Not


def main() -> list[str]:
    limit = 10
    model = consecutive_numbers.model(limit, (2, 3))
    a_knows = consecutive_numbers.knows_number("a", "b", limit)
    b_knows = consecutive_numbers.knows_number("b", "a", limit)
    lines = [f"a has 2, b has 3; {model.size} possible pairs."]
    for speaker, statement in [("a", Not(a_knows)), ("b", Not(b_knows)), ("a", a_knows), ("b", b_knows)]:
        if not model.holds(statement):
            lines.append(f"{speaker} cannot truthfully say {statement}!")
            break
        model = product_update(model, public_announcement(statement))
        said = "I know your number" if statement in (a_knows, b_knows) else "I don't know your number"
        lines.append(f"{speaker}: {said}.  (pairs left: {', '.join(model.worlds)})")
    lines.append(f"Answer: both know both numbers: {model.holds('K[a] num(b, 3) & K[b] num(a, 2)')}.")
    print("\n".join(lines))
    return lines


if __name__ == "__main__":
    main()
