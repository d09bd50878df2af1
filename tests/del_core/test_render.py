"""Pictures of models and action models: what they show (the drawing spec, the DOT text) and how
(the matplotlib figure's artists: boxes that hold their text, lines that end at the box borders,
a legend that names the agents, the designated worlds and the S5 convention)."""

import re

import numpy as np
import pytest
from hypothesis import given, settings
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from del_core.examples import muddy_children
from del_core.explicit.actions import private_announcement, private_assignment
from del_core.explicit.models import ModelBuilder
from del_core.io.files import load_action, load_model
from del_core.io.render import (
    S5_NOTE,
    action_picture,
    draw_picture,
    model_picture,
    model_to_dot,
    picture_to_dot,
    render_action,
    render_model,
)
from tests.strategies import BASIC_MODEL, action_models, kripke_models

PEEK = BASIC_MODEL.parents[1] / "puzzles" / "peek.toml"
BRIDGE = BASIC_MODEL.parent / "bridge.toml"
TOLERANCE = 6.0  # pixels at 120 dpi: a border's half width, the arrow's shrink and a rounded corner


def _s5_model():
    return (ModelBuilder(["a", "b"]).world("w1", "p").world("w2").world("w3", "q")
            .partition("a", [["w1", "w2"], ["w3"]]).partition("b", [["w1"], ["w2", "w3"]]).designate("w1").build())


def _k_model():
    """No agent is S5: a's relation is one-way with loops, b's has a pair both ways but is not symmetric."""
    return (ModelBuilder(["a", "b"]).world("u", "p").world("v").world("x")
            .edges("a", [("u", "v"), ("u", "u"), ("v", "v")])
            .edges("b", [("u", "v"), ("v", "u"), ("v", "x"), ("x", "x")]).designate("u").build())


def _dot_edges(text):
    """(source, target, attributes) for every edge line of a DOT text."""
    return [(int(s), int(t), rest) for s, t, rest in re.findall(r"^\s*w(\d+) -> w(\d+) \[(.*)\];$", text, re.M)]


def _drawn_pairs(picture, agent):
    """The relation read back from the picture: links, loops, and every loop for an S5 agent."""
    style = next(a for a in picture.agents if a.name == agent)
    pairs = {(i, i) for i in (range(len(picture.boxes)) if not style.loops_drawn else style.loops)}
    for link in picture.links:
        if link.agent == agent:
            pairs.add((link.source, link.target))
            if link.kind != "arrow":
                pairs.add((link.target, link.source))
    return pairs


def _pairs(relation):
    src, dst = relation.pairs()
    return set(zip(src.tolist(), dst.tolist(), strict=True))


# -- what is drawn -------------------------------------------------------------------------------------------------
@settings(max_examples=60)
@given(kripke_models(max_worlds=5))
def test_a_picture_shows_every_relation_exactly(model):
    picture = model_picture(model)
    for agent in model.agents:
        relation = model.knowledge(agent)
        assert _drawn_pairs(picture, agent) == _pairs(relation) | (
            {(i, i) for i in range(model.size)} if relation.frame_properties().logic == "S5" else set())
        if relation.frame_properties().logic == "S5":
            assert all(link.kind == "line" for link in picture.links if link.agent == agent)
    assert all(link.source != link.target for link in picture.links)
    assert len({(min(k.source, k.target), max(k.source, k.target), k.agent) for k in picture.links}) == \
        len(picture.links)  # one line per pair and agent
    s5 = any(model.knowledge(a).frame_properties().logic == "S5" for a in model.agents)
    assert (S5_NOTE in picture.legend()) == s5


@settings(max_examples=40)
@given(kripke_models(max_worlds=5))
def test_the_dot_text_has_the_same_edges_as_the_picture(model):
    picture = model_picture(model)
    text = picture_to_dot(picture)
    edges = _dot_edges(text)
    loops = sum(len(a.loops) for a in picture.agents)
    assert len(edges) == len(picture.links) + loops
    assert sum(1 for s, t, _ in edges if s == t) == loops
    for agent in picture.agents:
        if not agent.loops_drawn:
            assert not [1 for s, t, attr in edges if s == t and f'label="{agent.name}"' in attr]


