"""Pictures of a mission in the style of the paper's figures, and animations (GIF, or MP4 with ffmpeg).

A frame shows the true obstacles, each robot's explored area shaded in its colour (the robot that
first covered a cell), trails (solid) and planned routes (dotted), robots (triangles: aerial,
squares: ground), frontier cells coloured by their weighted Voronoi owner, tasks (grey: not found,
red: found, green: done) and communication links. With an epistemic controller and a chosen robot it
also draws that robot's belief particles of each teammate (circles in the teammate's colour, numbered;
filled: the one it believes the teammate follows; crosses: those it has ruled out) and its empathy
particles (diamonds: what the others believe of it; filled: the one it steers by), the meeting place,
faults (a robot's speed factor next to it) and each robot's status and whom it believes where. A
legend beside the map names the robots and every symbol. Only the Agg canvas is used: no window is
ever opened. An animation draws the static parts (obstacles, base, legend) once and, for each frame,
restores their picture and draws only what changed.
"""

from __future__ import annotations

import logging
import typing
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib import animation, colors
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon
from PIL import Image

from del_core.errors import ConfigError
from del_core.io.atomic import atomic_path
from robotics_adapter.config import Scenario, robot_names
from robotics_adapter.controller import Overlay
from robotics_adapter.simulator import Frame
from robotics_adapter.world import World

__all__ = ["draw_frame", "draw_static", "draw_dynamic", "save_frame", "write_animation", "check_animation_path",
           "robot_colors"]

log = logging.getLogger(__name__)


def robot_colors(n: int) -> list[tuple[float, float, float, float]]:
    """One distinct colour per robot (the ``tab10`` cycle)."""
    cmap = colors.ListedColormap(list(colors.TABLEAU_COLORS.values()))
    return [cmap(k % cmap.N) for k in range(n)]


_FIGURE_IN = (9.0, 6.0)  # the map on the left, the legend and the beliefs on the right
_MAP_AXES = (0.01, 0.02, 0.62, 0.93)


def _marker(scenario: Scenario, r: int) -> str:
    return "^" if "aerial" in scenario.robot_types[scenario.team[r]].capabilities else "s"


def draw_static(ax: Axes, world: World, scenario: Scenario, robot: int | None = None) -> None:
    """What every frame of a mission shares: obstacles, the base, the map's limits and the legend
    (the robots, the symbols, and with ``robot`` the key to its particles)."""
    width, height = world.grid.size_m
    for polygon in world.obstacles:
        ax.add_patch(Polygon(polygon, closed=True, facecolor="0.25", edgecolor="0.1", linewidth=0.5, zorder=2))
    ax.add_patch(Circle(tuple(world.base_xy), world.base_radius_m, fill=False, linestyle=":", color="0.3", zorder=2))
    ax.set_xlim(0, width)
    ax.set_ylim(0, height)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    palette = robot_colors(len(scenario.team))
    names = robot_names(scenario.team)

    def key(label: str, **style: typing.Any) -> Line2D:
        return Line2D([], [], linestyle=style.pop("linestyle", ""), label=label, **style)

    handles = [key(f"{names[r]} ({scenario.team[r]})", marker=_marker(scenario, r), color=palette[r],
                   markeredgecolor="k", markeredgewidth=0.5) for r in range(len(scenario.team))]
    handles += [key("trail", color="0.3", linestyle="-", linewidth=0.8),
                key("planned route", color="0.3", linestyle=":", linewidth=0.8),
                key("communication link", color="k", linestyle="--", linewidth=0.6),
                key("frontier (by Voronoi owner)", marker=".", color="0.3"),
                key("task: not found", marker="*", color="0.6", markersize=8),
                key("task: found", marker="*", color="red", markersize=8),
                key("task: done", marker="*", color="green", markersize=8),
                key("meeting place", marker="X", color="k")]
    if robot is not None:
        name = names[robot]
        handles += [key(f"{name}'s belief particles of a teammate", marker="o", fillstyle="none", color="0.3"),
                    key(f"... the one {name} believes it follows", marker="o", color="0.3"),
                    key(f"... ruled out by {name}", marker="x", color="0.3", alpha=0.6),
                    key(f"{name}'s empathy particles", marker="D", fillstyle="none", color=palette[robot],
                        markersize=5),
                    key(f"... the one {name} steers by", marker="D", color=palette[robot], markersize=5)]
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=7, frameon=False,
              borderaxespad=0.0, numpoints=1)


