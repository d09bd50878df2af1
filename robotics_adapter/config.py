"""Scenario configuration: dataclasses holding the paper's defaults, and loading them from TOML.

Every section of a scenario file maps onto one frozen dataclass; a missing key keeps its default,
an unknown key or a badly typed value raises :class:`~del_core.errors.ConfigError` naming the key.

>>> scenario = Scenario()
>>> scenario.world.width_m, scenario.robot_types["uav"].speed_mps, scenario.comms.range_m
(50.0, 6.0, 10.0)
>>> scenario_from_dict({"world": {"cell": 1}})
Traceback (most recent call last):
...
del_core.errors.ConfigError: key 'world.cell': unknown key (expected one of: base_radius_m, base_xy_m, \
cell_m, height_m, obstacle_radius_m, obstacles, obstacles_max, obstacles_min, starts_m, width_m)
"""

from __future__ import annotations

import dataclasses
import enum
import math
import tomllib
import types
import typing
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from del_core.errors import ConfigError
from del_core.io.documents import NestingError, loads_bounded
from robotics_adapter.allocation.choice import Allocator
from robotics_adapter.allocation.precedence import find_cycle

__all__ = [
    "MAX_GRID_CELLS",
    "MAX_OBSTACLES",
    "MAX_OBSTACLE_VERTICES",
    "MAX_RAY_SAMPLES",
    "MAX_STEPS",
    "MAX_TASKS",
    "WorldConfig",
    "RobotType",
    "SensingConfig",
    "MappingConfig",
    "CommsConfig",
    "TaskConfig",
    "FaultConfig",
    "MotionConfig",
    "EpistemicConfig",
    "PlacedTask",
    "PlacedFault",
    "Scenario",
    "load_scenario",
    "scenario_from_dict",
    "default_robot_types",
    "robot_names",
]


# The caps below keep one mission's run time and memory bounded: each is far above any mission of the
# paper or of the examples (whose grid has 10,000 cells, 15 obstacles and 1,500 steps), and each is
# checked when the scenario is built, before any world is generated.
MAX_GRID_CELLS = 1_000_000
"""Largest occupancy grid a scenario may ask for (``world.width_m / cell_m`` x ``height_m / cell_m``,
e.g. 500 m x 500 m at 0.5 m): every robot keeps maps of this size and updates them every step."""
MAX_OBSTACLES = 1000
"""Most obstacles a world may have: ``world.obstacles_max``, and the polygons of ``world.obstacles``."""
MAX_OBSTACLE_VERTICES = 1000
"""Most vertices of one polygon of ``world.obstacles``."""
MAX_RAY_SAMPLES = 1_000_000
"""Largest number of ray samples per robot and scan (``rays`` x samples per ray)."""
MAX_STEPS = 100_000
"""Most simulation steps a mission may take (``time_limit_s / dt_s``; 20,000 s at the default 0.2 s)."""
MAX_TASKS = 1000
"""Most tasks a mission may have: ``tasks.count``, and the entries of ``tasks.placed``."""


