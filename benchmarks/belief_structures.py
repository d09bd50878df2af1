"""Belief structures (relations on BDDs) beside the explicit engine: a KD45 puzzle family at sizes the
explicit engine cannot reach, and the random agreement of the two engines.

Run from the repository root: ``python benchmarks/belief_structures.py [--repeat 3] [--explicit-max 14]
[--pairs 2000] [--sizes 10,14,20,30,40] [--plausibility]``.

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

With ``--plausibility``, the same two for plausibility orders instead:

* **Soft muddy children**: n children, all muddy; each softly believes it is clean (its rank: 0 where
  it is clean, 1 where muddy). The question at the actual state: child 1 believes it is clean without
  knowing it, has no safe belief of it, and believes, were it muddy, that child 2 is muddy; after the
  father child 1 still believes it is clean; after the radical upgrade "everyone is muddy" (a trusted,
  fallible teacher) child 1 believes it is muddy without knowing it and all children commonly believe
  that everyone is muddy; after the conservative upgrade "child 1 is muddy" child 1 believes it is
  muddy and child 2 still believes it is clean. Explicit: :func:`del_core.puzzles.muddy_children` with
  those ranks; symbolic: the belief structure of SMCDEL's knowledge structure with the orders given by
  formulas (``from_knowledge(..., plausibility=...)``).
* **Random agreement**: ``--pairs`` cases from ``tests/strategies.py`` and ``tests/symbolic/strategies.py``,
  each of one of four kinds: models of up to 5 worlds with ranks (some agents with a belief relation or
  neither; partitions or any relation) and formulas with ``B``, ``B{c}``, ``SB``, ``K``, announcements;
  partition models and formulas with radical and conservative upgrades; ranked action models (the
  action-priority product); sequences of up to four upgrades and announcements applied to the model
  and the structure, then a formula. Each case is compared at every world.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # the test suite's strategies

from timing import best  # noqa: E402

from del_core.examples import muddy_children  # noqa: E402
from del_core.explicit.actions import private_announcement  # noqa: E402
from del_core.language import syntax as s  # noqa: E402
from del_core.symbolic import BeliefStructure  # noqa: E402


def peek_question(n: int) -> s.Formula:
    c = muddy_children.child
    m = muddy_children.muddy_atom
    others = tuple(c(i) for i in range(2, n + 1))
    after_father = s.Announce(muddy_children.father_announcement(n), s.Knows(c(1), m(1)) & ~s.KnowsWhether(c(2), m(2)))
    told = s.Knows(c(1), m(1)) & s.Believes(c(2), ~s.Knows(c(1), m(1))) & \
        s.CommonBelief(others, ~s.Knows(c(1), m(1))) & after_father
    return s.ActionBox("peek", None, told)


PEEK = {"peek": private_announcement("m1", ["c1"], name="peek")}


def symbolic_peek(n: int) -> bool:
    everyone = range(1, n + 1)
    bs = BeliefStructure.from_knowledge(muddy_children.structure(n, everyone))
    return bs.holds(peek_question(n), actions=PEEK)


def explicit_peek(n: int) -> bool:
    everyone = range(1, n + 1)
    return muddy_children.model(n, everyone).holds(peek_question(n), actions=PEEK)


def soft_question(n: int) -> s.Formula:
    c, m = muddy_children.child, muddy_children.muddy_atom
    everyone = s.conjunction([m(i) for i in range(1, n + 1)])
    children = tuple(c(i) for i in range(1, n + 1))
    radical = s.Upgrade("radical", everyone, s.Believes(c(1), m(1)) & ~s.Knows(c(1), m(1)) &
                        s.CommonBelief(children, everyone))
    conservative = s.Upgrade("conservative", m(1), s.Believes(c(1), m(1)) & s.Believes(c(2), ~m(2)))
    after_father = s.Announce(muddy_children.father_announcement(n), s.Believes(c(1), ~m(1)) & radical & conservative)
    return s.Believes(c(1), ~m(1)) & ~s.Knows(c(1), ~m(1)) & ~s.SafeBelief(c(1), ~m(1)) & \
        s.ConditionalBelief(c(1), m(2), m(1)) & after_father


def symbolic_soft(n: int) -> bool:
    ks = muddy_children.structure(n, range(1, n + 1))
    clean_first = {muddy_children.child(i): [~muddy_children.muddy_atom(i)] for i in range(1, n + 1)}
    bs = BeliefStructure.from_knowledge(ks, plausibility=clean_first)
    return bs.holds(soft_question(n))


def explicit_soft(n: int) -> bool:
    from del_core.explicit.models import KripkeModel

    model = muddy_children.model(n, range(1, n + 1))
    ranks = {a: model.truth(muddy_children.muddy_atom(i)).astype("int64") for i, a in enumerate(model.agents, start=1)}
    ranked = KripkeModel(model.worlds, model.agents, model.valuation, {a: model.knowledge(a) for a in model.agents},
                         model.designated_indices, ranks)
    return ranked.holds(soft_question(n))


def plausibility_agreement(pairs: int) -> tuple[int, int, int]:
    """(cases checked, worlds compared, disagreements) over random plausibility models, formulas,
    upgrades, announcements and ranked actions (one of four kinds of case each)."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from del_core.explicit.update import conservative_upgrade, radical_upgrade
    from tests.strategies import formulas, kripke_models
    from tests.symbolic.strategies import ATOMS, any_actions, boolean_formulas

    atoms, agents = ATOMS[:3], ("a", "b")
    ranked = kripke_models(max_worlds=5, agents=agents, atoms=atoms)
    cells = kripke_models(max_worlds=5, agents=agents, atoms=atoms, kind="partition")
    plain = formulas(atoms, agents, max_leaves=10)
    upgrading = formulas(atoms, agents, max_leaves=10, upgrades=True)
    static = formulas(atoms, agents, max_leaves=6, announcements=False)
    said = boolean_formulas(atoms, 3)
    counts = [0, 0, 0]

    def compare(bs: BeliefStructure, states: list, model: Any, formula: Any, actions: Any = None) -> None:
        symbolic = bs.holds_at(formula, states, actions)
        explicit = model.truth_vector(formula, actions).tolist()
        counts[1] += len(states)
        counts[2] += sum(a != b for a, b in zip(symbolic, explicit, strict=True))

    @settings(max_examples=pairs, deadline=None, database=None, derandomize=True,
              suppress_health_check=list(HealthCheck))
    @given(st.data())
    def run(data):
        kind = data.draw(st.integers(0, 3))
        counts[0] += 1
        model = data.draw(ranked if kind in (0, 2) else cells)
        bs, states = BeliefStructure.from_model_states(model)
        if kind == 0:
            compare(bs, states, model, data.draw(plain))
        elif kind == 1:
            compare(bs, states, model, data.draw(upgrading))
        elif kind == 2:
            action = data.draw(any_actions(atoms, agents, ranks=True))
            inner = data.draw(static)
            formula = data.draw(st.sampled_from([s.ActionBox("act", None, inner), s.ActionDiamond("act", None, inner),
                                                 s.ActionBox("act", "e0", inner)]))
            compare(bs, states, model, formula, {"act": action})
        else:
            for _ in range(data.draw(st.integers(1, 4))):
                step, psi = data.draw(st.sampled_from(["radical", "conservative", "announce"])), data.draw(said)
                if step == "announce":
                    kept = model.truth_vector(psi).tolist()
                    if any(kept):
                        model, bs = model.announce(psi), bs.announce(psi)
                        states = [state for state, alive in zip(states, kept, strict=True) if alive]
                else:
                    upgrade = radical_upgrade if step == "radical" else conservative_upgrade
                    model, bs = upgrade(model, psi), bs.upgrade(psi, step)
            compare(bs, states, model, data.draw(upgrading))

    run()
    return counts[0], counts[1], counts[2]


