"""Kripke models: worlds, agents, valuation, knowledge, plausibility or belief, designated worlds.

A :class:`KripkeModel` is immutable. Worlds have names and are indexed ``0..n-1`` internally; the
valuation maps each ground atom to a boolean vector over worlds (an atom the model never mentions is
false everywhere); each agent has a knowledge :class:`~del_core.relations.Relation` and, optionally,
plausibility ranks (lower = more plausible; Baltag and Smets) or an explicit belief relation.

>>> m = (ModelBuilder(["a"])
...      .world("w1", "p").world("w2")
...      .partition("a", [["w1", "w2"]])
...      .designate("w1").build())
>>> m.holds("p & ~K[a] p"), sorted(m.extension("M[a] ~p"))
(True, ['w1', 'w2'])
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from del_core.errors import ModelError, UnknownAgentError, UnknownWorldError
from del_core.parsing import as_formula, parse_atom
from del_core.relations import (
    DENSE_LIMIT,
    BlockRelation,
    EdgeRelation,
    FrameProperties,
    Relation,
    dense_closure,
    dense_union,
    union_reachability,
)
from del_core.syntax import Atom, Formula

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["KripkeModel", "ModelBuilder", "SubsetNames", "partition_from_blocks", "relation_from_edges"]


class KripkeModel:
    """An epistemic (plausibility) model ``(W, R_a, V, W_d)``; see the module docstring.

    Parameters
    ----------
    worlds:
        World names (any sequence of distinct strings).
    agents:
        Agent names.
    valuation:
        ``{atom: bool vector over worlds}`` (atoms as :class:`Atom` or text).
    knowledge:
        ``{agent: Relation}``; every agent needs one.
    designated:
        Indices of the designated (actual) worlds.
    plausibility:
        Optional ``{agent: int rank vector}``, lower is more plausible.
    belief:
        Optional ``{agent: Relation}``, an explicit (e.g. KD45) belief relation.
    """

    def __init__(
        self,
        worlds: Sequence[str],
        agents: Sequence[str],
        valuation: Mapping[Atom, np.ndarray] | Mapping[str, np.ndarray],
        knowledge: Mapping[str, Relation],
        designated: Iterable[int],
        plausibility: Mapping[str, np.ndarray] | None = None,
        belief: Mapping[str, Relation] | None = None,
    ) -> None:
        self._worlds = worlds
        n = len(worlds)
        if n == 0:
            raise ModelError("a model needs at least one world")
        self._agents = tuple(agents)
        if len(set(self._agents)) != len(self._agents):
            raise ModelError(f"duplicate agents in {list(self._agents)}")
        self._valuation: dict[Atom, np.ndarray] = {}
        for key, vector in valuation.items():
            atom = key if isinstance(key, Atom) else parse_atom(key)
            vec = np.asarray(vector, dtype=bool)
            if vec.shape != (n,):
                raise ModelError(f"valuation of {atom} must have one entry per world ({n}), got {vec.shape}")
            vec.setflags(write=False)
            self._valuation[atom] = vec
        self._knowledge = self._check_relations(knowledge, "knowledge", n, required=True)
        self._belief = self._check_relations(belief or {}, "belief", n, required=False)
        self._ranks: dict[str, np.ndarray] = {}
        converted: dict[int, np.ndarray] = {}  # agents given the same rank array share one copy
        for agent, ranks in (plausibility or {}).items():
            self._require_agent(agent, "plausibility")
            if agent in self._belief:
                raise ModelError(f"agent {agent!r} has both plausibility ranks and a belief relation")
            vec = np.asarray(ranks)
            if vec.shape != (n,) or not np.issubdtype(vec.dtype, np.integer):
                raise ModelError(f"plausibility of {agent!r} must be one integer per world")
            if id(ranks) not in converted:
                vec = vec.astype(np.int64)
                vec.setflags(write=False)
                converted[id(ranks)] = vec
            self._ranks[agent] = converted[id(ranks)]
        designated_idx = np.unique(np.asarray(list(designated), dtype=np.int64))
        if designated_idx.size and (designated_idx.min() < 0 or designated_idx.max() >= n):
            raise ModelError("a designated world index is out of range")
        designated_idx.setflags(write=False)
        self._designated = designated_idx
        self._caches: dict[str, Any] = {}

    def _require_agent(self, agent: str, where: str) -> None:
        if agent not in self._agents:
            raise UnknownAgentError(f"{where}: unknown agent {agent!r} (agents: {', '.join(self._agents)})")

    def _check_relations(self, relations: Mapping[str, Relation], what: str, n: int,
                         *, required: bool) -> dict[str, Relation]:
        checked: dict[str, Relation] = {}
        for agent, relation in relations.items():
            self._require_agent(agent, what)
            if not isinstance(relation, Relation) or relation.size != n:
                raise ModelError(f"{what} relation of {agent!r} must be a Relation over {n} worlds")
            checked[agent] = relation
        if required:
            missing = [a for a in self._agents if a not in checked]
            if missing:
                raise ModelError(f"no {what} relation for agent(s) {', '.join(missing)}")
        return checked

    # -- read-only views -----------------------------------------------------------------------
    @property
    def worlds(self) -> Sequence[str]:
        """World names, in index order."""
        return self._worlds

    @property
    def agents(self) -> tuple[str, ...]:
        return self._agents

    @property
    def size(self) -> int:
        """The number of worlds."""
        return len(self._worlds)

    def __len__(self) -> int:
        return self.size

    @property
    def atoms(self) -> frozenset[Atom]:
        """Atoms the valuation mentions."""
        return frozenset(self._valuation)

    @property
    def designated(self) -> tuple[str, ...]:
        """Names of the designated worlds."""
        return tuple(self._worlds[i] for i in self._designated)

    @property
    def designated_indices(self) -> np.ndarray:
        return self._designated

    def truth(self, atom: Atom | str) -> np.ndarray:
        """The atom's truth vector over worlds (all false for an atom the model never mentions)."""
        key = atom if isinstance(atom, Atom) else parse_atom(atom)
        found = self._valuation.get(key)
        return np.zeros(self.size, dtype=bool) if found is None else found

    @property
    def valuation(self) -> Mapping[Atom, np.ndarray]:
        return dict(self._valuation)

    def true_atoms(self, world: str | int) -> frozenset[Atom]:
        """The atoms true at one world."""
        index = self.index(world) if isinstance(world, str) else world
        return frozenset(a for a, v in self._valuation.items() if v[index])

    def knowledge(self, agent: str) -> Relation:
        """The agent's knowledge (epistemic accessibility) relation."""
        self._require_agent(agent, "knowledge")
        return self._knowledge[agent]

    def plausibility(self, agent: str) -> np.ndarray | None:
        """The agent's rank vector, or ``None``."""
        self._require_agent(agent, "plausibility")
        return self._ranks.get(agent)

    def explicit_belief(self, agent: str) -> Relation | None:
        """The agent's explicit belief relation, or ``None``."""
        self._require_agent(agent, "belief")
        return self._belief.get(agent)

    def belief(self, agent: str) -> Relation:
        """The relation ``B[agent]`` quantifies over: explicit, derived from ranks, or knowledge."""
        self._require_agent(agent, "belief")
        cache = self._caches.setdefault("belief", {})
        if agent not in cache:
            if agent in self._belief:
                cache[agent] = self._belief[agent]
            elif agent in self._ranks:  # agents sharing relation and ranks share the result
                shared = self._caches.setdefault("belief_by_input", {})
                key = (id(self._knowledge[agent]), id(self._ranks[agent]))
                if key not in shared:
                    shared[key] = self._knowledge[agent].most_plausible(self._ranks[agent])
                cache[agent] = shared[key]
            else:
                cache[agent] = self._knowledge[agent]
        return cache[agent]

    def index(self, world: str) -> int:
        """The index of a world name."""
        lookup = self._caches.get("index")
        if lookup is None:
            lookup = self._caches["index"] = {name: i for i, name in enumerate(self._worlds)}
            if len(lookup) != self.size:
                raise ModelError("world names are not distinct")
        try:
            return lookup[world]
        except (KeyError, TypeError):
            raise UnknownWorldError(f"unknown world {world!r}") from None

    # -- queries -------------------------------------------------------------------------------
    def _repr_svg_(self) -> str | None:
        """The picture of :func:`del_core.render.render_model`, for Jupyter (None above its size limit)."""
        import tempfile
        from pathlib import Path

        from del_core.render import MAX_RENDERED_WORLDS, render_model

        if self.size > MAX_RENDERED_WORLDS:
            return None
        with tempfile.TemporaryDirectory() as folder:
            return render_model(self, Path(folder) / "model.svg").read_text(encoding="utf-8")

    def explain(self, formula: Formula | str, world: str) -> Any:
        """Why ``formula`` holds or fails at ``world``: a :class:`del_core.explain.Explanation` tree."""
        from del_core.explain import explain

        return explain(self, formula, world)

    def truth_vector(self, formula: Formula | str, actions: Mapping[str, Any] | None = None) -> np.ndarray:
        """The formula's truth value at every world, as a boolean vector."""
        from del_core.checking import evaluate

        return evaluate(self, as_formula(formula), actions=actions)

    def extension(self, formula: Formula | str, actions: Mapping[str, Any] | None = None) -> frozenset[str]:
        """The names of the worlds where the formula holds."""
        vector = self.truth_vector(formula, actions)
        return frozenset(self._worlds[int(i)] for i in np.flatnonzero(vector))

    def holds(self, formula: Formula | str, world: str | Iterable[str] | None = None,
              actions: Mapping[str, Any] | None = None) -> bool:
        """Whether the formula holds at ``world`` (a name or several; default: every designated world)."""
        vector = self.truth_vector(formula, actions)
        if world is None:
            indices = self._designated
        elif isinstance(world, str):
            indices = np.array([self.index(world)])
        else:
            indices = np.array([self.index(w) for w in world], dtype=np.int64)
        return bool(vector[indices].all())

    def valid(self, formula: Formula | str, actions: Mapping[str, Any] | None = None) -> bool:
        """Whether the formula holds at every world of the model."""
        return bool(self.truth_vector(formula, actions).all())

    def satisfiable(self, formula: Formula | str, actions: Mapping[str, Any] | None = None) -> bool:
        """Whether the formula holds at some world of the model."""
        return bool(self.truth_vector(formula, actions).any())

    # -- structure -----------------------------------------------------------------------------
    def frame_properties(self, agent: str, *, belief: bool = False) -> FrameProperties:
        """Frame conditions of the agent's knowledge relation (or of its belief relation)."""
        relation = self.belief(agent) if belief else self.knowledge(agent)
        return relation.frame_properties()

    def restrict(self, keep: np.ndarray | Iterable[str]) -> KripkeModel:
        """The submodel on the kept worlds (a bool mask over worlds, or world names).

        Designated worlds outside the kept set are dropped. Belief derived from plausibility is
        recomputed among the kept worlds (most plausible *remaining* worlds).
        """
        mask = self._mask(keep)
        kept = np.flatnonzero(mask)
        if not kept.size:
            raise ModelError("cannot restrict a model to no worlds")
        designated = np.searchsorted(kept, self._designated[mask[self._designated]])
        restricted: dict[int, Any] = {}  # shared relations and rank vectors are restricted once

        def cut(item: Any) -> Any:
            if id(item) not in restricted:
                restricted[id(item)] = item.restrict(kept) if isinstance(item, Relation) else item[kept]
            return restricted[id(item)]

        return KripkeModel(
            worlds=SubsetNames(self._worlds, kept),
            agents=self._agents,
            valuation={a: v[kept] for a, v in self._valuation.items()},
            knowledge={a: cut(r) for a, r in self._knowledge.items()},
            designated=designated,
            plausibility={a: cut(r) for a, r in self._ranks.items()},
            belief={a: cut(r) for a, r in self._belief.items()},
        )

    def _mask(self, keep: np.ndarray | Iterable[str]) -> np.ndarray:
        if isinstance(keep, np.ndarray) and keep.dtype == bool:
            if keep.shape != (self.size,):
                raise ModelError("a world mask needs one entry per world")
            return keep
        mask = np.zeros(self.size, dtype=bool)
        for name in keep:
            mask[self.index(name)] = True
        return mask

    def generated_submodel(self, start: Iterable[str] | None = None) -> KripkeModel:
        """The submodel of worlds reachable (0 or more steps, any agent, knowledge or belief)
        from ``start`` (default: the designated worlds)."""
        origin = self._designated if start is None else np.array([self.index(w) for w in start], np.int64)
        if origin.size == 0:
            return self
        seed = np.zeros(self.size, dtype=bool)
        seed[origin] = True
        relations = list(self._knowledge.values()) + [self.belief(a) for a in self._agents]
        if self.size <= DENSE_LIMIT:  # small models: a dense fixed point beats building sparse graphs
            reached = dense_closure(dense_union(relations, self.size), seed)
            return self if reached.all() else self.restrict(reached)
        transposed = [EdgeRelation.from_sparse(r.to_sparse().T.tocsr()) if not r.is_partition() else r
                      for r in relations]
        reachable = seed | union_reachability(transposed, seed)
        return self if reachable.all() else self.restrict(reachable)

    @cached_property
    def _names_tuple(self) -> tuple[str, ...]:
        return tuple(self._worlds)

    def to_networkx(self) -> nx.MultiDiGraph:
        """A ``networkx.MultiDiGraph``: a node per world (``atoms``, ``designated``) and one edge per
        related pair and agent (``key=agent``, ``relation='knowledge'`` or ``'belief'``)."""
        import networkx as nx

        graph = nx.MultiDiGraph(agents=self._agents)
        designated = set(self._designated.tolist())
        for i, name in enumerate(self._worlds):
            graph.add_node(name, atoms=sorted(str(a) for a in self.true_atoms(i)), designated=i in designated)
        names = self._names_tuple
        for agent in self._agents:
            layers = [("knowledge", self._knowledge[agent])]
            if agent in self._ranks or agent in self._belief:
                layers.append(("belief", self.belief(agent)))
            for kind, relation in layers:
                src, dst = relation.pairs()
                graph.add_edges_from((names[s], names[d], f"{kind}:{agent}", {"agent": agent, "relation": kind})
                                     for s, d in zip(src.tolist(), dst.tolist(), strict=True))
        return graph

    def update(self, action: Any, *, contract: bool = False) -> KripkeModel:
        """The product update ``self ⊗ action`` (see :func:`del_core.update.product_update`)."""
        from del_core.update import product_update

        return product_update(self, action, contract=contract)

    def to_dict(self) -> dict[str, Any]:
        """The model in the model-file schema (see :mod:`del_core.files`)."""
        from del_core.files import model_to_dict

        return model_to_dict(self)

    def __repr__(self) -> str:
        return (f"KripkeModel({self.size} worlds, agents={list(self._agents)}, "
                f"designated={list(self.designated)[:5]}{'...' if len(self._designated) > 5 else ''})")


