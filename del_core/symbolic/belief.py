"""Belief structures: any Kripke model as a vocabulary, a state law and a relation per agent, all BDDs.

A belief structure ``(V, theta, R_1..R_n)`` (van Benthem, van Eijck, Gattinger and Su, *Symbolic model
checking for Dynamic Epistemic Logic -- S5 and beyond*, 2017; SMCDEL's ``Symbolic.K``) has the states
of a knowledge structure (the assignments to V satisfying the law theta) and, for each agent, a
relation ``R_i(x, x')`` over V and its primed copy V' (:mod:`del_core.symbolic.doubling`): so K, KD45
or any other relations, not only the partitions that observed atoms give. An agent may also have a
separate belief relation (what ``B``, ``Bd`` and ``CB`` follow, as an explicit belief relation does
on a Kripke model); without one, ``B`` follows ``R_i`` like ``K``. An agent may instead have a
plausibility order (:mod:`del_core.symbolic.plausibility`: its ranks as one BDD per rank), read by
``B``, ``B{c}``, ``SB`` and changed by upgrades as on an explicit plausibility model. Formulas are
translated by :mod:`del_core.symbolic.belief_translate`; action models of any shape are products on
BDDs (:mod:`del_core.symbolic.belief_product`).

Relation formulas write the target state's atoms with :func:`primed` (``p_`` for ``p``):

>>> bs = BeliefStructure(["p", "q"], "true", {"a": "p_ & (q <-> q_)"}, state=["q"])
>>> bs.holds("B[a] p & ~p & K[a] q & ~K[a] ~K[a] p"), len(bs)
(True, 4)
>>> after = bs.announce("p")
>>> after.state, after.holds("K[a] p")
(None, True)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from del_core.errors import ActionError, FormulaSyntaxError, UnknownAgentError
from del_core.explicit.events import ActionStructure
from del_core.explicit.models import KripkeModel
from del_core.explicit.relations import BlockRelation, EdgeRelation, Relation
from del_core.io.diagrams import Diagram
from del_core.language import syntax as s
from del_core.language.parsing import as_formula, parse_atom
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.belief_translate import BeliefContext, BeliefEvaluator
from del_core.symbolic.conversion import world_name, world_states
from del_core.symbolic.diagram import bdd_diagram
from del_core.symbolic.doubling import DoubleFrame
from del_core.symbolic.errors import (
    LawError,
    PlausibilityError,
    StateError,
    StructureSizeError,
    SymbolicError,
    VocabularyError,
)
from del_core.symbolic.plausibility import Order, from_ranks, rank_of
from del_core.symbolic.states import as_atom, as_state
from del_core.symbolic.structure import Extension, KnowledgeStructure

__all__ = ["BeliefStructure", "BeliefParts", "primed"]

State = frozenset[str]
Actions = Mapping[str, ActionStructure]

_BOOLEAN = (s.Atom, s.Top, s.Bottom, s.Not, s.BinaryOperator)


def primed(atom: s.Atom | str) -> s.Atom:
    """The name of an atom at the target state in a relation formula: ``p_`` for ``p``, ``m_(1)`` for ``m(1)``.

    >>> str(primed("muddy(1)"))
    'muddy_(1)'
    """
    a = atom if isinstance(atom, s.Atom) else parse_atom(atom)
    return s.Atom(a.name + "_", a.args)


@dataclass(frozen=True)
class BeliefParts:
    """A belief structure as BDDs: its manager and double frame, the vocabulary (in variable order) with
    each atom's variable, the atoms added by constructions (``_world``, event and copy atoms, which
    bisimulation ignores), the law, each agent's relation and belief relation, the actual state, each
    ranked agent's plausibility order (levels, most plausible first) and the agents whose relation is
    known to be an equivalence (the ones an upgrade can reorder)."""

    frame: DoubleFrame
    vocabulary: tuple[s.Atom, ...]
    atoms: dict[s.Atom, str]
    law: Node
    relations: dict[str, Node]
    beliefs: dict[str, Node] = field(default_factory=dict)
    auxiliary: frozenset[s.Atom] = frozenset()
    state: frozenset[s.Atom] | None = None
    orders: dict[str, Order] = field(default_factory=dict)
    partitions: frozenset[str] = frozenset()

    @property
    def manager(self) -> Manager:
        return self.frame.manager


class BeliefStructure:
    """A Kripke model on BDDs; see the module docstring.

    Parameters
    ----------
    vocabulary:
        The atoms; their order is the BDD order, each atom followed by its primed copy.
    law:
        A boolean formula over the vocabulary: the states are the sets of atoms satisfying it.
    relations:
        ``{agent: boolean formula}`` over the vocabulary (the source state) and the :func:`primed`
        atoms (the target state). Only pairs of states of the law count.
    beliefs:
        Optional ``{agent: formula}``, a separate relation for ``B``, ``Bd`` and ``CB``.
    plausibility:
        Optional ``{agent: [boolean formulas]}``, an order instead of a belief relation, most plausible
        first: a state's rank is the index of the first formula true there (the number of formulas if
        none is), as in :meth:`from_knowledge`. Upgrades need relations known to be equivalences, which
        a relation given as a formula is not: build those with :meth:`from_knowledge`.
    state:
        Optional actual state (its true atoms).
    backend:
        ``"cudd"`` or ``"autoref"`` (see :mod:`del_core.symbolic.bdd`).
    """

    _parts: BeliefParts
    _root: BeliefContext
    _evaluator: BeliefEvaluator

    def __init__(self, vocabulary: Iterable[s.Atom | str], law: s.Formula | str,
                 relations: Mapping[str, s.Formula | str], *, beliefs: Mapping[str, s.Formula | str] | None = None,
                 plausibility: Mapping[str, Sequence[s.Formula | str]] | None = None,
                 state: Iterable[s.Atom | str] | None = None, backend: str | None = None) -> None:
        parts = _empty_parts(vocabulary, list(relations), backend)
        targets = {primed(a): parts.frame.primed[v] for a, v in parts.atoms.items()}
        clash = sorted(set(targets) & set(parts.atoms), key=str)
        if clash:
            raise VocabularyError(f"vocabulary: {str(clash[0])!r} is also the primed name of an atom")
        evaluator = BeliefEvaluator(parts.manager, {**parts.atoms, **targets}, ())
        root = BeliefContext(parts.frame, parts.manager.true, {}, {})

        def boolean(formula: s.Formula | str, where: str, allowed: Mapping[s.Atom, str]) -> Node:
            return evaluator.truth(_boolean(formula, where, allowed), root)

        both = {**parts.atoms, **targets}
        law_bdd = boolean(law, "the law", parts.atoms)
        found = {agent: boolean(f, f"the relation of {agent!r}", both) for agent, f in relations.items()}
        believed = {agent: boolean(f, f"the belief relation of {agent!r}", both)
                    for agent, f in (beliefs or {}).items()}
        for agent in believed:
            if agent not in found:
                raise VocabularyError(f"beliefs: agent {agent!r} has no relation")
        for agent in sorted(set(believed) & set(plausibility or {})):
            raise PlausibilityError(f"agent {agent!r} has a belief relation and a plausibility order: give one")
        self._set(replace(parts, law=law_bdd, relations=found, beliefs=believed))
        if plausibility:
            self._set(replace(self._parts, orders=_orders(self, plausibility)))
        if state is not None:
            self._parts = replace(self._parts, state=self._as_state(state))

    def _set(self, parts: BeliefParts) -> None:
        self._parts = parts
        self._root = BeliefContext(parts.frame, parts.law, parts.relations, parts.beliefs, parts.orders,
                                   parts.partitions)
        self._evaluator = BeliefEvaluator(parts.manager, parts.atoms, parts.relations)

    @classmethod
    def from_parts(cls, parts: BeliefParts) -> BeliefStructure:
        """The structure of given BDDs (what constructions such as minimisation build)."""
        bs = cls.__new__(cls)
        bs._set(parts)
        return bs

    @classmethod
    def from_states(cls, vocabulary: Sequence[s.Atom | str], states: Sequence[Iterable[s.Atom | str]],
                    relations: Mapping[str, Iterable[tuple[int, int]]], *,
                    beliefs: Mapping[str, Iterable[tuple[int, int]]] | None = None,
                    state: Iterable[s.Atom | str] | None = None, auxiliary: Iterable[s.Atom | str] = (),
                    plausibility: Mapping[str, Sequence[int]] | None = None, partitions: Iterable[str] = (),
                    backend: str | None = None) -> BeliefStructure:
        """The structure whose states are exactly ``states`` (each the set of its true atoms) and whose
        relations are the listed pairs of state indices; the law and relations are built as BDDs
        directly. ``auxiliary`` atoms (say, ``_world(k)`` numbering worlds) are ignored by bisimulation.
        ``plausibility`` gives agents a rank per state (lower is more plausible; not with a belief
        relation), ``partitions`` names the agents whose pairs form an equivalence (upgrades need it).

        >>> bs = BeliefStructure.from_states(["p"], [["p"], []], {"a": [(0, 1), (1, 1)]}, state=["p"])
        >>> bs.holds("p & B[a] ~p & K[a] K[a] ~p"), len(bs)
        (True, 2)
        """
        parts = _empty_parts(vocabulary, list(relations), backend)
        m, frame = parts.manager, parts.frame
        order = [parts.atoms[a] for a in parts.vocabulary]
        cubes = []
        for row in states:
            if isinstance(row, str | s.Atom):
                raise StateError("states: give each state as a list of atoms, not one atom or text")
            true = set()
            for item in row:
                atom = as_atom(item, "states")
                if atom not in parts.atoms:
                    raise VocabularyError(f"states: atom {str(atom)!r} is not in the vocabulary")
                true.add(parts.atoms[atom])
            cubes.append({v: v in true for v in order})
        law = m.false
        for cube in cubes:
            law |= m.cube(cube)

        def relation(pairs: Iterable[tuple[int, int]], agent: str) -> Node:
            targets: dict[int, Node] = {}
            for source, target in pairs:
                if not (0 <= source < len(cubes) and 0 <= target < len(cubes)):
                    raise StateError(f"the relation of {agent!r} names state {max(source, target)}, but there are "
                                     f"{len(cubes)} states")
                edge = m.cube({frame.primed[v]: value for v, value in cubes[target].items()})
                targets[source] = targets.get(source, m.false) | edge
            result = m.false
            for source, reached in targets.items():
                result |= m.cube(cubes[source]) & reached
            return result

        hidden = frozenset(as_atom(a, "auxiliary") for a in auxiliary)
        state_bdds = [m.cube(cube) for cube in cubes]
        orders = {}
        for agent, ranks in (plausibility or {}).items():
            if agent not in relations or agent in (beliefs or {}):
                raise PlausibilityError(f"plausibility: agent {agent!r} needs a relation and no belief relation")
            if len(ranks) != len(cubes):
                raise StateError(f"plausibility of {agent!r}: {len(ranks)} ranks for {len(cubes)} states")
            orders[agent] = from_ranks(m, state_bdds, ranks)
        bs = cls.from_parts(replace(parts, law=law, auxiliary=hidden,
                                    relations={a: relation(p, a) for a, p in relations.items()},
                                    beliefs={a: relation(p, a) for a, p in (beliefs or {}).items()},
                                    orders=orders, partitions=frozenset(partitions) & set(relations)))
        if state is not None:
            bs._parts = replace(bs._parts, state=bs._as_state(state))
        return bs

    @classmethod
    def from_knowledge(cls, ks: KnowledgeStructure, *, plausibility: Mapping[str, Sequence[s.Formula | str]] | None
                       = None, backend: str | None = None) -> BeliefStructure:
        """The belief structure of a knowledge structure: the same vocabulary, law and state, and agent i's
        relation ``AND_(p in O_i) p <-> p'`` (it cannot tell apart states that agree on what it observes).
        ``plausibility`` ranks states for some agents by boolean formulas, most plausible first: a state's
        rank is the index of the first formula true there (the number of formulas if none is).

        >>> ks = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"]}, state=["p"])
        >>> BeliefStructure.from_knowledge(ks).holds("K[a] p & ~K[a] q & C[a] (p | q)")
        True
        >>> soft = BeliefStructure.from_knowledge(ks, plausibility={"a": ["~q"]})
        >>> soft.holds("B[a] ~q & ~K[a] ~q & [^^q] B[a] q")
        True
        """
        parts = _empty_parts(ks.vocabulary, ks.agents, backend or ks.backend)
        m = parts.manager
        source = {v: parts.atoms[a] for a, v in zip(ks.vocabulary, _variables(ks), strict=True)}
        law = m.copy_from(ks.manager, ks.law, source)
        relations = {agent: parts.frame.same(parts.atoms[a] for a in seen) for agent, seen in ks.observables.items()}
        state = None if ks.state is None else frozenset(parse_atom(a) for a in ks.state)
        bs = cls.from_parts(replace(parts, law=law, relations=relations, state=state, partitions=frozenset(relations)))
        orders = _orders(bs, plausibility or {})
        return cls.from_parts(replace(bs.parts, orders=orders)) if orders else bs

    @classmethod
    def from_model(cls, model: KripkeModel, *, backend: str | None = None) -> BeliefStructure:
        """The belief structure of any Kripke model (see :meth:`from_model_states`).

        >>> from del_core.explicit.actions import private_announcement
        >>> from del_core.examples import muddy_children
        >>> peeked = muddy_children.model(3, [1, 2]).update(private_announcement("m1", ["c1"]))
        >>> bs = BeliefStructure.from_model(peeked)
        >>> bs.holds("K[c1] m1 & B[c2] ~K[c1] m1"), len(bs) == peeked.size
        (True, True)
        """
        return cls.from_model_states(model, backend=backend)[0]

    @classmethod
    def from_model_states(cls, model: KripkeModel, *, backend: str | None = None
                          ) -> tuple[BeliefStructure, list[State]]:
        """The belief structure of a model, and the state of each world (in world index order): a state
        per world, the model's atoms told apart by fresh ``_world(k)`` atoms where the valuation does not
        (:func:`~del_core.symbolic.conversion.world_states`), each agent's relation and explicit belief
        relation as BDDs, its plausibility ranks as an order. The designated world, if there is exactly
        one, becomes the actual state.

        >>> from del_core.explicit.models import ModelBuilder
        >>> m = (ModelBuilder(["a"]).world("w", "p").world("v").partition("a", [["w", "v"]])
        ...      .ranks("a", {"w": 1, "v": 0}).designate("w").build())
        >>> BeliefStructure.from_model(m).holds("p & B[a] ~p & B[a]{p} p & [^p] B[a] p")
        True
        """
        vocabulary, rows = world_states(model)

        def pairs(relation: Relation) -> list[tuple[int, int]]:
            sources, targets = relation.pairs()
            return list(zip(sources.tolist(), targets.tolist(), strict=True))

        beliefs = {a: pairs(r) for a in model.agents if (r := model.explicit_belief(a)) is not None}
        designated = model.designated_indices
        state = rows[int(designated[0])] if designated.size == 1 else None
        ranks = {a: ranked.tolist() for a in model.agents if (ranked := model.plausibility(a)) is not None}
        cells = [a for a in model.agents if model.knowledge(a).is_partition()]
        bs = cls.from_states(vocabulary, rows, {a: pairs(model.knowledge(a)) for a in model.agents},
                             beliefs=beliefs, state=state, auxiliary=set(vocabulary) - set(model.atoms),
                             plausibility=ranks, partitions=cells, backend=backend)
        return bs, [frozenset(str(a) for a in row) for row in rows]

    # -- views --------------------------------------------------------------------------------------
    @property
    def parts(self) -> BeliefParts:
        return self._parts

    @property
    def vocabulary(self) -> tuple[s.Atom, ...]:
        return self._parts.vocabulary

    @property
    def atoms(self) -> tuple[s.Atom, ...]:
        """The vocabulary without the auxiliary atoms: what formulas about the model talk about."""
        return tuple(a for a in self._parts.vocabulary if a not in self._parts.auxiliary)

    @property
    def agents(self) -> tuple[str, ...]:
        return tuple(self._parts.relations)

    @property
    def law(self) -> Node:
        return self._parts.law

    @property
    def manager(self) -> Manager:
        return self._parts.manager

    @property
    def backend(self) -> str:
        return self.manager.backend

    @property
    def state(self) -> State | None:
        """The actual state, if there is one."""
        return None if self._parts.state is None else frozenset(str(a) for a in self._parts.state)

    def relation(self, agent: str) -> Node:
        """The agent's relation, a BDD over the state variables and their primed copies."""
        return self._parts.relations[agent]

    def belief(self, agent: str) -> Node | None:
        """The agent's separate belief relation, or ``None`` (``B`` then follows :meth:`relation`)."""
        return self._parts.beliefs.get(agent)

    def plausibility(self, agent: str) -> Order | None:
        """The agent's plausibility order (a BDD per rank, most plausible first), or ``None``."""
        return self._parts.orders.get(agent)

    def __len__(self) -> int:
        """The number of states."""
        return self._count(self._parts.law)

    def __repr__(self) -> str:
        return (f"BeliefStructure({len(self._parts.vocabulary)} atoms, {len(self)} states, "
                f"agents={list(self.agents)}, backend={self.backend!r})")

    # -- states (the protocol of Extension) -----------------------------------------------------------
    @property
    def _manager(self) -> Manager:
        return self.manager

    def _count(self, bdd: Node) -> int:
        return self.manager.count(bdd & self._parts.law, len(self._parts.frame.variables))

    def _variables_of(self, atoms: Iterable[s.Atom]) -> frozenset[str]:
        return frozenset(self._parts.atoms[a] for a in atoms)

    def _member(self, bdd: Node, state: Iterable[s.Atom | str]) -> bool:
        atoms = frozenset(as_atom(a, "state") for a in state)
        if any(a not in self._parts.atoms for a in atoms):
            return False
        return self.manager.value_at(bdd & self._parts.law, self._variables_of(atoms))

    def _states_of(self, bdd: Node) -> list[State]:
        """The states in ``bdd``, sorted as :meth:`KnowledgeStructure.states` sorts them."""
        names = [self._parts.atoms[a] for a in self._parts.vocabulary]
        position = {v: i for i, v in enumerate(names)}
        atom_of = {v: str(a) for a, v in self._parts.atoms.items()}
        found = []
        for assignment in self.manager.assignments(bdd & self._parts.law, names):
            true = sorted((v for v, value in assignment.items() if value), key=position.__getitem__)
            found.append((tuple(position[v] for v in true), frozenset(atom_of[v] for v in true)))
        found.sort(key=lambda item: (len(item[0]), item[0]))
        return [state for _, state in found]

    def _as_state(self, state: Iterable[s.Atom | str], where: str = "state") -> frozenset[s.Atom]:
        return as_state(state, self._parts.atoms, lambda atoms: self._member(self._parts.law, atoms), where)

    # -- queries --------------------------------------------------------------------------------------
    def _evaluator_for(self, formula: s.Formula, actions: Actions | None) -> BeliefEvaluator:
        evaluator = self._evaluator if not actions else \
            BeliefEvaluator(self.manager, self._parts.atoms, self.agents, actions)
        evaluator.check(formula)
        return evaluator

    def truth(self, formula: s.Formula | str, actions: Actions | None = None) -> Node:
        """``||formula||``, a BDD over the state variables (meaningful on the states of the law)."""
        f = as_formula(formula)
        return self._evaluator_for(f, actions).truth(f, self._root)

    def extension(self, formula: s.Formula | str, actions: Actions | None = None) -> Extension:
        """The states where ``formula`` holds, as a BDD with their ``count``."""
        return Extension(self, self.truth(formula, actions) & self._parts.law)  # type: ignore[arg-type]

    def holds(self, formula: s.Formula | str, state: Iterable[s.Atom | str] | None = None,
              actions: Actions | None = None) -> bool:
        """Whether ``formula`` holds at ``state`` (default: the actual state; with neither, at every state)."""
        chosen = self._parts.state if state is None else self._as_state(state)
        truth = self.truth(formula, actions)
        if chosen is None:
            return bool((self._parts.law & ~truth) == self.manager.false)
        return self.manager.value_at(truth, self._variables_of(chosen))

    def holds_at(self, formula: s.Formula | str, states: Iterable[Iterable[s.Atom | str]],
                 actions: Actions | None = None) -> list[bool]:
        """Whether ``formula`` holds at each of ``states`` (each the set of its true atoms), from one BDD.

        >>> BeliefStructure(["p"], "true", {"a": "p_"}).holds_at("B[a] p & ~p", [[], ["p"]])
        [True, False]
        """
        truth = self.truth(formula, actions)
        return [self.manager.value_at(truth, self._variables_of(self._as_state(state))) for state in states]

    def valid(self, formula: s.Formula | str, actions: Actions | None = None) -> bool:
        """Whether ``formula`` holds at every state."""
        return bool((self._parts.law & ~self.truth(formula, actions)) == self.manager.false)

    def satisfiable(self, formula: s.Formula | str, actions: Actions | None = None) -> bool:
        """Whether ``formula`` holds at some state."""
        return bool((self._parts.law & self.truth(formula, actions)) != self.manager.false)

    def states(self, formula: s.Formula | str = s.TOP, actions: Actions | None = None) -> list[State]:
        """The states where ``formula`` holds, each the frozenset of its true atoms' texts."""
        return self._states_of(self.truth(formula, actions))

    def with_state(self, state: Iterable[s.Atom | str] | None) -> BeliefStructure:
        """The same structure with another actual state (``None``: none), as
        :meth:`KnowledgeStructure.with_state <del_core.symbolic.structure.KnowledgeStructure.with_state>`.

        >>> BeliefStructure(["p"], "true", {"a": "p_"}).with_state(["p"]).state
        frozenset({'p'})
        """
        chosen = None if state is None else self._as_state(state)
        return BeliefStructure.from_parts(replace(self._parts, state=chosen))

    def diagram(self, formula: s.Formula | str | None = None, actions: Actions | None = None) -> Diagram:
        """The BDD of the law (and, given a formula, of the states where it holds) as a picture's data,
        as :meth:`KnowledgeStructure.diagram <del_core.symbolic.structure.KnowledgeStructure.diagram>`
        draws it (no level is marked with observers: relations are not observed atoms).

        >>> d = BeliefStructure(["p", "q"], "p | q", {"a": "p_"}).diagram("B[a] p")
        >>> [name for name, _ in d.roots], d.ruler()
        (['law', 'law & B[a] p'], ['p', 'q'])
        """
        p = self._parts
        roots = [("law", p.law)]
        if formula is not None:
            f = as_formula(formula)
            roots.append((f"law & {f}", self.truth(f, actions) & p.law))
        atoms = {p.atoms[a]: str(a) for a in p.vocabulary}
        return bdd_diagram(self.manager, roots, atoms, None,
                           notes=[f"{len(self)} states of {len(p.vocabulary)} atoms"])

    # -- updates --------------------------------------------------------------------------------------
    def announce(self, formula: s.Formula | str, actions: Actions | None = None) -> BeliefStructure:
        """After the public announcement of ``formula``: the law becomes ``law & ||f||`` and every relation
        is restricted to it (``R & law & law'``). The actual state is kept if ``formula`` holds there."""
        truth = self.truth(formula, actions)
        p = self._parts
        law = p.law & truth
        both = law & p.frame.prime(law)
        state = p.state if p.state is not None and self.manager.value_at(truth, self._variables_of(p.state)) \
            else None
        return BeliefStructure.from_parts(replace(
            p, law=law, relations={a: r & both for a, r in p.relations.items()},
            beliefs={a: r & both for a, r in p.beliefs.items()}, state=state,
            orders={a: _on(self.manager, law, order) for a, order in p.orders.items()}))

    def upgrade(self, formula: s.Formula | str, kind: str = "radical", actions: Actions | None = None
                ) -> BeliefStructure:
        """After every agent's plausibility is upgraded by ``formula`` (``kind``: ``"radical"``, ``[^^f]``,
        or ``"conservative"``, ``[^f]``): the same states and relations, new orders
        (:mod:`del_core.symbolic.plausibility`); belief relations give way to the orders. Every agent's
        relation must be known to be an equivalence (:class:`~del_core.symbolic.errors.PlausibilityError`).

        >>> bs = BeliefStructure.from_knowledge(KnowledgeStructure(["p"], "true", {"a": []}, state=[]))
        >>> bs.upgrade("p").holds("~p & B[a] p & ~K[a] p"), bs.upgrade("p").plausibility("a") is not None
        (True, True)
        """
        if kind not in ("radical", "conservative"):
            raise PlausibilityError(f"an upgrade is 'radical' or 'conservative', got {kind!r}")
        after = self._root.upgraded(kind, self.truth(formula, actions))
        return BeliefStructure.from_parts(replace(self._parts, beliefs={}, orders=after.orders))

    def update(self, action: ActionStructure, actions: Actions | None = None) -> BeliefStructure:
        """The product ``F x A`` with an action model of any shape (:mod:`del_core.symbolic.belief_product`):
        the event atoms ``_ev(action, k)`` and the old values of changed atoms (``_was_p``) join the
        vocabulary as auxiliary atoms, at the bottom of the order. With an actual state, the new one is
        the pair of it and the one designated event that can happen there (none if several can);
        :class:`~del_core.errors.ActionError` if none can.

        >>> from del_core.explicit.actions import private_announcement
        >>> bs = BeliefStructure.from_knowledge(KnowledgeStructure(["p"], "true", {"a": [], "b": []}, state=["p"]))
        >>> peeked = bs.update(private_announcement("p", ["a"]))
        >>> peeked.holds("K[a] p & ~K[b] p & B[b] ~K[a] p"), len(peeked)
        (True, 3)
        """
        named = {**(actions or {}), action.name: action}
        probe = s.ActionBox(action.name, None, s.TOP)
        evaluator = BeliefEvaluator(self.manager, self._parts.atoms, self.agents, named)
        evaluator.check(probe)
        prod, _ = evaluator.product(action.name, self._root)
        p = self._parts
        taken = set(p.atoms)
        atoms = dict(p.atoms)
        bits = []
        for k, var in enumerate(prod.events):
            atom = _fresh(s.Atom("_ev", (action.name, k)), taken)
            atoms[atom] = var
            bits.append(atom)
        was = []
        for changed, var in prod.copies:
            atom = _fresh(s.Atom("_was_" + changed.name, changed.args), taken)
            atoms[atom] = var
            was.append((changed, atom))
        added = (*bits, *(copy for _, copy in was))
        state = None if p.state is None else self._state_after(action, evaluator, bits, was)
        return BeliefStructure.from_parts(BeliefParts(
            prod.frame, (*p.vocabulary, *added), atoms, prod.law, prod.relations, prod.beliefs,
            p.auxiliary | frozenset(added), state, prod.orders, prod.partitions))

    def _state_after(self, action: ActionStructure, evaluator: BeliefEvaluator, bits: list[s.Atom],
                     was: list[tuple[s.Atom, s.Atom]]) -> frozenset[s.Atom] | None:
        """The actual state after ``action``: the old one with the one designated event that can happen
        there (``None`` if several can), its changes made, the old values in the copies."""
        old = self._parts.state
        assert old is not None
        here = self._variables_of(old)
        value = self.manager.value_at
        happening = [e for e in action.designated_indices.tolist()
                     if value(evaluator.truth(action.precondition(e), self._root), here)]
        if not happening:
            raise ActionError(f"action {action.name!r} cannot happen: no designated event's precondition holds "
                              "at the actual state")
        if len(happening) > 1:
            return None
        e = happening[0]
        post = action.postcondition(e)
        atoms = {a for a in old if a not in post}
        atoms |= {a for a, f in post.items() if value(evaluator.truth(f, self._root), here)}
        atoms |= {copy for changed, copy in was if changed in old}
        atoms |= {atom for k, atom in enumerate(bits) if e >> k & 1}
        return frozenset(atoms)

    # -- conversion -----------------------------------------------------------------------------------
    def to_model(self, *, max_states: int = 1 << 12) -> KripkeModel:
        """The explicit model: a world per state (named by its true atoms, ``{}`` for none; the valuation
        has the :attr:`atoms`, not the auxiliary ones), each agent's relation and belief relation as
        edges (an equivalence as a partition), its order as ranks, the actual state designated (or every state).

        >>> bs = BeliefStructure(["p"], "true", {"a": "p_"}, state=[])
        >>> m = bs.to_model()
        >>> list(m.worlds), m.designated, m.holds("B[a] p & ~p")
        (['{}', '{p}'], ('{}',), True)
        """
        count = len(self)
        if count > max_states:
            raise StructureSizeError(f"the structure has {count} states; to_model builds at most {max_states} "
                                     "(pass max_states= to allow more)")
        if count == 0:
            raise SymbolicError("the law has no state: an explicit model needs at least one world")
        p = self._parts
        states = self._states_of(p.law)
        order = {str(a): i for i, a in enumerate(p.vocabulary)}
        index = {state: i for i, state in enumerate(states)}
        text_of = {v: str(a) for a, v in p.atoms.items()}
        primed_names = [p.frame.primed[p.atoms[a]] for a in p.vocabulary]
        target_law = p.frame.prime(p.law)
        m = self.manager

        def edges(relation: Node) -> EdgeRelation:
            sources, targets = [], []
            for i, state in enumerate(states):
                here = {v: (text_of[v] in state) for v in (p.atoms[a] for a in p.vocabulary)}
                reached = m.bdd.let(here, relation) & target_law
                for assignment in m.assignments(reached, primed_names):
                    target = frozenset(text_of[p.frame.unprimed[v]] for v, value in assignment.items() if value)
                    sources.append(i)
                    targets.append(index[target])
            return EdgeRelation.from_pairs(np.array(sources, dtype=np.int64), np.array(targets, dtype=np.int64),
                                           len(states))

        valuation = {a: np.array([str(a) in state for state in states], dtype=bool) for a in self.atoms}
        knowledge: dict[str, Relation] = {a: edges(r) for a, r in p.relations.items()}
        for agent in p.partitions:  # each cell labelled by its first state
            found = knowledge[agent]
            first = np.full(len(states), len(states), dtype=np.int64)
            sources, targets = found.pairs()
            np.minimum.at(first, sources, targets)
            knowledge[agent] = BlockRelation(BlockRelation.compact(first))
        belief = {a: edges(r) for a, r in p.beliefs.items()}
        variables = [self._variables_of(self._as_state(state)) for state in states]
        ranks = {a: np.array([rank_of(m, order, v) for v in variables], dtype=np.int64)
                 for a, order in p.orders.items()}
        actual = self.state
        designated = range(len(states)) if actual is None else [index[actual]]
        names = [world_name(state, order) for state in states]
        return KripkeModel(names, list(p.relations), valuation, knowledge, designated, ranks, belief)