def agreement(pairs: int) -> tuple[int, int, int]:
    """(pairs checked, worlds compared, disagreements) over random models, formulas and actions."""
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st

    from del_core.explicit.actions import public_announcement, semi_private_announcement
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
        symbolic = bs.holds_at(formula, states, actions)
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
    parser.add_argument("--plausibility", action="store_true", help="soft muddy children and plausibility agreement")
    args = parser.parse_args(argv)
    if args.plausibility:
        return run(args, "soft muddy children (each believes it is clean), all muddy", lambda n: 2**n,
                   symbolic_soft, explicit_soft, "random plausibility agreement", plausibility_agreement, "cases")
    return run(args, "muddy children, child 1 peeks privately (KD45), all muddy", lambda n: 2**n + 2**(n - 1),
               symbolic_peek, explicit_peek, "random agreement", agreement, "(model, formula) pairs")


def run(args: argparse.Namespace, family: str, worlds_of, symbolic, explicit, agreement_name: str, agree,
        unit: str) -> int:
    """The family's table (symbolic beside explicit up to ``--explicit-max``), then the random agreement."""
    print(f"{family}: the question at the actual state")
    print(f"{'n':>4} {'worlds':>26} {'symbolic s':>11} {'explicit s':>11} answer")
    for n in (int(x) for x in args.sizes.split(",")):
        sym_time, sym = best(args.repeat, lambda n=n: symbolic(n))
        exp = "-"
        answer = str(sym)
        if n <= args.explicit_max:
            exp_time, explicit_answer = best(args.repeat, lambda n=n: explicit(n))
            exp = f"{exp_time:.3f}"
            answer += "" if explicit_answer == sym else f" (explicit: {explicit_answer}!)"
        print(f"{n:>4} {worlds_of(n):>26,} {sym_time:>11.3f} {exp:>11} {answer}")
    start = time.perf_counter()
    checked, worlds, wrong = agree(args.pairs)
    print(f"{agreement_name}: {checked} {unit}, {worlds} worlds compared, {wrong} disagreements "
          f"({time.perf_counter() - start:.1f} s)")
    return 1 if wrong else 0


if __name__ == "__main__":
    raise SystemExit(main())
