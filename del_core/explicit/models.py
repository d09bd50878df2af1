"""The models users hold: :class:`KripkeModel` and :class:`ActionModel`, and :class:`ModelBuilder`.

They are the data classes of :mod:`del_core.explicit.kripke` and :mod:`del_core.explicit.events`
with their queries and pictures as thin delegates to the modules that compute them
(:mod:`~del_core.explicit.checking`, :mod:`~del_core.explicit.explain`, :mod:`~del_core.explicit.update`,
:mod:`~del_core.io.render`). Those modules work on the data classes and so sit below this one; whatever
they derive from a model (an update, a submodel, a
contraction) is of the class they were given, so a model built here keeps its queries.

>>> m = (ModelBuilder(["a"])
...      .world("w1", "p").world("w2")
...      .partition("a", [["w1", "w2"]])
...      .designate("w1").build())
>>> m.holds("p & ~K[a] p"), sorted(m.extension("M[a] ~p"))
(True, ['w1', 'w2'])
"""

from __future__ import annotations

import tempfile
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Self

import numpy as np

from del_core.errors import ModelError, UnknownWorldError
from del_core.explicit.checking import evaluate
from del_core.explicit.events import ActionStructure
from del_core.explicit.explain import Explanation, explain
from del_core.explicit.kripke import KripkeStructure, SubsetNames
from del_core.explicit.relations import BlockRelation, EdgeRelation, Relation
from del_core.explicit.update import product_update
from del_core.io.render import MAX_RENDERED_WORLDS, render_action, render_model
from del_core.language.parsing import as_formula, parse_atom
from del_core.language.syntax import Atom, Formula

__all__ = ["KripkeModel", "ActionModel", "ModelBuilder", "SubsetNames", "partition_from_blocks",
           "relation_from_edges"]


class KripkeModel(KripkeStructure):
    """A Kripke (plausibility) model that answers questions; the data and its parameters are those of
    :class:`~del_core.explicit.kripke.KripkeStructure`. ``actions`` names the action models of ``[name] f``."""

    def truth_vector(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None
                     ) -> np.ndarray:
        """The formula's truth value at every world, as a boolean vector."""
        return evaluate(self, as_formula(formula), actions=actions)

    def extension(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None
                  ) -> frozenset[str]:
        """The names of the worlds where the formula holds."""
        return frozenset(self.worlds[int(i)] for i in np.flatnonzero(self.truth_vector(formula, actions)))

    def holds(self, formula: Formula | str, world: str | Iterable[str] | None = None,
              actions: Mapping[str, ActionStructure] | None = None) -> bool:
        """Whether the formula holds at ``world`` (a name or several; default: every designated world)."""
        vector = self.truth_vector(formula, actions)
        if world is None:
            indices = self.designated_indices
        elif isinstance(world, str):
            indices = np.array([self.index(world)])
        else:
            indices = np.array([self.index(w) for w in world], dtype=np.int64)
        return bool(vector[indices].all())

    def valid(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None) -> bool:
        """Whether the formula holds at every world of the model."""
        return bool(self.truth_vector(formula, actions).all())

    def satisfiable(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None) -> bool:
        """Whether the formula holds at some world of the model."""
        return bool(self.truth_vector(formula, actions).any())

    def explain(self, formula: Formula | str, world: str) -> Explanation:
        """Why ``formula`` holds or fails at ``world``: see :func:`del_core.explicit.explain.explain`."""
        return explain(self, formula, world)

    def update(self, action: ActionStructure, *, contract: bool = False) -> Self:
        """The product update ``self ⊗ action``: see :func:`del_core.explicit.update.product_update`."""
        return product_update(self, action, contract=contract)

    def announce(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None) -> Self:
        """The model after the public announcement of ``formula``, as ``[!f]`` reads it: the submodel of
        the worlds where ``formula`` holds (designated worlds where it fails are dropped, as
        :meth:`~del_core.symbolic.structure.KnowledgeStructure.announce` drops its state).

        >>> m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
        >>> after = m.announce("p")
        >>> list(after.worlds), after.holds("K[a] p"), m.holds("[!p] K[a] p")
        (['w1'], True, True)
        """
        truth = self.truth_vector(formula, actions)
        if not truth.any():
            raise ModelError(f"cannot announce {as_formula(formula)}: it holds at no world")
        return self.restrict(truth)

    def _repr_svg_(self) -> str | None:
        """The picture of :func:`del_core.io.render.render_model`, for Jupyter (None above its size limit)."""
        if self.size > MAX_RENDERED_WORLDS:
            return None
        with tempfile.TemporaryDirectory() as folder:
            return render_model(self, Path(folder) / "model.svg").read_text(encoding="utf-8")


class ActionModel(ActionStructure):
    """An action model that draws itself; the data and its parameters are those of
    :class:`~del_core.explicit.events.ActionStructure`, the standard actions are in :mod:`del_core.explicit.actions`."""

    def _repr_svg_(self) -> str:
        """The picture of :func:`del_core.io.render.render_action`, for Jupyter."""
        with tempfile.TemporaryDirectory() as folder:
            return render_action(self, Path(folder) / "action.svg").read_text(encoding="utf-8")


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