@dataclass(frozen=True, slots=True)
class WorldConfig:
    """The operating area, its random convex obstacles (unknown to the robots) and the base."""

    width_m: float = 50.0
    height_m: float = 50.0
    cell_m: float = 0.5
    obstacles_min: int = 5
    obstacles_max: int = 15
    obstacle_radius_m: tuple[float, float] = (2.0, 5.0)
    base_xy_m: tuple[float, float] = (5.0, 5.0)
    base_radius_m: float = 3.0
    obstacles: tuple[tuple[tuple[float, float], ...], ...] = ()
    starts_m: tuple[tuple[float, float], ...] = ()

    def validate(self) -> None:
        _positive("world.width_m", self.width_m)
        _positive("world.height_m", self.height_m)
        _positive("world.cell_m", self.cell_m)
        rows, cols = round(self.height_m / self.cell_m), round(self.width_m / self.cell_m)
        if rows < 1 or cols < 1:
            raise ConfigError("key 'world.cell_m': the world must be at least one cell wide and high")
        if rows * cols > MAX_GRID_CELLS:
            raise ConfigError(f"key 'world.cell_m': the grid would have {rows * cols} cells "
                              f"(at most {MAX_GRID_CELLS}); use larger cells or a smaller world")
        if not 0 <= self.obstacles_min <= self.obstacles_max:
            raise ConfigError("key 'world.obstacles_min': must satisfy 0 <= obstacles_min <= obstacles_max")
        if self.obstacles_max > MAX_OBSTACLES:
            raise ConfigError(f"key 'world.obstacles_max': at most {MAX_OBSTACLES}, got {self.obstacles_max}")
        _interval("world.obstacle_radius_m", self.obstacle_radius_m)
        if not self.obstacle_radius_m[0] > 0:
            raise ConfigError("key 'world.obstacle_radius_m': the smallest radius must be > 0")
        x, y = self.base_xy_m
        if not (0 < x < self.width_m and 0 < y < self.height_m):
            raise ConfigError("key 'world.base_xy_m': the base must lie inside the world")
        _positive("world.base_radius_m", self.base_radius_m)
        if len(self.obstacles) > MAX_OBSTACLES:
            raise ConfigError(f"key 'world.obstacles': at most {MAX_OBSTACLES} polygons, got {len(self.obstacles)}")
        for k, polygon in enumerate(self.obstacles):
            self._validate_obstacle(k, polygon)
        for k, (x, y) in enumerate(self.starts_m):
            if not (0 < x < self.width_m and 0 < y < self.height_m):
                raise ConfigError(f"key 'world.starts_m[{k}]': the start must lie inside the world")

    def _validate_obstacle(self, k: int, polygon: tuple[tuple[float, float], ...]) -> None:
        """A placed polygon has 3 to :data:`MAX_OBSTACLE_VERTICES` vertices and reaches into the world."""
        if not 3 <= len(polygon) <= MAX_OBSTACLE_VERTICES:
            raise ConfigError(f"key 'world.obstacles[{k}]': a polygon needs 3 to {MAX_OBSTACLE_VERTICES} "
                              f"vertices [x, y], got {len(polygon)}")
        xs, ys = [x for x, _ in polygon], [y for _, y in polygon]
        if max(xs) <= 0 or min(xs) >= self.width_m or max(ys) <= 0 or min(ys) >= self.height_m:
            raise ConfigError(f"key 'world.obstacles[{k}]': wholly outside the world "
                              f"(0..{self.width_m:g} m x 0..{self.height_m:g} m)")


@dataclass(frozen=True, slots=True)
class RobotType:
    """A vehicle type: top speed, capability set and Voronoi weight ``psi`` (smaller = larger cell)."""

    speed_mps: float
    capabilities: tuple[str, ...]
    coverage_weight: float = 1.0

    def validate(self, name: str) -> None:
        _positive(f"robot_types.{name}.speed_mps", self.speed_mps)
        if not self.capabilities:
            raise ConfigError(f"key 'robot_types.{name}.capabilities': needs at least one capability")
        _positive(f"robot_types.{name}.coverage_weight", self.coverage_weight)


def default_robot_types() -> dict[str, RobotType]:
    """The paper's two vehicle types: UAV (6 m/s, aerial) and UGV (2 m/s, ground).

    >>> sorted(default_robot_types())
    ['uav', 'ugv']
    """
    return {
        "uav": RobotType(speed_mps=6.0, capabilities=("aerial",), coverage_weight=1.0),
        "ugv": RobotType(speed_mps=2.0, capabilities=("ground",), coverage_weight=1.5),
    }


