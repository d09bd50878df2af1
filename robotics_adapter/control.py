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

import ctypes
import math

import numpy as np

from robotics_adapter import native
from robotics_adapter.geometry import GridSpec, segment_clear

__all__ = ["apf_velocity", "obstacle_points", "step_dynamics", "step_team"]

_TURNS = (0.0, np.pi / 6, -np.pi / 6, np.pi / 3, -np.pi / 3, np.pi / 2, -np.pi / 2)
_TURN_COS_SIN = tuple((float(np.cos(turn)), float(np.sin(turn))) for turn in _TURNS)  # once: _guard runs every step
_TURNS_C = (ctypes.c_double * 14)(*(v for pair in _TURN_COS_SIN for v in pair))  # (the same, for the C field)


def obstacle_points(occupied_or_log_odds: np.ndarray, grid: GridSpec, position: np.ndarray | tuple[float, float],
                    radius_m: float, threshold: float | None = None) -> np.ndarray:
    """Centres ``(k, 2)`` of obstacle cells within a square window of ``radius_m`` around ``position``.

    Pass a boolean grid, or a log-odds grid with the ``threshold`` above which a cell is an obstacle.
    """
    r = math.ceil(radius_m / grid.cell_m)
    iy, ix = grid.to_cell(position)
    y0, y1 = max(iy - r, 0), min(iy + r + 1, grid.rows)
    x0, x1 = max(ix - r, 0), min(ix + r + 1, grid.cols)
    window = occupied_or_log_odds[y0:y1, x0:x1]
    mask = window if threshold is None else window >= threshold
    rows, cols = np.nonzero(mask)
    if not len(rows):  # (most steps: nothing near)
        return np.zeros((0, 2))
    return grid.centers(rows + y0, cols + x0)


def apf_velocity(position: np.ndarray, target: np.ndarray, occupied: np.ndarray, grid: GridSpec, speed: float,
                 dt: float, repulsion: float = 0.6, influence_m: float = 1.2,
                 obstacles: np.ndarray | None = None) -> np.ndarray:
    """Velocity command towards ``target`` through the potential field, guarded against known obstacles.

    ``obstacles`` (cell centres) defaults to the occupied cells of ``occupied`` near ``position``;
    the returned step ``v * dt`` never ends in, nor crosses, an ``occupied`` cell. (Two-vectors are
    plain floats here: the same doubles as numpy's, without its overhead on a pair of numbers.) Without
    ``obstacles``, the field is computed in C where the package's kernels were built (``_apf.c``: the same
    doubles, :mod:`robotics_adapter.native`).
    """
    px, py = float(position[0]), float(position[1])
    if obstacles is None and native.LIBRARY is not None and native.fits(occupied, grid) and \
            math.isfinite(px) and math.isfinite(py) and math.isfinite(influence_m):
        out = (ctypes.c_double * 2)()
        if not native.LIBRARY.apf_velocity(occupied.ctypes.data, grid.rows, grid.cols, grid.cell_m, px, py,
                                           float(target[0]), float(target[1]), float(speed), float(dt),
                                           float(repulsion), float(influence_m), _TURNS_C, out):
            return np.array([out[0], out[1]])
    return _field(px, py, target, occupied, grid, speed, dt, repulsion, influence_m, obstacles)


def _field(px: float, py: float, target: np.ndarray, occupied: np.ndarray, grid: GridSpec, speed: float, dt: float,
           repulsion: float, influence_m: float, obstacles: np.ndarray | None) -> np.ndarray:
    """:func:`apf_velocity` in Python (the C field's statement, and the field where it was not built)."""
    tx, ty = float(target[0]) - px, float(target[1]) - py
    dist = float(np.hypot(tx, ty))
    if dist < 1e-9 or speed <= 0:
        return np.zeros(2)
    if obstacles is None:
        obstacles = obstacle_points(occupied, grid, (px, py), influence_m)
    fx, fy = tx / dist, ty / dist
    if len(obstacles):
        rx, ry = _repulsion((px, py), obstacles, repulsion, influence_m)
        fx, fy = fx + rx, fy + ry
    norm = float(np.hypot(fx, fy))
    if norm < 1e-9:
        return np.zeros(2)
    pace = min(speed, dist / dt)
    return _guard((px, py), fx / norm * pace, fy / norm * pace, occupied, grid, dt)


