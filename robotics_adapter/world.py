"""Ground truth: a seeded world of random convex obstacles, the base, start poses and tasks.

Obstacles are convex polygons (the convex hull of points around a random centre) kept clear of the
base; tasks are placed on free cells reachable from the base (with the planner's inflation), away
from the base and from each other, with requirements the team can staff.

>>> from robotics_adapter.config import Scenario
>>> import numpy as np
>>> world = generate_world(Scenario(), np.random.default_rng(0), np.random.default_rng(1))
>>> world.occupied.shape, len(world.tasks), bool(world.occupied[world.grid.to_cell(world.base_xy)])
((100, 100), 2, False)
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage
from scipy.spatial import ConvexHull, QhullError

from del_core.errors import ConfigError
from robotics_adapter.config import Scenario
from robotics_adapter.geometry import GridSpec, disk
from robotics_adapter.tasks import MissionTask, can_staff

__all__ = ["World", "generate_world", "start_positions", "rasterize_polygon"]


@dataclass(frozen=True, slots=True)
class World:
    """The true environment: occupancy (rows = y), obstacle polygons, base, start poses and tasks."""

    grid: GridSpec
    occupied: np.ndarray
    obstacles: tuple[np.ndarray, ...]
    base_xy: np.ndarray
    base_radius_m: float
    starts: np.ndarray
    tasks: tuple[MissionTask, ...]

    def free_fraction_known(self, known: np.ndarray) -> float:
        """Share of the true free cells that ``known`` (a boolean grid) marks as known."""
        free = ~self.occupied
        return float((known & free).sum() / max(int(free.sum()), 1))


def rasterize_polygon(grid: GridSpec, vertices: np.ndarray) -> np.ndarray:
    """Cells whose centre lies inside a convex polygon (vertices counter-clockwise).

    >>> g = GridSpec(4, 4, 1.0)
    >>> int(rasterize_polygon(g, np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])).sum())
    4
    """
    centres = grid.centers(*np.indices(grid.shape).reshape(2, -1))
    inside = np.ones(len(centres), dtype=bool)
    for a, b in zip(vertices, np.roll(vertices, -1, axis=0), strict=True):
        edge = b - a
        inside &= (edge[0] * (centres[:, 1] - a[1]) - edge[1] * (centres[:, 0] - a[0])) >= 0
    return inside.reshape(grid.shape)


def start_positions(base_xy: np.ndarray, n: int, spacing_m: float = 1.0) -> np.ndarray:
    """``n`` start points on a square lattice around the base, nearest first.

    >>> start_positions(np.array([5.0, 5.0]), 3).tolist()
    [[5.0, 5.0], [5.0, 4.0], [4.0, 5.0]]
    """
    k = int(np.ceil(np.sqrt(n))) + 1
    offsets = np.array([(dx, dy) for dy in range(-k, k + 1) for dx in range(-k, k + 1)], dtype=float)
    order = np.lexsort((offsets[:, 0], offsets[:, 1], np.hypot(offsets[:, 0], offsets[:, 1])))
    return base_xy + spacing_m * offsets[order[:n]]


_PLACEMENT_TRIES = 10_000


def _random_obstacle(scenario: Scenario, rng: np.random.Generator) -> np.ndarray:
    w = scenario.world
    base = np.asarray(w.base_xy_m)
    for _ in range(_PLACEMENT_TRIES):
        radius = rng.uniform(*w.obstacle_radius_m)
        centre = rng.uniform((0.0, 0.0), (w.width_m, w.height_m))
        if np.hypot(*(centre - base)) > radius + w.base_radius_m + 2.0:
            break
    else:
        raise ConfigError("key 'world.obstacle_radius_m': no room for an obstacle at least 2 m away from the "
                          "base area; use a larger world, a smaller base or smaller obstacles")
    angles = np.sort(rng.uniform(0.0, 2 * np.pi, size=int(rng.integers(4, 9))))
    radii = radius * rng.uniform(0.6, 1.0, size=len(angles))
    points = centre + np.stack([radii * np.cos(angles), radii * np.sin(angles)], axis=1)
    try:
        hull = ConvexHull(points)
    except QhullError:
        raise ConfigError(f"key 'world.obstacle_radius_m': an obstacle of radius {radius:.3g} m is too small "
                          "to build a polygon") from None
    return points[hull.vertices]  # counter-clockwise


def _place_tasks(scenario: Scenario, grid: GridSpec, occupied: np.ndarray, base: np.ndarray,
                 rng: np.random.Generator) -> tuple[MissionTask, ...]:
    cfg = scenario.tasks
    if cfg.placed:
        placed = tuple(MissionTask(k, (float(t.position[0]), float(t.position[1])), dict(t.requires), t.duration_s,
                                   t.predecessors()) for k, t in enumerate(cfg.placed))
        for k, task in enumerate(placed):
            if not grid.inside(np.asarray(task.position)) or occupied[grid.to_cell(np.asarray(task.position))]:
                raise ConfigError(f"key 'tasks.placed[{k}].position': outside the world or inside an obstacle")
        return placed
    if cfg.count == 0:
        return ()
    team_caps = [set(scenario.robot_types[name].capabilities) for name in scenario.team]
    options = [dict(req) for req in cfg.requirements if can_staff(req, team_caps)]
    if not options:
        raise ConfigError("key 'tasks.requirements': the team cannot staff any of the requirements")
    margin = scenario.motion.inflation_m / grid.cell_m + 1.0
    free = ~ndimage.binary_dilation(occupied, structure=disk(margin))
    labels, _ = ndimage.label(free, structure=np.ones((3, 3), dtype=bool))
    base_label = labels[grid.to_cell(base)]
    rows, cols = np.nonzero(labels == base_label)
    centres = grid.centers(rows, cols)
    w, h = grid.size_m
    ok = (np.hypot(*(centres - base).T) >= cfg.min_base_distance_m)
    ok &= (centres[:, 0] > 1.0) & (centres[:, 0] < w - 1.0) & (centres[:, 1] > 1.0) & (centres[:, 1] < h - 1.0)
    candidates = centres[ok]
    tasks: list[MissionTask] = []
    for k in range(cfg.count):
        if len(candidates) == 0:
            raise ConfigError("key 'tasks.count': not enough reachable free space for the tasks")
        xy = candidates[rng.integers(len(candidates))]
        candidates = candidates[np.hypot(*(candidates - xy).T) > 4 * cfg.radius_m]
        requires = options[int(rng.integers(len(options)))]
        duration = round(float(rng.uniform(*cfg.duration_s)), 2)
        tasks.append(MissionTask(k, (float(xy[0]), float(xy[1])), requires, duration))
    return tuple(tasks)


def _counter_clockwise(polygon: np.ndarray) -> np.ndarray:
    x, y = polygon[:, 0], polygon[:, 1]
    area = float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))
    return polygon if area >= 0 else polygon[::-1].copy()


def generate_world(scenario: Scenario, obstacle_rng: np.random.Generator, task_rng: np.random.Generator) -> World:
    """Build the true world of a scenario from two independent random streams."""
    w = scenario.world
    grid = GridSpec(int(round(w.height_m / w.cell_m)), int(round(w.width_m / w.cell_m)), w.cell_m)
    base = np.asarray(w.base_xy_m, dtype=float)
    if w.obstacles:  # a scripted world: the polygons as given (made counter-clockwise)
        polygons = tuple(_counter_clockwise(np.asarray(p, dtype=float)) for p in w.obstacles)
    else:
        n_obstacles = int(obstacle_rng.integers(w.obstacles_min, w.obstacles_max + 1))
        polygons = tuple(_random_obstacle(scenario, obstacle_rng) for _ in range(n_obstacles))
    occupied = np.zeros(grid.shape, dtype=bool)
    for polygon in polygons:
        occupied |= rasterize_polygon(grid, polygon)
    starts = (np.asarray(w.starts_m, dtype=float) if w.starts_m else start_positions(base, len(scenario.team)))
    if occupied[grid.to_cells(starts)].any():
        raise ConfigError("key 'world.starts_m': a start position lies inside an obstacle")
    if not grid.inside(starts).all():
        raise ConfigError("key 'world.base_xy_m': the team's start positions leave the world")
    # A robot sent home stops within arrival_m of its start: it must still be inside the base then,
    # or the mission ("every robot back at the base") could never complete.
    needed = float(np.hypot(*(starts - base).T).max()) + scenario.motion.arrival_m
    if needed > w.base_radius_m + 1e-9:
        raise ConfigError(f"key 'world.base_radius_m': a base of radius {w.base_radius_m:g} m cannot hold the "
                          f"start positions of {len(scenario.team)} robots (needs at least {needed:.2f} m)")
    tasks = _place_tasks(scenario, grid, occupied, base, task_rng)
    return World(grid, occupied, polygons, base, w.base_radius_m, starts, tasks)
