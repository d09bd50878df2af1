"""Pictures of a mission in the style of the paper's figures, and animations (GIF, or MP4 with ffmpeg).

A frame shows the true obstacles, each robot's explored area shaded in its colour (the robot that
first covered a cell), trails (solid) and planned routes (dotted), robots (triangles: aerial,
squares: ground), frontier cells coloured by their weighted Voronoi owner, tasks (grey: unknown,
red: discovered, green: done) and communication links. With an epistemic controller it also draws
the common-belief particles (particle b as a circle labelled b, fainter for less likely ones), the
meeting place, faults (a robot's speed factor next to it), each robot's status and whom it believes
where, and a legend of the robots. Only the Agg canvas is used: no window is ever opened.
"""

from __future__ import annotations

import logging
import typing
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib import animation, colors
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Circle, Polygon
from PIL import Image

from del_core.atomic import atomic_path
from del_core.errors import ConfigError
from robotics_adapter.config import Scenario, robot_names
from robotics_adapter.controller import Overlay
from robotics_adapter.simulator import Frame
from robotics_adapter.world import World

__all__ = ["draw_frame", "save_frame", "write_animation", "check_animation_path", "robot_colors"]

log = logging.getLogger(__name__)


def robot_colors(n: int) -> list[tuple[float, float, float, float]]:
    """One distinct colour per robot (the ``tab10`` cycle)."""
    cmap = colors.ListedColormap(list(colors.TABLEAU_COLORS.values()))
    return [cmap(k % cmap.N) for k in range(n)]


def draw_frame(ax: Axes, world: World, frame: Frame, scenario: Scenario) -> None:
    """Draw one frame of a mission of ``scenario`` on ``ax``."""
    team = scenario.team
    task_radius_m = scenario.tasks.radius_m
    width, height = world.grid.size_m
    palette = robot_colors(len(team))
    shade = np.zeros((*world.grid.shape, 4))
    for r, colour in enumerate(palette):
        shade[frame.covered_by == r] = (*colour[:3], 0.22)
    ax.imshow(shade, origin="lower", extent=(0, width, 0, height), interpolation="nearest")
    for polygon in world.obstacles:
        ax.add_patch(Polygon(polygon, closed=True, facecolor="0.25", edgecolor="0.1", linewidth=0.5))
    ax.add_patch(Circle(tuple(world.base_xy), world.base_radius_m, fill=False, linestyle=":", color="0.3"))
    if len(frame.frontier_xy):
        ax.scatter(frame.frontier_xy[:, 0], frame.frontier_xy[:, 1], s=4,
                   c=[palette[k] for k in frame.frontier_owner], marker=".", linewidths=0)
    for i, j in frame.links:
        a, b = frame.positions[i], frame.positions[j]
        ax.plot([a[0], b[0]], [a[1], b[1]], color="k", linewidth=0.6, linestyle="--", alpha=0.6)
    for r, (trail, colour) in enumerate(zip(frame.trails, palette, strict=True)):
        if len(trail) > 1:
            ax.plot(trail[:, 0], trail[:, 1], color=colour, linewidth=0.8)
        route = frame.routes[r]
        if len(route) > 1:
            ax.plot(route[:, 0], route[:, 1], color=colour, linewidth=0.8, linestyle=":")
        marker = "^" if "aerial" in scenario.robot_types[team[r]].capabilities else "s"
        ax.plot(*frame.positions[r], marker=marker, color=colour, markersize=5, markeredgecolor="k",
                markeredgewidth=0.5)
    for k, task in enumerate(world.tasks):
        state = "green" if frame.completed[k] else ("red" if frame.discovered[k] else "0.6")
        ax.add_patch(Circle(task.position, task_radius_m, fill=False, color=state, linewidth=0.8))
        ax.plot(*task.position, marker="*", color=state, markersize=7)
    names = robot_names(team)
    for r, factor in enumerate(frame.speed_factors):
        if factor < 1:
            ax.annotate(f"{factor:.0%}", frame.positions[r], textcoords="offset points", xytext=(4, 4), fontsize=5,
                        color="crimson")
    overlay = frame.overlay
    if overlay is not None:
        _draw_overlay(ax, overlay, palette, width)
    handles = [ax.plot([], [], marker="^" if "aerial" in scenario.robot_types[team[r]].capabilities else "s",
                       color=palette[r], linestyle="", markeredgecolor="k", markeredgewidth=0.5, label=names[r])[0]
               for r in range(len(team))]
    if overlay is not None and overlay.particles is not None:
        handles.append(ax.plot([], [], marker="o", fillstyle="none", color="0.3", linestyle="", label="particles")[0])
    ax.legend(handles=handles, loc="upper right", fontsize=6, framealpha=0.7)
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"t = {frame.time_s:.1f} s", fontsize=8)


