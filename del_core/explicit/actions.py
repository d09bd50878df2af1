"""The standard actions of DEL, including the paper's robot actions, and the composition of actions.

Each returns an :class:`~del_core.explicit.models.ActionModel` (events, pre- and postconditions, event relations,
ranks, designated events: see :mod:`del_core.explicit.events`) whose ``others`` relation covers every agent it
does not list. Action files are read and written by :mod:`del_core.io.files`.

>>> a = private_announcement("p", ["a"])
>>> a.events, [str(a.precondition(e)) for e in a.events]
(('e', 'skip'), ['p', 'true'])
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from del_core.errors import ActionError
from del_core.explicit.models import ActionModel
from del_core.explicit.relations import BlockRelation, EdgeRelation, Relation, product_relation
from del_core.language.parsing import as_formula
from del_core.language.syntax import ActionBox, Atom, Formula, Not, conjunction

__all__ = [
    "ActionModel", "public_announcement", "announce_whether", "private_announcement", "semi_private_announcement",
    "public_assignment", "private_assignment", "private_upgrade", "lose_sight", "perceive", "announce",
    "trivial_action", "compose",
]


def _identity(m: int) -> BlockRelation:
    return BlockRelation(np.arange(m))


def _blind(m: int) -> BlockRelation:
    return BlockRelation(np.zeros(m, dtype=np.int64))


def _everyone_thinks_skip(m: int, skip: int) -> EdgeRelation:
    return EdgeRelation.from_pairs(np.arange(m), np.full(m, skip), m)


# -- the standard actions ----------------------------------------------------------------------------


def public_announcement(phi: Formula | str, name: str = "announce_public") -> ActionModel:
    """Everyone learns ``phi`` (which is true), and that everyone learns it: one event, pre ``phi``."""
    return ActionModel(["e"], {"e": phi}, {}, ["e"], others=_identity(1), name=name)


def announce_whether(phi: Formula | str, name: str = "announce_whether") -> ActionModel:
    """Everyone learns whether ``phi``: events ``yes`` (pre phi) and ``no`` (pre ~phi), told apart by all."""
    f = as_formula(phi)
    return ActionModel(["yes", "no"], {"yes": f, "no": Not(f)}, {}, ["yes", "no"], others=_identity(2), name=name)


def private_announcement(phi: Formula | str, group: Iterable[str], name: str = "announce_private", *,
                         soft: bool = False) -> ActionModel:
    """The group learns ``phi`` (commonly, among themselves); every other agent believes nothing happened.

    Events ``e`` (pre phi, designated) and ``skip`` (pre true). Group members tell them apart. The
    others, by default, take both to ``skip`` (the textbook KD45 relation: afterwards their ``K`` is a
    belief and may be false). With ``soft=True`` the others cannot tell the events apart (their knowledge
    stays S5 and true) but find ``skip`` more plausible: ``B`` says nothing happened, ``K`` only that
    something might have.
    """
    return ActionModel(["e", "skip"], {"e": phi}, {a: _identity(2) for a in group}, ["e"],
                       others=_blind(2) if soft else _everyone_thinks_skip(2, 1),
                       plausibility={"others": [1, 0]} if soft else None, name=name)


def semi_private_announcement(phi: Formula | str, group: Iterable[str],
                              name: str = "announce_semi_private") -> ActionModel:
    """The group learns whether ``phi``; the others know that the group learnt it, not which answer."""
    f = as_formula(phi)
    return ActionModel(["yes", "no"], {"yes": f, "no": Not(f)}, {a: _identity(2) for a in group}, ["yes", "no"],
                       others=_blind(2), name=name)


def public_assignment(assignment: Mapping[Atom, Formula] | Mapping[str, str], name: str = "assign_public"
                      ) -> ActionModel:
    """Ontic change seen by everyone: each ``atom := formula`` (formulas read in the old world)."""
    return ActionModel(["e"], {}, {}, ["e"], postconditions={"e": assignment}, others=_identity(1), name=name)


def private_assignment(assignment: Mapping[Atom, Formula] | Mapping[str, str], group: Iterable[str],
                       name: str = "assign_private", *, soft: bool = False) -> ActionModel:
    """Ontic change seen only by the group; every other agent believes nothing changed
    (``soft`` as for :func:`private_announcement`)."""
    return ActionModel(["e", "skip"], {}, {a: _identity(2) for a in group}, ["e"],
                       postconditions={"e": assignment}, others=_blind(2) if soft else _everyone_thinks_skip(2, 1),
                       plausibility={"others": [1, 0]} if soft else None, name=name)


def private_upgrade(phi: Formula | str, group: Iterable[str], name: str = "upgrade_private", *,
                    soft: bool = True) -> ActionModel:
    """The group hears ``phi`` from a source it trusts but cannot check: a radical upgrade (Baltag and
    Smets' ``[⇑phi]``) of the members' plausibility, seen only by them. They come to believe ``phi`` (if
    some world they consider possible has it) and know nothing more; the others believe nothing happened
    (``soft``: they cannot tell the events apart and find ``skip`` most plausible; else KD45, as for
    :func:`private_announcement`).

    Events ``up`` (pre phi) and ``down`` (pre ~phi), both designated, which members cannot tell apart
    and rank ``up`` first; and ``skip``.

    >>> from del_core import ModelBuilder
    >>> m = (ModelBuilder(["a", "b"]).world("w1", "p").world("w0").partition("a", [["w1", "w0"]])
    ...      .partition("b", [["w1", "w0"]]).designate("w0").build())
    >>> m.update(private_upgrade("p", ["a"])).holds("B[a] p & ~K[a] p & ~p & ~B[b] p")
    True
    """
    f = as_formula(phi)
    members = BlockRelation(np.array([0, 0, 1]))
    return ActionModel(["up", "down", "skip"], {"up": f, "down": Not(f)}, {a: members for a in group},
                       ["up", "down"], others=_blind(3) if soft else _everyone_thinks_skip(3, 2),
                       plausibility={"others": [1, 1, 0], **{a: [0, 1, 0] for a in group}} if soft
                       else {a: [0, 1, 0] for a in group}, name=name)


def lose_sight(watchers: Iterable[str], outcomes: Sequence[Mapping[Atom, Formula]], *, keepers: Iterable[str] = (),
               preconditions: Sequence[Formula | str] | None = None, name: str = "lose_sight") -> ActionModel:
    """The ``watchers`` stop seeing some atoms: nothing changes, but afterwards they consider each of the
    ``outcomes`` (an assignment of those atoms, most plausible first) possible, and cannot tell which
    holds. The ``keepers`` (e.g. the robot the atoms are about) still see them and see the watchers go;
    every other agent did not notice: it cannot tell the action from nothing happening, which it finds
    most plausible. Knowledge stays S5, so it stays true.

    Events: ``keep`` (designated: no change; the watchers rank it last, below the outcomes, since it
    repeats one of them), ``o1`` ... ``oN`` (outcome ``k`` assigned, under ``preconditions[k]``, e.g.
    "only later particles"), and ``skip`` (nothing happened, for the agents who did not notice).

    >>> from del_core import ModelBuilder
    >>> from del_core.language.syntax import BOTTOM, TOP
    >>> m = ModelBuilder(["a", "b", "c"]).world("w", "p").designate("w")
    >>> m = m.partition("a", [["w"]]).partition("b", [["w"]]).partition("c", [["w"]]).build()
    >>> lost = m.update(lose_sight(["a"], [{Atom("p"): TOP}, {Atom("p"): BOTTOM}], keepers=["b"]))
    >>> lost.holds("p & ~K[a] p & B[a] p & K[b] p & K[b] ~K[a] p & K[c] p & ~K[c] ~K[a] p & B[c] K[a] p")
    True
    """
    outcomes = list(outcomes)
    if not outcomes:
        raise ActionError(f"action {name!r} needs at least one outcome")
    if preconditions is not None and len(preconditions) != len(outcomes):
        raise ActionError(f"action {name!r}: one precondition per outcome, got {len(preconditions)} for "
                          f"{len(outcomes)}")
    watching, keeping = tuple(dict.fromkeys(watchers)), tuple(dict.fromkeys(keepers))
    both = set(watching) & set(keeping)
    if both:
        raise ActionError(f"action {name!r}: {', '.join(sorted(both))} cannot both watch and keep sight")
    m = len(outcomes)
    events = ["keep", *(f"o{k + 1}" for k in range(m)), "skip"]
    pre: dict[str, Formula | str] = {f"o{k + 1}": c for k, c in enumerate(preconditions or [])}
    post = {f"o{k + 1}": dict(o) for k, o in enumerate(outcomes)}
    watch = BlockRelation(np.r_[np.zeros(m + 1, dtype=np.int64), 1])
    relations: dict[str, Relation] = {a: watch for a in watching}
    relations.update({a: _identity(m + 2) for a in keeping})
    unaware = BlockRelation(np.r_[0, np.arange(1, m + 1), 0])  # keep ~ skip; the outcomes apart
    ranks = {a: [m, *range(m), 0] for a in watching}
    return ActionModel(events, pre, relations, ["keep"], post, {**ranks, "others": [1, *([0] * m), 0]},
                       others=unaware, name=name)


def perceive(agent: str, phi: Formula | str, name: str = "perceive", *, soft: bool = False) -> ActionModel:
    """The paper's ``i:perceive(phi)``: robot ``agent`` observes ``phi`` (a task, a teammate, a particle).

    Only ``agent`` learns ``phi``; the other robots' knowledge is unchanged and ``agent`` does not come
    to believe that they know it (a private announcement to ``[agent]``; ``soft`` as there).
    """
    return private_announcement(phi, [agent], name=name, soft=soft)


def announce(group: Iterable[str], facts: Iterable[Formula | str] | Formula | str,
             name: str = "announce", *, soft: bool = False) -> ActionModel:
    """The paper's ``announce(Omega)``: a connected team shares its dispositions.

    The conjunction of ``facts`` (e.g. every member's ``status(...)``) becomes common knowledge in the
    team; robots outside the team are unaware that anything happened (``soft`` as for
    :func:`private_announcement`).
    """
    items = [facts] if isinstance(facts, str | Formula) else list(facts)
    return private_announcement(conjunction([as_formula(f) for f in items]), group, name=name, soft=soft)


def trivial_action(name: str = "skip") -> ActionModel:
    """Nothing happens, and everyone sees it: one event, pre ``true``, no change."""
    return ActionModel(["e"], {}, {}, ["e"], others=_identity(1), name=name)


def compose(first: ActionModel, second: ActionModel, name: str | None = None) -> ActionModel:
    """The action "``first``, then ``second``": updating by it equals updating by one, then the other.

    Events are pairs ``e1_e2``; ``pre = pre1 & [first:e1] pre2``; an atom assigned by ``second`` gets
    ``[first:e1] post2``, else ``post1`` (van Ditmarsch, van der Hoek and Kooi, sec. 6.4); relations are
    products; plausibility ranks follow action priority (the later action first).
    """
    name = name or f"{first.name}_then_{second.name}"
    if first.name == second.name:
        raise ActionError("compose needs two actions with different names (their events are referred to by name)")
    pairs = [(i, j) for i in range(len(first.events)) for j in range(len(second.events))]
    events = [f"{first.events[i]}_{second.events[j]}" for i, j in pairs]
    if len(set(events)) < len(events):  # e.g. a_b + c and a + b_c: number them
        events = [f"{e}_{k}" for k, e in enumerate(events)]
    pre: dict[str, Formula] = {}
    post: dict[str, dict[Atom, Formula]] = {}
    for (i, j), event in zip(pairs, events, strict=True):
        e1 = first.events[i]
        pre[event] = first.precondition(i) & ActionBox(first.name, e1, second.precondition(j))
        change: dict[Atom, Formula] = dict(first.postcondition(i))
        for atom, formula in second.postcondition(j).items():
            change[atom] = ActionBox(first.name, e1, formula)
        post[event] = change
    i_of = np.array([i for i, _ in pairs])
    j_of = np.array([j for _, j in pairs])
    agents = set(first.agents) | set(second.agents)
    relations = {a: _pair_relation(first.relation(a), second.relation(a), i_of, j_of) for a in agents}
    others = None
    if first.others is not None and second.others is not None:
        others = _pair_relation(first.others, second.others, i_of, j_of)
    ranks = {}
    for agent in sorted(set(first.ranked) | set(second.ranked) | (agents & _ranked_by_others(first, second))):
        r1, r2 = first.plausibility(agent), second.plausibility(agent)  # for "others": the others' ranks
        if r1 is None and r2 is None:
            continue
        r1 = np.zeros(len(first.events), np.int64) if r1 is None else np.unique(r1, return_inverse=True)[1]
        r2 = np.zeros(len(second.events), np.int64) if r2 is None else np.unique(r2, return_inverse=True)[1]
        ranks[agent] = r2[j_of] * (int(r1.max()) + 1) + r1[i_of]  # action priority: the later action first
    designated = [events[k] for k, (i, j) in enumerate(pairs)
                  if i in first.designated_indices and j in second.designated_indices]
    requires = {**first.requires, **second.requires, first.name: first}
    return ActionModel(events, pre, relations, designated, post, ranks, others, name=name, requires=requires)


def _ranked_by_others(first: ActionModel, second: ActionModel) -> set[str]:
    """Agents with their own relation in one action but ranked through ``others`` in the other."""
    return {a for a in set(first.agents) | set(second.agents)
            if first.plausibility(a) is not None or second.plausibility(a) is not None}


def _pair_relation(r1: Relation, r2: Relation, i_of: np.ndarray, j_of: np.ndarray) -> Relation:
    """``(e1, e2) R (f1, f2)`` iff ``e1 R1 f1`` and ``e2 R2 f2``: the product update's relation product."""
    pair_index = np.arange(i_of.size, dtype=np.int64).reshape(r1.size, r2.size)
    return product_relation(r1, r2, i_of, j_of, pair_index)
