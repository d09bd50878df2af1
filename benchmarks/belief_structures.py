"""Belief structures (relations on BDDs) beside the explicit engine: a KD45 puzzle family at sizes the
explicit engine cannot reach, and the random agreement of the two engines.

Run from the repository root: ``python benchmarks/belief_structures.py [--repeat 3] [--explicit-max 14]
[--pairs 2000] [--sizes 10,14,20,30,40]``.

* **Muddy children with a private peek** (KD45): n children, all muddy; child 1 privately looks at
  its own forehead (``private_announcement("m1", ["c1"])``: the others believe nothing happened). The
  question, at the actual state: after the peek child 1 knows it is muddy, child 2 believes that it
  does not, the other children commonly believe that it does not, and after the father's "at least one
  of you is muddy" child 1 still knows and child 2 still does not know whether it is muddy. Explicit:
  the same formula on :func:`del_core.puzzles.muddy_children` (2^n worlds; the product has
  2^n + 2^(n-1) worlds) up to ``--explicit-max``; symbolic: the belief structure of SMCDEL's muddy
  children knowledge structure, the product taken on BDDs. Each time is the whole question (structure,
  formula, check), best of ``--repeat``.
* **Random agreement**: ``--pairs`` (model, formula) pairs from the test suite's strategies
  (``tests/symbolic/strategies.py``: K, KD45 and S5 models of up to 6 worlds, some agents with a
  separate belief relation; formulas with every operator, public, private and semi-private
  announcements and random action models of any shape, in sequences of two); each pair is compared at
  every world, and the disagreements are counted (there should be none).
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # the test suite's strategies

from del_core import puzzles as explicit_puzzles  # noqa: E402
from del_core import syntax as s  # noqa: E402
from del_core.actions import private_announcement  # noqa: E402
from del_core.symbolic import BeliefStructure  # noqa: E402
from del_core.symbolic import puzzles as P  # noqa: E402


def best(repeat: int, run: Callable[[], Any]) -> tuple[float, Any]:
    times, result = [], None
    for _ in range(repeat):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return min(times), result


def peek_question(n: int) -> s.Formula:
    c = P.child
    m = P.muddy_atom
    others = tuple(c(i) for i in range(2, n + 1))
    after_father = s.Announce(P.father_announcement(n), s.Knows(c(1), m(1)) & ~s.KnowsWhether(c(2), m(2)))
    told = s.Knows(c(1), m(1)) & s.Believes(c(2), ~s.Knows(c(1), m(1))) & \
        s.CommonBelief(others, ~s.Knows(c(1), m(1))) & after_father
    return s.ActionBox("peek", None, told)


PEEK = {"peek": private_announcement("m1", ["c1"], name="peek")}


def symbolic_peek(n: int) -> bool:
    everyone = range(1, n + 1)
    bs = BeliefStructure.from_knowledge(P.muddy_children(n, everyone))
    return bs.holds(peek_question(n), actions=PEEK)


def explicit_peek(n: int) -> bool:
    everyone = range(1, n + 1)
    return explicit_puzzles.muddy_children(n, everyone).holds(peek_question(n), actions=PEEK)


def agreement(pairs: int) -> tuple[int, int, int]:
    """(pairs checked, worlds compared, disagreements) over random models, formulas and actions."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from del_core.actions import public_announcement, semi_private_announcement
    from tests.strategies import formulas
    from tests.symbolic.strategies import ATOMS, any_actions, belief_models, boolean_formulas

    atoms, agents = ATOMS[:3], ("a", "b")
    names = ("act", "pub", "priv", "semi")
    static = formulas(atoms, agents, max_leaves=10)
    dynamic = formulas(atoms, agents, max_leaves=8, actions=names, events=("e0",), evented=("act",))
    said = boolean_formulas(atoms, 3)
    counts = [0, 0, 0]

    @settings(max_examples=pairs, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(belief_models(), st.data())
    def run(model, data):
        actions = {"act": data.draw(any_actions(atoms, agents)),
                   "pub": public_announcement(data.draw(said), name="pub"),
                   "priv": private_announcement(data.draw(said), ["a"], name="priv"),
                   "semi": semi_private_announcement(data.draw(said), ["b"], name="semi")}
        formula = data.draw(st.one_of(static, dynamic))
        bs, states = BeliefStructure.from_model_states(model)
        truth = bs.truth(formula, actions)
        symbolic = [bs.manager.value_at(truth, bs._variables_of(bs._as_state(state))) for state in states]
        explicit = model.truth_vector(formula, actions).tolist()
        counts[0] += 1
        counts[1] += len(states)
        counts[2] += sum(a != b for a, b in zip(symbolic, explicit, strict=True))

    run()
    return counts[0], counts[1], counts[2]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--explicit-max", type=int, default=14, help="largest n the explicit engine runs")
    parser.add_argument("--sizes", default="10,14,20,30,40")
    parser.add_argument("--pairs", type=int, default=2000)
    args = parser.parse_args(argv)
    print("muddy children, child 1 peeks privately (KD45), all muddy: the question at the actual state")
    print(f"{'n':>4} {'product worlds':>16} {'symbolic s':>11} {'explicit s':>11} answer")
    for n in (int(x) for x in args.sizes.split(",")):
        sym_time, sym = best(args.repeat, lambda n=n: symbolic_peek(n))
        exp = "-"
        answer = str(sym)
        if n <= args.explicit_max:
            exp_time, explicit = best(args.repeat, lambda n=n: explicit_peek(n))
            exp = f"{exp_time:.3f}"
            answer += "" if explicit == sym else f" (explicit: {explicit}!)"
        print(f"{n:>4} {2**n + 2**(n - 1):>16,} {sym_time:>11.3f} {exp:>11} {answer}")
    start = time.perf_counter()
    checked, worlds, wrong = agreement(args.pairs)
    print(f"random agreement: {checked} (model, formula) pairs, {worlds} worlds compared, {wrong} disagreements "
          f"({time.perf_counter() - start:.1f} s)")
    return 1 if wrong else 0


if __name__ == "__main__":
    raise SystemExit(main())
