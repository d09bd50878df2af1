"""Epistemic controller speed: DEL updates and queries per robot per step, and whole missions.

Table 1 drives one :class:`~robotics_adapter.epistemic.grounding.EpistemicState` per robot through a
mission-like step mix (after ``reset`` + ``lose_contact``: every step the controller's search-index
queries ``K[i] ~track(j, b)`` for every teammate j, b = 1.. until one is false, as ``Mind.search_index``
does; now and then ``perceive ~track(j, b)``, a task ``perceive present(tau)``, a status ``assign``, an
``announce`` within a pair and, some steps after that meeting, ``lose_contact(robots=[j], first={j: b})``),
for teams of 2, 3, 5 and 8. It prints median / p95 microseconds per robot per step, the per-call cost of
each action kind, the largest component sizes reached, and the cost of propagating the shared
:class:`~robotics_adapter.epistemic.common.CommonEpoch` one step. Target: < 1 ms per robot per step at 8.

Table 2 runs whole missions with ``--method proposed`` on the default 50 m x 50 m world: simulated
seconds per wall second, completion, mission time, the share of wall time in the controller (the
simulator's "decision" phase) and the number of events by action. Target: 8 robots >= 20x real time.

    python benchmarks/epistemic.py [--quick] [--seeds 0 1] [--steps 300] [--time-limit 300]
"""

from __future__ import annotations

import argparse
import collections
import dataclasses
import random
import statistics
import time
import traceback

import numpy as np

from del_core.parsing import as_formula
from robotics_adapter import EpistemicController, Scenario, Simulator
from robotics_adapter.config import robot_names
from robotics_adapter.epistemic.common import CommonEpoch
from robotics_adapter.epistemic.grounding import STATUSES, EpistemicState, GroundingError

TEAMS: dict[int, tuple[str, ...]] = {
    2: ("uav", "ugv"),
    3: ("uav", "ugv", "ugv"),
    5: ("uav",) * 2 + ("ugv",) * 3,
    8: ("uav",) * 3 + ("ugv",) * 5,
}
KINDS = ("query", "perceive", "perceive_task", "assign", "announce", "lose_contact")
ACTIONS = ("lose_contact", "perceive", "announce", "assign", "reset", "allocate")
UPDATE_TARGET_US = 1000.0
SPEED_TARGET = 20.0

# per robot and step: probabilities of the occasional actions (a mission at dt = 0.2 s has a few per minute)
P_PERCEIVE = 0.02
P_TASK = 0.005
P_ASSIGN = 0.02
P_MEET = 0.01
MEET_STEPS = (1, 10)  # a meeting lasts this many steps, then contact is lost again


def _pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def _search_index(state: EpistemicState, me: str, other: str, nb: int, calls: list[float]) -> int | None:
    """``Mind.search_index``, one timed ``holds`` per query."""
    for b in range(1, nb + 1):
        t0 = time.perf_counter()
        known_wrong = state.holds(f"K[{me}] ~track({other}, {b})")
        calls.append(time.perf_counter() - t0)
        if not known_wrong:
            return b
    return None


def update_mix(team: tuple[str, ...], steps: int, seed: int = 0, nb: int = 3) -> dict:
    """One state per robot through ``steps`` mission-like steps; timings in seconds."""
    names = robot_names(team)
    per_step: list[float] = []
    calls: dict[str, list[float]] = {k: [] for k in KINDS}
    skipped = collections.Counter()
    max_robot = max_task = 0
    for i, me in enumerate(names):
        rng = random.Random(seed * 1000 + i)
        state = EpistemicState(me, names, nb)
        state.reset({r: "exploring" for r in names})
        t0 = time.perf_counter()
        state.lose_contact(own_track=1)
        calls["lose_contact"].append(time.perf_counter() - t0)
        others = [j for j in names if j != me]
        status = "exploring"
        met: dict[str, int] = {}   # teammate -> step at which contact is lost again
        first: dict[str, int] = {}  # teammate -> the particle it announced at the meeting
        tasks = 0
        for step in range(steps):
            start = time.perf_counter()
            index = {j: _search_index(state, me, j, nb, calls["query"]) for j in others if j not in met}
            for j, until in list(met.items()):  # the meeting is over: contact lost from the announced particle
                if step >= until:
                    del met[j]
                    t0 = time.perf_counter()
                    state.lose_contact(own_track=1, robots=[j], first={j: first[j]})
                    calls["lose_contact"].append(time.perf_counter() - t0)
            searching = [j for j, b in index.items() if b is not None]
            if searching and rng.random() < P_PERCEIVE:
                j = rng.choice(searching)
                t0 = time.perf_counter()
                try:
                    state.perceive(f"~track({j}, {index[j]})")
                    calls["perceive"].append(time.perf_counter() - t0)
                except GroundingError:
                    skipped["perceive"] += 1
            if rng.random() < P_TASK:
                tasks += 1
                t0 = time.perf_counter()
                state.perceive(f"present(tau{tasks})")
                calls["perceive_task"].append(time.perf_counter() - t0)
            if rng.random() < P_ASSIGN:
                status = rng.choice([s for s in STATUSES[:5] if s != status])
                t0 = time.perf_counter()
                state.assign([me], [f"status({me}, {status})"])
                calls["assign"].append(time.perf_counter() - t0)
            free = [j for j in others if j not in met]
            if free and rng.random() < P_MEET:
                j = rng.choice(free)
                b = index.get(j) or 1  # j announces its track: here the particle i was looking at
                facts = [f"status({me}, {status})", f"track({me}, 1)",
                         f"status({j}, {rng.choice(STATUSES[:5])})", f"track({j}, {b})"]
                facts += [f"present(tau{k})" for k in range(1, tasks + 1)]
                t0 = time.perf_counter()
                state.announce([me, j], facts)
                calls["announce"].append(time.perf_counter() - t0)
                met[j] = step + rng.randint(*MEET_STEPS)
                first[j] = b
            per_step.append(time.perf_counter() - start)
            sizes = state.sizes()
            max_robot = max(max_robot, *(sizes[r] for r in names))
            max_task = max([max_task] + [v for k, v in sizes.items() if k not in names])
    return {"per_step": per_step, "calls": calls, "max_robot": max_robot, "max_task": max_task,
            "skipped": skipped}


