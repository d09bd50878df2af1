"""Pictures of Kripke models and action models as logicians draw them: PNG/SVG through matplotlib, or DOT text.

A world (an event) is a rounded box that fits its text: its name in bold, its true atoms (its pre- and
postconditions), and the agents' plausibility ranks (``rank a:0``, lower is more plausible). Each agent
has its own colour and its name beside its links; a symmetric relation is drawn as plain lines, another
as arrows (a double-headed arrow where both directions hold), every line ending at the box borders.
The reflexive loops of S5 agents are left out (the legend says so); those of other agents are small
rings beside the box. Designated worlds have a thick border and are listed in the legend.

The picture is first described as data (:class:`Picture`, from :func:`model_picture` or
:func:`action_picture`), then drawn (:func:`draw_picture`, a matplotlib figure) or written as DOT
(:func:`picture_to_dot`). The layout is seeded; no window is ever opened and no global matplotlib
state is changed.
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Literal

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.checking import evaluate
from del_core.explicit.events import ActionStructure
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import Relation
from del_core.io.diagrams import write_picture
from del_core.language.parsing import as_formula
from del_core.language.syntax import Formula

if TYPE_CHECKING:
    import networkx as nx
    from matplotlib.figure import Figure
    from matplotlib.text import Text

__all__ = ["render_model", "render_action", "model_to_dot", "MAX_RENDERED_WORLDS", "Picture", "Box", "Link",
           "AgentStyle", "model_picture", "action_picture", "picture_to_dot", "draw_picture"]

MAX_RENDERED_WORLDS = 300
_PALETTE = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22"]
S5_NOTE = "S5 agents: reflexive loops not drawn"
_DESIGNATED_FILL = "#fff3c4"
_SHADED_FILL = "#b9e6c3"

LinkKind = Literal["line", "arrow", "both"]


# -- the picture as data -------------------------------------------------------------------------------------------
@dataclass(frozen=True, slots=True)
class Box:
    """A world or an event: its name, its text lines (atoms, or pre- and postconditions) and its ranks."""

    name: str
    lines: tuple[str, ...]
    ranks: str = ""
    designated: bool = False
    shaded: bool | None = None  # whether the picture's formula holds here (None: the picture has none)

    @property
    def fill(self) -> str:
        """The box's colour: with a formula green where it holds, else yellow if designated; else white."""
        if self.shaded is None:
            return _DESIGNATED_FILL if self.designated else "white"
        return _SHADED_FILL if self.shaded else "white"

    @property
    def label(self) -> str:
        """The whole text, one line per row (the DOT label)."""
        return "\n".join([self.name, *self.lines, *([self.ranks] if self.ranks else [])])


@dataclass(frozen=True, slots=True)
class Link:
    """One drawn link of an agent between two different boxes.

    ``line``: both directions, the agent's relation is symmetric; ``arrow``: from ``source`` to
    ``target`` only; ``both``: both directions in a relation that is not symmetric (a double arrow).
    """

    agent: str
    source: int
    target: int
    kind: LinkKind


@dataclass(frozen=True, slots=True)
class AgentStyle:
    """An agent's colour, the logic of its relation, and the boxes where its reflexive loops are drawn."""

    name: str
    colour: str
    logic: str
    loops: tuple[int, ...]

    @property
    def loops_drawn(self) -> bool:
        """False for S5 agents: their loops are everywhere, so none is drawn."""
        return self.logic != "S5"


