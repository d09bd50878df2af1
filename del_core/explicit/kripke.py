"""Kripke structures: the data of a model -- worlds, agents, valuation, knowledge, plausibility or
belief, designated worlds -- and what follows from the data alone (belief relations, submodels, graphs).

A :class:`KripkeStructure` is immutable. Worlds have names and are indexed ``0..n-1`` internally; the
valuation maps each ground atom to a boolean vector over worlds (an atom the model never mentions is
false everywhere); each agent has a knowledge :class:`~del_core.explicit.relations.Relation` and, optionally,
plausibility ranks (lower = more plausible; Baltag and Smets) or an explicit belief relation. Its
queries (``holds``, ``explain``...) are added by :class:`del_core.explicit.models.KripkeModel`, the class users
hold; everything here that derives a structure from a structure returns one of the same class.

>>> import numpy as np
>>> from del_core.explicit.relations import BlockRelation
>>> m = KripkeStructure(["w1", "w2"], ["a"], {"p": np.array([True, False])}, {"a": BlockRelation(np.zeros(2, int))},
...                     designated=[0])
>>> sorted(map(str, m.true_atoms("w1"))), list(m.restrict(["w2"]).worlds), m.belief("a") is m.knowledge("a")
(['p'], ['w2'], True)
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from functools import cached_property
from typing import TYPE_CHECKING, Any, Self

import numpy as np

from del_core.errors import ModelError, UnknownAgentError, UnknownWorldError
from del_core.explicit.relations import (
    DENSE_LIMIT,
    EdgeRelation,
    FrameProperties,
    Relation,
    dense_closure,
    dense_union,
    union_reachability,
)
from del_core.language.parsing import parse_atom
from del_core.language.syntax import Atom

if TYPE_CHECKING:
    import networkx as nx

__all__ = ["KripkeStructure", "SubsetNames"]


class KripkeStructure:
    """The data of an epistemic (plausibility) model ``(W, R_a, V, W_d)``; see the module docstring.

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
            if id(ranks) not in converted:  # (a shared array is checked once)
                vec = np.asarray(ranks)
                if vec.shape != (n,) or not (vec.dtype.kind in "iu" or np.issubdtype(vec.dtype, np.integer)):
                    raise ModelError(f"plausibility of {agent!r} must be one integer per world")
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

    def __getstate__(self) -> dict[str, Any]:
        """What a pickle keeps: the model, not the answers derived from it (equal models pickle equal)."""
        state = dict(vars(self))
        state["_caches"] = {}
        state.pop("_names_tuple", None)
        return state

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

    # -- structure -----------------------------------------------------------------------------
    def frame_properties(self, agent: str, *, belief: bool = False) -> FrameProperties:
        """Frame conditions of the agent's knowledge relation (or of its belief relation)."""
        relation = self.belief(agent) if belief else self.knowledge(agent)
        return relation.frame_properties()

    def designate(self, indices: np.ndarray | Iterable[int]) -> Self:
        """This model with other designated worlds; everything else (and what was derived from it) shared.

        >>> from del_core.explicit.models import KripkeModel
        >>> from del_core.explicit.relations import BlockRelation
        >>> m = KripkeModel(["u", "v"], ["a"], {"p": [True, False]}, {"a": BlockRelation([0, 0])}, [0])
        >>> m.designate([1]).designated, m.designated
        (('v',), ('u',))
        """
        designated = np.unique(np.asarray(indices, dtype=np.int64))
        if designated.size and (designated.min() < 0 or designated.max() >= self.size):
            raise ModelError("a designated world index is out of range")
        designated.setflags(write=False)
        clone = object.__new__(type(self))
        clone.__dict__.update(self.__dict__)  # the caches depend on the frame only: shared on purpose
        clone._designated = designated
        return clone

    def restrict(self, keep: np.ndarray | Iterable[str]) -> Self:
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

        return type(self)(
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

    def generated_submodel(self, start: Iterable[str] | None = None) -> Self:
        """The submodel of worlds reachable (0 or more steps, any agent, knowledge or belief)
        from ``start`` (default: the designated worlds)."""
        origin = self._designated if start is None else np.array([self.index(w) for w in start], np.int64)
        if origin.size == 0:
            return self
        seed = np.zeros(self.size, dtype=bool)
        seed[origin] = True
        # belief derived from ranks is part of knowledge and adds no step; agents sharing a relation share it
        steps = [*self._knowledge.values(), *self._belief.values()]
        relations = list({id(r): r for r in steps}.values())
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

    def __repr__(self) -> str:
        return (f"{type(self).__name__}({self.size} worlds, agents={list(self._agents)}, "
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
