"""Action (event) models and the standard actions of DEL, including the paper's robot actions.

An :class:`ActionModel` has events, a precondition per event, optional postconditions per event
(factual change ``atom := formula``, evaluated in the old world), per-agent event relations (partition
or edges, as for Kripke models), optional plausibility ranks on events, and designated events. An agent
the action does not list uses the ``others`` relation (the standard constructors set it).

>>> a = private_announcement("p", ["a"])
>>> a.events, [str(a.precondition(e)) for e in a.events]
(('e', 'skip'), ['p', 'true'])
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from del_core.errors import ActionError, ModelFileError
from del_core.parsing import as_formula, parse
from del_core.relations import BlockRelation, EdgeRelation, Relation
from del_core.syntax import TOP, ActionBox, Atom, Formula, Not, conjunction

__all__ = [
    "ActionModel", "load_action", "load_actions", "action_from_dict", "action_to_dict", "save_action",
    "public_announcement", "announce_whether", "private_announcement", "semi_private_announcement",
    "public_assignment", "private_assignment", "perceive", "announce", "trivial_action", "compose",
]


class ActionModel:
    """An immutable action model; see the module docstring.

    Parameters
    ----------
    events: event names.
    preconditions: ``{event: formula}`` (missing events: ``true``).
    relations: ``{agent: Relation over events}``.
    designated: designated event names.
    postconditions: ``{event: {atom: formula}}``.
    plausibility: ``{agent: int rank per event}``, lower is more plausible; the key ``"others"`` ranks the
        events for every agent that uses the ``others`` relation.
    others: the relation of every agent not in ``relations`` (``None``: such agents are an error).
    name: the action's name (used by ``[name] phi`` and by :func:`compose`).
    requires: actions that the pre/postconditions refer to by name (filled by :func:`compose`).
    """

    def __init__(
        self,
        events: Sequence[str],
        preconditions: Mapping[str, Formula | str],
        relations: Mapping[str, Relation],
        designated: Iterable[str],
        postconditions: Mapping[str, Mapping[Any, Formula | str]] | None = None,
        plausibility: Mapping[str, Sequence[int] | np.ndarray] | None = None,
        others: Relation | None = None,
        name: str = "action",
        requires: Mapping[str, ActionModel] | None = None,
    ) -> None:
        self.name = name
        self.events = tuple(events)
        if not self.events:
            raise ActionError(f"action {name!r} needs at least one event")
        if len(set(self.events)) != len(self.events):
            raise ActionError(f"action {name!r} has duplicate events")
        bad = [e for e in self.events if not isinstance(e, str) or not e.isidentifier() or not e.isascii()]
        if bad:
            raise ActionError(f"action {name!r}: event names must be identifiers [A-Za-z_][A-Za-z0-9_]* "
                              f"(they are written [{name}:event] in formulas), got {bad[0]!r}")
        self._index = {e: i for i, e in enumerate(self.events)}
        m = len(self.events)
        self._pre: list[Formula] = [TOP] * m
        for event, formula in preconditions.items():
            self._pre[self.event_index(event)] = as_formula(formula)
        self._post: list[dict[Atom, Formula]] = [{} for _ in range(m)]
        for event, assignment in (postconditions or {}).items():
            i = self.event_index(event)
            for atom, formula in assignment.items():
                key = atom if isinstance(atom, Atom) else _atom(atom)
                self._post[i][key] = as_formula(formula)
        self._relations: dict[str, Relation] = {}
        for agent, relation in relations.items():
            if not isinstance(relation, Relation) or relation.size != m:
                raise ActionError(f"action {name!r}: the relation of {agent!r} must be over its {m} events")
            self._relations[agent] = relation
        if others is not None and (not isinstance(others, Relation) or others.size != m):
            raise ActionError(f"action {name!r}: the 'others' relation must be over its {m} events")
        self._others = others
        self._ranks: dict[str, np.ndarray] = {}  # "others" holds the ranks of the agents using `others`
        for agent, ranks in (plausibility or {}).items():
            vec = np.asarray(ranks)
            if vec.shape != (m,) or not np.issubdtype(vec.dtype, np.integer):
                raise ActionError(f"action {name!r}: plausibility of {agent!r} must be one integer per event")
            self._ranks[agent] = vec.astype(np.int64)
        self._designated = np.array(sorted(self.event_index(e) for e in set(designated)), dtype=np.int64)
        if not self._designated.size:
            raise ActionError(f"action {name!r} needs at least one designated event")
        self.requires: dict[str, ActionModel] = dict(requires or {})

    # -- access ----------------------------------------------------------------------------------
    def event_index(self, event: str) -> int:
        try:
            return self._index[event]
        except KeyError:
            raise ActionError(f"action {self.name!r} has no event {event!r} (events: {', '.join(self.events)})") \
                from None

    @property
    def designated(self) -> tuple[str, ...]:
        return tuple(self.events[i] for i in self._designated)

    @property
    def designated_indices(self) -> np.ndarray:
        return self._designated

    @property
    def agents(self) -> tuple[str, ...]:
        """The agents with their own relation (others use :attr:`others`)."""
        return tuple(self._relations)

    @property
    def others(self) -> Relation | None:
        return self._others

    def precondition(self, event: str | int) -> Formula:
        return self._pre[event if isinstance(event, int) else self.event_index(event)]

    def postcondition(self, event: str | int) -> Mapping[Atom, Formula]:
        return dict(self._post[event if isinstance(event, int) else self.event_index(event)])

    def assigned_atoms(self) -> frozenset[Atom]:
        return frozenset(a for post in self._post for a in post)

    def _repr_svg_(self) -> str:
        """The picture of :func:`del_core.render.render_action`, for Jupyter."""
        import tempfile

        from del_core.render import render_action

        with tempfile.TemporaryDirectory() as folder:
            return render_action(self, Path(folder) / "action.svg").read_text(encoding="utf-8")

    def relation(self, agent: str) -> Relation:
        """The agent's event relation (its own, or ``others``)."""
        found = self._relations.get(agent, self._others)
        if found is None:
            raise ActionError(f"action {self.name!r} has no relation for agent {agent!r} and no 'others' relation")
        return found

    def plausibility(self, agent: str) -> np.ndarray | None:
        """The agent's event ranks (its own, or those of ``others`` if it uses that relation)."""
        if agent in self._ranks and (agent in self._relations or agent != "others"):
            return self._ranks[agent]
        return self._ranks.get("others") if agent not in self._relations else None

    @property
    def ranked(self) -> tuple[str, ...]:
        """Names with their own event ranks (``"others"`` for the agents using the others relation)."""
        return tuple(self._ranks)

    def formulas(self) -> tuple[Formula, ...]:
        """Every pre- and postcondition (distinct), evaluated in the model before the update."""
        found: dict[Formula, None] = dict.fromkeys(self._pre)
        for post in self._post:
            found.update(dict.fromkeys(post.values()))
        return tuple(found)

    def with_name(self, name: str) -> ActionModel:
        copy = object.__new__(ActionModel)
        copy.__dict__.update(self.__dict__)
        copy.name = name
        return copy

    def __repr__(self) -> str:
        return f"ActionModel({self.name!r}, events={list(self.events)}, designated={list(self.designated)})"


