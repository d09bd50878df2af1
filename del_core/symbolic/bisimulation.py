"""Bisimulation of belief structures on BDDs: the coarsest bisimulation by partition refinement, the
minimal structure, and bisimilarity of two pointed structures (or a structure and an explicit model).

The blocks are BDDs over the state variables. They start as the states of the law split by the value
of every atom (auxiliary atoms such as ``_world(k)`` or event atoms do not count: formulas do not
mention them); a block B is then split by a splitter C and a relation R into the states that have an
R-successor in C (the preimage ``exists x' (R(x, x') & C(x'))``, one relational product) and those
that have none. Every block made is used as a splitter once, for each agent's relation and each
belief relation, so when no splitter is left the partition is stable under every one of its blocks:
two states in one block agree on the atoms and reach the same blocks, which is the coarsest
bisimulation (Kanellakis and Smolka's naive refinement; states are never listed, only blocks).

The quotient (:func:`minimise`) numbers the blocks with fresh atoms ``_block(k)``: its states are the
blocks, each with its atoms' values, and its relation ``Q(c, c') = exists x, x' (M(x, c) & R(x, x') &
M(x', c'))``, where ``M(x, c)`` says that state x is in the block numbered c: two relational products,
whatever the number of states.

An agent with a plausibility order also splits by its relation "at least as plausible, within its
cell" (:func:`~del_core.symbolic.plausibility.at_least_as_plausible`): Baltag and Smets' plausibility
bisimulation, as :mod:`del_core.explicit.bisimulation` splits by it, which keeps conditional and safe belief.

>>> from del_core.explicit.models import ModelBuilder
>>> m = (ModelBuilder(["a"]).world("u", "p").world("v", "p").world("w")
...      .edges("a", [("u", "v"), ("v", "u"), ("w", "u")]).designate("w").build())
>>> bs = BeliefStructure.from_model(m)  # u and v get told apart by an auxiliary atom _world(0)
>>> len(bs), len(bisimulation_blocks(bs)), minimise(bs).holds("~p & K[a] p & K[a] K[a] p")
(3, 2, True)
"""

from __future__ import annotations

from collections.abc import Iterable

from del_core.errors import ModelError
from del_core.explicit.models import KripkeModel
from del_core.language import syntax as s
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.belief import BeliefParts, BeliefStructure
from del_core.symbolic.doubling import DoubleFrame, preimage
from del_core.symbolic.errors import PlausibilityError
from del_core.symbolic.plausibility import at_least_as_plausible

__all__ = ["bisimulation_blocks", "minimise", "bisimilar", "disjoint_union"]


def _relations(parts: BeliefParts) -> list[Node]:
    """Every relation a bisimulation respects: each agent's, each separate belief relation, and each
    order's "at least as plausible" within the agent's cells."""
    m, frame = parts.manager, parts.frame
    found: list[Node] = []
    ordered = []
    for agent, order in parts.orders.items():
        if agent not in parts.partitions:
            raise PlausibilityError(f"bisimulation: agent {agent!r} has a plausibility order but its relation is not "
                                    "known to be an equivalence")
        ordered.append(at_least_as_plausible(m, frame, parts.relations[agent], order))
    for relation in [*parts.relations.values(), *parts.beliefs.values(), *ordered]:
        if not any(relation == r for r in found):
            found.append(relation)
    return found


def bisimulation_blocks(structure: BeliefStructure, *, by_rank: bool = False) -> list[Node]:
    """The blocks of the coarsest bisimulation, as BDDs over the state variables (see the module docstring);
    with ``by_rank``, of the coarsest one that also keeps each agent's rank (what a quotient carries)."""
    parts = structure.parts
    m, frame = parts.manager, parts.frame
    blocks = [parts.law] if parts.law != m.false else []
    splits = [m.var(parts.atoms[atom]) for atom in structure.atoms]
    if by_rank:
        splits += [level for order in parts.orders.values() for level in order]
    for split in splits:
        blocks = [half for block in blocks for half in (block & split, block & ~split) if half != m.false]
    relations = _relations(parts)
    pending = list(blocks)
    while pending:
        splitter = pending.pop()
        for relation in relations:
            reach = preimage(m, frame, relation, splitter)
            kept = []
            for block in blocks:
                inside = block & reach
                if inside == m.false or inside == block:
                    kept.append(block)
                    continue
                halves = [inside, block & ~reach]
                kept.extend(halves)
                pending.extend(halves)
            blocks = kept
    return blocks


def _numbered(m: Manager, variables: list[str], index: int) -> Node:
    return m.cube({v: bool(index >> k & 1) for k, v in enumerate(variables)})


