"""Products of models over disjoint atoms as one belief structure: a factored state asked whole.

:func:`del_core.explicit.factored.product_model` multiplies small explicit models over disjoint atoms into one
model whose worlds are the tuples of their worlds. :func:`product_structure` builds the same product
without listing a tuple: each factor's worlds are written as cubes over its own variables, and

* the vocabulary is the factors' atoms, factor after factor, plus fresh atoms ``_world(c, k)``
  numbering (in binary) the worlds of factor ``c`` that its valuation does not tell apart;
* the law is the conjunction of the factors' laws (each the disjunction of its worlds' cubes);
* each agent's relation is the conjunction of its relations in the factors (each over the factor's
  variables and their primed copies), a partition where every factor's is one;
* each ranked agent's plausibility is the **sum** of its ranks in the factors (a factor where it has
  none counts 0), as the explicit product adds them: its levels are the sums, each the disjunction
  of the conjunctions of factor levels that add up to it;
* the actual state is the tuple of the factors' designated worlds when each factor has exactly one.

So the structure has the explicit product's states, relations and ranks, and answers every formula
as the explicit product does; its BDDs grow with the sum of the factors' sizes, not their product.

>>> from del_core import ModelBuilder
>>> a = (ModelBuilder(["x"]).world("p1", "p").world("p0").partition("x", [["p1", "p0"]])
...      .ranks("x", {"p1": 1, "p0": 0}).designate("p1").build())
>>> b = ModelBuilder(["x"]).world("q1", "q").partition("x", [["q1"]]).designate("q1").build()
>>> bs = product_structure([a, b])
>>> len(bs), bs.holds("p & q & K[x] q & ~K[x] p & B[x] ~p & B[x]{p} q")
(2, True)
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import BlockRelation, Relation
from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.belief import BeliefParts, BeliefStructure
from del_core.symbolic.conversion import world_states
from del_core.symbolic.doubling import DoubleFrame

__all__ = ["product_structure", "product_structure_states"]

State = frozenset[str]

Levels = dict[int, Node]  # rank -> the states of that rank


def _checked(models: Sequence[KripkeStructure]) -> tuple[str, ...]:
    """The factors' common agents; :class:`ModelError` unless the factors can be multiplied."""
    if not models:
        raise ModelError("a product needs at least one model")
    agents = tuple(models[0].agents)
    seen: set[s.Atom] = set()
    for model in models:
        if set(model.agents) != set(agents):
            raise ModelError(f"a product needs the same agents, got {list(agents)} and {list(model.agents)}")
        shared = seen & model.atoms
        if shared:
            raise ModelError(f"a product needs disjoint atoms, two factors have {', '.join(sorted(map(str, shared)))}")
        seen |= model.atoms
        for agent in agents:
            if model.explicit_belief(agent) is not None:
                raise ModelError(f"products of explicit belief relations are not supported (agent {agent!r})")
    return agents


def _factor_atoms(models: Sequence[KripkeStructure]) -> tuple[list[list[s.Atom]], list[list[list[s.Atom]]]]:
    """Per factor, its vocabulary (its atoms, then fresh ``_world(c, k)``) and each world's true atoms."""
    taken = {a for model in models for a in model.atoms}
    vocabularies, rows = [], []
    for c, model in enumerate(models):
        vocabulary, true = world_states(model)  # type: ignore[arg-type]
        renamed: dict[s.Atom, s.Atom] = {}
        for atom in vocabulary:
            if atom in model.atoms:
                continue
            fresh = s.Atom(atom.name, (c, *atom.args))
            while fresh in taken:
                fresh = s.Atom("_" + fresh.name, fresh.args)
            taken.add(fresh)
            renamed[atom] = fresh
        vocabularies.append([renamed.get(a, a) for a in vocabulary])
        rows.append([[renamed.get(a, a) for a in row] for row in true])
    return vocabularies, rows


def _relation(m: Manager, frame: DoubleFrame, cubes: Sequence[Node], relation: Relation) -> Node:
    """A factor's relation over its variables and their copies: by blocks for a partition, else by edges."""
    if isinstance(relation, BlockRelation) and relation.is_partition():
        result = m.false
        for label in np.unique(relation.labels).tolist():
            block = m.false
            for w in np.flatnonzero(relation.labels == label).tolist():
                block |= cubes[w]
            result |= block & frame.prime(block)
        return result
    sources, targets = relation.pairs()
    reached: dict[int, Node] = {}
    for source, target in zip(sources.tolist(), targets.tolist(), strict=True):
        reached[source] = reached.get(source, m.false) | frame.prime(cubes[target])
    result = m.false
    for source, found in reached.items():
        result |= cubes[source] & found
    return result