def _draw_overlay(ax: Axes, overlay: Overlay, palette: list[tuple[float, float, float, float]], width: float) -> None:
    if overlay.particles is not None:
        nb = overlay.particles.shape[1]
        for r, colour in enumerate(palette):
            for b in range(nb):
                xy = overlay.particles[r, b]
                alpha = 1.0 - 0.6 * b / max(nb - 1, 1)
                ax.plot(*xy, marker="o", fillstyle="none", color=colour, alpha=alpha, markersize=5,
                        markeredgewidth=0.8)
                ax.annotate(str(b + 1), xy, fontsize=5, color=colour, alpha=alpha, ha="center", va="center")
    if overlay.meeting is not None:
        ax.plot(*overlay.meeting, marker="X", color="k", markersize=6)
    ax.text(0.01, 0.01, "\n".join(overlay.beliefs), transform=ax.transAxes, fontsize=7, family="monospace",
            va="bottom", ha="left", bbox={"facecolor": "white", "alpha": 0.7, "linewidth": 0})


def _figure(size_in: float) -> tuple[Figure, Axes]:
    fig = Figure(figsize=(size_in, size_in))
    FigureCanvasAgg(fig)
    ax = fig.add_axes((0.02, 0.02, 0.96, 0.9))
    return fig, ax


def save_frame(path: str | Path, world: World, frame: Frame, scenario: Scenario, size_in: float = 5.0,
               dpi: int = 100) -> Path:
    """Write one frame as an image (format from the suffix, e.g. ``.png``)."""
    fig, ax = _figure(size_in)
    draw_frame(ax, world, frame, scenario)
    with atomic_path(path) as temporary:
        fig.savefig(temporary, dpi=dpi)
    return Path(path)


def check_animation_path(path: str | Path) -> None:
    """Raise :class:`ConfigError` unless an animation can be written to ``path`` (.gif, or .mp4 with ffmpeg)."""
    suffix = Path(path).suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ConfigError(f"{path}: animations are written as .gif or .mp4")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ConfigError(f"{path}: writing MP4 needs ffmpeg, which is not installed (use a .gif)")


def write_animation(path: str | Path, world: World, frames: Sequence[Frame], scenario: Scenario, fps: int = 8,
                    size_in: float = 4.0, dpi: int = 75) -> Path:
    """Write the frames as an animated GIF (pillow) or, for ``.mp4``, a video (needs ffmpeg)."""
    path = Path(path)
    check_animation_path(path)
    if not frames:
        raise ConfigError("no frames to animate")
    if any(f.overlay is not None for f in frames):  # beliefs are written on the frame: make it readable
        size_in, dpi = max(size_in, 6.0), max(dpi, 100)
    fig, ax = _figure(size_in)
    if path.suffix.lower() == ".mp4":
        writer = animation.FFMpegWriter(fps=fps)
        with atomic_path(path) as temporary, writer.saving(fig, str(temporary), dpi):
            for frame in frames:
                ax.clear()
                draw_frame(ax, world, frame, scenario)
                writer.grab_frame()
        return path
    fig.set_dpi(dpi)
    images = []
    for frame in frames:
        ax.clear()
        draw_frame(ax, world, frame, scenario)
        fig.canvas.draw()
        rgba = np.asarray(typing.cast(FigureCanvasAgg, fig.canvas).buffer_rgba())  # _figure attaches an Agg canvas
        images.append(Image.fromarray(rgba[..., :3]).quantize(colors=64, method=Image.Quantize.MEDIANCUT))
    with atomic_path(path) as temporary:
        images[0].save(temporary, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0,
                       optimize=True)
    log.info("wrote %s (%d frames)", path, len(images))
    return path