def minimise(structure: BeliefStructure) -> BeliefStructure:
    """The quotient of a structure by its coarsest bisimulation: the smallest bisimilar structure, a state
    per block (see the module docstring), on the same manager, states of one block sharing their ranks.
    The actual state becomes its block."""
    parts = structure.parts
    m, frame = parts.manager, parts.frame
    blocks = bisimulation_blocks(structure, by_rank=True)
    visible = [parts.atoms[a] for a in structure.atoms]
    kept = DoubleFrame(m, [(x, frame.primed[x]) for x in visible])
    width = max(1, (len(blocks) - 1).bit_length())
    new_frame, codes = kept.extended(width)
    primed_codes = [new_frame.primed[c] for c in codes]
    member = m.false  # M(x, c): state x is in the block numbered c
    member_primed = m.false
    for k, block in enumerate(blocks):
        member |= block & _numbered(m, codes, k)
        member_primed |= frame.prime(block) & _numbered(m, primed_codes, k)
    old = frozenset(frame.variables)
    old_primed = frame.primed_variables
    hidden = old - frozenset(visible)
    law = m.exist(hidden, member)

    def quotient(relation: Node) -> Node:
        reached = m.and_exists(relation, member_primed, old_primed)
        return m.and_exists(member, reached, old)

    relations = {agent: quotient(r) for agent, r in parts.relations.items()}
    beliefs = {agent: quotient(r) for agent, r in parts.beliefs.items()}
    orders = {agent: tuple(m.and_exists(member, level, old) for level in order)
              for agent, order in parts.orders.items()}
    code_atoms = _fresh_atoms("_block", width, set(parts.vocabulary))
    atoms = {a: parts.atoms[a] for a in structure.atoms}
    atoms.update(zip(code_atoms, codes, strict=True))
    state = None
    if parts.state is not None:
        here = frozenset(parts.atoms[a] for a in parts.state)
        k = next(i for i, block in enumerate(blocks) if m.value_at(block, here))
        state = frozenset(a for a in parts.state if a not in parts.auxiliary) | \
            frozenset(a for j, a in enumerate(code_atoms) if k >> j & 1)
    return BeliefStructure.from_parts(BeliefParts(
        new_frame, (*structure.atoms, *code_atoms), atoms, law, relations, beliefs, frozenset(code_atoms), state,
        orders, parts.partitions))


def _fresh_atoms(name: str, count: int, taken: set[s.Atom]) -> list[s.Atom]:
    found = []
    for k in range(count):
        atom = s.Atom(name, (k,))
        while atom in taken:
            atom = s.Atom("_" + atom.name, atom.args)
        taken.add(atom)
        found.append(atom)
    return found


