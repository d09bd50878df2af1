"""The grid-world simulator (Gymnasium-style ``reset`` / ``step``) and the mission runner.

One step: faults due now take effect; each robot follows its :class:`Command` (A* + APF towards a
goal, or a raw velocity) through the noisy dynamics; all LiDARs are cast and every robot's map is
updated; tasks in range and line of sight are discovered (and seen done); task clocks advance; the
communication graph is built and each connected component merges maps and task lists and calls the
message hook. The mission ends when every task is done and every robot that can still move is at
the base (``terminated``), or at the time limit (``truncated``).

Every random choice comes from one of four generators spawned from the seed (obstacles, tasks,
faults, motion noise), so a seed fixes the whole mission.

The simulator knows no strategy: ``run`` asks a :class:`Controller` for commands once per connected
component, with that component's views only (``robotics_adapter.missions.run_mission`` picks a
controller by method name).

>>> from robotics_adapter.config import Scenario, WorldConfig
>>> from robotics_adapter.reference import ReferenceController
>>> scenario = Scenario(world=WorldConfig(width_m=20, height_m=20, obstacles_min=1, obstacles_max=2),
...                     time_limit_s=20.0)
>>> result = Simulator(scenario, seed=3).run(ReferenceController())
>>> result.seed, len(result.robots), result.mission_time_s <= 20.0
(3, 3, True)
"""

from __future__ import annotations

import dataclasses
import logging
import time
import typing
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.allocation.choice import Solver
from robotics_adapter.bounds import WorkBounds, work_bounds
from robotics_adapter.comms import comm_adjacency, components, edges
from robotics_adapter.config import Scenario, robot_names
from robotics_adapter.control import step_team
from robotics_adapter.controller import (
    Command,
    Controller,
    Group,
    KnownTask,
    MissionInfo,
    MissionLog,
    Overlay,
    RobotView,
    Sighting,
)
from robotics_adapter.coverage import weighted_voronoi
from robotics_adapter.mapping import TeamMaps, frontier_mask, merge_log_odds
from robotics_adapter.navigation import Navigator
from robotics_adapter.results import COVERED, FaultPlan, FaultRecord, MissionResult, RobotRecord, TaskRecord
from robotics_adapter.sensing import Lidar, visible
from robotics_adapter.tasks import Fault, TaskTracker, plan_faults
from robotics_adapter.world import World, generate_world

__all__ = ["Simulator", "StepResult", "Frame", "PHASES"]

log = logging.getLogger(__name__)

PHASES = ("sensing", "mapping", "planning", "control", "comms", "decision")


@dataclass(frozen=True, slots=True)
class StepResult:
    """What ``step`` returns: the new views and whether the mission ended (done, or out of time)."""

    views: list[RobotView]
    terminated: bool
    truncated: bool


@dataclass(frozen=True, slots=True)
class Frame:
    """A snapshot for pictures: robot poses, trails and planned routes, who covered which cell,
    frontiers with their Voronoi owner, communication links, task states."""

    time_s: float
    positions: np.ndarray
    trails: tuple[np.ndarray, ...]
    covered_by: np.ndarray
    frontier_xy: np.ndarray
    frontier_owner: np.ndarray
    links: tuple[tuple[int, int], ...]
    routes: tuple[np.ndarray, ...]
    discovered: tuple[bool, ...]
    completed: tuple[bool, ...]
    speed_factors: tuple[float, ...] = ()
    overlay: Overlay | None = None


@dataclass(slots=True)
class _Knowledge:
    """One robot's task list and teammate sightings (updated in place), with read-only live views of both."""

    tasks: dict[int, KnownTask] = field(default_factory=dict)
    teammates: dict[int, Sighting] = field(default_factory=dict)
    tasks_view: Mapping[int, KnownTask] = field(init=False)
    teammates_view: Mapping[int, Sighting] = field(init=False)

    def __post_init__(self) -> None:
        self.tasks_view = MappingProxyType(self.tasks)
        self.teammates_view = MappingProxyType(self.teammates)


