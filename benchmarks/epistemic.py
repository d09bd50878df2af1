"""Epistemic controller speed: the team model's events and queries inside real missions, and whole missions.

Table 1 runs proposed missions (the default 50 m x 50 m world, teams of 2, 3, 5 and 8) with every
:class:`~robotics_adapter.epistemic.team.TeamModel` event and every query of the controller timed: it
prints, per team size, the epistemic work per robot per step (median, p95, max over steps), the per-call
median and count of each kind (``query`` = one belief question of a mind, e.g. ``B[i] ~track(j, b)``),
and the component sizes reached (worlds per component, p95 and max). Target: < 1 ms per robot per step
at 8 robots.

Table 2 runs whole missions with ``--method proposed`` on the default 50 m x 50 m world: simulated
seconds per wall second, completion, mission time, the share of wall time in the controller (the
simulator's "decision" phase) and the number of events by action. Target: 8 robots >= 20x real time.

    python benchmarks/epistemic.py [--quick] [--seeds 0 1] [--time-limit 300] [--skip-missions]
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import statistics
import time
import traceback
from collections.abc import Callable
from typing import Any

import numpy as np

from del_core.language.parsing import parse
from robotics_adapter import EpistemicController, Scenario, Simulator
from robotics_adapter.epistemic.team import TeamModel, TeamSnapshot

TEAMS: dict[int, tuple[str, ...]] = {
    2: ("uav", "ugv"),
    3: ("uav", "ugv", "ugv"),
    5: ("uav",) * 2 + ("ugv",) * 3,
    8: ("uav",) * 3 + ("ugv",) * 5,
}
KINDS = ("query", "perceive", "announce", "upgrade", "assign", "lose_contact", "part", "reset")
ACTIONS = ("lose_contact", "perceive", "announce", "assign", "reset", "allocate")
UPDATE_TARGET_US = 1000.0
SPEED_TARGET = 20.0


def _pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


class _Timed:
    """Wraps the team model's events and the snapshots' queries with timers while a mission runs."""

    def __init__(self) -> None:
        self.calls: dict[str, list[float]] = {k: [] for k in KINDS}
        self._saved: list[tuple[type, str, Callable[..., Any]]] = []

    def _wrap(self, cls: type, name: str, kind: str) -> None:
        original = getattr(cls, name)
        calls = self.calls[kind]

        def timed(*args: Any, **kwargs: Any) -> Any:
            t0 = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                calls.append(time.perf_counter() - t0)

        self._saved.append((cls, name, original))
        setattr(cls, name, timed)

    def __enter__(self) -> _Timed:
        for kind in KINDS[1:]:
            self._wrap(TeamModel, kind, kind)
        self._wrap(TeamSnapshot, "holds", "query")
        return self

    def __exit__(self, *exc: object) -> None:
        for cls, name, original in reversed(self._saved):
            setattr(cls, name, original)


def update_table(sizes: list[int], seeds: list[int], time_limit: float | None) -> tuple[str, bool | None]:
    base = Scenario() if time_limit is None else dataclasses.replace(Scenario(), time_limit_s=time_limit)
    lines = ["table 1: epistemic work (team model events + the minds' queries) per robot per step, in proposed "
             f"missions ({len(seeds)} seed(s), faults 0 and 1; microseconds)",
             f"{'robots':>6} {'median':>7} {'p95':>7} {'max':>8} " + " ".join(f"{k:>13}" for k in KINDS)
             + f" {'worlds p95/max':>15}"]
    met: bool | None = None
    for n in sizes:
        per_step: list[float] = []
        calls: dict[str, list[float]] = {k: [] for k in KINDS}
        sizes_seen: list[int] = []
        for seed in seeds:
            for faults in (0, 1):
                scenario = base.with_team(TEAMS[n])
                scenario = dataclasses.replace(scenario, faults=dataclasses.replace(scenario.faults, count=faults))
                sim = Simulator(scenario, seed=seed)
                ctrl = EpistemicController()
                with _Timed() as timer:
                    views = sim.views()
                    ctrl.reset(sim.info)
                    sim.hooks = [ctrl.communicate]
                    while True:
                        before = sum(sum(c) for c in timer.calls.values())
                        commands = sim.decisions(ctrl, views)
                        spent = sum(sum(c) for c in timer.calls.values()) - before
                        per_step.append(spent / n)
                        outcome = sim.step(commands)
                        views = outcome.views
                        if outcome.terminated or outcome.truncated:
                            break
                for kind, values in timer.calls.items():
                    calls[kind] += values
                sizes_seen += ctrl.knowledge.sizes_over_time()["robot"]
        us = [x * 1e6 for x in per_step]
        med, p95 = statistics.median(us), _pct(us, 95)
        cells = [f"{statistics.median(c) * 1e6:7.0f} x{len(c):<5d}" if c else f"{'-':>7} x0    "
                 for c in (calls[k] for k in KINDS)]
        lines.append(f"{n:>6} {med:7.0f} {p95:7.0f} {max(us):8.0f} " + " ".join(f"{c:>13}" for c in cells)
                     + f" {_pct(sizes_seen, 95):>9.0f}/{max(sizes_seen):<5}")
        if n == 8:
            met = p95 < UPDATE_TARGET_US
            lines.append(f"target < {UPDATE_TARGET_US:g} us per robot per step at 8 robots: "
                         f"{'met' if met else 'missed'} (median {med:.0f} us, p95 {p95:.0f} us)")
    lines.append("columns: per-call median us and number of calls per kind (query = one holds() of a mind's "
                 "belief question); worlds = robot components over the missions' snapshots")
    if met is None:
        lines.append("target < 1000 us per robot per step at 8 robots: not measured (8 robots not in this run)")
    return "\n".join(lines), met


def run_one(scenario: Scenario, seed: int) -> dict:
    sim = Simulator(scenario, seed=seed)
    start = time.perf_counter()
    result = sim.run(EpistemicController())
    wall = time.perf_counter() - start
    return {"sim": result.mission_time_s, "wall": wall, "done": result.completed,
            "decision": sim.timings["decision"], "events": collections.Counter(e.action for e in result.events)}


def mission_table(sizes: list[int], seeds: list[int], faults: list[int], time_limit: float | None
                  ) -> tuple[str, bool | None, list[str]]:
    base = Scenario()
    if time_limit is not None:
        base = dataclasses.replace(base, time_limit_s=time_limit)
    lines = [f"table 2: whole missions, --method proposed, {base.world.width_m:g} m x {base.world.height_m:g} m, "
             f"comms {base.comms.range_m:g} m, dt {base.dt_s} s, time limit {base.time_limit_s:g} s",
             f"{'robots':>6} {'faults':>6} {'seed':>4} {'done':>5} {'sim s':>7} {'wall s':>7} {'x real':>7} "
             f"{'decide':>7} " + " ".join(f"{a:>12}" for a in ACTIONS)]
    errors: list[str] = []
    speed: dict[int, list[float]] = {}
    for n in sizes:
        for count in faults:
            scenario = base.with_team(TEAMS[n])
            scenario = dataclasses.replace(scenario, faults=dataclasses.replace(scenario.faults, count=count))
            for seed in seeds:
                try:
                    out = run_one(scenario, seed)
                except Exception as exc:  # report and go on: the table says which mission failed
                    errors.append(f"robots {n}, faults {count}, seed {seed}:\n{traceback.format_exc()}")
                    lines.append(f"{n:>6} {count:>6} {seed:>4} error: {type(exc).__name__}: {exc}")
                    continue
                tot = speed.setdefault(n, [0.0, 0.0])
                tot[0] += out["sim"]
                tot[1] += out["wall"]
                lines.append(f"{n:>6} {count:>6} {seed:>4} {'yes' if out['done'] else 'no':>5} {out['sim']:7.1f} "
                             f"{out['wall']:7.2f} {out['sim'] / out['wall']:7.1f} "
                             f"{out['decision'] / out['wall']:7.1%} "
                             + " ".join(f"{out['events'][a]:>12}" for a in ACTIONS))
    for n, (s, w) in speed.items():
        lines.append(f"{n:>6} robots, all: {s:.1f} sim s in {w:.2f} wall s = {s / w:.1f}x real time")
    met: bool | None = None
    if 8 in speed:
        ratio = speed[8][0] / speed[8][1]
        met = ratio >= SPEED_TARGET
        lines.append(f"target 8 robots >= {SPEED_TARGET:g}x real time on one core: "
                     f"{'met' if met else 'missed'} ({ratio:.1f}x)")
    else:
        lines.append(f"target 8 robots >= {SPEED_TARGET:g}x real time: not measured (8 robots not in this run)")
    lines.append("decide = share of wall time in the controller (Simulator.timings['decision']); "
                 "events: the controller's event log by action")
    return "\n".join(lines), met, errors


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true",
                        help="reduced set: missions of teams 2 and 3, one seed, 20 s limit")
    parser.add_argument("--seeds", type=int, nargs="+", default=None, help="mission seeds (default 0 1)")
    parser.add_argument("--time-limit", type=float, default=None, help="mission time limit, s (default: scenario's)")
    parser.add_argument("--skip-missions", action="store_true", help="only table 1")
    args = parser.parse_args(argv)
    seeds = args.seeds or ([0] if args.quick else [0, 1])
    time_limit = args.time_limit if args.time_limit is not None else (20.0 if args.quick else None)
    sizes = [2, 3] if args.quick else sorted(TEAMS)
    parse("K[a] p")  # warm-up: the parser is built once per process
    table, _ = update_table(sizes, seeds, time_limit)
    print(table)
    if args.skip_missions:
        return 0
    print()
    table, _, errors = mission_table(sizes, seeds, [0, 1], time_limit)
    print(table)
    for error in errors:
        print(f"\nmission error, {error}", end="")
    return 1 if errors else 0


if __name__ == "__main__":
    raise SystemExit(main())
