"""Action structures: the data of an action (event) model.

An :class:`ActionStructure` has events, a precondition per event, optional postconditions per event
(factual change ``atom := formula``, evaluated in the old world), per-agent event relations (partition
or edges, as for Kripke models), optional plausibility ranks on events, and designated events. An agent
the action does not list uses the ``others`` relation. Users hold :class:`del_core.explicit.models.ActionModel`
(this data and its picture); the standard actions are in :mod:`del_core.explicit.actions`.

>>> import numpy as np
>>> from del_core.explicit.relations import BlockRelation
>>> a = ActionStructure(["e", "skip"], {"e": "p"}, {}, ["e"], others=BlockRelation(np.zeros(2, int)), name="peek")
>>> a, [str(a.precondition(e)) for e in a.events], a.relation("b").is_partition()
(ActionStructure('peek', events=['e', 'skip'], designated=['e']), ['p', 'true'], True)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any, Self

import numpy as np

from del_core.errors import ActionError
from del_core.explicit.relations import Relation
from del_core.language.parsing import as_formula, parse_atom
from del_core.language.syntax import TOP, Atom, Formula

__all__ = ["ActionStructure"]


class ActionStructure:
    """The data of an immutable action model; see the module docstring.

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
    name: the action's name (used by ``[name] phi`` and by :func:`del_core.explicit.actions.compose`).
    requires: actions that the pre/postconditions refer to by name (filled by ``compose``).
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
        requires: Mapping[str, Self] | None = None,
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
                key = atom if isinstance(atom, Atom) else parse_atom(atom)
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
        self.requires: dict[str, Self] = dict(requires or {})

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

    def with_name(self, name: str) -> Self:
        copy = object.__new__(type(self))
        copy.__dict__.update(self.__dict__)
        copy.name = name
        return copy

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.name!r}, events={list(self.events)}, designated={list(self.designated)})"
