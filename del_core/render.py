"""Pictures of Kripke models in the style of Hintikka's World: PNG/SVG through matplotlib, or DOT text.

Worlds are labelled with their true atoms (wrapped, the node sized to its label) and the agents'
plausibility ranks, each agent has its own edge colour, S5 relations are drawn as undirected links
without loops, other relations as arrows with their loops as rings above the node, and designated
worlds have a thick border (shown in the legend). No window is ever opened (the Agg backend).
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np

from del_core.actions import ActionModel
from del_core.errors import ModelError
from del_core.models import KripkeModel
from del_core.relations import Relation

__all__ = ["render_model", "render_action", "model_to_dot", "MAX_RENDERED_WORLDS"]

MAX_RENDERED_WORLDS = 300
_PALETTE = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22"]


def _label(model: KripkeModel, i: int, width: int = 16) -> str:
    """World name, its true atoms wrapped to ``width`` characters, and the agents' ranks if any."""
    atoms = sorted(str(a) for a in model.true_atoms(i))
    lines = [str(model.worlds[i]), *(textwrap.wrap(", ".join(atoms), width, break_on_hyphens=False) or ["∅"])]
    ranks = [f"{a}:{int(r[i])}" for a in model.agents if (r := model.plausibility(a)) is not None]
    if ranks:
        lines.append("rank " + " ".join(ranks))
    return "\n".join(lines)


def _links(model: KripkeModel, agent: str) -> tuple[list[tuple[int, int]], bool]:
    """The pairs to draw for an agent and whether they are undirected (S5)."""
    return _relation_links(model.knowledge(agent))


def _relation_links(relation: Relation) -> tuple[list[tuple[int, int]], bool]:
    src, dst = relation.pairs()
    s5 = relation.frame_properties().logic == "S5"
    if s5:
        keep = src < dst
        return list(zip(src[keep].tolist(), dst[keep].tolist(), strict=True)), True
    return list(zip(src.tolist(), dst.tolist(), strict=True)), False


def _check_size(model: KripkeModel) -> None:
    if model.size > MAX_RENDERED_WORLDS:
        raise ModelError(f"the model has {model.size} worlds; pictures are limited to {MAX_RENDERED_WORLDS} "
                         "(draw a generated or restricted submodel)")


def _dot_escape(text: str) -> str:
    """Text for a DOT double-quoted string."""
    return text.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n")


def model_to_dot(model: KripkeModel) -> str:
    """The model as Graphviz DOT text."""
    _check_size(model)
    labels = [_label(model, i) for i in range(model.size)]
    links = {agent: _links(model, agent) for agent in model.agents}
    return _dot("kripke", labels, links, set(model.designated_indices.tolist()))


def _dot(name: str, labels: list[str], links: dict[str, tuple[list[tuple[int, int]], bool]],
         designated: set[int]) -> str:
    lines = [f"digraph {name} {{", '  node [shape=ellipse, fontname="Helvetica"];']
    for i, text in enumerate(labels):
        shape = ", peripheries=2" if i in designated else ""
        lines.append(f'  w{i} [label="{_dot_escape(text)}"{shape}];')
    for k, (agent, (pairs, undirected)) in enumerate(links.items()):
        colour = _PALETTE[k % len(_PALETTE)]
        style = ", dir=none" if undirected else ""
        attributes = f'label="{_dot_escape(agent)}", color="{colour}", fontcolor="{colour}"{style}'
        lines += [f"  w{s} -> w{d} [{attributes}];" for s, d in pairs]
    lines.append("}")
    return "\n".join(lines) + "\n"


def _action_labels(action: ActionModel, width: int = 18) -> list[str]:
    labels = []
    for e in action.events:
        lines = [e, *textwrap.wrap(f"pre {action.precondition(e)}", width, break_on_hyphens=False)]
        post = ", ".join(f"{a} := {f}" for a, f in action.postcondition(e).items())
        lines += textwrap.wrap(f"post {post}", width, break_on_hyphens=False) if post else []
        labels.append("\n".join(lines))
    return labels


def _action_links(action: ActionModel) -> dict[str, tuple[list[tuple[int, int]], bool]]:
    links = {agent: _relation_links(action.relation(agent)) for agent in action.agents}
    if action.others is not None:
        links["others"] = _relation_links(action.others)
    return links


def render_action(action: ActionModel, path: str | Path, *, seed: int = 0) -> Path:
    """Draw an action model (events with their pre- and postconditions, relations, designated events)
    to ``path`` (``.png``, ``.svg`` or ``.dot``), like :func:`render_model`."""
    path = Path(path)
    labels, links = _action_labels(action), _action_links(action)
    designated = set(action.designated_indices.tolist())
    if path.suffix.lower() == ".dot":
        path.write_text(_dot("action", labels, links, designated), encoding="utf-8")
        return path
    return _draw(path, labels, links, designated, seed)