def draw_dynamic(ax: Axes, world: World, frame: Frame, scenario: Scenario, robot: int | None = None) -> list[Artist]:
    """What changes from frame to frame, drawn on ``ax``; the artists, to draw or remove them.

    With ``robot`` (an index of the team) and an overlay that has particle views, that robot's belief
    particles of each teammate (in the teammate's colour, labelled with their number) and its empathy
    particles; without, the common-belief particles of every robot.
    """
    artists: list[Artist] = []
    width, height = world.grid.size_m
    palette = robot_colors(len(scenario.team))
    shade = np.zeros((*world.grid.shape, 4))
    for r, colour in enumerate(palette):
        shade[frame.covered_by == r] = (*colour[:3], 0.22)
    artists.append(ax.imshow(shade, origin="lower", extent=(0, width, 0, height), interpolation="nearest",
                             zorder=1))
    if len(frame.frontier_xy):
        artists.append(ax.scatter(frame.frontier_xy[:, 0], frame.frontier_xy[:, 1], s=4,
                                  c=[palette[k] for k in frame.frontier_owner], marker=".", linewidths=0, zorder=3))
    for i, j in frame.links:
        a, b = frame.positions[i], frame.positions[j]
        artists += ax.plot([a[0], b[0]], [a[1], b[1]], color="k", linewidth=0.6, linestyle="--", alpha=0.6, zorder=3)
    for k, task in enumerate(world.tasks):
        state = "green" if frame.completed[k] else ("red" if frame.discovered[k] else "0.6")
        artists.append(ax.add_patch(Circle(task.position, scenario.tasks.radius_m, fill=False, color=state,
                                           linewidth=0.8, zorder=3)))
        artists += ax.plot(*task.position, marker="*", color=state, markersize=8, zorder=4)
    overlay = frame.overlay
    if overlay is not None:
        artists += _draw_overlay(ax, overlay, palette, robot)
    for r, (trail, colour) in enumerate(zip(frame.trails, palette, strict=True)):
        if len(trail) > 1:
            artists += ax.plot(trail[:, 0], trail[:, 1], color=colour, linewidth=0.8, zorder=5)
        route = frame.routes[r]
        if len(route) > 1:
            artists += ax.plot(route[:, 0], route[:, 1], color=colour, linewidth=0.8, linestyle=":", zorder=5)
        artists += ax.plot(*frame.positions[r], marker=_marker(scenario, r), color=colour, markersize=7,
                           markeredgecolor="k", markeredgewidth=0.6, zorder=7)
    for r, factor in enumerate(frame.speed_factors):
        if factor < 1:
            artists.append(ax.annotate(f"{factor:.0%}", frame.positions[r], textcoords="offset points",
                                       xytext=(5, 5), fontsize=7, color="crimson", zorder=8))
    title = f"t = {frame.time_s:.1f} s" + (f", particles of {robot_names(scenario.team)[robot]}"
                                          if robot is not None else "")
    artists.append(ax.text(0.5, 1.01, title, transform=ax.transAxes, ha="center", va="bottom", fontsize=9))
    if overlay is not None and overlay.beliefs:
        artists.append(ax.text(1.02, 0.0, "\n".join(overlay.beliefs), transform=ax.transAxes, fontsize=6.5,
                               family="monospace", va="bottom", ha="left"))
    return artists


def draw_frame(ax: Axes, world: World, frame: Frame, scenario: Scenario, robot: int | None = None) -> None:
    """Draw one frame of a mission of ``scenario`` on ``ax`` (see :func:`draw_dynamic` for ``robot``)."""
    draw_static(ax, world, scenario, robot)
    draw_dynamic(ax, world, frame, scenario, robot)


