"""Local control and dynamics: an artificial potential field (APF) and ``x(t+1) = g(x, u, nu)``.

The APF pulls towards the current waypoint and pushes away from known obstacle cells within an
influence distance; a guard then shortens or turns the step so it never enters a known obstacle
cell. The dynamics add zero-mean Gaussian velocity noise, cap the speed at the robot's (possibly
faulty) limit, and stop a robot rather than let it enter a true obstacle.

>>> from robotics_adapter.geometry import GridSpec
>>> grid = GridSpec(10, 10, 1.0)
>>> occupied = np.zeros(grid.shape, dtype=bool)
>>> v = apf_velocity(np.array([1.5, 1.5]), np.array([8.5, 1.5]), occupied, grid, speed=2.0, dt=0.5)
>>> v.round(3).tolist()
[2.0, 0.0]
"""

from __future__ import annotations

import numpy as np

from robotics_adapter.geometry import GridSpec, segment_clear

__all__ = ["apf_velocity", "obstacle_points", "step_dynamics"]

_TURNS = (0.0, np.pi / 6, -np.pi / 6, np.pi / 3, -np.pi / 3, np.pi / 2, -np.pi / 2)
_TURN_COS_SIN = tuple((np.cos(turn), np.sin(turn)) for turn in _TURNS)  # computed once: _guard runs every step


def obstacle_points(occupied_or_log_odds: np.ndarray, grid: GridSpec, position: np.ndarray, radius_m: float,
                    threshold: float | None = None) -> np.ndarray:
    """Centres ``(k, 2)`` of obstacle cells within a square window of ``radius_m`` around ``position``.

    Pass a boolean grid, or a log-odds grid with the ``threshold`` above which a cell is an obstacle.
    """
    r = int(np.ceil(radius_m / grid.cell_m))
    iy, ix = grid.to_cell(position)
    y0, y1 = max(iy - r, 0), min(iy + r + 1, grid.rows)
    x0, x1 = max(ix - r, 0), min(ix + r + 1, grid.cols)
    window = occupied_or_log_odds[y0:y1, x0:x1]
    mask = window if threshold is None else window >= threshold
    rows, cols = np.nonzero(mask)
    return grid.centers(rows + y0, cols + x0)


def apf_velocity(position: np.ndarray, target: np.ndarray, occupied: np.ndarray, grid: GridSpec, speed: float,
                 dt: float, repulsion: float = 0.6, influence_m: float = 1.2,
                 obstacles: np.ndarray | None = None) -> np.ndarray:
    """Velocity command towards ``target`` through the potential field, guarded against known obstacles.

    ``obstacles`` (cell centres) defaults to the occupied cells of ``occupied`` near ``position``;
    the returned step ``v * dt`` never ends in, nor crosses, an ``occupied`` cell.
    """
    position = np.asarray(position, dtype=float)
    to_target = np.asarray(target, dtype=float) - position
    dist = float(np.hypot(*to_target))
    if dist < 1e-9 or speed <= 0:
        return np.zeros(2)
    if obstacles is None:
        obstacles = obstacle_points(occupied, grid, position, influence_m)
    force = to_target / dist
    if len(obstacles):
        away = position - obstacles
        d = np.maximum(np.hypot(away[:, 0], away[:, 1]), 1e-3)
        near = d < influence_m
        gain = repulsion * (1.0 / d[near] - 1.0 / influence_m) / d[near] ** 2
        force = force + (gain[:, None] * away[near] / d[near, None]).sum(axis=0)
    norm = float(np.hypot(*force))
    if norm < 1e-9:
        return np.zeros(2)
    v = force / norm * min(speed, dist / dt)
    return _guard(position, v, occupied, grid, dt)


def _guard(position: np.ndarray, v: np.ndarray, occupied: np.ndarray, grid: GridSpec, dt: float) -> np.ndarray:
    for scale in (1.0, 0.5, 0.25):
        for c, s in _TURN_COS_SIN:
            u = scale * np.array([c * v[0] - s * v[1], s * v[0] + c * v[1]])
            end = position + u * dt
            if grid.contains(end) and segment_clear(occupied, grid, position, end):
                return u
    return np.zeros(2)


def step_dynamics(position: np.ndarray, u: np.ndarray, dt: float, speed_limit: float, noise_std: float,
                  rng: np.random.Generator, true_occupied: np.ndarray, grid: GridSpec) -> np.ndarray:
    """One step of ``x(t+1) = x + dt * clip(u + nu)``, ``nu ~ N(0, noise_std^2 I)``.

    A robot commanded to hold (``u = 0``) or stopped by a fault stays put; otherwise the noisy
    velocity is capped at ``speed_limit``; a step that would leave the world or cross a
    true obstacle cell is not taken (the robot stays put), so no robot is ever inside an obstacle.

    >>> from robotics_adapter.geometry import GridSpec
    >>> grid = GridSpec(4, 4, 1.0); occ = np.zeros((4, 4), dtype=bool)
    >>> step_dynamics(np.array([0.5, 0.5]), np.array([9.0, 0.0]), 0.5, 2.0, 0.0,
    ...               np.random.default_rng(0), occ, grid).tolist()
    [1.5, 0.5]
    """
    u = np.asarray(u, dtype=float)
    if speed_limit <= 0 or not u.any():
        return np.asarray(position, dtype=float).copy()
    v = u + (rng.normal(0.0, noise_std, size=2) if noise_std > 0 else 0.0)
    norm = float(np.hypot(*v))
    if norm > speed_limit:
        v = v * (speed_limit / norm)
    end = position + v * dt
    if not grid.contains(end) or not segment_clear(true_occupied, grid, position, end):
        return np.asarray(position, dtype=float).copy()
    return end