@dataclass(frozen=True, slots=True)
class Picture:
    """Everything a drawing shows: boxes, agents (with their loops), links and the legend's notes."""

    kind: Literal["kripke", "action"]
    boxes: tuple[Box, ...]
    agents: tuple[AgentStyle, ...]
    links: tuple[Link, ...]
    notes: tuple[str, ...]
    formula: str | None = None  # the formula whose worlds are shaded

    @property
    def designated(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.boxes if b.designated)

    def legend(self) -> list[str]:
        """The legend's entries, top to bottom: one per agent, the designated boxes, then the notes."""
        what = "worlds" if self.kind == "kripke" else "events"
        entries = [f"{a.name} ({a.logic})" for a in self.agents]
        if self.designated:
            listed = ", ".join(self.designated) if len(self.designated) < len(self.boxes) or len(self.boxes) < 3 \
                else f"all {len(self.boxes)}"
            entries.append(f"designated {what}: " + "\n".join(_pack([listed], 60)))
        if self.formula is not None:
            shaded = sum(bool(b.shaded) for b in self.boxes)
            entries.append(f"shaded: {self.formula} holds ({shaded} of {len(self.boxes)} {what})")
        return entries + list(self.notes)


def _pack(items: Iterable[str], width: int, prefix: str = "") -> list[str]:
    """``prefix`` then the items joined by ", " on lines of about ``width`` characters, never cutting
    an item in two unless it is longer than a line on its own.

    >>> _pack(["p", "q", "status(ugv1, exploring)"], 18)
    ['p, q,', 'status(ugv1, exploring)']
    """
    lines: list[str] = []
    current, empty = prefix, True
    for item in items:
        if not empty and len(current) + 2 + len(item) > width:
            lines.append(current + ",")
            current, empty = "", True
        current, empty = (current + item if empty else f"{current}, {item}"), False
        if len(current) > width + 8:  # one long item (a formula): wrapped on lines of its own
            *done, current = textwrap.wrap(current, width, break_on_hyphens=False)
            lines += done
    return lines if empty else [*lines, current]


def _links_of(agent: str, relation: Relation) -> tuple[list[Link], list[int], str]:
    """The links to draw for an agent, the boxes with a loop, and the logic of its relation."""
    src, dst = relation.pairs()
    properties = relation.frame_properties()
    pairs = set(zip(src.tolist(), dst.tolist(), strict=True))
    loops = sorted(s for s, d in pairs if s == d)
    links = []
    for s, d in sorted(pairs):
        if s == d:
            continue
        if (d, s) not in pairs:
            links.append(Link(agent, s, d, "arrow"))
        elif s < d:
            links.append(Link(agent, s, d, "line" if properties.symmetric else "both"))
    return links, loops, properties.logic


def _picture(kind: Literal["kripke", "action"], boxes: list[Box], relations: dict[str, Relation],
             ranked: str, formula: str | None = None) -> Picture:
    """The picture; ``ranked`` names the first agent with ranks, for the legend ("" when none has)."""
    agents, links = [], []
    for k, (agent, relation) in enumerate(relations.items()):
        found, loops, logic = _links_of(agent, relation)
        links += found
        agents.append(AgentStyle(agent, _PALETTE[k % len(_PALETTE)], logic, tuple(loops) if logic != "S5" else ()))
    notes = [S5_NOTE] if any(not a.loops_drawn for a in agents) else []
    if ranked:
        notes.append(f"rank {ranked}:k = plausibility for {ranked} (lower is more plausible)")
    return Picture(kind, tuple(boxes), tuple(agents), tuple(links), tuple(notes), formula)


def _check_size(model: KripkeStructure) -> None:
    if model.size > MAX_RENDERED_WORLDS:
        raise ModelError(f"the model has {model.size} worlds; pictures are limited to {MAX_RENDERED_WORLDS} "
                         "(draw a generated or restricted submodel)")