class Simulator:
    """A seeded mission of a :class:`Scenario`.

    Parameters
    ----------
    scenario
        The configuration (world, team, sensors, comms, tasks, faults, clock).
    seed
        Overrides ``scenario.seed``.
    frame_every_s
        Keep a :class:`Frame` every so many simulated seconds (None: no frames).
    frame_at_s
        With frames on, also keep one at the first step after each of these times (a still picture: the
        events at the time itself are then in it).

    Attributes
    ----------
    timings
        Wall-clock seconds spent per phase (:data:`PHASES`) since the last reset; never part of
        the results, so they cannot break determinism.
    hooks
        Callables ``hook(time_s, group)`` run once per connected component (two or more robots) per
        step with the members' views, after maps and task lists were merged; :meth:`run` installs
        the controller's ``communicate``.

    Robots know their own position exactly (localisation is not simulated); everything else they
    know comes from their own LiDAR, their own task sightings, and merges with connected teammates.
    """

    def __init__(self, scenario: Scenario, seed: int | None = None, frame_every_s: float | None = None,
                 frame_at_s: Sequence[float] = ()) -> None:
        self.scenario = scenario
        self.seed = scenario.seed if seed is None else _check_seed(seed)
        self.frame_every_s = frame_every_s
        self._frame_at = sorted(frame_at_s, reverse=True)  # pending, the next one last
        self.hooks: list[Callable[[float, Group], None]] = []
        self._step_views: list[RobotView] | None = None  # the views of this step, if the hooks needed them
        self.overlay: Callable[[], Overlay | None] = lambda: None
        self.reset()

    # -- set-up -----------------------------------------------------------------------------------
    def reset(self, seed: int | None = None) -> list[RobotView]:
        """Start the mission again (same seed unless given) and return the first views."""
        if seed is not None:
            self.seed = _check_seed(seed)
        sc = self.scenario
        obstacles_rng, tasks_rng, faults_rng, self._motion_rng = (
            np.random.default_rng(s) for s in np.random.SeedSequence(self.seed).spawn(4)
        )
        self.world: World = generate_world(sc, obstacles_rng, tasks_rng)
        n = len(sc.team)
        self.names = robot_names(sc.team)
        self.faults: tuple[Fault, ...] = plan_faults(sc.faults, self.names, faults_rng)
        grid = self.world.grid
        kinds = [sc.robot_types[name] for name in sc.team]
        self.capabilities = [frozenset(k.capabilities) for k in kinds]
        self.speeds = np.array([k.speed_mps for k in kinds], dtype=float)
        self.weights = np.array([k.coverage_weight for k in kinds], dtype=float)
        self.speed_factor = np.ones(n)
        self.positions = self.world.starts.copy()
        self._homes = [_read_only(p) for p in self.world.starts]
        self.distance = np.zeros(n)
        self.maps = TeamMaps(grid, n, sc.mapping)
        self._lidar = Lidar(self.world.occupied, grid, sc.sensing.lidar_range_m, sc.sensing.rays,
                            sc.sensing.sample_step_cells)
        self.covered_by = np.full(grid.shape, -1, dtype=np.int32)
        self.navigators = [Navigator(grid, sc.motion) for _ in range(n)]
        self.tracker = TaskTracker(self.world.tasks, sc.tasks.radius_m)
        self.discovered_at: list[float | None] = [None] * len(self.world.tasks)
        self.discovered_by: list[int | None] = [None] * len(self.world.tasks)
        self.task_names: list[str | None] = [None] * len(self.world.tasks)
        self.knowledge = [_Knowledge() for _ in range(n)]
        self._task_xy = np.array([t.position for t in self.world.tasks], dtype=float).reshape(-1, 2)
        self.steps = 0
        self.connected_steps = 0  # steps after which the communication graph was connected
        self.time_s = 0.0
        self.done_at: float | None = None
        self.coverage: list[tuple[float, float]] = []
        self.frames: list[Frame] = []
        self._trail: list[list[np.ndarray]] = [[p.copy()] for p in self.positions]
        self._fault_seen = 0
        self.components: list[tuple[int, ...]] = []
        self.adjacency = np.zeros((n, n), dtype=bool)
        self.timings = dict.fromkeys(PHASES, 0.0)
        self.info = MissionInfo(grid=grid, base_xy=self.world.base_xy.copy(), base_radius_m=self.world.base_radius_m,
                                team=tuple(sc.team), robot_types=MappingProxyType(dict(sc.robot_types)),
                                starts=self.world.starts.copy(), dt_s=sc.dt_s, task_radius_m=sc.tasks.radius_m,
                                lidar_range_m=sc.sensing.lidar_range_m,
                                comms_range_m=float("inf") if sc.comms.global_ else sc.comms.range_m,
                                names=self.names, epistemic=sc.epistemic, motion=sc.motion, mapping=sc.mapping,
                                tasks_known=sc.tasks_known, allocator=sc.allocator)
        self._sense()
        self._perceive_tasks()
        self._communicate()
        self._record_coverage()
        self._maybe_frame(force=True)
        return self.views()

    # -- the step ---------------------------------------------------------------------------------
    def step(self, commands: Sequence[Command]) -> StepResult:
        """Advance one time step with one command per robot."""
        sc = self.scenario
        if len(commands) != len(sc.team):
            raise ValueError(f"expected {len(sc.team)} commands, got {len(commands)}")
        dt = sc.dt_s
        while self._fault_seen < len(self.faults) and self.faults[self._fault_seen].time_s <= self.time_s + 1e-9:
            fault = self.faults[self._fault_seen]
            self.speed_factor[fault.robot] = min(self.speed_factor[fault.robot], fault.speed_factor)
            log.info("t=%.1fs fault: %s now at %.0f%% speed", self.time_s, self.names[fault.robot],
                     100 * self.speed_factor[fault.robot])
            self._fault_seen += 1
        self._move(commands, dt)
        self.steps += 1
        self.time_s = round(self.steps * dt, 9)
        self._sense()
        for task_id in self.tracker.update(self.time_s, dt, self.positions, self.capabilities):
            log.info("t=%.1fs %s completed", self.time_s, self._task_label(task_id))
        self._perceive_tasks()
        self._communicate()
        self.connected_steps += len(self.components) == 1
        if self.steps % max(int(round(1.0 / dt)), 1) == 0:
            self._record_coverage()
        # done: every task done, the map explored (COVERED of the free cells known, unless the team knows
        # how many tasks there are: then the tasks are the mission) and every robot that can still move back
        # at the base (a robot stopped by a fault never can)
        terminated = self.done_at is None and self.tracker.all_done and self._all_home() and self._explored()
        if terminated:
            self.done_at = self.time_s
        truncated = not terminated and self.time_s >= sc.time_limit_s - 1e-9
        self._maybe_frame(force=terminated or truncated)
        return StepResult(self._step_views or self.views(), terminated, truncated)

    def _move(self, commands: Sequence[Command], dt: float) -> None:
        """Every robot's velocity from its command (navigation), then one dynamics step for the team."""
        limits = self.speeds * self.speed_factor
        velocities = np.array([self._velocity(r, command, float(limits[r]), dt) for r, command in enumerate(commands)],
                              dtype=float).reshape(-1, 2)
        t0 = time.perf_counter()
        new = step_team(self.positions, velocities, dt, limits, self.scenario.motion.noise_std_mps, self._motion_rng,
                        self.world.occupied, self.world.grid)
        moved = new - self.positions
        self.distance += np.hypot(moved[:, 0], moved[:, 1])
        self.positions[:] = new
        if self.frame_every_s is not None:
            for trail, p in zip(self._trail, new, strict=True):
                trail.append(p.copy())
        self.timings["control"] += time.perf_counter() - t0

    def _velocity(self, r: int, command: Command, speed: float, dt: float) -> np.ndarray | tuple[float, float]:
        """Robot ``r``'s commanded velocity: the raw one, or its navigator's towards the goal."""
        nav = self.navigators[r]
        if command.velocity is not None:
            nav.set_goal(None)
            return command.velocity
        clock = time.perf_counter
        omap = self.maps.view(r)
        t0 = clock()
        nav.set_goal(command.goal)
        nav.plan(self.positions[r], omap)
        t1 = clock()
        u = nav.velocity(self.positions[r], omap, speed, dt)
        self.timings["planning"] += t1 - t0
        self.timings["control"] += clock() - t1
        return u

    def _sense(self) -> None:
        clock = time.perf_counter
        t0 = clock()
        scan = self._lidar.scan(self.positions)
        t1 = clock()
        self.maps.update(scan.free, scan.hit)
        self._mark_covered(np.concatenate([scan.free, scan.hit]))
        t2 = clock()
        self.timings["sensing"] += t1 - t0
        self.timings["mapping"] += t2 - t1

    def _mark_covered(self, seen: np.ndarray) -> None:
        """Give the cells first seen now (flat indices as in a scan) to the lowest robot that saw them."""
        cells = self.covered_by.size
        flat = self.covered_by.reshape(-1)
        fresh = np.sort(seen[flat[seen % cells] < 0])[::-1]  # (robot-major: the lowest robot is written last, wins)
        robot, cell = np.divmod(fresh, cells)
        flat[cell] = robot

    def _task_label(self, k: int) -> str:
        """A task's name in the logs: ``tau1``... in order of discovery, ``task k`` before it is found."""
        return self.task_names[k] or f"task {k}"

    def _perceive_tasks(self) -> None:
        if not len(self._task_xy):
            return
        t0 = time.perf_counter()
        sees = visible(self.world.occupied, self.world.grid, self.positions, self._task_xy,
                       self.scenario.sensing.lidar_range_m)
        for r, k in zip(*np.nonzero(sees), strict=True):
            task = self.world.tasks[k]
            known = self.knowledge[r].tasks.get(task.id)
            done = self.tracker.completed_at[k] is not None
            if known is None:
                if self.discovered_at[k] is None:
                    self.discovered_at[k], self.discovered_by[k] = self.time_s, int(r)
                    self.task_names[k] = f"tau{sum(n is not None for n in self.task_names) + 1}"
                    log.info("t=%.1fs %s discovered %s", self.time_s, self.names[r], self._task_label(k))
                self.knowledge[r].tasks[task.id] = KnownTask(task.id, task.position, task.requires, task.duration_s,
                                                             self.time_s, done, self.task_names[k] or "", task.after)
            elif done and not known.completed:
                self.knowledge[r].tasks[task.id] = _completed(known)
        self.timings["sensing"] += time.perf_counter() - t0

    def _communicate(self) -> None:
        t0 = time.perf_counter()
        sc = self.scenario
        grid = self.world.grid
        reach = float("inf") if sc.comms.global_ else sc.comms.range_m
        los = (self.world.occupied, grid) if sc.comms.line_of_sight else (None, None)
        self.adjacency = comm_adjacency(self.positions, reach, *los)
        self.components = components(self.adjacency)
        now = self.time_s
        for r, (x, y) in enumerate(self.positions.tolist()):
            self.knowledge[r].teammates[r] = Sighting((x, y), now)
        t1 = time.perf_counter()
        for members in self.components:
            if len(members) < 2:
                continue
            self.maps.merge(members)
            _merge_knowledge([self.knowledge[m] for m in members])
        t2 = time.perf_counter()
        self.timings["comms"] += t1 - t0
        self.timings["mapping"] += t2 - t1
        self._step_views = None
        if self.hooks:
            views = self._step_views = self.views()  # (nothing they show changes before the step ends)
            for members in self.components:
                if len(members) > 1:
                    group = MappingProxyType({m: views[m] for m in members})
                    for hook in self.hooks:
                        hook(now, group)
        self.timings["comms"] += time.perf_counter() - t2

    # -- observations and bookkeeping -------------------------------------------------------------
    def views(self) -> list[RobotView]:
        """What each robot knows now."""
        component_of = {m: members for members in self.components for m in members}
        team, names, homes = self.scenario.team, self.names, self._homes
        positions = self.positions.copy()  # (one copy for the team: each view gets its own row)
        weights, speeds, factors = self.weights.tolist(), self.speeds.tolist(), self.speed_factor.tolist()
        return [
            RobotView(id=r, type=team[r], capabilities=self.capabilities[r], coverage_weight=weights[r],
                      position=positions[r], speed_mps=speeds[r], speed_factor=factors[r], home=homes[r],
                      time_s=self.time_s, map=self.maps.view(r), tasks=knowledge.tasks_view,
                      teammates=knowledge.teammates_view, component=component_of.get(r, (r,)),
                      nav_status=nav.status, name=names[r],
                      nav_goal=nav.goal)  # (the navigator rebinds its goal, never writes into it)
            for r, (knowledge, nav) in enumerate(zip(self.knowledge, self.navigators, strict=True))
        ]

    def at_base(self) -> np.ndarray:
        """Which robots are within the base radius."""
        return np.hypot(*(self.positions - self.world.base_xy).T) <= self.world.base_radius_m

    def known_fraction(self) -> float:
        """Share of the true free cells known to at least one robot."""
        known = typing.cast(np.ndarray, (np.abs(self.maps.log_odds) >= self.maps.view(0).known_threshold).any(axis=0))
        return self.world.free_fraction_known(known)

    def work_bounds(self) -> WorkBounds:
        """The floors of the work time (the map's area, its reach, the tasks): no team works faster."""
        sc = self.scenario
        types = [sc.robot_types[t] for t in sc.team]
        return work_bounds(self.world.grid, ~self.world.occupied, self.world.base_xy, [t.speed_mps for t in types],
                           sc.sensing.lidar_range_m, covered=COVERED, tasks=self.world.tasks,
                           capabilities=[t.capabilities for t in types], task_radius_m=sc.tasks.radius_m)

    def _all_home(self) -> bool:
        """Whether every robot that can still move is at the base (a robot stopped by a fault never can)."""
        return bool((self.at_base() | (self.speed_factor <= 0)).all())

    def _explored(self) -> bool:
        return self.scenario.tasks_known is not None or self.known_fraction() >= COVERED - 1e-9

    def _record_coverage(self) -> None:
        self.coverage.append((self.time_s, self.known_fraction()))

    def _maybe_frame(self, force: bool = False) -> None:
        every = self.frame_every_s
        if every is None:
            return
        period = max(int(round(every / self.scenario.dt_s)), 1)
        due = bool(self._frame_at) and self._frame_at[-1] < self.time_s - 1e-9
        while self._frame_at and self._frame_at[-1] < self.time_s - 1e-9:
            self._frame_at.pop()
        if not force and not due and self.steps % period:
            return
        union = merge_log_odds(self.maps.log_odds)
        thr = self.maps.view(0).known_threshold
        cells = np.argwhere(frontier_mask(union <= -thr, np.abs(union) < thr))
        xy = self.world.grid.centers(cells[:, 0], cells[:, 1])
        owner = weighted_voronoi(xy, self.positions, self.weights)
        self.frames.append(Frame(
            time_s=self.time_s,
            positions=self.positions.copy(),
            trails=tuple(np.array(t) for t in self._trail),
            covered_by=self.covered_by.copy(),
            frontier_xy=xy,
            frontier_owner=owner,
            links=tuple(edges(self.adjacency)),
            routes=tuple(n.route(p) for n, p in zip(self.navigators, self.positions, strict=True)),
            discovered=tuple(d is not None for d in self.discovered_at),
            completed=tuple(c is not None for c in self.tracker.completed_at),
            speed_factors=tuple(float(f) for f in self.speed_factor),
            overlay=self.overlay(),
        ))

    def run(self, controller: Controller, progress: Callable[[float], None] | None = None) -> MissionResult:
        """Run the mission from its current state to the end with ``controller``.

        ``progress`` is called with the simulated time once per simulated second.
        """
        start = time.perf_counter()
        controller.reset(self.info)
        self.hooks = [controller.communicate]
        self.overlay = controller.overlay
        views = self.views()
        per_second = max(int(round(1.0 / self.scenario.dt_s)), 1)
        while True:
            t0 = time.perf_counter()
            commands = self.decisions(controller, views)
            self.timings["decision"] += time.perf_counter() - t0
            outcome = self.step(commands)
            views = outcome.views
            if progress is not None and self.steps % per_second == 0:
                progress(self.time_s)
            if outcome.terminated or outcome.truncated:
                break
        return self.result(controller.name, wall_time_s=time.perf_counter() - start, log=controller.log(),
                           plans=controller.plans_by_solver())

    def decisions(self, controller: Controller, views: Sequence[RobotView]) -> list[Command]:
        """Ask ``controller`` once per connected component, with that component's views only."""
        commands: list[Command | None] = [None] * len(views)
        for members in self.components:
            group = MappingProxyType({m: views[m] for m in members})
            answer = controller.decide(self.time_s, group)
            if set(answer) != set(members):
                raise ValueError(f"controller {controller.name!r} must answer for exactly {members}, "
                                 f"got {sorted(answer)}")
            for m in members:
                commands[m] = answer[m]
        return [c if c is not None else Command() for c in commands]

    def result(self, controller: str = "", wall_time_s: float = 0.0, log: MissionLog | None = None,
               plans: Mapping[Solver, int] | None = None) -> MissionResult:
        """The results record of the mission so far; ``plans``: how many plans each solver made."""
        sc = self.scenario
        at_base = self.at_base()
        tasks = tuple(
            TaskRecord(t.id, t.position, dict(t.requires), t.duration_s, self.discovered_at[k],
                       self.discovered_by[k], self.tracker.completed_at[k], self.task_names[k] or "")
            for k, t in enumerate(self.world.tasks)
        )
        robots = tuple(
            RobotRecord(r, sc.team[r], float(self.distance[r]),
                        tuple(FaultRecord(f.time_s, f.speed_factor) for f in self.faults[: self._fault_seen]
                              if f.robot == r),
                        bool(at_base[r]), self.names[r])
            for r in range(len(sc.team))
        )
        return MissionResult(
            seed=self.seed, scenario=sc.name, controller=controller, team=tuple(sc.team),
            completed=self.done_at is not None,
            mission_time_s=self.done_at if self.done_at is not None else self.time_s,
            time_limit_s=sc.time_limit_s, dt_s=sc.dt_s, steps=self.steps, tasks=tasks, robots=robots,
            coverage=tuple(self.coverage), wall_time_s=wall_time_s,
            connected_fraction=self.connected_steps / self.steps if self.steps else 1.0,
            fault_plan=tuple(FaultPlan(self.names[f.robot], f.time_s, f.speed_factor) for f in self.faults),
            events=tuple(log.events) if log is not None else (),
            bounds=self.work_bounds(),
            beliefs=log.beliefs if log is not None else None,
            truth_record=log.truth if log is not None else None,
            plans_by_solver={s: n for s, n in (plans or {}).items() if n},
        )