def epoch_step_cost(team: tuple[str, ...], steps: int, seed: int = 0) -> float:
    """Median seconds to propagate the team's CommonEpoch (shared by all robots) by one ``dt``."""
    sim = Simulator(Scenario().with_team(team), seed=seed)
    epoch = CommonEpoch.from_snapshot(sim.info, 0.0, sim.positions, sim.speeds, sim.maps.log_odds[0])
    costs = []
    for k in range(1, steps + 1):
        t0 = time.perf_counter()
        epoch.advance_to(k * sim.info.dt_s)
        costs.append(time.perf_counter() - t0)
    return statistics.median(costs)


def query_split(calls: int = 500) -> str:
    """Where one search-index query goes: parsing, EpistemicState.holds on a parsed formula, the component's holds."""
    names = robot_names(TEAMS[8])
    state = EpistemicState(names[0], names, 3)
    state.lose_contact(own_track=1)
    text = f"K[{names[0]}] ~track({names[-1]}, 1)"
    formula = as_formula(text)
    model = state.component(names[-1])

    def cost(fn) -> float:
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        return (time.perf_counter() - t0) / calls * 1e6

    whole, parse = cost(lambda: state.holds(text)), cost(lambda: as_formula(text))
    parsed, component = cost(lambda: state.holds(formula)), cost(lambda: model.holds(formula))
    return (f"one query {text!r} (8 robots, {calls} calls): holds(str) {whole:.0f} us = parse {parse:.0f} us "
            f"+ holds(parsed) {parsed:.0f} us (of which KripkeModel.holds on the {model.size}-world component "
            f"{component:.0f} us)")


def update_table(sizes: list[int], steps: int, epoch_steps: int) -> tuple[str, bool | None]:
    lines = [f"table 1: epistemic update + queries per robot per step ({steps} steps per robot, "
             f"{len(robot_names(TEAMS[2]))}..{max(sizes)} robots, 3 particles; microseconds)",
             f"{'robots':>6} {'team':<26} {'median':>7} {'p95':>7} {'max':>8} "
             + " ".join(f"{k:>13}" for k in KINDS) + f" {'worlds r/t':>10} {'epoch':>8}"]
    met: bool | None = None
    for n in sizes:
        team = TEAMS[n]
        out = update_mix(team, steps)
        us = [s * 1e6 for s in out["per_step"]]
        med, p95 = statistics.median(us), _pct(us, 95)
        cells = []
        for kind in KINDS:
            c = out["calls"][kind]
            cells.append(f"{statistics.median(c) * 1e6:7.0f} x{len(c):<5d}" if c else f"{'-':>7} x0    ")
        epoch_us = epoch_step_cost(team, epoch_steps) * 1e6
        lines.append(f"{n:>6} {','.join(robot_names(team)):<26.26} {med:7.0f} {p95:7.0f} {max(us):8.0f} "
                     + " ".join(f"{c:>13}" for c in cells)
                     + f" {out['max_robot']:>5}/{out['max_task']:<4} {epoch_us:8.0f}")
        if out["skipped"]:
            lines.append(f"{'':>6} (skipped, inconsistent observation: {dict(out['skipped'])})")
        if n == 8:
            met = p95 < UPDATE_TARGET_US
            lines.append(f"target < {UPDATE_TARGET_US:g} us per robot per step at 8 robots: "
                         f"{'met' if met else 'missed'} (median {med:.0f} us, p95 {p95:.0f} us)")
    lines.append("columns: per-call median us and number of calls per action kind (query = one holds() of "
                 "K[i] ~track(j, b)); worlds r/t = largest robot / task component; epoch = CommonEpoch "
                 "propagation by one dt (once per team, median us)")
    lines.append(query_split())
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
                        help="reduced set: fewer update steps, missions of teams 2 and 3, one seed, 20 s limit")
    parser.add_argument("--seeds", type=int, nargs="+", default=None, help="mission seeds (default 0 1)")
    parser.add_argument("--steps", type=int, default=None, help="update-mix steps per robot (default 300)")
    parser.add_argument("--time-limit", type=float, default=None, help="mission time limit, s (default: scenario's)")
    parser.add_argument("--skip-missions", action="store_true", help="only table 1")
    args = parser.parse_args(argv)
    steps = args.steps or (40 if args.quick else 300)
    seeds = args.seeds or ([0] if args.quick else [0, 1])
    time_limit = args.time_limit if args.time_limit is not None else (20.0 if args.quick else None)
    update_mix(TEAMS[2], 5)  # warm-up (parser caches, first numpy calls)
    table, _ = update_table(sorted(TEAMS), steps, epoch_steps=10 if args.quick else 50)
    print(table)
    if args.skip_missions:
        return 0
    print()
    sizes = [2, 3] if args.quick else sorted(TEAMS)
    table, _, errors = mission_table(sizes, seeds, [0, 1], time_limit)
    print(table)
    for error in errors:
        print(f"\nmission error, {error}", end="")
    return 1 if errors else 0


if __name__ == "__main__":
    raise SystemExit(main())