def model_picture(model: KripkeStructure, formula: Formula | str | None = None,
                  actions: Mapping[str, ActionStructure] | None = None) -> Picture:
    """What a picture of ``model`` shows (boxes, links, loops, legend), before any layout; given a
    ``formula``, the worlds where it holds are shaded (``actions`` names the action models it uses).

    >>> from del_core.explicit.models import ModelBuilder
    >>> m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
    >>> picture = model_picture(m)
    >>> picture.links
    (Link(agent='a', source=0, target=1, kind='line'),)
    >>> picture.legend()
    ['a (S5)', 'designated worlds: w1', 'S5 agents: reflexive loops not drawn']
    >>> [b.shaded for b in model_picture(m, "~p").boxes], model_picture(m, "~p").legend()[2]
    ([False, True], 'shaded: ~p holds (1 of 2 worlds)')
    """
    _check_size(model)
    truth = None if formula is None else evaluate(model, as_formula(formula), actions)
    designated = set(model.designated_indices.tolist())
    ranks = {a: r for a in model.agents if (r := model.plausibility(a)) is not None}
    boxes = []
    for i in range(model.size):
        atoms = sorted(str(a) for a in model.true_atoms(i))
        rank = " ".join(f"{a}:{int(r[i])}" for a, r in ranks.items())
        boxes.append(Box(str(model.worlds[i]), tuple(_pack(atoms, 18) or ["∅"]), f"rank {rank}" if rank else "",
                         i in designated, None if truth is None else bool(truth[i])))
    return _picture("kripke", boxes, {a: model.knowledge(a) for a in model.agents}, next(iter(ranks), ""),
                    None if formula is None else str(as_formula(formula)))


def action_picture(action: ActionStructure) -> Picture:
    """What a picture of ``action`` shows: events with their pre- and postconditions, links, legend."""
    designated = set(action.designated_indices.tolist())
    ranks = {a: r for a in action.ranked if (r := action.plausibility(a)) is not None}
    boxes = []
    for i, event in enumerate(action.events):
        lines = _pack([str(action.precondition(i))], 22, "pre ")
        lines += _pack([f"{a} := {f}" for a, f in action.postcondition(i).items()], 22, "post ")
        rank = " ".join(f"{a}:{int(r[i])}" for a, r in ranks.items())
        boxes.append(Box(event, tuple(lines), f"rank {rank}" if rank else "", i in designated))
    relations = {agent: action.relation(agent) for agent in action.agents}
    if action.others is not None:
        relations["others"] = action.others
    return _picture("action", boxes, relations, next(iter(ranks), ""))


# -- DOT -----------------------------------------------------------------------------------------------------------
def _dot_escape(text: str) -> str:
    """Text for a DOT double-quoted string."""
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def picture_to_dot(picture: Picture) -> str:
    """The picture as Graphviz DOT text: rounded boxes, one colour per agent, the legend as the graph label."""
    lines = [f"digraph {picture.kind} {{", '  node [shape=box, style=rounded, fontname="Helvetica"];',
             '  edge [fontname="Helvetica", fontsize=10];']
    for i, box in enumerate(picture.boxes):
        extra = ', peripheries=2, penwidth=2' if box.designated else ""
        if box.fill != "white":
            extra += f', style="rounded,filled", fillcolor="{box.fill}"'
        lines.append(f'  w{i} [label="{_dot_escape(box.label)}"{extra}];')
    for agent in picture.agents:  # loops first, then the links, agent by agent
        attributes = f'label="{_dot_escape(agent.name)}", color="{agent.colour}", fontcolor="{agent.colour}"'
        lines += [f"  w{i} -> w{i} [{attributes}];" for i in agent.loops]
        for link in (link for link in picture.links if link.agent == agent.name):
            style = {"line": ", dir=none", "arrow": "", "both": ", dir=both"}[link.kind]
            lines.append(f"  w{link.source} -> w{link.target} [{attributes}{style}];")
    legend = "\n".join(picture.legend())
    lines.append(f'  label="{_dot_escape(legend)}"; labelloc=b; labeljust=l; fontname="Helvetica";')
    lines.append("}")
    return "\n".join(lines) + "\n"


def model_to_dot(model: KripkeStructure) -> str:
    """The model as Graphviz DOT text."""
    return picture_to_dot(model_picture(model))


