"""Hypothesis strategies for the symbolic backend: knowledge structures, S5 models and S5 actions, and
formulas over the operators a knowledge structure answers."""

from __future__ import annotations

import functools

import numpy as np
from hypothesis import strategies as st

from del_core.explicit.actions import ActionModel, public_announcement, semi_private_announcement
from del_core.explicit.models import KripkeModel, partition_from_blocks
from del_core.language import syntax as s
from del_core.symbolic import KnowledgeStructure
from tests.strategies import formulas as all_formulas

AGENTS = ("a", "b", "c")
ATOMS = (s.Atom("p"), s.Atom("q"), s.Atom("r"), s.Atom("s"), s.Atom("muddy", (1,)), s.Atom("t"),
         s.Atom("status", ("ugv1", "exploring")), s.Atom("u"))  # 8 atoms, predicates among them
ACTIONS = ("act", "pub", "semi")


SLOTS = tuple(s.Atom(f"slot{i}") for i in range(len(ATOMS)))
"""Stand-ins the formula strategies are built over once; a draw renames them to a structure's atoms."""


def _renamed(base: st.SearchStrategy[s.Formula], atoms: tuple[s.Atom, ...]) -> st.SearchStrategy[s.Formula]:
    mapping: dict[s.Atom, s.Formula] = dict(zip(SLOTS, atoms, strict=False))
    return base.map(lambda f: s.substitute(f, mapping))


def boolean_formulas(atoms: tuple[s.Atom, ...], max_leaves: int = 6) -> st.SearchStrategy[s.Formula]:
    """Formulas of ``atoms``, constants and the boolean connectives."""
    return _renamed(_boolean_formulas(len(atoms), max_leaves), tuple(atoms))


@functools.cache  # (building and validating a recursive strategy costs far more than a draw: once per shape)
def _boolean_formulas(k: int, max_leaves: int) -> st.SearchStrategy[s.Formula]:
    leaves = st.one_of(st.sampled_from(SLOTS[:k]), st.just(s.TOP), st.just(s.BOTTOM))

    def extend(children: st.SearchStrategy[s.Formula]) -> st.SearchStrategy[s.Formula]:
        return st.one_of(children.map(s.Not), st.builds(s.And, children, children),
                         st.builds(s.Or, children, children), st.builds(s.Implies, children, children),
                         st.builds(s.Iff, children, children))

    return st.recursive(leaves, extend, max_leaves=max_leaves)


def formulas(atoms: tuple[s.Atom, ...], agents: tuple[str, ...], *, max_leaves: int = 8,
             actions: tuple[str, ...] = (), events: tuple[str, ...] = ()) -> st.SearchStrategy[s.Formula]:
    """Random formulas over every operator a knowledge structure supports (no plausibility, no
    upgrades; events named for the action ``act`` only)."""
    base = all_formulas(SLOTS[:len(atoms)], tuple(agents), max_leaves=max_leaves, actions=tuple(actions),
                        events=tuple(events), evented=("act",), plausibility=False)
    return _renamed(base, tuple(atoms))


@st.composite
def knowledge_structures(draw: st.DrawFn, *, min_atoms: int = 1, max_atoms: int = 8,
                         agents: tuple[str, ...] = AGENTS):
    """Random structures: a subset of ATOMS (``min_atoms`` to ``max_atoms`` of them), a law with at least one
    state, random observables."""
    k = draw(st.integers(min_atoms, max_atoms))
    vocabulary = tuple(draw(st.permutations(ATOMS))[:k])
    law = draw(boolean_formulas(vocabulary))
    witness = draw(st.lists(st.booleans(), min_size=k, max_size=k))
    law = s.Or(law, s.conjunction([a if v else s.Not(a) for a, v in zip(vocabulary, witness, strict=True)]))
    count = draw(st.integers(1, len(agents)))
    observables = {a: draw(st.lists(st.sampled_from(vocabulary), unique=True, max_size=k)) for a in agents[:count]}
    return KnowledgeStructure(vocabulary, law, observables)


@st.composite
def s5_models(draw: st.DrawFn, *, max_worlds: int = 7, max_atoms: int = 8, agents: tuple[str, ...] = AGENTS):
    """Random S5 models (duplicate valuations allowed: from_model must tell such worlds apart)."""
    n = draw(st.integers(1, max_worlds))
    k = draw(st.integers(0, max_atoms))
    atoms = ATOMS[:k]
    valuation = {a: np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)), dtype=bool) for a in atoms}
    count = draw(st.integers(1, len(agents)))
    knowledge = {}
    for agent in agents[:count]:
        labels = draw(st.lists(st.integers(0, n - 1), min_size=n, max_size=n))
        blocks: dict[int, list[int]] = {}
        for w, label in enumerate(labels):
            blocks.setdefault(label, []).append(w)
        knowledge[agent] = partition_from_blocks(list(blocks.values()), n)
    designated = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))
    return KripkeModel([f"w{i}" for i in range(n)], list(agents[:count]), valuation, knowledge, designated)


def _event_conditions(draw: st.DrawFn, m: int, atoms: tuple[s.Atom, ...], agents: tuple[str, ...]):
    """``m`` event names, a precondition for each and some factual change (a boolean formula per atom)."""
    events = [f"e{i}" for i in range(m)]
    pre = {e: draw(formulas(atoms, agents, max_leaves=3)) for e in events}
    post = {}
    for e in events:
        changed = draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True))
        post[e] = {a: draw(boolean_formulas(atoms, max_leaves=2)) for a in changed}
    return events, pre, post


