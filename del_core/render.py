"""Pictures of Kripke models in the style of Hintikka's World: PNG/SVG through matplotlib, or DOT text.

Worlds are labelled with their true atoms, each agent has its own edge colour, S5 relations are drawn
as undirected links without loops, other relations as arrows (loops included), and designated worlds
have a double border. No window is ever opened (the Agg backend).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from del_core.errors import ModelError
from del_core.models import KripkeModel

__all__ = ["render_model", "model_to_dot", "MAX_RENDERED_WORLDS"]

MAX_RENDERED_WORLDS = 300
_PALETTE = ["#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf", "#bcbd22"]


def _label(model: KripkeModel, i: int) -> str:
    atoms = sorted(str(a) for a in model.true_atoms(i))
    return f"{model.worlds[i]}\n" + (", ".join(atoms) if atoms else "∅")


def _links(model: KripkeModel, agent: str) -> tuple[list[tuple[int, int]], bool]:
    """The pairs to draw for an agent and whether they are undirected (S5)."""
    relation = model.knowledge(agent)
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
    designated = set(model.designated_indices.tolist())
    lines = ["digraph kripke {", '  node [shape=ellipse, fontname="Helvetica"];']
    for i in range(model.size):
        label = _dot_escape(_label(model, i))
        shape = ", peripheries=2" if i in designated else ""
        lines.append(f'  w{i} [label="{label}"{shape}];')
    for k, agent in enumerate(model.agents):
        pairs, undirected = _links(model, agent)
        colour = _PALETTE[k % len(_PALETTE)]
        style = ", dir=none" if undirected else ""
        name = _dot_escape(agent)
        for s, d in pairs:
            lines.append(f'  w{s} -> w{d} [label="{name}", color="{colour}", fontcolor="{colour}"{style}];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def render_model(model: KripkeModel, path: str | Path, *, seed: int = 0) -> Path:
    """Draw the model to ``path`` (``.png``, ``.svg`` or ``.dot``); the layout is seeded."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".dot":
        path.write_text(model_to_dot(model), encoding="utf-8")
        return path
    if suffix not in (".png", ".svg"):
        raise ModelError(f"cannot render to {suffix or 'a file without suffix'!r}: use .png, .svg or .dot")
    _check_size(model)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import networkx as nx
    from matplotlib.lines import Line2D

    graph = nx.MultiDiGraph()
    graph.add_nodes_from(range(model.size))
    links = {agent: _links(model, agent) for agent in model.agents}
    layout_graph = nx.Graph()
    layout_graph.add_nodes_from(range(model.size))
    for pairs, _ in links.values():
        layout_graph.add_edges_from((s, d) for s, d in pairs if s != d)
    pos = nx.spring_layout(layout_graph, seed=seed) if model.size > 1 else {0: np.zeros(2)}
    width = max(4.0, min(16.0, 2.0 + 1.2 * np.sqrt(model.size) * 2))
    fig, ax = plt.subplots(figsize=(width, width * 0.75))
    designated = set(model.designated_indices.tolist())
    handles = []
    for k, agent in enumerate(model.agents):
        pairs, undirected = links[agent]
        colour = _PALETTE[k % len(_PALETTE)]
        rad = 0.08 * (k - (len(model.agents) - 1) / 2)
        nx.draw_networkx_edges(graph, pos, edgelist=pairs, ax=ax, edge_color=colour, width=1.6,
                               arrows=not undirected or None, arrowstyle="-" if undirected else "-|>",
                               connectionstyle=f"arc3,rad={rad}", node_size=1800)
        handles.append(Line2D([0], [0], color=colour, lw=2, label=agent))
    plain = [i for i in range(model.size) if i not in designated]
    nx.draw_networkx_nodes(graph, pos, nodelist=plain, ax=ax, node_color="white", edgecolors="black",
                           node_size=1800)
    nx.draw_networkx_nodes(graph, pos, nodelist=sorted(designated), ax=ax, node_color="#fff3c4",
                           edgecolors="black", linewidths=3.0, node_size=1800)
    nx.draw_networkx_labels(graph, pos, labels={i: _label(model, i) for i in range(model.size)}, ax=ax,
                            font_size=8)
    ax.legend(handles=handles, title="agents", loc="best", fontsize=8)
    ax.set_axis_off()
    ax.margins(0.15)
    fig.tight_layout()
    fig.savefig(path, dpi=120, metadata={"Software": None} if suffix == ".png" else {"Date": None})
    plt.close(fig)
    return path