def _atom(text: str) -> Atom:
    from del_core.parsing import parse_atom

    return parse_atom(text)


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
        r1 = first._ranks.get("others") if agent == "others" else first.plausibility(agent)
        r2 = second._ranks.get("others") if agent == "others" else second.plausibility(agent)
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
    from del_core.update import product_relation

    pair_index = np.arange(i_of.size, dtype=np.int64).reshape(r1.size, r2.size)
    return product_relation(r1, r2, i_of, j_of, pair_index)


# -- files ----------------------------------------------------------------------------------------

_ACTION_KEYS = {"name", "events", "designated", "precondition", "postcondition", "relations", "others",
                "plausibility"}


def action_from_dict(data: Mapping[str, Any], source: str = "<action>", name: str | None = None) -> ActionModel:
    """Build an action model from the file schema (same conventions as model files).

    ```toml
    name = "peek"                       # optional: default is the file's stem
    events = ["e", "skip"]
    designated = ["e"]
    [precondition]                      # formulas; missing events: true
    e = "p"
    [postcondition]                     # optional: atom = formula, read in the old world
    e = { "done(ugv1)" = "true" }
    [relations]                         # per agent: blocks (partition) or { edges = [...] }
    a = [["e"], ["skip"]]
    others = { edges = [["e", "skip"], ["skip", "skip"]] }   # optional: every agent not listed
    [plausibility]                      # optional, per agent: lower is more plausible
    a = { e = 0, skip = 1 }
    ```
    """
    from del_core.errors import FormulaSyntaxError
    from del_core.files import SchemaReader

    r = SchemaReader(source)
    r.only_keys(data, _ACTION_KEYS)
    for required in ("events", "designated"):
        if required not in data:
            raise r.fail(required, "missing key")
    events = r.names(data["events"], "events")
    index = {e: i for i, e in enumerate(events)}
    designated = r.names(data["designated"], "designated")
    unknown = [e for e in designated if e not in index]
    if unknown:
        raise r.fail("designated", f"unknown event {unknown[0]!r}")

    def formula(value: Any, key: str) -> Formula:
        if not isinstance(value, str):
            raise r.fail(key, f"a formula must be text, got {type(value).__name__}")
        try:
            return parse(value)
        except FormulaSyntaxError as exc:
            raise r.fail(key, f"bad formula: {exc}") from None

    pre_table = r.table(data.get("precondition", {}), "precondition")
    pre = {}
    for event, text in pre_table.items():
        if event not in index:
            raise r.fail(f"precondition.{event}", f"unknown event {event!r}")
        pre[event] = formula(text, f"precondition.{event}")
    post_table = r.table(data.get("postcondition", {}), "postcondition")
    post: dict[str, dict[Atom, Formula]] = {}
    for event, assignment in post_table.items():
        if event not in index:
            raise r.fail(f"postcondition.{event}", f"unknown event {event!r}")
        table = r.table(assignment, f"postcondition.{event}")
        post[event] = {}
        for atom_text, value in table.items():
            [atom] = r.atoms([atom_text], f"postcondition.{event}")
            post[event][atom] = formula(value, f"postcondition.{event}.{atom_text}")
    relations_table = r.table(data.get("relations", {}), "relations")
    relations = {agent: r.relation(value, f"relations.{agent}", index, what="event")
                 for agent, value in relations_table.items()}
    others = relations.pop("others", None)
    if "others" in data:
        if others is not None:
            raise r.fail("others", "give 'others' once, at the top level or under [relations]")
        others = r.relation(data["others"], "others", index, what="event")
    ranks_table = r.table(data.get("plausibility", {}), "plausibility")
    ranks = {agent: r.ranks(value, f"plausibility.{agent}", index, what="event")
             for agent, value in ranks_table.items()}
    action_name = data.get("name", name or "action")
    if not isinstance(action_name, str) or not action_name.isidentifier():
        raise r.fail("name", f"an action name must be an identifier, got {action_name!r}")
    try:
        return ActionModel(events, pre, relations, designated, post, ranks, others, name=action_name)
    except ActionError as exc:
        raise r.fail("", str(exc)) from None


