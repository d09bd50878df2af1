"""Hypothesis strategies shared by the test suite: formulas now, models and actions later.

Everything is drawn from small fixed vocabularies so that random formulas and random models meet.
"""

from __future__ import annotations

import functools
from pathlib import Path

from hypothesis import strategies as st

from del_core.language import syntax as s

BASIC_MODEL = Path(__file__).resolve().parent.parent / "examples" / "models" / "basic.toml"  # the schema example
AGENTS = ("a", "b", "c")
ATOMS = (s.Atom("p"), s.Atom("q"), s.Atom("r"), s.Atom("status", ("ugv1", "exploring")), s.Atom("track", ("u", 2)))
ACTIONS = ("act",)
EVENTS = ("e0", "e1")


def groups(agents: tuple[str, ...] = AGENTS) -> st.SearchStrategy[tuple[str, ...]]:
    """Non-empty tuples of agents, in any order (duplicates allowed: the syntax keeps what is written)."""
    return st.lists(st.sampled_from(agents), min_size=1, max_size=3).map(tuple)


@functools.cache  # (a strategy is a value: built once per choice of arguments, not at every draw of a
def formulas(       # model's preconditions, where building and validating it took most of the test's time)
    atoms: tuple[s.Atom, ...] = ATOMS,
    agents: tuple[str, ...] = AGENTS,
    *,
    max_leaves: int = 12,
    announcements: bool = True,
    actions: tuple[str, ...] = (),
    events: tuple[str, ...] = EVENTS,
    evented: tuple[str, ...] | None = None,
    upgrades: bool = False,
    plausibility: bool = True,
) -> st.SearchStrategy[s.Formula]:
    """Random formulas over the given atoms and agents, using every construct of the language.

    ``[act:e]`` names an event of ``events`` for the actions in ``evented`` (default: all of them);
    ``plausibility=False`` leaves out conditional and safe belief (which need plausibility ranks).
    """
    leaves = st.one_of(st.sampled_from(atoms), st.just(s.TOP), st.just(s.BOTTOM))

    def extend(children: st.SearchStrategy[s.Formula]) -> st.SearchStrategy[s.Formula]:
        agent = st.sampled_from(agents)
        options = [
            children.map(s.Not),
            st.builds(s.And, children, children),
            st.builds(s.Or, children, children),
            st.builds(s.Implies, children, children),
            st.builds(s.Iff, children, children),
            st.builds(s.Knows, agent, children),
            st.builds(s.Believes, agent, children),
            st.builds(s.Possible, agent, children),
            st.builds(s.BelievesPossible, agent, children),
            st.builds(s.KnowsWhether, agent, children),
            st.builds(s.Everybody, groups(agents), children),
            st.builds(s.Common, groups(agents), children),
            st.builds(s.Distributed, groups(agents), children),
            st.builds(s.CommonBelief, groups(agents), children),
        ]
        if plausibility:
            options += [st.builds(s.ConditionalBelief, agent, children, children),
                        st.builds(s.SafeBelief, agent, children)]
        if announcements:
            options += [st.builds(s.Announce, children, children), st.builds(s.AnnounceDual, children, children)]
        if upgrades:  # (only where every agent's knowledge is a partition)
            options += [st.builds(s.Upgrade, st.sampled_from(["radical", "conservative"]), children, children)]
        for name in actions:
            named = events and (evented is None or name in evented)
            event = st.one_of(st.none(), st.sampled_from(events)) if named else st.none()
            options += [st.builds(s.ActionBox, st.just(name), event, children),
                        st.builds(s.ActionDiamond, st.just(name), event, children)]
        return st.one_of(options)

    return st.recursive(leaves, extend, max_leaves=max_leaves)


def static_formulas(atoms: tuple[s.Atom, ...] = ATOMS, agents: tuple[str, ...] = AGENTS,
                    *, max_leaves: int = 10) -> st.SearchStrategy[s.Formula]:
    """Formulas without dynamic modalities."""
    return formulas(atoms, agents, max_leaves=max_leaves, announcements=False)


def shallow_formulas(atoms: tuple[s.Atom, ...] = ATOMS, agents: tuple[str, ...] = AGENTS,
                     *, max_leaves: int = 6) -> st.SearchStrategy[s.Formula]:
    """Formulas of the checker's fast path (del_core.explicit.shallow): the connectives and K, B, M, BM, KW,
    with now and then an agent no model has."""
    leaves = st.one_of(st.sampled_from(atoms), st.just(s.TOP), st.just(s.BOTTOM))
    agent = st.sampled_from((*agents, "stranger"))
    unary = (s.Knows, s.Believes, s.Possible, s.BelievesPossible, s.KnowsWhether)
    binary = (s.And, s.Or, s.Implies, s.Iff)

    def extend(children: st.SearchStrategy[s.Formula]) -> st.SearchStrategy[s.Formula]:
        return st.one_of(children.map(s.Not), *(st.builds(op, children, children) for op in binary),
                         *(st.builds(op, agent, children) for op in unary))

    return st.recursive(leaves, extend, max_leaves=max_leaves)