def render_model(model: KripkeModel, path: str | Path, *, seed: int = 0) -> Path:
    """Draw the model to ``path`` (``.png``, ``.svg`` or ``.dot``); the layout is seeded."""
    path = Path(path)
    if path.suffix.lower() == ".dot":
        path.write_text(model_to_dot(model), encoding="utf-8")
        return path
    _check_size(model)
    labels = [_label(model, i) for i in range(model.size)]
    links = {agent: _links(model, agent) for agent in model.agents}
    return _draw(path, labels, links, set(model.designated_indices.tolist()), seed)


def _draw(path: Path, label_list: list[str], links: dict[str, tuple[list[tuple[int, int]], bool]],
          designated: set[int], seed: int) -> Path:
    suffix = path.suffix.lower()
    if suffix not in (".png", ".svg"):
        raise ModelError(f"cannot render to {suffix or 'a file without suffix'!r}: use .png, .svg or .dot")
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import networkx as nx
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle

    size = len(label_list)
    graph = nx.MultiDiGraph()
    graph.add_nodes_from(range(size))
    layout_graph = nx.Graph()
    layout_graph.add_nodes_from(range(size))
    for pairs, _ in links.values():
        layout_graph.add_edges_from((s, d) for s, d in pairs if s != d)
    pos = nx.spring_layout(layout_graph, seed=seed) if size > 1 else {0: np.zeros(2)}
    width = max(4.0, min(16.0, 2.0 + 1.2 * np.sqrt(size) * 2))
    fig, ax = plt.subplots(figsize=(width, width * 0.75))
    handles = []
    labels = dict(enumerate(label_list))
    longest = max((max(len(line) for line in text.split("\n")) for text in labels.values()), default=4)
    rows = max((text.count("\n") + 1 for text in labels.values()), default=1)
    radius_pt = 0.5 * max(5.0 * longest, 11.0 * rows) + 8.0  # the label (8 pt font) inside the node
    node_size = (2 * radius_pt) ** 2
    loops: dict[str, tuple[str, list[int]]] = {}
    for k, (agent, (pairs, undirected)) in enumerate(links.items()):
        colour = _PALETTE[k % len(_PALETTE)]
        rad = 0.08 * (k - (len(links) - 1) / 2)
        nx.draw_networkx_edges(graph, pos, edgelist=[(a, b) for a, b in pairs if a != b], ax=ax, edge_color=colour,
                               width=1.6, arrows=not undirected or None, arrowstyle="-" if undirected else "-|>",
                               connectionstyle=f"arc3,rad={rad}", node_size=node_size)
        loops[agent] = (colour, [a for a, b in pairs if a == b])
        handles.append(Line2D([0], [0], color=colour, lw=2, label=agent))
    plain = [i for i in range(size) if i not in designated]
    nx.draw_networkx_nodes(graph, pos, nodelist=plain, ax=ax, node_color="white", edgecolors="black",
                           node_size=node_size)
    nx.draw_networkx_nodes(graph, pos, nodelist=sorted(designated), ax=ax, node_color="#fff3c4",
                           edgecolors="black", linewidths=3.0, node_size=node_size)
    nx.draw_networkx_labels(graph, pos, labels=labels, ax=ax, font_size=8)
    ax.margins(0.15)
    ax.autoscale_view()
    per_pixel = abs(ax.transData.inverted().transform((0, 1))[1] - ax.transData.inverted().transform((0, 0))[1])
    radius = np.sqrt(node_size) / 2 * 120 / 72 * per_pixel  # the node's radius in data units (dpi 120)
    for k, (colour, worlds) in enumerate(loops.values()):  # a ring on top of the node, one per agent
        ring = (6 + 3 * k) * 120 / 72 * per_pixel
        for w in worlds:
            centre = np.asarray(pos[w]) + np.array([0.0, radius + ring * 0.6])
            ax.add_patch(Circle(centre, ring, fill=False, edgecolor=colour, linewidth=1.6, zorder=5))
    handles.append(Line2D([0], [0], marker="o", color="white", markeredgecolor="black", markerfacecolor="#fff3c4",
                          markeredgewidth=3.0, markersize=10, label="designated"))
    ax.legend(handles=handles, title="agents", loc="best", fontsize=8)
    ax.set_axis_off()
    fig.tight_layout()
    fig.savefig(path, dpi=120, metadata={"Software": None} if suffix == ".png" else {"Date": None})
    plt.close(fig)
    return path