# -- layout --------------------------------------------------------------------------------------------------------
_DPI = 120
_PAD = 0.07  # inches between a box's text and its border
_EDGE_GAP = 0.95  # inches of line at least between two linked boxes
_PAIR_GAP = 0.4  # inches at least between any two boxes (more when loops are drawn)
_LOOP = 0.30  # how far a loop reaches out of its box, inches
_MARGIN = 0.3
_MIN_WIDTH = 0.34  # inches of text width at least, so that a box is never a thin slab
_MAX_SPAN = 40.0  # inches: beyond this a layout may overlap rather than grow


def _components(size: int, edges: Iterable[tuple[int, int]]) -> tuple[list[list[int]], nx.Graph]:
    import networkx as nx

    graph = nx.Graph()
    graph.add_nodes_from(range(size))
    graph.add_edges_from(edges)
    return sorted((sorted(c) for c in nx.connected_components(graph)), key=lambda c: c[0]), graph


def _shape(nodes: list[int], graph: nx.Graph, seed: int) -> np.ndarray:
    """Unit-free positions of one connected component: a row for two, Kamada-Kawai (from a seeded
    spring layout) for more, turned so that its long axis is horizontal."""
    import networkx as nx

    if len(nodes) == 1:
        return np.zeros((1, 2))
    if len(nodes) == 2:
        return np.array([[0.0, 0.0], [1.0, 0.0]])
    sub = graph.subgraph(nodes)
    start = nx.spring_layout(sub, seed=seed)
    pos = nx.kamada_kawai_layout(sub, pos=start)
    xy = np.array([pos[n] for n in nodes], dtype=float)
    xy -= xy.mean(axis=0)
    _, _, axes = np.linalg.svd(xy, full_matrices=False)
    xy = xy @ axes.T
    for column in range(2):  # a sign convention, so that the turn is deterministic
        if xy[np.argmax(np.abs(xy[:, column])), column] < 0:
            xy[:, column] *= -1
    return xy