# -- random Kripke models ------------------------------------------------------------------------------

@st.composite
def relations(draw: st.DrawFn, size: int, *, kind: str | None = None):
    """A random relation over ``size`` worlds: a partition or an arbitrary (possibly non-serial) edge set."""
    import numpy as np

    from del_core.explicit.relations import BlockRelation, EdgeRelation

    kind = kind or draw(st.sampled_from(["partition", "edges"]))
    if kind == "partition":
        labels = draw(st.lists(st.integers(0, size - 1), min_size=size, max_size=size))
        return BlockRelation(np.array(labels, dtype=np.int64))
    pairs = draw(st.lists(st.tuples(st.integers(0, size - 1), st.integers(0, size - 1)), max_size=size * 3))
    src = np.array([a for a, _ in pairs], dtype=np.int64)
    dst = np.array([b for _, b in pairs], dtype=np.int64)
    return EdgeRelation.from_pairs(src, dst, size)


@st.composite
def kripke_models(draw: st.DrawFn, *, max_worlds: int = 6, agents: tuple[str, ...] = AGENTS,
                  atoms: tuple[s.Atom, ...] = ATOMS, kind: str | None = None, beliefs: bool = True):
    """Random Kripke models: partitions or arbitrary relations, optional ranks or explicit belief."""
    import numpy as np

    from del_core.explicit.models import KripkeModel

    n = draw(st.integers(1, max_worlds))
    valuation = {a: np.array(draw(st.lists(st.booleans(), min_size=n, max_size=n)), dtype=bool) for a in atoms}
    knowledge = {a: draw(relations(n, kind=kind)) for a in agents}
    plausibility, belief = {}, {}
    if beliefs:
        for a in agents:
            choice = draw(st.sampled_from(["none", "ranks", "relation"]))
            if choice == "ranks":
                plausibility[a] = np.array(draw(st.lists(st.integers(0, 2), min_size=n, max_size=n)), dtype=np.int64)
            elif choice == "relation":
                belief[a] = draw(relations(n))
    designated = draw(st.lists(st.integers(0, n - 1), min_size=1, max_size=n, unique=True))
    names = [f"w{i}" for i in range(n)]
    return KripkeModel(names, agents, valuation, knowledge, designated, plausibility, belief)


def s5_models(**kwargs):
    """Random models whose knowledge relations are partitions (no separate belief)."""
    return kripke_models(kind="partition", beliefs=False, **kwargs)


@st.composite
def action_models(draw: st.DrawFn, *, max_events: int = 3, agents: tuple[str, ...] = AGENTS,
                  atoms: tuple[s.Atom, ...] = ATOMS[:3], kind: str | None = None, name: str = "act",
                  postconditions: bool = True, ranks: bool = True):
    """Random action models: preconditions and postconditions from small static formulas."""
    import numpy as np

    from del_core.explicit.actions import ActionModel

    m = draw(st.integers(1, max_events))
    events = [f"e{i}" for i in range(m)]
    pre = {e: draw(formulas(atoms, agents, max_leaves=3, announcements=False)) for e in events}
    post = {}
    if postconditions:
        for e in events:
            changed = draw(st.lists(st.sampled_from(atoms), max_size=2, unique=True))
            post[e] = {a: draw(formulas(atoms, agents, max_leaves=2, announcements=False)) for a in changed}
    relations = {a: draw(relations_over(m, kind)) for a in agents}
    others = None
    if draw(st.booleans()):  # the last agent uses the `others` relation instead of its own
        del relations[agents[-1]]
        others = draw(relations_over(m, kind))
    plausibility = {}
    if ranks:
        for a in [*relations, *(["others"] if others is not None else [])]:
            if draw(st.booleans()):
                plausibility[a] = np.array(draw(st.lists(st.integers(0, 2), min_size=m, max_size=m)), dtype=np.int64)
    designated = draw(st.lists(st.sampled_from(events), min_size=1, max_size=m, unique=True))
    return ActionModel(events, pre, relations, designated, post, plausibility, others, name=name)


def relations_over(size: int, kind: str | None = None):
    return relations(size, kind=kind)
