"""Check that what the robots know is so: knowledge against the world and against the other robots.

At a time ``t`` of a mission, for every robot ``i``, every other robot ``k`` and every literal ``X`` of
the mission's atoms (``track``, ``status``, ``present``, ``done``, each positive and negative):

* ``K[i] X`` implies that ``X`` is true in the world (:meth:`MissionResult.truth`);
* ``K[i] K[k] X`` implies ``K[k] X`` in ``k``'s own state, ``K[i] B[k] X`` implies ``B[k] X``,
  ``K[i] ~K[k] X`` implies ``~K[k] X`` and ``K[i] ~B[k] X`` implies ``~B[k] X``;
* no two robots know contradicting literals.

>>> import dataclasses
>>> from robotics_adapter import load_scenario, run_mission
>>> scenario = dataclasses.replace(load_scenario("examples/missions/one_task.toml"), time_limit_s=12.0)
>>> result = run_mission(scenario, "proposed")
>>> report = audit(result, [6.0, 11.0])
>>> report.checks > 1000, report.failures
(True, [])
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, field

from del_core.language.syntax import Believes, Formula, Knows, Not
from robotics_adapter.epistemic.atoms import STATUSES, done, present, status, track
from robotics_adapter.results import MissionResult

__all__ = ["Audit", "audit", "literals"]


@dataclass
class Audit:
    """How many implications were checked, and the ones that failed (``(time, claim, why)``)."""

    checks: int = 0
    failures: list[tuple[float, str, str]] = field(default_factory=list)

    def add(self, other: Audit) -> None:
        self.checks += other.checks
        self.failures += other.failures


def literals(result: MissionResult, particles: int) -> list[Formula]:
    """Every literal of the mission's atoms (its robots' tracks and statuses, its tasks' presence and
    completion, the tasks named by discovery order), positive and negative."""
    names = [r.name for r in result.robots]
    atoms: list[Formula] = [track(j, b) for j in names for b in range(1, particles + 1)]
    atoms += [status(j, s) for j in names for s in STATUSES]
    for k in range(1, len(result.tasks) + 1):
        atoms += [present(f"tau{k}"), done(f"tau{k}")]
    return [*atoms, *(Not(a) for a in atoms)]


def audit(result: MissionResult, times: Iterable[float], particles: int = 3) -> Audit:
    """Check every implication of the module docstring at each of ``times``."""
    report = Audit()
    names = [r.name for r in result.robots]
    facts = literals(result, particles)
    for t in times:
        ask = result.ask
        known = {i: [x for x in facts if ask(i, t, Knows(i, x))] for i in names}
        own_k = {k: set(known[k]) for k in names}
        own_b = {k: {x for x in facts if ask(k, t, Believes(k, x))} for k in names}
        for i in names:
            for x in known[i]:
                report.checks += 1
                if not result.truth(t, x):
                    report.failures.append((t, str(Knows(i, x)), f"{x} is false in the world"))
            for k in names:
                if k == i:
                    continue
                for x in facts:
                    claims = ((Knows(k, x), x in own_k[k]), (Believes(k, x), x in own_b[k]))
                    for inner, inner_holds in claims:
                        for formula, needs in ((inner, True), (Not(inner), False)):
                            report.checks += 1
                            if ask(i, t, Knows(i, formula)) and inner_holds != needs:
                                report.failures.append((t, str(Knows(i, formula)), f"{k}'s own state has "
                                                        f"{'~' if needs else ''}{inner}"))
                for x in known[i]:
                    report.checks += 1
                    if Not(x) in own_k[k] or (isinstance(x, Not) and x.operand in own_k[k]):
                        report.failures.append((t, f"K[{i}] {x} & K[{k}] ~({x})", "contradicting knowledge"))
    return report