def _sum(m: Manager, first: Levels, second: Levels) -> Levels:
    """The levels of the sum of two independent rankings."""
    total: Levels = {}
    for r1, u in first.items():
        for r2, v in second.items():
            total[r1 + r2] = total.get(r1 + r2, m.false) | (u & v)
    return total


def product_structure(models: Sequence[KripkeStructure], *, backend: str | None = None) -> BeliefStructure:
    """The product of models over disjoint atoms as one belief structure (see the module docstring).

    Parameters
    ----------
    models:
        The factors: the same agents, disjoint atoms, no explicit belief relations (as
        :func:`del_core.explicit.factored.product_model` requires).
    backend:
        ``"cudd"`` or ``"autoref"`` (see :mod:`del_core.symbolic.bdd`).

    Returns
    -------
    BeliefStructure
        Its states are the tuples of the factors' worlds; the actual state is the tuple of their
        designated worlds when every factor has exactly one, else there is none.

    Examples
    --------
    >>> from del_core import ModelBuilder
    >>> from del_core.explicit.actions import private_announcement
    >>> from del_core.explicit.factored import product_model
    >>> from del_core.examples import muddy_children
    >>> one = muddy_children.model(2, [1]).update(private_announcement("m1", ["c1"], soft=True))
    >>> two = (ModelBuilder(["c1", "c2"]).world("q1", "q").world("q0").partition("c1", [["q1"], ["q0"]])
    ...        .partition("c2", [["q1", "q0"]]).ranks("c2", {"q1": 2, "q0": 0}).designate("q1").build())
    >>> bs, m = product_structure([one, two]), product_model([one, two])
    >>> f = "K[c1] m1 & B[c2] ~K[c1] m1 & K[c1] q & B[c2] ~q & B[c2]{q} m1 & ~B[c2] ~m2"
    >>> len(bs) == m.size, bs.holds(f), m.holds(f)
    (True, True, True)
    """
    return product_structure_states(models, backend=backend)[0]


def product_structure_states(models: Sequence[KripkeStructure], *, backend: str | None = None
                             ) -> tuple[BeliefStructure, list[list[State]]]:
    """:func:`product_structure`, and for each factor the state of each of its worlds (in world index
    order): the state of a tuple of worlds is the union of theirs (what a test compares world by world).

    >>> from del_core import ModelBuilder
    >>> a = ModelBuilder(["x"]).world("u", "p").world("v", "p").partition("x", [["u"], ["v"]]).designate("u").build()
    >>> bs, states = product_structure_states([a])
    >>> [sorted(row) for row in states[0]], bs.holds_at("K[x] p", states[0])
    ([['p'], ['_world(0, 0)', 'p']], [True, True])
    """
    agents = _checked(models)
    vocabularies, rows = _factor_atoms(models)
    vocabulary = [a for block in vocabularies for a in block]
    m = Manager(backend)
    frame = DoubleFrame.declare(m, len(vocabulary))
    atoms = dict(zip(vocabulary, frame.variables, strict=True))
    law = m.true
    relations = {a: m.true for a in agents}
    ranked = [a for a in agents if any(model.plausibility(a) is not None for model in models)]
    levels: dict[str, Levels] = {a: {0: m.true} for a in ranked}
    for model, block, true in zip(models, vocabularies, rows, strict=True):
        cubes = [m.cube({atoms[a]: a in set(row) for a in block}) for row in true]
        factor_law = m.false
        for cube in cubes:
            factor_law |= cube
        law &= factor_law
        for agent in agents:
            relations[agent] &= _relation(m, frame, cubes, model.knowledge(agent))
        for agent in ranked:
            ranks = model.plausibility(agent)
            own: Levels = {0: factor_law} if ranks is None else {}
            for w, rank in enumerate([] if ranks is None else ranks.tolist()):
                own[rank] = own.get(rank, m.false) | cubes[w]
            levels[agent] = _sum(m, levels[agent], own)
    orders = {a: tuple(u for _, u in sorted(found.items()) if (u & law) != m.false) for a, found in levels.items()}
    partitions = frozenset(a for a in agents if all(model.knowledge(a).is_partition() for model in models))
    pointed = all(model.designated_indices.size == 1 for model in models)
    state = frozenset(a for model, true in zip(models, rows, strict=True)
                      for a in true[int(model.designated_indices[0])]) if pointed else None
    auxiliary = frozenset(vocabulary) - {a for model in models for a in model.atoms}
    bs = BeliefStructure.from_parts(BeliefParts(frame, tuple(vocabulary), atoms, law, relations, {}, auxiliary,
                                                state, orders, partitions))
    return bs, [[frozenset(str(a) for a in row) for row in true] for true in rows]
