"""Hypothesis strategies shared by the test suite: formulas now, models and actions later.

Everything is drawn from small fixed vocabularies so that random formulas and random models meet.
"""

from __future__ import annotations

from hypothesis import strategies as st

from del_core import syntax as s

AGENTS = ("a", "b", "c")
ATOMS = (s.Atom("p"), s.Atom("q"), s.Atom("r"), s.Atom("status", ("ugv1", "exploring")), s.Atom("track", ("u", 2)))
ACTIONS = ("act",)
EVENTS = ("e0", "e1")


def groups(agents: tuple[str, ...] = AGENTS) -> st.SearchStrategy[tuple[str, ...]]:
    """Non-empty tuples of agents, in any order (duplicates allowed: the syntax keeps what is written)."""
    return st.lists(st.sampled_from(agents), min_size=1, max_size=3).map(tuple)


def formulas(
    atoms: tuple[s.Atom, ...] = ATOMS,
    agents: tuple[str, ...] = AGENTS,
    *,
    max_leaves: int = 12,
    announcements: bool = True,
    actions: tuple[str, ...] = (),
    events: tuple[str, ...] = EVENTS,
) -> st.SearchStrategy[s.Formula]:
    """Random formulas over the given atoms and agents, using every construct of the language."""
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
        if announcements:
            options += [st.builds(s.Announce, children, children), st.builds(s.AnnounceDual, children, children)]
        if actions:
            event = st.one_of(st.none(), st.sampled_from(events))
            options += [
                st.builds(s.ActionBox, st.sampled_from(actions), event, children),
                st.builds(s.ActionDiamond, st.sampled_from(actions), event, children),
            ]
        return st.one_of(options)

    return st.recursive(leaves, extend, max_leaves=max_leaves)


def static_formulas(atoms: tuple[s.Atom, ...] = ATOMS, agents: tuple[str, ...] = AGENTS,
                    *, max_leaves: int = 10) -> st.SearchStrategy[s.Formula]:
    """Formulas without dynamic modalities."""
    return formulas(atoms, agents, max_leaves=max_leaves, announcements=False)