def _check_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ConfigError(f"seed must be a non-negative integer, got {seed!r}")
    return int(seed)


def _read_only(array: np.ndarray) -> np.ndarray:
    """A read-only copy of ``array`` (safe to hand to every view of a mission)."""
    copy = array.copy()
    copy.flags.writeable = False
    return copy


def _completed(task: KnownTask) -> KnownTask:
    return dataclasses.replace(task, completed=True)


def _merge_knowledge(group: list[_Knowledge]) -> None:
    """Give every member the union of the group's tasks (done if anyone saw it done) and the latest sighting
    of every robot, both in id order."""
    tasks: dict[int, KnownTask] = {}
    mates: dict[int, Sighting] = {}
    for k in group:
        for tid, task in k.tasks.items():
            old = tasks.get(tid)
            if old is None:
                tasks[tid] = task
            elif task.completed and not old.completed:
                tasks[tid] = _completed(old)
        for rid, seen in k.teammates.items():
            latest = mates.get(rid)
            if latest is None or seen.time_s > latest.time_s:
                mates[rid] = seen
    tasks, mates = dict(sorted(tasks.items())), dict(sorted(mates.items()))
    for k in group:
        k.tasks.clear()
        k.tasks.update(tasks)
        k.teammates.clear()
        k.teammates.update(mates)