@dataclass(frozen=True, slots=True)
class SensingConfig:
    """The LiDAR: range, number of rays per scan, and the ray sampling step (in cells)."""

    lidar_range_m: float = 5.0
    rays: int = 90
    sample_step_cells: float = 0.5

    def validate(self) -> None:
        _positive("sensing.lidar_range_m", self.lidar_range_m)
        if self.rays < 4:
            raise ConfigError("key 'sensing.rays': needs at least 4 rays")
        _positive("sensing.sample_step_cells", self.sample_step_cells)


@dataclass(frozen=True, slots=True)
class MappingConfig:
    """Inverse sensor model of the log-odds occupancy grid and the known/unknown threshold."""

    p_hit: float = 0.7
    p_miss: float = 0.3
    p_known: float = 0.6
    clamp_log_odds: float = 6.0

    def validate(self) -> None:
        for name in ("p_hit", "p_miss", "p_known"):
            value = getattr(self, name)
            if not 0 < value < 1:
                raise ConfigError(f"key 'mapping.{name}': must lie strictly between 0 and 1")
        if not self.p_miss < 0.5 < self.p_hit:
            raise ConfigError("key 'mapping.p_hit': need p_miss < 0.5 < p_hit")
        if not 0.5 < self.p_known:
            raise ConfigError("key 'mapping.p_known': must exceed 0.5")
        _positive("mapping.clamp_log_odds", self.clamp_log_odds)
        if self.clamp_log_odds > 100:
            raise ConfigError(f"key 'mapping.clamp_log_odds': at most 100, got {self.clamp_log_odds!r}")
        if math.log(self.p_known / (1 - self.p_known)) > self.clamp_log_odds:
            raise ConfigError("key 'mapping.p_known': its log-odds exceed clamp_log_odds, so no cell could "
                              "ever become known")


@dataclass(frozen=True, slots=True)
class CommsConfig:
    """Who can talk: within ``range_m`` (optionally only with line of sight), or everyone (``global``)."""

    range_m: float = 10.0
    line_of_sight: bool = False
    global_: bool = False

    def validate(self) -> None:
        _positive("comms.range_m", self.range_m)


@dataclass(frozen=True, slots=True)
class PlacedTask:
    """A task fixed in the scenario file (scripted missions): where, what it needs, how long, and the
    placed tasks that must be done before it (``after = ["tau1"]``: ``tau<k>`` is the k-th placed task,
    whatever order the team discovers them in)."""

    position: tuple[float, float]
    requires: Mapping[str, int]
    duration_s: float = 3.0
    after: tuple[str, ...] = ()

    def predecessors(self) -> tuple[int, ...]:
        """The indices in ``tasks.placed`` of the tasks named in ``after`` (validated names).

        >>> PlacedTask((1.0, 2.0), {"ground": 1}, after=("tau1", "tau3")).predecessors()
        (0, 2)
        """
        return tuple(int(name[3:]) - 1 for name in self.after)


@dataclass(frozen=True, slots=True)
class TaskConfig:
    """Tasks at unknown places: how many, their radius ``r_c``, durations and possible requirements."""

    count: int = 2
    radius_m: float = 1.0
    duration_s: tuple[float, float] = (2.0, 5.0)
    min_base_distance_m: float = 10.0
    requirements: tuple[Mapping[str, int], ...] = (
        {"aerial": 1, "ground": 1},
        {"ground": 2},
        {"ground": 1},
    )
    placed: tuple[PlacedTask, ...] = ()

    @property
    def total(self) -> int:
        """How many tasks the world has: the placed ones, else ``count`` at random places."""
        return len(self.placed) if self.placed else self.count

    def validate(self) -> None:
        if not 0 <= self.count <= MAX_TASKS:
            raise ConfigError(f"key 'tasks.count': must lie in [0, {MAX_TASKS}], got {self.count}")
        if len(self.placed) > MAX_TASKS:
            raise ConfigError(f"key 'tasks.placed': at most {MAX_TASKS} tasks, got {len(self.placed)}")
        for k, task in enumerate(self.placed):
            req = task.requires
            if not req or any(not isinstance(n, int) or isinstance(n, bool) or n < 1 for n in req.values()):
                raise ConfigError(f"key 'tasks.placed[{k}].requires': needs capability = count pairs, counts >= 1")
            if task.duration_s < 0:
                raise ConfigError(f"key 'tasks.placed[{k}].duration_s': must be >= 0")
        _positive("tasks.radius_m", self.radius_m)
        _interval("tasks.duration_s", self.duration_s)
        if self.min_base_distance_m < 0:
            raise ConfigError("key 'tasks.min_base_distance_m': must be >= 0")
        if self.count and not self.requirements:
            raise ConfigError("key 'tasks.requirements': needs at least one requirement")
        for k, req in enumerate(self.requirements):
            if not req or any(not isinstance(n, int) or isinstance(n, bool) or n < 1 for n in req.values()):
                raise ConfigError(f"key 'tasks.requirements[{k}]': needs capability = count pairs, counts >= 1")


