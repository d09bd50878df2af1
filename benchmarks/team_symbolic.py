"""The robot team's joint epistemic state on the symbolic backend beside the explicit joint product.

Run from the repository root: ``python benchmarks/team_symbolic.py [--sizes 3,5,8,16] [--repeat 3]
[--explicit-max 2000000]``.

For each team size (UAVs first, a third of the team, N_b = 3 particles) a :class:`TeamModel` goes
through a representative sequence of events, all through its public methods: the team loses contact;
the last UGV faults and falls to its second particle (``assign``); uav1 finds a task (``discover``) and
misses the faulty UGV at its first particle (``perceive``); uav1 meets ugv1 (``meet``: they announce
their states and the task, and uav1 relays the faulty UGV's miss), ugv1 takes the task (``assign``),
they part (``part``); every other robot from the fourth on slows to its second particle, and each
UAV misses the next UGV at its first. Then a set of questions is asked in robots' views:

* K: ``K[uav1] ~track(X, 1)`` (X the faulty UGV), ``K[ugv1] present(tau1)``;
* B: ``B[uav1] track(X, 2)``, ``B[ugv1] status(ugv1, tasking)``;
* nested: ``B[uav1] B[ugv2] track(X, 1)``, ``K[X] B[uav1] track(X, 1)`` (false: uav1 missed it),
  ``K[ugv1] ~K[X] present(tau1)``;
* common belief of a group: ``CB[uav1,ugv1] present(tau1)``, ``C[uav1,ugv1] status(ugv1, tasking)``, and
  the whole team's ``CB[...] AND_j ~status(j, failed)``, which mentions every robot's component;
* one question about every component at once: ``B[uav1] AND_j (track(j, 1) | track(j, 2))``.

Three ways answer them: **symbolic**, the joint state of every component as one belief structure
(:func:`robotics_adapter.epistemic.symbolic.team_structure`; build, then all questions); **explicit**,
the joint product model of every component (:func:`del_core.explicit.factored.product_model`, each question
``K[robot] f`` at its actual world) where it has at most ``--explicit-max`` worlds (its size printed
either way); **factored**, what the mission asks (:meth:`TeamSnapshot.holds`: each question on the
product of the components it mentions, which a question about every component of a large team
exceeds: ``MAX_PRODUCT_WORLDS``, then it is counted, not answered). All three must agree. Times: best
of ``--repeat``, each on a fresh structure or model (the factored answers on a fresh snapshot, so
nothing is cached).
"""

from __future__ import annotations

import argparse
import sys
import time
from math import prod
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from timing import best  # noqa: E402

from del_core.errors import ModelError  # noqa: E402
from del_core.explicit.factored import product_model  # noqa: E402
from del_core.language import syntax as s  # noqa: E402
from del_core.language.parsing import parse  # noqa: E402
from robotics_adapter.epistemic.atoms import present, status, track  # noqa: E402
from robotics_adapter.epistemic.symbolic import team_structure  # noqa: E402
from robotics_adapter.epistemic.team import Answers, TeamModel, TeamSnapshot  # noqa: E402

Question = tuple[str, s.Formula]