@settings(max_examples=30)
@given(action_models())
def test_an_action_picture_shows_its_events_and_relations(action):
    picture = action_picture(action)
    assert [b.name for b in picture.boxes] == list(action.events)
    assert all(b.lines[0].startswith("pre ") for b in picture.boxes)
    assert {b.name for b in picture.boxes if b.designated} == set(action.designated)
    for agent in picture.agents:
        relation = action.others if agent.name == "others" else action.relation(agent.name)
        assert relation is not None
        extra = {(i, i) for i in range(len(action.events))} if not agent.loops_drawn else set()
        assert _drawn_pairs(picture, agent.name) == _pairs(relation) | extra


def test_dot_draws_rounded_boxes_and_s5_without_loops():
    s5, k = model_to_dot(_s5_model()), model_to_dot(_k_model())
    for text in (s5, k):
        assert "shape=box" in text and "style=rounded" in text and "shape=ellipse" not in text
    assert not [1 for s, t, _ in _dot_edges(s5) if s == t]
    assert all("dir=none" in attr for _, _, attr in _dot_edges(s5))
    assert S5_NOTE in s5 and S5_NOTE not in k
    edges = _dot_edges(k)
    assert {(s, t) for s, t, _ in edges if s == t} == {(0, 0), (1, 1), (2, 2)}
    assert [(s, t) for s, t, attr in edges if "dir=both" in attr] == [(0, 1)]  # b: u<->v, drawn once
    assert (1, 2, 'label="b", color="#1f77b4", fontcolor="#1f77b4"') in edges  # b: v->x, an arrow
    assert "designated worlds: u" in k


def test_the_schema_example_as_dot():
    text = model_to_dot(load_model(BASIC_MODEL))
    assert 'w0 [label="w1\\np,\\nstatus(ugv1, exploring)\\nrank a:0", peripheries=2' in text
    assert {(s, t) for s, t, attr in _dot_edges(text) if 'label="b"' in attr} == {(0, 1), (0, 0), (1, 1), (2, 2)}
    assert [(s, t) for s, t, attr in _dot_edges(text) if 'label="a"' in attr] == [(0, 1)]


def test_action_boxes_list_pre_and_postconditions():
    picture = action_picture(private_assignment({"p": "~p"}, ["a"]))
    assert picture.boxes[0].lines == ("pre true", "post p := ~p")
    long = action_picture(private_announcement("K[a] p & K[b] q & ~C[a,b] (p | q | r)", ["a"]))
    assert len(long.boxes[0].lines) > 1 and all(len(line) <= 30 for line in long.boxes[0].lines)


# -- how it is drawn -----------------------------------------------------------------------------------------------
def _artists(fig):
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    ax = fig.axes[0]
    boxes = {p.get_gid(): p.get_window_extent(renderer) for p in ax.patches if isinstance(p, FancyBboxPatch)}
    texts = [(t.get_gid(), t.get_window_extent(renderer)) for t in ax.texts if (t.get_gid() or "").endswith("-text")]
    arrows = [p for p in ax.patches if isinstance(p, FancyArrowPatch)]
    return ax, renderer, boxes, texts, arrows


def _depth(points, box):
    """How deep each point lies inside ``box`` (negative: outside), and its distance to the box."""
    inside = np.minimum.reduce([points[:, 0] - box.x0, box.x1 - points[:, 0], points[:, 1] - box.y0,
                                box.y1 - points[:, 1]])
    dx = np.maximum.reduce([box.x0 - points[:, 0], np.zeros(len(points)), points[:, 0] - box.x1])
    dy = np.maximum.reduce([box.y0 - points[:, 1], np.zeros(len(points)), points[:, 1] - box.y1])
    return inside, np.hypot(dx, dy)