@dataclass(frozen=True, slots=True)
class PlacedFault:
    """A fault fixed in the scenario file: robot (by name, e.g. ``ugv2``), time and remaining speed factor."""

    robot: str
    time_s: float
    factor: float


@dataclass(frozen=True, slots=True)
class FaultConfig:
    """Faults at seeded random times that scale a robot's speed (0.6 and 0.2: the paper's particles),
    or ``placed`` faults at fixed times (scripted missions; ``count`` is then ignored)."""

    count: int = 0
    speed_factors: tuple[float, ...] = (0.6, 0.2)
    window_s: tuple[float, float] = (5.0, 60.0)
    placed: tuple[PlacedFault, ...] = ()

    def validate(self) -> None:
        if not 0 <= self.count <= 2:
            raise ConfigError("key 'faults.count': must be 0, 1 or 2")
        for k, fault in enumerate(self.placed):
            if not 0 <= fault.factor < 1:
                raise ConfigError(f"key 'faults.placed[{k}].factor': must lie in [0, 1)")
            if fault.time_s < 0:
                raise ConfigError(f"key 'faults.placed[{k}].time_s': must be >= 0")
        if not self.speed_factors or any(not 0 <= f < 1 for f in self.speed_factors):
            raise ConfigError("key 'faults.speed_factors': each factor must lie in [0, 1)")
        _interval("faults.window_s", self.window_s)


@dataclass(frozen=True, slots=True)
class MotionConfig:
    """Dynamics noise, obstacle inflation for A*, and the artificial potential field gains."""

    noise_std_mps: float = 0.05
    inflation_m: float = 0.5
    apf_repulsion: float = 0.6
    apf_influence_m: float = 1.2
    lookahead_m: float = 1.5
    arrival_m: float = 0.6

    def validate(self) -> None:
        if self.noise_std_mps < 0:
            raise ConfigError("key 'motion.noise_std_mps': must be >= 0")
        if self.inflation_m < 0:
            raise ConfigError("key 'motion.inflation_m': must be >= 0")
        for name in ("apf_influence_m", "lookahead_m", "arrival_m"):
            _positive(f"motion.{name}", getattr(self, name))
        if self.apf_repulsion < 0:
            raise ConfigError("key 'motion.apf_repulsion': must be >= 0")