@st.composite
def s5_actions(draw: st.DrawFn, atoms: tuple[s.Atom, ...], agents: tuple[str, ...], *, max_events: int = 3,
               name: str = "act") -> ActionModel:
    """Random S5 action models: partitions over events, static preconditions, some factual change."""
    m = draw(st.integers(1, max_events))
    events, pre, post = _event_conditions(draw, m, atoms, agents)

    def partition():
        labels = draw(st.lists(st.integers(0, m - 1), min_size=m, max_size=m))
        blocks: dict[int, list[int]] = {}
        for i, label in enumerate(labels):
            blocks.setdefault(label, []).append(i)
        return partition_from_blocks(list(blocks.values()), m)

    relations = {a: partition() for a in agents}
    others = None
    if len(agents) > 1 and draw(st.booleans()):
        del relations[agents[-1]]
        others = partition()
    designated = draw(st.lists(st.sampled_from(events), min_size=1, max_size=m, unique=True))
    return ActionModel(events, pre, relations, designated, post, None, others, name=name)


@st.composite
def action_sets(draw: st.DrawFn, atoms: tuple[s.Atom, ...], agents: tuple[str, ...]) -> dict[str, ActionModel]:
    """A random S5 action ``act`` (events e0..e2), a public and a semi-private announcement."""
    return {
        "act": draw(s5_actions(atoms, agents)),
        "pub": public_announcement(draw(formulas(atoms, agents, max_leaves=3)), name="pub"),
        "semi": semi_private_announcement(draw(boolean_formulas(atoms, 3)),
                                          draw(st.lists(st.sampled_from(agents), max_size=2, unique=True)),
                                          name="semi"),
    }


# -- belief structures: K, KD45 and S5 models ------------------------------------------------------------

@st.composite
def kd45_relations(draw: st.DrawFn, size: int):
    """A random KD45 relation: worlds fall into cells, each cell points to a non-empty subset of itself."""
    from del_core.explicit.relations import EdgeRelation

    cells = draw(st.lists(st.integers(0, size - 1), min_size=size, max_size=size))
    targets = {}
    for cell in set(cells):
        members = [w for w in range(size) if cells[w] == cell]
        chosen = draw(st.lists(st.sampled_from(members), min_size=1, max_size=len(members), unique=True))
        targets[cell] = chosen
    pairs = [(w, t) for w in range(size) for t in targets[cells[w]]]
    return EdgeRelation.from_pairs(np.array([a for a, _ in pairs]), np.array([b for _, b in pairs]), size)


@st.composite
def belief_models(draw: st.DrawFn, *, kind: str | None = None, max_worlds: int = 6,
                  agents: tuple[str, ...] = ("a", "b"), atoms: tuple[s.Atom, ...] = ATOMS[:3],
                  beliefs: bool = True) -> KripkeModel:
    """Random models whose relations are arbitrary (``"K"``), KD45 or S5 (``kind``; default: drawn), some
    agents with a separate KD45 belief relation; duplicate valuations allowed, no plausibility ranks."""
    from tests.strategies import relations as any_relation

    kind = kind or draw(st.sampled_from(["K", "KD45", "S5"]))
    n = draw(st.integers(1, max_worlds))
    valuation = {a: np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)), dtype=bool) for a in atoms}

    def relation():
        if kind == "K":
            return draw(any_relation(n, kind="edges"))
        if kind == "KD45":
            return draw(kd45_relations(n))
        return draw(any_relation(n, kind="partition"))

    knowledge = {a: relation() for a in agents}
    belief = {a: draw(kd45_relations(n)) for a in agents if beliefs and draw(st.booleans())}
    designated = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))
    return KripkeModel([f"w{i}" for i in range(n)], agents, valuation, knowledge, designated, None, belief)


@st.composite
def any_actions(draw: st.DrawFn, atoms: tuple[s.Atom, ...], agents: tuple[str, ...], *, max_events: int = 3,
                name: str = "act", shape: str | None = None, ranks: bool = False) -> ActionModel:
    """Random action models of any shape (arbitrary, KD45 or S5 event relations, or the given ``shape``;
    some factual change; with ``ranks``, some agents rank the events), their conditions drawn from
    cached strategies."""
    from tests.strategies import relations as any_relation

    m = draw(st.integers(1, max_events))
    events, pre, post = _event_conditions(draw, m, atoms, agents)
    shape = shape or draw(st.sampled_from(["edges", "KD45", "partition"]))

    def relation():
        return draw(kd45_relations(m)) if shape == "KD45" else draw(any_relation(m, kind=shape))

    relations = {a: relation() for a in agents}
    others = None
    if len(agents) > 1 and draw(st.booleans()):
        del relations[agents[-1]]
        others = relation()
    plausibility = {}
    for agent in [*relations, *(["others"] if others is not None else [])]:
        if ranks and draw(st.booleans()):
            plausibility[agent] = np.array(draw(st.lists(st.integers(0, 2), min_size=m, max_size=m)), dtype=np.int64)
    designated = draw(st.lists(st.sampled_from(events), min_size=1, max_size=m, unique=True))
    return ActionModel(events, pre, relations, designated, post, plausibility, others, name=name)