def _boolean(formula: s.Formula | str, where: str, allowed: Mapping[s.Atom, str]) -> s.Formula:
    """``formula`` parsed, refused unless it is boolean over the ``allowed`` atoms."""
    try:
        f = as_formula(formula)
    except FormulaSyntaxError as exc:
        raise LawError(f"{where}: {exc}") from None
    for node in s.walk(f):
        if not isinstance(node, _BOOLEAN):
            raise LawError(f"{where} must be a boolean formula, but it has the modality {node}")
        if isinstance(node, s.Atom) and node not in allowed:
            raise VocabularyError(f"{where}: atom {str(node)!r} is not in the vocabulary")
    return f


def _orders(bs: BeliefStructure, plausibility: Mapping[str, Sequence[s.Formula | str]]) -> dict[str, Order]:
    """Each listed agent's order from boolean formulas, most plausible first (a state's level is the
    first formula true there; one more level for the states where none is)."""
    p, m = bs.parts, bs.manager
    orders = {}
    for agent, levels in plausibility.items():
        if agent not in p.relations:
            raise UnknownAgentError(f"plausibility: unknown agent {agent!r} (agents: {', '.join(p.relations)})")
        if isinstance(levels, str):
            raise PlausibilityError(f"plausibility of {agent!r}: give a list of formulas, not one text")
        left, found = m.true, []
        for k, formula in enumerate([*levels, s.TOP]):
            truth = bs.truth(_boolean(formula, f"plausibility of {agent!r}, level {k}", p.atoms))
            found.append(left & truth)
            left &= ~truth
        orders[agent] = tuple(level for level in found if (level & p.law) != m.false)
    return orders