def _draw_overlay(ax: Axes, overlay: Overlay, palette: list[tuple[float, float, float, float]],
                  robot: int | None) -> list[Artist]:
    artists: list[Artist] = []
    view = overlay.views[robot] if robot is not None and robot < len(overlay.views) else None
    if view is not None:
        particles = view.particles
        styles: dict[tuple[str, bool, int], list[np.ndarray]] = {}  # one line of markers per style and robot
        for j in range(len(palette)):
            follows = view.follows[j]
            for b in range(particles.shape[1]):
                if j == robot:  # empathy: what the others believe of this robot
                    style = ("D", follows == b + 1, j)
                elif follows is None or b + 1 < follows:  # ruled out
                    style = ("x", False, j)
                else:
                    style = ("o", follows == b + 1, j)
                styles.setdefault(style, []).append(particles[j, b])
                artists.append(ax.annotate(str(b + 1), particles[j, b], textcoords="offset points", xytext=(5, -8),
                                           fontsize=6, color=palette[j], zorder=6))
        for (marker, filled, j), points in styles.items():
            xy = np.array(points)
            artists += ax.plot(xy[:, 0], xy[:, 1], linestyle="", marker=marker, color=palette[j],
                               fillstyle="full" if filled else "none", markersize=6 if marker == "D" else 7,
                               markeredgewidth=1.0, alpha=0.6 if marker == "x" else 1.0, zorder=6)
    elif overlay.particles is not None and robot is None:
        nb = overlay.particles.shape[1]
        for r, colour in enumerate(palette):
            for b in range(nb):
                xy = overlay.particles[r, b]
                alpha = 1.0 - 0.6 * b / max(nb - 1, 1)
                artists += ax.plot(*xy, marker="o", fillstyle="none", color=colour, alpha=alpha, markersize=6,
                                   markeredgewidth=0.8, zorder=6)
                artists.append(ax.annotate(str(b + 1), xy, textcoords="offset points", xytext=(5, -8), fontsize=6,
                                           color=colour, alpha=alpha, zorder=6))
    if overlay.meeting is not None:
        artists += ax.plot(*overlay.meeting, marker="X", color="k", markersize=7, zorder=6)
    return artists


def _figure() -> tuple[Figure, Axes]:
    fig = Figure(figsize=_FIGURE_IN)
    FigureCanvasAgg(fig)
    ax = fig.add_axes(_MAP_AXES)
    return fig, ax


def save_frame(path: str | Path, world: World, frame: Frame, scenario: Scenario, robot: int | None = None,
               dpi: int = 110) -> Path:
    """Write one frame as a still picture (format from the suffix, e.g. ``.png``), with the legend and,
    given ``robot``, that robot's particles."""
    fig, ax = _figure()
    draw_frame(ax, world, frame, scenario, robot)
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
                    robot: int | None = None, dpi: int = 80) -> Path:
    """Write the frames as an animated GIF (pillow) or, for ``.mp4``, a video (needs ffmpeg), with the
    legend and, given ``robot``, that robot's particles. The static parts (obstacles, base, legend) are
    drawn once: each frame restores their picture and draws only what changed."""
    path = Path(path)
    check_animation_path(path)
    if not frames:
        raise ConfigError("no frames to animate")
    fig, ax = _figure()
    fig.set_dpi(dpi)
    draw_static(ax, world, scenario, robot)
    if path.suffix.lower() == ".mp4":
        writer = animation.FFMpegWriter(fps=fps)
        with atomic_path(path) as temporary, writer.saving(fig, str(temporary), dpi):
            for frame in frames:
                artists = draw_dynamic(ax, world, frame, scenario, robot)
                writer.grab_frame()
                for artist in artists:
                    artist.remove()
        return path
    canvas = typing.cast(FigureCanvasAgg, fig.canvas)  # _figure attaches an Agg canvas
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    images = []
    for frame in frames:
        canvas.restore_region(background)
        artists = draw_dynamic(ax, world, frame, scenario, robot)
        for artist in sorted(artists, key=lambda a: a.get_zorder()):
            fig.draw_artist(artist)
        rgba = np.asarray(canvas.buffer_rgba())
        images.append(Image.fromarray(rgba[..., :3]).quantize(colors=64, method=Image.Quantize.FASTOCTREE))
        for artist in artists:
            artist.remove()
    with atomic_path(path) as temporary:
        images[0].save(temporary, save_all=True, append_images=images[1:], duration=int(1000 / fps), loop=0,
                       optimize=True)
    log.info("wrote %s (%d frames)", path, len(images))
    return path