def _along(half: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """Distance from a box's centre to its border along each unit ``direction`` (rows)."""
    with np.errstate(divide="ignore"):
        tx = np.where(np.abs(direction[:, 0]) > 1e-12, half[:, 0] / np.abs(direction[:, 0]), np.inf)
        ty = np.where(np.abs(direction[:, 1]) > 1e-12, half[:, 1] / np.abs(direction[:, 1]), np.inf)
    return np.minimum(tx, ty)


def _scale(xy: np.ndarray, half: np.ndarray, edges: list[tuple[int, int]], pair_gap: float) -> np.ndarray:
    """Positions in inches: the unit-free ``xy`` scaled just enough that no two boxes (half sizes
    ``half``) come closer than ``pair_gap`` and linked boxes have ``_EDGE_GAP`` of line between them."""
    n = len(xy)
    if n == 1:
        return xy * 0.0
    i, j = np.triu_indices(n, 1)
    d = xy[j] - xy[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        need_x = (half[i, 0] + half[j, 0] + pair_gap) / np.abs(d[:, 0])
        need_y = (half[i, 1] + half[j, 1] + pair_gap) / np.abs(d[:, 1])
    need = np.nanmin(np.stack([need_x, need_y]), axis=0)
    scale = float(np.max(need[np.isfinite(need)], initial=1.0))
    if edges:
        s, t = np.array(edges).T
        v = xy[t] - xy[s]
        length = np.linalg.norm(v, axis=1)
        unit = v / np.maximum(length, 1e-12)[:, None]
        gap = (_EDGE_GAP + _along(half[s], unit) + _along(half[t], unit)) / np.maximum(length, 1e-12)
        scale = max(scale, float(gap.max()))
    span = np.ptp(xy, axis=0).max()
    if span * scale > _MAX_SPAN:
        scale = _MAX_SPAN / span
    return xy * scale


def _layout(half: np.ndarray, edges: list[tuple[int, int]], seed: int, pair_gap: float) -> np.ndarray:
    """Box centres in inches: each connected component laid out and scaled on its own, the
    components then placed in rows, left to right, in the order of their first box."""
    size = len(half)
    components, graph = _components(size, edges)
    placed = np.zeros((size, 2))
    pieces = []
    for nodes in components:
        local = {n: k for k, n in enumerate(nodes)}
        inner = [(local[s], local[t]) for s, t in edges if s in local and t in local]
        xy = _scale(_shape(nodes, graph, seed), half[nodes], inner, pair_gap)
        low, high = (xy - half[nodes]).min(axis=0), (xy + half[nodes]).max(axis=0)
        pieces.append((nodes, xy - low, high - low))
    gap = max(pair_gap, 0.55)
    widest = max(extent[0] for _, _, extent in pieces)
    area = sum((extent[0] + gap) * (extent[1] + gap) for _, _, extent in pieces)
    row_limit = max(widest, 4.0, 1.5 * float(np.sqrt(area)))  # rows of a roughly 3:2 picture
    rows: list[list[tuple[list[int], np.ndarray, np.ndarray]]] = [[]]
    width = 0.0
    for piece in pieces:
        if rows[-1] and width + piece[2][0] > row_limit:
            rows.append([])
            width = 0.0
        rows[-1].append(piece)
        width += piece[2][0] + gap
    top = 0.0
    for row in rows:  # rows grow downwards, each piece centred on its row's middle line
        height = max(extent[1] for _, _, extent in row)
        x = 0.0
        for nodes, xy, extent in row:
            placed[nodes] = xy + np.array([x, top - height / 2 - extent[1] / 2])
            x += extent[0] + gap
        top -= height + gap
    return placed


# -- drawing -------------------------------------------------------------------------------------------------------
_SIDES = {"top": (0.0, 1.0), "right": (1.0, 0.0), "left": (-1.0, 0.0), "bottom": (0.0, -1.0)}


def _loop_sides(picture: Picture, centres: np.ndarray) -> dict[tuple[str, int], tuple[float, float]]:
    """For each drawn loop (agent, box) the outward side of the box where it sits: the side with
    the fewest links leaving it and no other loop, if there is one."""
    away: dict[int, list[np.ndarray]] = {}
    for link in picture.links:
        v = centres[link.target] - centres[link.source]
        v = v / max(float(np.linalg.norm(v)), 1e-12)
        away.setdefault(link.source, []).append(v)
        away.setdefault(link.target, []).append(-v)
    chosen: dict[tuple[str, int], tuple[float, float]] = {}
    used: dict[int, list[str]] = {}
    for agent in picture.agents:
        for box in agent.loops:
            def cost(side: str, box: int = box) -> float:
                normal = np.array(_SIDES[side])
                crowd = sum(max(0.0, float(v @ normal)) ** 2 for v in away.get(box, []))
                return crowd + 10.0 * used.get(box, []).count(side)
            side = min(_SIDES, key=cost)
            used.setdefault(box, []).append(side)
            chosen[(agent.name, box)] = _SIDES[side]
    return chosen


def draw_picture(picture: Picture, *, seed: int = 0) -> Figure:
    """The picture as a matplotlib figure (not attached to pyplot), laid out from ``seed``.

    Coordinates are inches: the axes fill the figure and one data unit is one inch, so boxes and
    lines keep their sizes whatever the number of worlds. Artists carry ids (``box-K``, ``box-K-text``,
    ``link-AGENT-SOURCE-TARGET``, ``loop-AGENT-K``), kept as element ids in SVG.
    """
    from matplotlib.artist import Artist
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.lines import Line2D
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch, Patch
    from matplotlib.path import Path as MplPath

    fig = Figure(figsize=(4, 3), dpi=_DPI)
    renderer = FigureCanvasAgg(fig).get_renderer()
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_axis_off()

    # 1. the text of every box, measured in inches
    blocks: list[list[tuple[Text, float, float]]] = []
    half = np.zeros((len(picture.boxes), 2))
    for k, box in enumerate(picture.boxes):
        parts = [ax.text(0, 0, box.name, fontsize=9, fontweight="bold", ha="center", va="center", zorder=5)]
        if box.lines:
            parts.append(ax.text(0, 0, "\n".join(box.lines), fontsize=8, ha="center", va="center",
                                 multialignment="center", zorder=5, linespacing=1.15))
        if box.ranks:
            parts.append(ax.text(0, 0, box.ranks, fontsize=7, style="italic", color="#444444", ha="center",
                                 va="center", zorder=5))
        sizes = []
        for text in parts:
            extent = text.get_window_extent(renderer)
            sizes.append((text, extent.width / _DPI, extent.height / _DPI))
        blocks.append(sizes)
        width = max(_MIN_WIDTH, *(w for _, w, _ in sizes))
        height = sum(h for _, _, h in sizes) + 0.03 * (len(sizes) - 1)
        half[k] = (width / 2 + _PAD, height / 2 + _PAD)

    # 2. where the boxes go
    pairs = sorted({(min(link.source, link.target), max(link.source, link.target)) for link in picture.links})
    loops = any(agent.loops for agent in picture.agents)
    centres = _layout(half, pairs, seed, _PAIR_GAP + (2 * _LOOP if loops else 0.0))

    # 3. the boxes and their text
    patches = []
    for k, box in enumerate(picture.boxes):
        cx, cy = centres[k]
        inner_w, inner_h = 2 * (half[k] - _PAD)
        patch = FancyBboxPatch((cx - inner_w / 2, cy - inner_h / 2), inner_w, inner_h,
                               boxstyle=f"round,pad={_PAD},rounding_size={min(0.09, _PAD + inner_h / 2)}",
                               facecolor=box.fill, edgecolor="black",
                               linewidth=2.8 if box.designated else 1.2, zorder=4, gid=f"box-{k}")
        ax.add_patch(patch)
        patches.append(patch)
        y = cy + inner_h / 2
        for text, _, h in blocks[k]:
            text.set_position((cx, y - h / 2))
            text.set_gid(f"box-{k}-text")
            y -= h + 0.03

    # 4. links: one curve per agent between two boxes, curves of one pair bent apart
    colours = {agent.name: agent.colour for agent in picture.agents}
    by_pair: dict[tuple[int, int], list[Link]] = {}
    for link in picture.links:
        by_pair.setdefault((min(link.source, link.target), max(link.source, link.target)), []).append(link)
    extent_low = (centres - half).min(axis=0)
    extent_high = (centres + half).max(axis=0)
    for (lo, hi), found in by_pair.items():
        for k, link in enumerate(found):
            rad = 0.22 * (k - (len(found) - 1) / 2)
            style = {"line": "-", "both": "<|-|>"}.get(link.kind, "-|>" if link.source == lo else "<|-")
            colour = colours[link.agent]
            ax.add_patch(FancyArrowPatch(tuple(centres[lo]), tuple(centres[hi]), patchA=patches[lo],
                                         patchB=patches[hi], shrinkA=0.0, shrinkB=0.0,
                                         connectionstyle=f"arc3,rad={rad}", arrowstyle=style, mutation_scale=13,
                                         color=colour, linewidth=1.6, zorder=2,
                                         gid=f"link-{link.agent}-{link.source}-{link.target}"))
            a, b = centres[lo], centres[hi]
            d = b - a
            middle = (a + b) / 2 + 0.5 * rad * np.array([d[1], -d[0]])
            ax.text(middle[0], middle[1], link.agent, fontsize=7, color=colour, ha="center", va="center", zorder=3,
                    bbox={"boxstyle": "round,pad=0.12", "facecolor": "white", "edgecolor": "none", "alpha": 0.9})

    # 5. loops: a small ring leaving and entering one side of the box, with its agent's name
    for (agent_name, k), (nx_, ny_) in _loop_sides(picture, centres).items():
        normal, tangent = np.array([nx_, ny_]), np.array([-ny_, nx_])
        anchor = centres[k] + normal * (half[k] @ np.abs(normal))
        start, end = anchor - 0.07 * tangent, anchor + 0.07 * tangent
        path = MplPath([start, start + _LOOP * normal - 0.16 * tangent, end + _LOOP * normal + 0.16 * tangent, end],
                       [MplPath.MOVETO, MplPath.CURVE4, MplPath.CURVE4, MplPath.CURVE4])
        colour = colours[agent_name]
        ax.add_patch(FancyArrowPatch(path=path, arrowstyle="-|>", mutation_scale=9, color=colour, linewidth=1.4,
                                     zorder=3, gid=f"loop-{agent_name}-{k}"))
        label = anchor + normal * (_LOOP * 0.75 + 0.1) + tangent * 0.2
        ax.text(label[0], label[1], agent_name, fontsize=7, color=colour, ha="center", va="center", zorder=3)
        reach = anchor + normal * (_LOOP + 0.2)
        extent_low = np.minimum(extent_low, reach - 0.3 * np.abs(tangent))
        extent_high = np.maximum(extent_high, reach + 0.3 * np.abs(tangent))

    # 6. the legend, beside the drawing (below it when the drawing is wide)
    entries = picture.legend()
    handles: list[Artist] = [Line2D([], [], color=a.colour, linewidth=2, label=entries.pop(0))
                             for a in picture.agents]
    if picture.designated:
        handles.append(Patch(facecolor="white" if picture.formula is not None else _DESIGNATED_FILL,
                             edgecolor="black", linewidth=2.4, label=entries.pop(0)))
    if picture.formula is not None:
        handles.append(Patch(facecolor=_SHADED_FILL, edgecolor="black", linewidth=1.2, label=entries.pop(0)))
    handles += [Line2D([], [], linestyle="none", label=note) for note in entries]
    legend = ax.legend(handles=handles, fontsize=8, loc="upper left",
                       frameon=True, framealpha=1.0, edgecolor="#999999", handlelength=1.6)
    frame = legend.get_window_extent(renderer)
    legend_w, legend_h = frame.width / _DPI, frame.height / _DPI
    width, height = extent_high - extent_low
    below = width > 1.4 * height and width >= legend_w
    low = extent_low - _MARGIN
    if below:
        anchor_xy = (extent_low[0], extent_low[1] - 0.25)
        low[1] -= legend_h + 0.25
        high = extent_high + _MARGIN
        high[0] = max(high[0], extent_low[0] + legend_w + _MARGIN)
    else:
        top = max(extent_high[1], (extent_low[1] + extent_high[1] + legend_h) / 2)  # centred beside it
        anchor_xy = (extent_high[0] + 0.4, top)
        high = np.array([extent_high[0] + 0.4 + legend_w, max(extent_high[1], top)]) + _MARGIN
        low[1] = min(low[1], top - legend_h - _MARGIN)
    legend.set_bbox_to_anchor(anchor_xy, transform=ax.transData)
    fig.set_size_inches(*(high - low))
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    return fig


def _save(picture: Picture, path: Path, seed: int) -> Path:
    return write_picture(path, lambda: picture_to_dot(picture), lambda: draw_picture(picture, seed=seed),
                         f"epiplan-{seed}")


def render_model(model: KripkeStructure, path: str | Path, *, seed: int = 0,
                 formula: Formula | str | None = None, actions: Mapping[str, ActionStructure] | None = None) -> Path:
    """Draw the model to ``path`` (``.png``, ``.svg`` or ``.dot``), the worlds where ``formula`` holds
    shaded; the layout is seeded."""
    return _save(model_picture(model, formula, actions), Path(path), seed)


def render_action(action: ActionStructure, path: str | Path, *, seed: int = 0) -> Path:
    """Draw an action model (events with their pre- and postconditions, relations, designated events)
    to ``path`` (``.png``, ``.svg`` or ``.dot``), like :func:`render_model`."""
    return _save(action_picture(action), Path(path), seed)