def _on(m: Manager, law: Node, order: Order) -> Order:
    """The levels of ``order`` restricted to the law, empty ones dropped."""
    return tuple(level & law for level in order if (level & law) != m.false)


def _fresh(atom: s.Atom, taken: set[s.Atom]) -> s.Atom:
    while atom in taken:
        atom = s.Atom("_" + atom.name, atom.args)
    taken.add(atom)
    return atom


def _variables(ks: KnowledgeStructure) -> list[str]:
    """The BDD variable of each vocabulary atom of a knowledge structure (in vocabulary order)."""
    return [ks._frame.atoms[a] for a in ks.vocabulary]


def _empty_parts(vocabulary: Iterable[s.Atom | str], agents: Iterable[str], backend: str | None) -> BeliefParts:
    """A fresh manager with the vocabulary's variables, each followed by its copy; no law yet."""
    if isinstance(vocabulary, str):
        raise VocabularyError("the vocabulary must be a list of atoms, not one text")
    atoms = [as_atom(a, "vocabulary") for a in vocabulary]
    if len(set(atoms)) != len(atoms):
        twice = next(a for a in atoms if atoms.count(a) > 1)
        raise VocabularyError(f"vocabulary: atom {str(twice)!r} is listed twice")
    listed = list(agents)
    for agent in listed:
        if not isinstance(agent, str) or not agent.isidentifier() or not agent.isascii():
            raise VocabularyError(f"relations: agent names must be identifiers, got {agent!r}")
    manager = Manager(backend)
    frame = DoubleFrame.declare(manager, len(atoms))
    return BeliefParts(frame, tuple(atoms), dict(zip(atoms, frame.variables, strict=True)), manager.true,
                       {a: manager.true for a in listed})