def _check(fig, picture):
    ax, renderer, boxes, texts, arrows = _artists(fig)
    assert len(boxes) == len(picture.boxes)
    for gid, extent in texts:  # every line of text inside its own box
        box = boxes[gid.removesuffix("-text")]
        assert box.x0 < extent.x0 and extent.x1 < box.x1 and box.y0 < extent.y0 and extent.y1 < box.y1, gid
    names = list(boxes)
    for i, first in enumerate(names):  # no two boxes overlap
        for second in names[i + 1:]:
            assert not boxes[first].overlaps(boxes[second]), (first, second)
    links = [a for a in arrows if a.get_gid().startswith("link")]
    loops = [a for a in arrows if a.get_gid().startswith("loop")]
    assert len(links) == len(picture.links) and len(loops) == sum(len(a.loops) for a in picture.agents)
    for arrow in links:  # a line starts and ends at a box border: never under the box, never short of it
        points = ax.transData.transform(arrow.get_path().vertices)
        _, source, target = arrow.get_gid().rsplit("-", 2)
        for end in (source, target):
            inside, distance = _depth(points, boxes[f"box-{end}"])
            assert inside.max() <= TOLERANCE and distance.min() <= TOLERANCE, (arrow.get_gid(), end)
        for other in set(names) - {f"box-{source}", f"box-{target}"}:
            assert _depth(points, boxes[other])[0].max() <= TOLERANCE, (arrow.get_gid(), other)
    for arrow in loops:  # a loop leaves and enters its own box and stays out of the others
        points = ax.transData.transform(arrow.get_path().vertices)
        own = f"box-{arrow.get_gid().rsplit('-', 1)[1]}"
        inside, distance = _depth(points, boxes[own])
        assert inside.max() <= TOLERANCE and distance.min() <= TOLERANCE
        assert all(_depth(points, boxes[other])[1].min() > 0 for other in set(names) - {own})
    legend = ax.get_legend()
    frame = legend.get_window_extent(renderer)
    assert not any(frame.overlaps(box) for box in boxes.values())
    assert [t.get_text() for t in legend.get_texts()] == picture.legend()
    figure = fig.bbox
    assert all(figure.x0 <= b.x0 and b.x1 <= figure.x1 and figure.y0 <= b.y0 and b.y1 <= figure.y1
               for b in [*boxes.values(), frame])
    return boxes


@pytest.mark.parametrize("make", [lambda: load_model(BASIC_MODEL), lambda: load_model(BRIDGE), _s5_model, _k_model,
                                  lambda: muddy_children.model(3, muddy=[1, 2])],
                         ids=["basic", "bridge", "s5", "k", "muddy"])
def test_a_model_figure_has_fitting_boxes_and_lines_to_their_borders(make):
    model = make()
    picture = model_picture(model)
    _check(draw_picture(picture, seed=0), picture)


def test_an_action_figure_has_fitting_boxes_and_lines_to_their_borders():
    for action in (load_action(PEEK), private_assignment({"p": "~p"}, ["a"])):
        picture = action_picture(action)
        _check(draw_picture(picture, seed=1), picture)


def test_the_legend_notes_s5_only_when_an_agent_is_s5():
    s5 = [t.get_text() for t in draw_picture(model_picture(_s5_model())).axes[0].get_legend().get_texts()]
    k = [t.get_text() for t in draw_picture(model_picture(_k_model())).axes[0].get_legend().get_texts()]
    assert s5 == ["a (S5)", "b (S5)", "designated worlds: w1", S5_NOTE]
    assert k == ["a (K)", "b (KD)", "designated worlds: u"]


def test_designated_boxes_have_a_thick_border():
    ax = draw_picture(model_picture(load_model(BASIC_MODEL))).axes[0]
    widths = {p.get_gid(): p.get_linewidth() for p in ax.patches if isinstance(p, FancyBboxPatch)}
    assert widths["box-0"] > 2 * widths["box-1"] and widths["box-1"] == widths["box-2"]


def test_pictures_are_the_same_for_a_seed(tmp_path):
    model = muddy_children.model(3, muddy=[1, 2])
    for suffix in (".svg", ".png"):
        first = render_model(model, tmp_path / f"a{suffix}", seed=3)
        second = render_model(model, tmp_path / f"b{suffix}", seed=3)
        assert first.read_bytes() == second.read_bytes()
    assert render_action(load_action(PEEK), tmp_path / "peek.svg").read_text().count("<svg") == 1


def test_jupyter_pictures_are_svg():
    assert load_model(BASIC_MODEL)._repr_svg_().lstrip().startswith("<?xml")
    assert "<svg" in load_action(PEEK)._repr_svg_()