def disjoint_union(first: BeliefStructure, second: BeliefStructure
                   ) -> tuple[BeliefStructure, tuple[dict[s.Atom, s.Atom], dict[s.Atom, s.Atom]]]:
    """Both structures side by side in a fresh manager: an auxiliary atom ``_side`` (false on the first's
    states, true on the second's), the atoms of both (an atom one side lacks is false there), each
    side's auxiliary atoms kept apart, and the relations of each side within it. An agent with a
    belief relation on one side only believes along its relation on the other (as ``B`` reads it); an
    agent with an order on one side only finds the other side's states equally plausible (as its ``B``,
    ``B{c}`` and ``SB`` read them without one).
    Also returns, for each side, where each of its atoms went (``_side`` is the union's first atom)."""
    if set(first.agents) != set(second.agents):
        raise ModelError("bisimulation compares structures with the same agents")
    shared = list(dict.fromkeys([*first.atoms, *second.atoms]))
    taken = set(shared) | set(first.vocabulary) | set(second.vocabulary)
    side = _fresh_atoms("_side", 1, taken)[0]
    extra = [[a for a in bs.vocabulary if a in bs.parts.auxiliary] for bs in (first, second)]
    renamed = [_fresh_atoms("_aux", len(extra[0]), taken), _fresh_atoms("_aux", len(extra[1]), taken)]
    vocabulary = [side, *shared, *renamed[0], *renamed[1]]
    manager = Manager(first.backend)
    frame = DoubleFrame.declare(manager, len(vocabulary))
    var = dict(zip(vocabulary, frame.variables, strict=True))
    m = manager
    t = m.var(var[side])
    t_primed = m.var(frame.primed[var[side]])
    law = m.false
    targets = []
    relations = {agent: m.false for agent in first.agents}
    believing = {agent for bs in (first, second) for agent in bs.parts.beliefs}
    beliefs = {agent: m.false for agent in believing}
    ranked = {agent for bs in (first, second) for agent in bs.parts.orders}
    if ranked & believing:
        raise PlausibilityError(f"bisimulation: agent {sorted(ranked & believing)[0]!r} has a plausibility order on "
                                "one side and a belief relation on the other")
    depth = max((len(bs.parts.orders.get(a, ())) for bs in (first, second) for a in ranked), default=0)
    levels = {agent: [m.false] * depth for agent in ranked}
    for k, bs in enumerate((first, second)):
        parts = bs.parts
        target = {a: a for a in bs.atoms} | dict(zip(extra[k], renamed[k], strict=True))
        targets.append(target)
        names = {parts.atoms[a]: var[target[a]] for a in parts.vocabulary}
        names |= {parts.frame.primed[v]: frame.primed[w] for v, w in list(names.items())}
        on_side = t if k else ~t
        both_sides = (t & t_primed) if k else (~t & ~t_primed)
        absent = [a for a in vocabulary if a is not side and a not in target.values()]
        blank = m.cube({var[a]: False for a in absent})
        law |= on_side & blank & m.copy_from(parts.manager, parts.law, names)
        for agent in first.agents:
            relation = m.copy_from(parts.manager, parts.relations[agent], names)
            relations[agent] |= both_sides & relation
            if agent in believing:
                found = parts.beliefs.get(agent)
                beliefs[agent] |= both_sides & (relation if found is None else
                                                m.copy_from(parts.manager, found, names))
            if agent in ranked:  # level k of the union: level k of either side (no relation crosses sides)
                order = parts.orders.get(agent, (parts.manager.true,))
                for j, level in enumerate(order):
                    levels[agent][j] |= on_side & m.copy_from(parts.manager, level, names)
    atoms = dict(var)
    auxiliary = frozenset([side, *renamed[0], *renamed[1]])
    orders = {agent: tuple(level for level in found if level != m.false) for agent, found in levels.items()}
    cells = first.parts.partitions & second.parts.partitions
    union = BeliefStructure.from_parts(BeliefParts(frame, tuple(vocabulary), atoms, law, relations, beliefs,
                                                   auxiliary, None, orders, cells))
    return union, (targets[0], targets[1])


def _pointed(item: BeliefStructure | KripkeModel, point: Iterable[str] | str | None
             ) -> tuple[BeliefStructure, frozenset[str]]:
    """A structure and one of its states: a model's world becomes its state, ``None`` the actual state."""
    if isinstance(item, KripkeModel):
        if not isinstance(point, str):
            raise ModelError("give a world of the explicit model by its name")
        structure, states = BeliefStructure.from_model_states(item)
        return structure, states[item.index(point)]
    if point is None:
        if item.state is None:
            raise ModelError("the structure has no actual state: give one")
        return item, item.state
    if isinstance(point, str):
        raise ModelError("give a state of a belief structure as its set of true atoms")
    return item, frozenset(point)


def bisimilar(first: BeliefStructure | KripkeModel, first_point: Iterable[str] | str | None,
              second: BeliefStructure | KripkeModel, second_point: Iterable[str] | str | None) -> bool:
    """Whether two pointed structures are bisimilar; either may be an explicit model with a world name,
    and a structure's point ``None`` is its actual state.

    >>> from del_core.explicit.models import ModelBuilder
    >>> twice = ModelBuilder(["a"]).world("u", "p").world("v", "p").edges("a", [("u", "v"), ("v", "u")]).build()
    >>> once = BeliefStructure(["p"], "p", {"a": "true"}, state=["p"])
    >>> bisimilar(once, None, twice, "u"), bisimilar(once, None, BeliefStructure(["p"], "p", {"a": "false"}), ["p"])
    (True, False)
    """
    one, here = _pointed(first, first_point)
    two, there = _pointed(second, second_point)
    one._as_state(here)  # (raises naming a state that breaks the law)
    two._as_state(there)
    union, maps = disjoint_union(one, two)
    parts = union.parts
    points = []
    for k, (bs, state) in enumerate(((one, here), (two, there))):
        by_text = {str(a): a for a in bs.vocabulary}
        true = {maps[k][by_text[a]] for a in state} | ({parts.vocabulary[0]} if k else set())
        points.append(frozenset(parts.atoms[a] for a in true))
    for block in bisimulation_blocks(union):
        if parts.manager.value_at(block, points[0]):
            return parts.manager.value_at(block, points[1])
    raise ModelError("internal error: a state in no block")  # pragma: no cover