def _repulsion(position: tuple[float, float], obstacles: np.ndarray, repulsion: float,
               influence_m: float) -> tuple[float, float]:
    """The sum of the obstacles' pushes ``repulsion * (1/d - 1/influence) / d^2`` (away from each, those
    closer than ``influence_m``), added up obstacle by obstacle in their order."""
    away = np.array(position) - obstacles
    d = np.hypot(away[:, 0], away[:, 1])
    np.maximum(d, 1e-3, out=d)
    near = d < influence_m
    if not near.all():
        away, d = away[near], d[near]
    gain = repulsion * (1.0 / d - 1.0 / influence_m) / (d * d)
    push = (gain[:, None] * away / d[:, None]).sum(axis=0)  # ((k, 2) rows summed in turn, as numpy does)
    return float(push[0]), float(push[1])


def _guard(position: tuple[float, float], vx: float, vy: float, occupied: np.ndarray, grid: GridSpec,
           dt: float) -> np.ndarray:
    """The first of the turned and shortened steps ``(vx, vy)`` that stays clear (two-vectors as floats: the
    same doubles as numpy's, without its overhead on a pair of numbers)."""
    px, py = position
    for scale in (1.0, 0.5, 0.25):
        for c, s in _TURN_COS_SIN:
            ux, uy = scale * (c * vx - s * vy), scale * (s * vx + c * vy)
            end = (px + ux * dt, py + uy * dt)
            if grid.contains(end) and segment_clear(occupied, grid, position, end):
                return np.array([ux, uy])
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
    return step_team(np.asarray(position, dtype=float)[None], np.asarray(u, dtype=float)[None], dt,
                     np.array([speed_limit], dtype=float), noise_std, rng, true_occupied, grid)[0]


def step_team(positions: np.ndarray, u: np.ndarray, dt: float, speed_limits: np.ndarray, noise_std: float,
              rng: np.random.Generator, true_occupied: np.ndarray, grid: GridSpec) -> np.ndarray:
    """:func:`step_dynamics` for every robot at once: row ``r`` of the new positions ``(R, 2)`` is robot
    ``r``'s step from ``positions[r]`` with ``u[r]`` and ``speed_limits[r]``, the same numbers (the
    noise is drawn for the moving robots in their order, as one call per robot would draw it; the
    arithmetic is on plain floats, the same doubles as numpy's on two-vectors)."""
    new = np.array(positions, dtype=float)
    limits = np.asarray(speed_limits, dtype=float).tolist()
    commands = np.asarray(u, dtype=float).reshape(-1, 2).tolist()
    moving = [r for r, ((ux, uy), limit) in enumerate(zip(commands, limits, strict=True)) if limit > 0 and (ux or uy)]
    noise = rng.normal(0.0, noise_std, size=(len(moving), 2)).tolist() if noise_std > 0 and moving else \
        [(0.0, 0.0)] * len(moving)
    for r, (nx, ny) in zip(moving, noise, strict=True):
        vx, vy = commands[r][0] + nx, commands[r][1] + ny
        norm = float(np.hypot(vx, vy))
        if norm > limits[r]:
            scale = limits[r] / norm
            vx, vy = vx * scale, vy * scale
        px, py = float(new[r, 0]), float(new[r, 1])
        end = (px + vx * dt, py + vy * dt)
        if grid.contains(end) and segment_clear(true_occupied, grid, (px, py), end):
            new[r] = end
    return new