def team_of(n: int) -> list[str]:
    uavs = max(1, n // 3)
    return [f"uav{k}" for k in range(1, uavs + 1)] + [f"ugv{k}" for k in range(1, n - uavs + 1)]


def story(robots: list[str]) -> TeamModel:
    """The representative events (module docstring)."""
    team = TeamModel(robots, 3)
    ugvs = [r for r in robots if r.startswith("ugv")]
    uavs = [r for r in robots if r.startswith("uav")]
    faulty = ugvs[-1]
    team.lose_contact()
    team.assign([faulty], [track(faulty, 2)])
    team.discover(["uav1"], ["tau1"])
    team.perceive("uav1", s.Not(track(faulty, 1)))
    team.meet(["uav1", "ugv1"], [status("uav1", "exploring"), track("uav1", 1), status("ugv1", "exploring"),
                                 track("ugv1", 1), present("tau1")], [s.Not(track(faulty, 1))])
    team.assign(["uav1", "ugv1"], [status("ugv1", "tasking")])
    team.part(["uav1"], {"ugv1": 1})
    team.part(["ugv1"], {"uav1": 1})
    for robot in robots[3::2]:
        if robot != faulty:
            team.assign([robot], [track(robot, 2)])
    for uav, ugv in zip(uavs[1:], ugvs[1:-1], strict=False):
        if team.truth(s.Not(track(ugv, 1))):
            team.perceive(uav, s.Not(track(ugv, 1)))
    return team


def questions(robots: list[str]) -> list[Question]:
    faulty = [r for r in robots if r.startswith("ugv")][-1]
    other = "ugv2" if "ugv2" in robots and faulty != "ugv2" else "ugv1"
    everyone = tuple(robots)
    f = parse
    return [
        ("uav1", f(f"K[uav1] ~track({faulty}, 1)")), ("ugv1", f("K[ugv1] present(tau1)")),
        ("uav1", f(f"B[uav1] track({faulty}, 2)")), ("ugv1", f("B[ugv1] status(ugv1, tasking)")),
        ("uav1", f(f"B[uav1] B[{other}] track({faulty}, 1)")), (faulty, f(f"K[{faulty}] B[uav1] track({faulty}, 1)")),
        ("ugv1", f(f"K[ugv1] ~K[{faulty}] present(tau1)")),
        ("uav1", f("CB[uav1,ugv1] present(tau1)")), ("ugv1", f("C[uav1,ugv1] status(ugv1, tasking)")),
        ("uav1", s.CommonBelief(everyone, s.conjunction([s.Not(status(j, "failed")) for j in robots]))),
        ("uav1", s.Believes("uav1", s.conjunction([s.Or(track(j, 1), track(j, 2)) for j in robots]))),
    ]




def fresh(team: TeamModel) -> TeamSnapshot:
    """The team's state in a snapshot with nothing cached."""
    return TeamSnapshot(team, team.snapshot().components(), Answers())


def factored(team: TeamModel, asked: list[Question]) -> list[bool | None]:
    """The mission's answers (``None`` where the product of the mentioned components is over its limit)."""
    snapshot = fresh(team)
    found: list[bool | None] = []
    for robot, f in asked:
        try:
            found.append(snapshot.holds(robot, f))
        except ModelError:
            found.append(None)
    return found


def symbolic(team: TeamModel, asked: list[Question]) -> tuple[list[bool], int, float]:
    start = time.perf_counter()
    joint = team_structure(team.snapshot())
    built = time.perf_counter() - start
    return [joint.holds(robot, f) for robot, f in asked], len(joint.structure.vocabulary), built


def explicit(team: TeamModel, asked: list[Question], limit: int) -> tuple[list[bool], float]:
    start = time.perf_counter()
    model = product_model(list(team.snapshot().components().values()), limit=limit)
    built = time.perf_counter() - start
    return [model.holds(s.Knows(robot, f)) for robot, f in asked], built


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="3,5,8,16")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--explicit-max", type=int, default=2_000_000, help="largest explicit product built")
    args = parser.parse_args(argv)
    print(f"{'robots':>6} {'comps':>5} {'worlds/comp':>14} {'product worlds':>16} {'vars':>5} "
          f"{'symbolic s (build)':>19} {'explicit s (build)':>19} {'factored s':>10} answers")
    wrong = 0
    for n in (int(x) for x in args.sizes.split(",")):
        robots = team_of(n)
        team = story(robots)
        asked = questions(robots)
        sizes = team.sizes()
        worlds = prod(sizes.values())
        sym_time, (sym, variables, sym_build) = best(args.repeat, lambda t=team, q=asked: symbolic(t, q))
        fac_time, fac = best(args.repeat, lambda t=team, q=asked: factored(t, q))
        exp_text = "-"
        agree = all(a is None or a == b for a, b in zip(fac, sym, strict=True))
        if worlds <= args.explicit_max:
            exp_time, (exp, exp_build) = best(args.repeat, lambda t=team, q=asked: explicit(t, q, args.explicit_max))
            exp_text = f"{exp_time:.3f} ({exp_build:.3f})"
            agree = agree and exp == sym
        wrong += not agree
        shown = "".join("T" if a else "F" for a in sym)
        shown += "" if agree else " DISAGREE"
        missing = sum(a is None for a in fac)
        shown += f" (factored: {missing} over its limit)" if missing else ""
        print(f"{n:>6} {len(sizes):>5} {min(sizes.values()):>6}-{max(sizes.values()):<7} {worlds:>16,} "
              f"{variables:>5} {f'{sym_time:.3f} ({sym_build:.3f})':>19} {exp_text:>19} {fac_time:>10.3f} {shown}")
    return 1 if wrong else 0


if __name__ == "__main__":
    raise SystemExit(main())