def action_to_dict(action: ActionModel) -> dict[str, Any]:
    """The action in the file schema."""
    from del_core.files import relation_to_data

    names = list(action.events)
    data: dict[str, Any] = {"name": action.name, "events": names, "designated": list(action.designated)}
    data["precondition"] = {e: str(action.precondition(e)) for e in names}
    post = {e: {str(a): str(f) for a, f in action.postcondition(e).items()} for e in names if action.postcondition(e)}
    if post:
        data["postcondition"] = post
    relations = {a: relation_to_data(action.relation(a), names) for a in action.agents}
    if action.others is not None:
        relations["others"] = relation_to_data(action.others, names)
    data["relations"] = relations
    ranks = {a: {e: int(r) for e, r in zip(names, vec.tolist(), strict=True)} for a, vec in action._ranks.items()}
    if ranks:
        data["plausibility"] = ranks
    return data


def load_action(path: str | Path) -> ActionModel:
    """Read an action file (``.toml`` or ``.json``); its name defaults to the file's stem."""
    from del_core.files import read_document

    path = Path(path)
    return action_from_dict(read_document(path), str(path), name=path.stem if path.stem.isidentifier() else None)


def load_actions(path: str | Path) -> dict[str, ActionModel]:
    """``{name: action}`` for one action file (for ``[name] phi`` in formulas)."""
    action = load_action(path)
    return {action.name: action, **action.requires}


def save_action(action: ActionModel, path: str | Path) -> None:
    """Write an action file (``.toml`` or ``.json``)."""
    from del_core.files import write_document

    if action.requires:
        raise ModelFileError(str(path), "", "a composed action refers to other actions and cannot be saved alone")
    write_document(action_to_dict(action), path)