@dataclass(frozen=True, slots=True)
class EpistemicConfig:
    """The epistemic layer: belief/empathy particles and the gossip search (the ``[epistemic]`` table).

    ``speed_factors`` are the particles' speeds as fractions of the robot's top speed, most likely
    first (the paper: 1.0, 0.6, 0.2); ``particles`` must equal their number. A robot perceives that a
    teammate is not at a particle once within ``comms.range_m - perception_margin_m`` of it, and a robot
    is *on* particle b (``track(j, b)``) while it explores by it within ``perception_margin_m`` of it.
    ``knowledge`` is how ``K`` reads in the robots' states: ``sound`` (true knowledge; what a robot heard
    of absent teammates is belief) or ``paper`` (the paper's KD45 reading, where ``K`` may be false).
    """

    particles: int = 3
    speed_factors: tuple[float, ...] = (1.0, 0.6, 0.2)
    perception_margin_m: float = 2.0
    meeting_wait_s: float = 30.0
    reassign_s: float = 2.0
    knowledge: str = "sound"

    def validate(self) -> None:
        if self.knowledge not in ("sound", "paper"):
            raise ConfigError(f"key 'epistemic.knowledge': 'sound' or 'paper', got {self.knowledge!r}")
        if not 1 <= self.particles <= 6:
            raise ConfigError(f"key 'epistemic.particles': must be between 1 and 6, got {self.particles}")
        if len(self.speed_factors) != self.particles:
            raise ConfigError(f"key 'epistemic.speed_factors': needs one factor per particle ({self.particles}), "
                              f"got {len(self.speed_factors)}")
        if any(not 0 < f <= 1 for f in self.speed_factors):
            raise ConfigError("key 'epistemic.speed_factors': each factor must lie in (0, 1]")
        if list(self.speed_factors) != sorted(self.speed_factors, reverse=True) or self.speed_factors[0] != 1.0:
            raise ConfigError("key 'epistemic.speed_factors': must start at 1.0 and decrease (most likely first)")
        if self.perception_margin_m < 0:
            raise ConfigError("key 'epistemic.perception_margin_m': must be >= 0")
        _positive("epistemic.meeting_wait_s", self.meeting_wait_s)
        _positive("epistemic.reassign_s", self.reassign_s)


def robot_names(team: tuple[str, ...] | list[str]) -> tuple[str, ...]:
    """The agents' names in formulas: type and 1-based index within the type, as in the paper.

    >>> robot_names(("uav", "ugv", "ugv"))
    ('uav1', 'ugv1', 'ugv2')
    """
    seen: dict[str, int] = {}
    names = []
    for kind in team:
        seen[kind] = seen.get(kind, 0) + 1
        names.append(f"{kind}{seen[kind]}")
    return tuple(names)