class SubsetNames(Sequence[str]):
    """The names of some of a model's worlds (a restriction, a quotient), without copying them."""

    def __init__(self, names: Sequence[str], indices: np.ndarray) -> None:
        if isinstance(names, SubsetNames):  # flatten chains of restrictions
            indices = names._indices[indices]
            names = names._names
        self._names: Sequence[str] = names
        self._indices: np.ndarray = indices

    def __len__(self) -> int:
        return int(self._indices.size)

    def __getitem__(self, i: int) -> str:  # type: ignore[override]
        return self._names[int(self._indices[i])]


# -- building models ---------------------------------------------------------------------------------


def partition_from_blocks(blocks: Sequence[Sequence[int]], size: int) -> BlockRelation:
    """An S5 relation from blocks of world indices that cover ``0..size-1`` exactly once."""
    labels = np.full(size, -1, dtype=np.int64)
    for label, block in enumerate(blocks):
        for w in block:
            if labels[w] != -1:
                raise ModelError(f"world index {w} is in two blocks")
            labels[w] = label
    missing = np.flatnonzero(labels < 0)
    if missing.size:
        raise ModelError(f"world index {int(missing[0])} is in no block")
    return BlockRelation(labels)


def relation_from_edges(edges: Iterable[tuple[int, int]], size: int) -> EdgeRelation:
    """An arbitrary relation from ``(source, target)`` index pairs."""
    pairs = np.array(list(edges), dtype=np.int64).reshape(-1, 2)
    return EdgeRelation.from_pairs(pairs[:, 0], pairs[:, 1], size)


