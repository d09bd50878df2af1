"""Pictures of reduced ordered binary decision diagrams: PNG/SVG through matplotlib, or DOT text.

A :class:`Diagram` is plain data (decision nodes, the two terminals, named roots, the variable order
with who observes each variable), built by :func:`del_core.symbolic.diagram.bdd_diagram` from a
knowledge structure's BDDs. It is drawn as logicians draw BDDs: one row per variable, top to bottom
in the variable order, a circle per decision node with its atom, a dashed line to the child where the
atom is false and a solid one to the child where it is true, the terminals ``0`` and ``1`` as squares
at the bottom, each root named by a label above its node. A ruler on the left names each row's atom
and the agents that observe it. No window is ever opened and no global matplotlib state is changed.

>>> d = Diagram(nodes=(Decision("p", 0, -1, -2),), roots=(("law", 0),), levels=(("p", ("a",)),))
>>> print(diagram_to_dot(d).splitlines()[3])
  n0 [label="p", shape=circle];
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from del_core.errors import ModelError
from del_core.io.atomic import atomic_path, atomic_write_text

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.backends.backend_agg import RendererAgg
    from matplotlib.figure import Figure
    from matplotlib.text import Text

__all__ = ["Decision", "Diagram", "FALSE", "TRUE", "diagram_to_dot", "draw_diagram", "render_diagram",
           "diagram_svg", "write_picture"]

FALSE = -1  # the index of the terminal 0 in Decision.low / Decision.high and in Diagram.roots
TRUE = -2  # ... and of the terminal 1


@dataclass(frozen=True, slots=True)
class Decision:
    """A decision node: it tests ``atom`` (at ``level`` of the order) and goes to ``low`` where the atom
    is false, ``high`` where it is true (indices into :attr:`Diagram.nodes`, or :data:`FALSE`/:data:`TRUE`)."""

    atom: str
    level: int
    low: int
    high: int


@dataclass(frozen=True, slots=True)
class Diagram:
    """Decision nodes, the named roots (``(name, node index or FALSE/TRUE)``), and for each level of the
    variable order its atom and the agents that observe it; ``notes`` are shown under the picture.
    ``observers`` is false where agents observe no atoms (a belief structure's relations): the ruler
    then names the atoms alone."""

    nodes: tuple[Decision, ...]
    roots: tuple[tuple[str, int], ...]
    levels: tuple[tuple[str, tuple[str, ...]], ...]
    notes: tuple[str, ...] = ()
    observers: bool = True

    def __len__(self) -> int:
        """The number of decision nodes (the terminals not counted)."""
        return len(self.nodes)

    def ruler(self) -> list[str]:
        """One line per level: the atom and who observes it (``m1  (seen by c2, c3)``)."""
        if not self.observers:
            return [atom for atom, _ in self.levels]
        return [f"{atom}  (seen by {', '.join(agents)})" if agents else f"{atom}  (seen by nobody)"
                for atom, agents in self.levels]


# -- DOT -----------------------------------------------------------------------------------------------------------
def _name(index: int) -> str:
    return {FALSE: "f0", TRUE: "f1"}.get(index, f"n{index}")


def _escape(text: str) -> str:
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def diagram_to_dot(diagram: Diagram) -> str:
    """The diagram as Graphviz DOT text: a rank per level, dashed low and solid high edges."""
    lines = ["digraph bdd {", '  node [fontname="Helvetica"];', '  edge [arrowsize=0.6];']
    lines += [f'  {_name(k)} [label="{_escape(n.atom)}", shape=circle];' for k, n in enumerate(diagram.nodes)]
    used = _reached(diagram)
    lines += [f'  {_name(t)} [label="{label}", shape=box];' for t, label in ((FALSE, "0"), (TRUE, "1")) if t in used]
    for k, (name, _) in enumerate(diagram.roots):
        lines.append(f'  r{k} [label="{_escape(name)}", shape=plaintext];')
    for level in sorted({n.level for n in diagram.nodes}):
        same = " ".join(_name(k) for k, n in enumerate(diagram.nodes) if n.level == level)
        lines.append(f"  {{rank=same; {same}}}")
    for k, node in enumerate(diagram.nodes):
        lines.append(f"  {_name(k)} -> {_name(node.low)} [style=dashed];")
        lines.append(f"  {_name(k)} -> {_name(node.high)};")
    lines += [f"  r{k} -> {_name(root)};" for k, (_, root) in enumerate(diagram.roots)]
    label = "\n".join([*diagram.ruler(), *diagram.notes])
    lines.append(f'  label="{_escape(label)}"; labelloc=b; labeljust=l; fontname="Helvetica";')
    lines.append("}")
    return "\n".join(lines) + "\n"


def _reached(diagram: Diagram) -> set[int]:
    """Every node index a root reaches, the terminals included."""
    seen: set[int] = set()
    stack = [root for _, root in diagram.roots]
    while stack:
        k = stack.pop()
        if k in seen:
            continue
        seen.add(k)
        if k >= 0:
            stack += [diagram.nodes[k].low, diagram.nodes[k].high]
    return seen


# -- layout and drawing --------------------------------------------------------------------------------------------
_ROW = 0.75  # inches between two rows
_COLUMN = 0.7  # inches between two nodes of a row
_RADIUS = 0.2
_DPI = 120


def _positions(diagram: Diagram) -> tuple[dict[int, tuple[float, float]], list[int]]:
    """Node centres in inches and the rows' levels: one row per level that has a node, the terminals
    one row below (0 left of 1); in each row the nodes in the order of the mean position of their parents."""
    rows = sorted({n.level for n in diagram.nodes})
    row_of = {level: r for r, level in enumerate(rows)}
    members: list[list[int]] = [[] for _ in rows]
    for k, node in enumerate(diagram.nodes):
        members[row_of[node.level]].append(k)
    used = {child for node in diagram.nodes for child in (node.low, node.high)}
    terminals = [t for t in (FALSE, TRUE) if t in used]
    x: dict[int, float] = {}
    root_order = {root: k for k, (_, root) in enumerate(diagram.roots)}
    parents: dict[int, list[int]] = {}
    for k, node in enumerate(diagram.nodes):
        parents.setdefault(node.low, []).append(k)
        parents.setdefault(node.high, []).append(k)

    def place(row: list[int]) -> None:
        def key(k: int) -> tuple[float, int]:
            above = [x[p] for p in parents.get(k, []) if p in x]
            return (sum(above) / len(above) if above else float(root_order.get(k, 0)), k)
        for i, k in enumerate(sorted(row, key=key)):
            x[k] = (i - (len(row) - 1) / 2) * _COLUMN

    for row in members:
        place(row)
    for i, t in enumerate(terminals):  # 0 on the left, 1 on the right
        x[t] = (i - (len(terminals) - 1) / 2) * _COLUMN
    xy = {k: (x[k], -r * _ROW) for r, row in enumerate([*members, terminals]) for k in row}
    return xy, rows


def draw_diagram(diagram: Diagram) -> Figure:
    """The diagram as a matplotlib figure (not attached to pyplot); one data unit is one inch.

    Artists carry ids (``node-K``, ``terminal-0``, ``terminal-1``, ``root-K``), kept in SVG.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure
    from matplotlib.patches import Circle, FancyArrowPatch

    xy, rows = _positions(diagram)
    fig = Figure(figsize=(4, 3), dpi=_DPI)
    renderer = FigureCanvasAgg(fig).get_renderer()
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.set_axis_off()
    for k, node in enumerate(diagram.nodes):
        ax.add_patch(Circle(xy[k], _RADIUS, facecolor="white", edgecolor="black", linewidth=1.2, zorder=3,
                            gid=f"node-{k}"))
        ax.text(*xy[k], node.atom, fontsize=8 if len(node.atom) < 4 else 6, ha="center", va="center", zorder=4)
    for t in (FALSE, TRUE):
        if t in xy:
            _terminal(ax, xy[t], t)
    shrink = _RADIUS * 72  # points
    for k, node in enumerate(diagram.nodes):
        for child, style in ((node.low, "--"), (node.high, "-")):  # (reduced: low and high differ)
            ax.add_patch(FancyArrowPatch(xy[k], xy[child], arrowstyle="-|>", mutation_scale=9, linestyle=style,
                                         linewidth=1.1, color="black", shrinkA=shrink, shrinkB=shrink, zorder=2))
    xs, ys = [x for x, _ in xy.values()] or [0.0], [y for _, y in xy.values()] or [0.0]
    constant = any(root < 0 for _, root in diagram.roots)  # a constant root gets a terminal of its own
    top = max(ys) + (1.2 if constant and xy else 0.6)
    # the roots' names in a row above the diagram, in order, each with an arrow to its node
    labels = [ax.text(0, top, name, fontsize=8, ha="left", va="bottom", color="#1f77b4", gid=f"root-{k}")
              for k, (name, _) in enumerate(diagram.roots)]
    widths = [_inches(label, renderer)[0] for label in labels]
    x0 = labels_left = (min(xs) + max(xs)) / 2 - (sum(widths) + 0.3 * (len(widths) - 1)) / 2
    for label, width, (_, root) in zip(labels, widths, diagram.roots, strict=True):
        label.set_x(x0)
        target = xy[root] if root >= 0 else (x0 + width / 2, top - 0.6)
        if root < 0:
            _terminal(ax, target, root)
        ax.add_patch(FancyArrowPatch((x0 + width / 2, top - 0.02), (target[0], target[1] + _RADIUS),
                                     arrowstyle="-|>", mutation_scale=9, color="#1f77b4", linewidth=1.0, zorder=5))
        x0 += width + 0.3
    label_right = max(max(xs), x0 - 0.3)
    ruler_x = min(xs) - _RADIUS - 0.3
    ruler_w = 0.0
    ruler = diagram.ruler()
    for r, level in enumerate(rows):
        text = ax.text(ruler_x, -r * _ROW, ruler[level], fontsize=7, ha="right", va="center", color="#444444")
        ruler_w = max(ruler_w, _inches(text, renderer)[0])
    left = min(ruler_x - ruler_w if rows else min(xs) - _RADIUS, labels_left)
    untested = [diagram.levels[level][0] for level in range(len(diagram.levels)) if level not in rows]
    footer = ["dashed: the atom is false, solid: it is true",
              *([f"tested by no node: {', '.join(untested)}"] if untested else []), *diagram.notes]
    bottom = min(ys) - _RADIUS - 0.3
    text = ax.text(left, bottom, "\n".join(footer), fontsize=7, ha="left", va="top", color="#444444")
    footer_w, footer_h = _inches(text, renderer)
    low = (left - _MARGIN, bottom - footer_h - _MARGIN)
    high = (max(label_right, max(xs) + _RADIUS, left + footer_w) + _MARGIN, top + 0.25 + _MARGIN)
    fig.set_size_inches(high[0] - low[0], high[1] - low[1])
    ax.set_xlim(low[0], high[0])
    ax.set_ylim(low[1], high[1])
    return fig


_MARGIN = 0.2


def _terminal(ax: Axes, centre: tuple[float, float], terminal: int) -> None:
    """A terminal square, ``0`` or ``1``, at ``centre``."""
    from matplotlib.patches import Rectangle

    label = "1" if terminal == TRUE else "0"
    ax.add_patch(Rectangle((centre[0] - _RADIUS, centre[1] - _RADIUS), 2 * _RADIUS, 2 * _RADIUS,
                           facecolor="#eeeeee", edgecolor="black", linewidth=1.2, zorder=3, gid=f"terminal-{label}"))
    ax.text(*centre, label, fontsize=9, fontweight="bold", ha="center", va="center", zorder=4)


def _inches(text: Text, renderer: RendererAgg) -> tuple[float, float]:
    """A text's width and height in inches."""
    extent = text.get_window_extent(renderer)
    return extent.width / _DPI, extent.height / _DPI


def diagram_svg(diagram: Diagram) -> str:
    """The picture as SVG text (for Jupyter's ``_repr_svg_``)."""
    import io

    import matplotlib

    out = io.StringIO()
    with matplotlib.rc_context({"svg.hashsalt": "epiplan-bdd"}):
        draw_diagram(diagram).savefig(out, format="svg", dpi=_DPI, metadata={"Date": None})
    return out.getvalue()


def render_diagram(diagram: Diagram, path: str | Path) -> Path:
    """Draw the diagram to ``path``: ``.png``, ``.svg`` (matplotlib) or ``.dot`` (Graphviz text)."""
    return write_picture(Path(path), lambda: diagram_to_dot(diagram), lambda: draw_diagram(diagram), "epiplan-bdd")


def write_picture(path: Path, dot: Callable[[], str], draw: Callable[[], Figure], salt: str) -> Path:
    """Write a picture whole: ``.dot`` as the text ``dot()`` gives, ``.png``/``.svg`` as the figure ``draw()``
    gives (byte-stable: SVG ids salted with ``salt``, no dates or software stamps)."""
    suffix = path.suffix.lower()
    if suffix == ".dot":
        atomic_write_text(path, dot())
        return path
    if suffix not in (".png", ".svg"):
        raise ModelError(f"cannot render to {suffix or 'a file without suffix'!r}: use .png, .svg or .dot")
    import matplotlib

    fig = draw()
    with matplotlib.rc_context({"svg.hashsalt": salt}), atomic_path(path) as temporary:
        fig.savefig(temporary, dpi=_DPI, metadata={"Software": None} if suffix == ".png" else {"Date": None})
    return path