@dataclass(frozen=True, slots=True)
class Scenario:
    """A whole mission: world, team (names of robot types), sensors, comms, tasks, faults, clock, seed, and
    the allocator the robots run (``allocator = "auto"`` or ``"paper-ga"``)."""

    name: str = "paper-default"
    seed: int = 0
    dt_s: float = 0.2
    time_limit_s: float = 300.0
    team: tuple[str, ...] = ("uav", "ugv", "ugv")
    world: WorldConfig = field(default_factory=WorldConfig)
    robot_types: Mapping[str, RobotType] = field(default_factory=default_robot_types)
    sensing: SensingConfig = field(default_factory=SensingConfig)
    mapping: MappingConfig = field(default_factory=MappingConfig)
    comms: CommsConfig = field(default_factory=CommsConfig)
    tasks: TaskConfig = field(default_factory=TaskConfig)
    faults: FaultConfig = field(default_factory=FaultConfig)
    motion: MotionConfig = field(default_factory=MotionConfig)
    epistemic: EpistemicConfig = field(default_factory=EpistemicConfig)
    tasks_known: int | None = None
    """How many tasks there are, when the team knows it before deployment (the paper: it "may be known a
    priori"): once a robot knows that many done it stops exploring and goes home. None: not known."""
    allocator: Allocator = Allocator.AUTO

    def __post_init__(self) -> None:
        self.validate()

    def validate(self) -> None:
        """Raise :class:`ConfigError` naming the first bad key."""
        _finite("", self)
        if self.seed < 0:
            raise ConfigError("key 'seed': must be >= 0")
        _positive("dt_s", self.dt_s)
        _positive("time_limit_s", self.time_limit_s)
        if self.time_limit_s / self.dt_s > MAX_STEPS:
            raise ConfigError(f"key 'dt_s': time_limit_s / dt_s = {self.time_limit_s / self.dt_s:.3g} steps, "
                              f"at most {MAX_STEPS}; use a larger dt_s or a shorter time_limit_s")
        if not self.team:
            raise ConfigError("key 'team': needs at least one robot")
        for name in self.team:
            if name not in self.robot_types:
                raise ConfigError(f"key 'team': unknown robot type {name!r} (known: "
                                  f"{', '.join(sorted(self.robot_types))})")
        for name, kind in self.robot_types.items():
            kind.validate(name)
        for part in (self.world, self.sensing, self.mapping, self.comms, self.tasks, self.faults, self.motion,
                     self.epistemic):
            part.validate()
        names = robot_names(self.team)
        for k, fault in enumerate(self.faults.placed):
            if fault.robot not in names:
                raise ConfigError(f"key 'faults.placed[{k}].robot': unknown robot {fault.robot!r} "
                                  f"(the team is {', '.join(names)})")
        if self.world.starts_m and len(self.world.starts_m) != len(self.team):
            raise ConfigError(f"key 'world.starts_m': needs one start per robot ({len(self.team)}), "
                              f"got {len(self.world.starts_m)}")
        if len(names) != len(set(names)) or any(not n.isidentifier() for n in names):
            raise ConfigError("key 'team': robot type names must be identifiers (they name agents in formulas)")
        self._validate_placed_tasks()
        if self.tasks_known is not None and self.tasks_known != self.tasks.total:
            raise ConfigError(f"key 'tasks_known': the scenario has {self.tasks.total} task(s), "
                              f"got {self.tasks_known}")
        if self.faults.count > len(self.team):
            raise ConfigError("key 'faults.count': more faults than robots")
        samples = int(self.sensing.lidar_range_m / (self.world.cell_m * self.sensing.sample_step_cells))
        if samples < 1:
            raise ConfigError("key 'sensing.lidar_range_m': shorter than one ray sample step "
                              "(sample_step_cells x world.cell_m)")
        if self.sensing.rays * samples > MAX_RAY_SAMPLES:
            raise ConfigError(f"key 'sensing.rays': {self.sensing.rays} rays x {samples} samples per ray "
                              f"(lidar_range_m / (cell_m * sample_step_cells)) exceed {MAX_RAY_SAMPLES}")

    def _validate_placed_tasks(self) -> None:
        """Every placed task needs known capabilities, the team can staff it all at once, and ``after``
        names other placed tasks (``tau1`` ... ``tau<N>``) without a cycle."""
        from robotics_adapter.tasks import can_staff  # robotics_adapter.tasks imports this module

        known = {c for kind in self.robot_types.values() for c in kind.capabilities}
        team_caps = [set(self.robot_types[name].capabilities) for name in self.team]
        for k, task in enumerate(self.tasks.placed):
            where = f"tasks.placed[{k}].requires"
            unknown = sorted(set(task.requires) - known)
            if unknown:
                raise ConfigError(f"key {where!r}: unknown capability {unknown[0]!r} "
                                  f"(known: {', '.join(sorted(known))})")
            if sum(task.requires.values()) > len(self.team) or not can_staff(task.requires, team_caps):
                wanted = ", ".join(f"{cap}={n}" for cap, n in sorted(task.requires.items()))
                raise ConfigError(f"key {where!r}: the team ({', '.join(self.team)}) cannot staff "
                                  f"{{{wanted}}} at once")
        names = [f"tau{k + 1}" for k in range(len(self.tasks.placed))]
        for k, task in enumerate(self.tasks.placed):
            where = f"tasks.placed[{k}].after"
            for name in task.after:
                if name not in names:
                    raise ConfigError(f"key {where!r}: unknown task {name!r} (the placed tasks are "
                                      f"tau1 to tau{len(names)}, in the order listed)")
                if name == names[k]:
                    raise ConfigError(f"key {where!r}: {name} cannot come after itself")
        cycle = find_cycle({names[k]: t.after for k, t in enumerate(self.tasks.placed)})
        if cycle:
            raise ConfigError(f"key 'tasks.placed': tasks wait for one another in a cycle: {' after '.join(cycle)}")

    def with_team(self, team: tuple[str, ...]) -> Scenario:
        """A copy with another team (validated)."""
        return dataclasses.replace(self, team=tuple(team))

    def with_seed(self, seed: int) -> Scenario:
        """A copy with another seed."""
        return dataclasses.replace(self, seed=int(seed))

    def with_allocator(self, allocator: Allocator) -> Scenario:
        """A copy whose robots allocate with ``allocator``."""
        return dataclasses.replace(self, allocator=allocator)

    def with_knowledge(self, knowledge: str) -> Scenario:
        """A copy whose robots read knowledge as ``"sound"`` or ``"paper"`` (``epistemic.knowledge``)."""
        epistemic = dataclasses.replace(self.epistemic, knowledge=knowledge)
        epistemic.validate()
        return dataclasses.replace(self, epistemic=epistemic)


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario TOML file; errors name the file and the key.

    Examples
    --------
    >>> import tempfile, os
    >>> with tempfile.NamedTemporaryFile("w", suffix=".toml", delete=False) as f:
    ...     _ = f.write('team = ["uav", "ugv"]\\n[comms]\\nglobal = true\\n')
    >>> load_scenario(f.name).comms.global_
    True
    >>> os.unlink(f.name)
    """
    path = Path(path)
    try:
        data = loads_bounded(tomllib.loads, path.read_text(encoding="utf-8"))
    except NestingError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{path}: not valid TOML: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        scenario = scenario_from_dict(data)
    except ConfigError as exc:
        raise ConfigError(f"{path}: {exc}") from None
    if "name" not in data:
        scenario = dataclasses.replace(scenario, name=path.stem)
    return scenario


def scenario_from_dict(data: Mapping[str, Any]) -> Scenario:
    """Build a :class:`Scenario` from plain (TOML-shaped) data, defaults filling the gaps.

    >>> scenario_from_dict({"team": ["ugv"], "tasks": {"count": 1}}).team
    ('ugv',)
    """
    values = dict(data)
    types_data = values.pop("robot_types", {})
    if not isinstance(types_data, Mapping):
        raise ConfigError("key 'robot_types': expected a table of robot types")
    robot_types = default_robot_types()
    for name, spec in types_data.items():
        if not isinstance(spec, Mapping):
            raise ConfigError(f"key 'robot_types.{name}': expected a table")
        base = robot_types.get(name)
        merged = {f.name: getattr(base, f.name) for f in dataclasses.fields(RobotType)} if base else {}
        merged.update(spec)
        robot_types[name] = _build(RobotType, merged, f"robot_types.{name}")
    kwargs = _convert_fields(Scenario, values, "", skip=frozenset({"robot_types"}))
    return Scenario(robot_types=robot_types, **kwargs)


def _toml_name(name: str) -> str:
    return name.rstrip("_")


def _build(cls: type, data: Any, prefix: str) -> Any:
    if not isinstance(data, Mapping):
        raise ConfigError(f"key {prefix!r}: expected a table")
    kwargs = _convert_fields(cls, data, prefix)
    for f in dataclasses.fields(cls):
        if f.name not in kwargs and f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING:
            raise ConfigError(f"key '{prefix}.{_toml_name(f.name)}': missing (required)")
    return cls(**kwargs)


def _convert_fields(cls: type, data: Mapping[str, Any], prefix: str,
                    skip: frozenset[str] = frozenset()) -> dict[str, Any]:
    hints = typing.get_type_hints(cls)
    by_toml = {_toml_name(f.name): f for f in dataclasses.fields(cls) if f.name not in skip}
    out: dict[str, Any] = {}
    for key, value in data.items():
        where = f"{prefix}.{key}" if prefix else key
        if key not in by_toml:
            raise ConfigError(f"key {where!r}: unknown key (expected one of: {', '.join(sorted(by_toml))})")
        f = by_toml[key]
        out[f.name] = _convert(hints[f.name], value, where)
    return out


def _convert(hint: Any, value: Any, where: str) -> Any:
    origin = typing.get_origin(hint)
    args = typing.get_args(hint)
    if origin is types.UnionType and type(None) in args:  # X | None: TOML has no null, so a value is an X
        (inner,) = (a for a in args if a is not type(None))
        return _convert(inner, value, where)
    if dataclasses.is_dataclass(hint):
        return _build(typing.cast(type, hint), value, where)  # is_dataclass narrows to class-or-instance
    if isinstance(hint, type) and issubclass(hint, enum.Enum):
        choices = [member.value for member in hint]
        if value not in choices:
            raise ConfigError(f"key {where!r}: expected one of {', '.join(map(repr, choices))}, got {value!r}")
        return hint(value)
    if hint is bool:
        if not isinstance(value, bool):
            raise ConfigError(f"key {where!r}: expected true or false, got {value!r}")
        return value
    if hint is int:
        if not isinstance(value, int) or isinstance(value, bool):
            raise ConfigError(f"key {where!r}: expected an integer, got {value!r}")
        return value
    if hint is float:
        if not isinstance(value, int | float) or isinstance(value, bool):
            raise ConfigError(f"key {where!r}: expected a number, got {value!r}")
        return float(value)
    if hint is str:
        if not isinstance(value, str):
            raise ConfigError(f"key {where!r}: expected a string, got {value!r}")
        return value
    if origin is tuple:
        if not isinstance(value, list | tuple):
            raise ConfigError(f"key {where!r}: expected an array, got {value!r}")
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(_convert(args[0], v, f"{where}[{k}]") for k, v in enumerate(value))
        if len(value) != len(args):
            raise ConfigError(f"key {where!r}: expected {len(args)} values, got {len(value)}")
        return tuple(_convert(a, v, f"{where}[{k}]") for k, (a, v) in enumerate(zip(args, value, strict=True)))
    if origin in (Mapping, dict) or (isinstance(origin, type) and issubclass(origin, Mapping)):
        if not isinstance(value, Mapping):
            raise ConfigError(f"key {where!r}: expected a table, got {value!r}")
        return {str(k): _convert(args[1], v, f"{where}.{k}") for k, v in value.items()}
    raise ConfigError(f"key {where!r}: unsupported type {hint!r}")  # pragma: no cover


def _finite(prefix: str, obj: Any) -> None:
    """Reject ``inf`` and ``nan`` in any float (or tuple of floats) of a config dataclass, recursively."""
    if isinstance(obj, Mapping):
        for name, value in obj.items():
            _finite(f"{prefix}.{name}", value)
        return
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        where = f"{prefix}.{_toml_name(f.name)}" if prefix else _toml_name(f.name)
        if dataclasses.is_dataclass(value) or (isinstance(value, Mapping) and f.name == "robot_types"):
            _finite(where, value)
            continue
        values = value if isinstance(value, tuple) else (value,)
        for v in values:
            if isinstance(v, float) and not math.isfinite(v):
                hint = " (use comms.global = true for unlimited range)" if where == "comms.range_m" else ""
                raise ConfigError(f"key {where!r}: must be a finite number, got {v!r}{hint}")


def _positive(key: str, value: float) -> None:
    if not value > 0:
        raise ConfigError(f"key {key!r}: must be > 0, got {value!r}")


def _interval(key: str, pair: tuple[float, float]) -> None:
    low, high = pair
    if not 0 <= low <= high:
        raise ConfigError(f"key {key!r}: need 0 <= low <= high, got {list(pair)!r}")