class ModelBuilder:
    """Build a :class:`KripkeModel` step by step with world names.

    >>> m = (ModelBuilder(["a", "b"]).world("w1", "p").world("w2")
    ...      .partition("a", [["w1", "w2"]]).edges("b", [("w1", "w1"), ("w2", "w1")])
    ...      .ranks("a", {"w1": 1, "w2": 0}).designate("w1").build())
    >>> m.holds("B[a] ~p & K[b] p")
    True
    """

    def __init__(self, agents: Iterable[str]) -> None:
        self._agents = list(agents)
        self._worlds: dict[str, set[Atom]] = {}
        self._partitions: dict[str, list[list[str]]] = {}
        self._edges: dict[str, list[tuple[str, str]]] = {}
        self._belief_edges: dict[str, list[tuple[str, str]]] = {}
        self._ranks: dict[str, dict[str, int]] = {}
        self._designated: list[str] = []

    def world(self, name: str, *atoms: Atom | str) -> ModelBuilder:
        """Add a world with the atoms true in it."""
        if name in self._worlds:
            raise ModelError(f"world {name!r} defined twice")
        self._worlds[name] = {a if isinstance(a, Atom) else parse_atom(a) for a in atoms}
        return self

    def partition(self, agent: str, blocks: Iterable[Iterable[str]]) -> ModelBuilder:
        """Give ``agent`` an S5 relation: blocks of indistinguishable worlds."""
        self._partitions[agent] = [list(b) for b in blocks]
        return self

    def edges(self, agent: str, pairs: Iterable[tuple[str, str]]) -> ModelBuilder:
        """Give ``agent`` an arbitrary knowledge relation."""
        self._edges[agent] = list(pairs)
        return self

    def belief_edges(self, agent: str, pairs: Iterable[tuple[str, str]]) -> ModelBuilder:
        """Give ``agent`` an explicit belief relation."""
        self._belief_edges[agent] = list(pairs)
        return self

    def ranks(self, agent: str, ranks: Mapping[str, int]) -> ModelBuilder:
        """Give ``agent`` plausibility ranks (unlisted worlds get rank 0)."""
        self._ranks[agent] = dict(ranks)
        return self

    def designate(self, *worlds: str) -> ModelBuilder:
        self._designated.extend(worlds)
        return self

    def build(self) -> KripkeModel:
        names = list(self._worlds)
        index = {w: i for i, w in enumerate(names)}
        n = len(names)

        def idx(world: str, where: str) -> int:
            try:
                return index[world]
            except KeyError:
                raise UnknownWorldError(f"{where}: unknown world {world!r}") from None

        atoms = sorted({a for s in self._worlds.values() for a in s}, key=str)
        valuation = {a: np.array([a in self._worlds[w] for w in names], dtype=bool) for a in atoms}
        knowledge: dict[str, Relation] = {}
        for agent, blocks in self._partitions.items():
            knowledge[agent] = partition_from_blocks([[idx(w, f"partition of {agent}") for w in b] for b in blocks], n)
        for agent, pairs in self._edges.items():
            if agent in knowledge:
                raise ModelError(f"agent {agent!r} has both a partition and edges")
            knowledge[agent] = relation_from_edges(
                [(idx(s, f"edges of {agent}"), idx(t, f"edges of {agent}")) for s, t in pairs], n)
        belief = {agent: relation_from_edges([(idx(s, f"belief of {agent}"), idx(t, f"belief of {agent}"))
                                              for s, t in pairs], n)
                  for agent, pairs in self._belief_edges.items()}
        ranks = {}
        for agent, table in self._ranks.items():
            vec = np.zeros(n, dtype=np.int64)
            for w, r in table.items():
                if isinstance(r, bool) or not isinstance(r, int | np.integer) or abs(int(r)) > 2**63 - 1:
                    raise ModelError(f"plausibility of {agent!r}: rank {r!r} of {w!r} must be a 64-bit integer")
                vec[idx(w, f"plausibility of {agent}")] = r
            ranks[agent] = vec
        designated = [idx(w, "designated") for w in self._designated]
        return KripkeModel(names, self._agents, valuation, knowledge, designated, ranks, belief)
