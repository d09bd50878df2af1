"""Hypothesis strategies for allocation problems and plans, and an independent reference evaluator.

The reference evaluator is written from the objective's statement alone (plain Python, one step at a time,
``math.dist``), not from the vectorised implementation it checks.
"""

from __future__ import annotations

import math

from hypothesis import strategies as st

from robotics_adapter.allocation import AllocationProblem, Gossip, PerformTask, ReturnToBase, Robot, Task

CAPABILITIES = ({"aerial"}, {"ground"}, {"aerial", "ground"})
NEEDS = ({"aerial": 1}, {"ground": 1}, {"aerial": 1, "ground": 1}, {"ground": 2})

coordinate = st.integers(0, 10).map(float)
point = st.tuples(coordinate, coordinate)


@st.composite
def robots(draw: st.DrawFn, index: int, connected: bool | None = None) -> Robot:
    """A robot; the first one (index 0) is always connected."""
    caps = draw(st.sampled_from(CAPABILITIES))
    speed = draw(st.sampled_from([1.0, 2.0]))
    free_at = draw(st.sampled_from([0.0, 0.0, 1.5, 3.0]))
    if index == 0 or (connected if connected is not None else draw(st.booleans())):
        return Robot(f"r{index}", caps, speed=speed, free_at=free_at, position=draw(point))
    parts = draw(st.lists(point, min_size=1, max_size=2))
    return Robot(f"r{index}", caps, speed=speed, free_at=free_at, particles=parts)


@st.composite
def problems(
    draw: st.DrawFn, max_robots: int = 3, max_tasks: int = 4, feasible: bool | None = None
) -> AllocationProblem:
    """Small random problems: 1..max_robots robots, 0..max_tasks tasks, some gossip, sometimes infeasible."""
    n = draw(st.integers(1, max_robots))
    team = [draw(robots(i)) for i in range(n)]
    count = {c: sum(c in r.capabilities for r in team) for c in ("aerial", "ground")}
    possible = [need for need in NEEDS if all(count[c] >= k for c, k in need.items())]
    if feasible is None:
        feasible = draw(st.integers(0, 4)) > 0
    kinds = possible if feasible and possible else list(NEEDS)
    tasks = [
        Task(f"t{t}", draw(point), draw(st.sampled_from(kinds)), duration=draw(st.sampled_from([0.0, 1.0, 2.5])))
        for t in range(draw(st.integers(0 if feasible else 1, max_tasks)))
    ]
    return AllocationProblem(team, tasks, base=draw(point), return_to_base=draw(st.booleans()))


@st.composite
def plans(draw: st.DrawFn, problem: AllocationProblem) -> dict[str, list]:
    """Arbitrary (often infeasible) plans: each robot a random order of distinct tasks and gossips."""
    out: dict[str, list] = {}
    for robot in problem.robots:
        options = [PerformTask(t.id) for t in problem.tasks] + [
            Gossip(r.id, b) for r in problem.disconnected if r.id != robot.id for b in range(len(r.particles))
        ]
        steps = draw(st.permutations(options))[: draw(st.integers(0, len(options)))]
        if draw(st.booleans()):
            steps = [*steps, ReturnToBase()]
        out[robot.id] = steps
    return out


def _travel(problem: AllocationProblem, robot: Robot, a: tuple, b: tuple) -> float:
    if problem.travel_time is not None:
        return problem.travel_time(robot, a, b)
    return math.dist(a, b) / robot.speed


def reference(problem: AllocationProblem, plans: dict[str, list]) -> tuple[float, int]:
    """``(cost, violations)`` of plans, computed one step at a time in plain Python."""
    team = {r.id: r for r in problem.robots}
    tasks = {t.id: t for t in problem.tasks}
    body = {rid: [s for s in plans.get(rid, []) if not isinstance(s, ReturnToBase)] for rid in team}
    goes_home = {rid: bool(plans.get(rid)) and isinstance(plans[rid][-1], ReturnToBase) for rid in team}
    violations = 0
    for task in problem.tasks:
        crew = [team[rid] for rid in team if PerformTask(task.id) in body[rid]]
        for cap, count in task.requires:
            violations += max(0, count - sum(cap in r.capabilities for r in crew))
    informer: dict[str, tuple[str, int]] = {}
    for rid in team:
        for k, step in enumerate(body[rid]):
            if isinstance(step, Gossip):
                if step.robot in informer:
                    violations += 1
                else:
                    informer[step.robot] = (rid, k)
    known = {rid: team[rid].connected for rid in team}
    now = {rid: team[rid].free_at for rid in team}
    where = {rid: team[rid].position for rid in team}
    done = dict.fromkeys(team, 0)
    last = dict.fromkeys(team, 0.0)
    ended: dict[str, float] = {}  # task -> when it ended
    progress = True
    while progress:
        progress = False
        for rid in team:
            if not known[rid] or done[rid] >= len(body[rid]):
                continue
            step = body[rid][done[rid]]
            robot = team[rid]
            if isinstance(step, Gossip):
                parts = team[step.robot].particles
                t = now[rid] + _travel(problem, robot, where[rid], parts[0])
                for q in range(step.particle):
                    t += _travel(problem, robot, parts[q], parts[q + 1])
                now[rid] = last[rid] = t
                where[rid] = parts[step.particle]
                if informer[step.robot] == (rid, done[rid]):
                    known[step.robot] = True
                    now[step.robot] = max(team[step.robot].free_at, t)
                    where[step.robot] = parts[step.particle]
                done[rid] += 1
                progress = True
                continue
            task = tasks[step.task]
            crew = [q for q in team if step in body[q]]
            waited = all(s in ended for s in task.after)
            if waited and all(known[q] and done[q] < len(body[q]) and body[q][done[q]] == step for q in crew):
                begin = max([now[q] + _travel(problem, team[q], where[q], task.position) for q in crew]
                            + [ended[s] for s in task.after])
                ended[task.id] = begin + task.duration
                for q in crew:
                    now[q] = last[q] = begin + task.duration
                    where[q] = task.position
                    done[q] += 1
                progress = True
    total = 0.0
    for rid in team:
        finished = known[rid] and done[rid] == len(body[rid])
        violations += len(body[rid]) - done[rid]
        if goes_home[rid] and finished:
            total += now[rid] + _travel(problem, team[rid], where[rid], problem.base)
        else:
            violations += goes_home[rid] and not finished
            total += last[rid]
    return total + problem.penalty * violations, violations


@st.composite
def with_precedence(draw: st.DrawFn, problem: AllocationProblem) -> AllocationProblem:
    """``problem`` with random precedence: each task may come after some of the tasks listed before it."""
    tasks = [Task(t.id, t.position, dict(t.requires), duration=t.duration,
                  after=[s.id for s in problem.tasks[:k] if draw(st.booleans())])
             for k, t in enumerate(problem.tasks)]
    return AllocationProblem(problem.robots, tasks, base=problem.base, return_to_base=problem.return_to_base)
