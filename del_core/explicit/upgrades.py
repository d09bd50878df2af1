"""Soft belief change on plausibility models (van Benthem; Baltag and Smets): radical and conservative
upgrades. Knowledge never changes, only each agent's plausibility order within its information cells.

* radical (``⇑psi``): in every cell, every psi-world becomes strictly more plausible than every
  non-psi-world; each group keeps its old order.
* conservative (``↑psi``): in every cell, the most plausible psi-worlds become the most plausible worlds
  of the cell; everything else keeps its old order.

An agent without ranks counts as finding all the worlds of a cell equally plausible before the upgrade
(its explicit belief relation, if any, is replaced by the ranks). Ranks come out dense, ``0..k`` per
cell, so they stay small integers after any number of upgrades. An agent whose knowledge is not a
partition has no information cells: upgrading is then a :class:`~del_core.errors.ModelError` naming it.

:func:`upgraded` takes psi's truth vector, so the checker can call it for ``[^^psi] f``; upgrading by a
formula is :func:`del_core.explicit.update.radical_upgrade` / :func:`~del_core.explicit.update.conservative_upgrade`.

>>> import numpy as np
>>> from del_core import ModelBuilder
>>> m = (ModelBuilder(["a"]).world("w", "p").world("v").partition("a", [["w", "v"]])
...      .designate("w", "v").build())
>>> m.holds("~B[a] p")
True
>>> upgraded(m, np.array([True, False]), "radical").holds("B[a] p & ~K[a] p")
True
"""

from __future__ import annotations

from typing import TypeVar

import numpy as np

from del_core.errors import ModelError
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.relations import BlockRelation

__all__ = ["upgraded"]

M = TypeVar("M", bound=KripkeStructure)


def _cells(model: KripkeStructure, agent: str) -> np.ndarray:
    relation = model.knowledge(agent)
    if not (isinstance(relation, BlockRelation) and relation.is_partition()):
        raise ModelError(f"cannot upgrade agent {agent!r}: its knowledge is not a partition, so it has no "
                         "information cells")
    return relation.labels


def _dense_within(cells: np.ndarray, keys: np.ndarray) -> np.ndarray:
    """Per world, the dense rank (0, 1, ...) of its key among the keys of its cell."""
    pairs = np.stack([cells, keys], axis=1)
    unique, inverse = np.unique(pairs, axis=0, return_inverse=True)  # sorted by cell, then key
    first = np.searchsorted(unique[:, 0], unique[:, 0], side="left")
    return (np.arange(len(unique)) - first)[inverse.reshape(-1)].astype(np.int64)


def upgraded(model: M, truth: np.ndarray, kind: str, alive: np.ndarray | None = None) -> M:
    """``model`` with every agent's ranks upgraded (``kind``: ``"radical"`` or ``"conservative"``) by the
    worlds where ``truth`` holds; with ``alive`` (the worlds left by announcements, as the checker has
    them) the best psi-worlds of a cell are its best *alive* psi-worlds."""
    ranks: dict[str, np.ndarray] = {}
    psi = truth if alive is None else truth & alive
    for agent in model.agents:
        cells = _cells(model, agent)
        old = model.plausibility(agent)
        old = np.zeros(model.size, dtype=np.int64) if old is None else _dense_within(cells, old)
        if kind == "radical":
            keys = np.where(truth, 0, model.size + 1) + old
        else:
            best = np.full(int(cells.max()) + 1, np.iinfo(np.int64).max, dtype=np.int64)
            np.minimum.at(best, cells[psi], old[psi])
            top = psi & (old == best[cells])
            keys = np.where(top, 0, 1 + old)
        ranks[agent] = _dense_within(cells, keys)
    return type(model)(model.worlds, model.agents, {a: model.truth(a) for a in model.atoms},
                       {a: model.knowledge(a) for a in model.agents}, model.designated_indices, ranks)

