"""One interface for the explicit and the symbolic backends: :class:`EpistemicModel`.

An explicit :class:`~del_core.explicit.models.KripkeModel`, a
:class:`~del_core.symbolic.structure.KnowledgeStructure` (S5 on BDDs) and a
:class:`~del_core.symbolic.belief.BeliefStructure` (any relations, belief, plausibility on BDDs) all
satisfy it, so a caller that asks formulas, announces and updates need not know which one it holds
(SMCDEL's ``Semantics`` and ``Update`` classes, dd's backend ``Protocol``). The protocol is structural:
nothing here imports a backend, and a backend does not import this module.

What the operations mean on each backend:

* ``holds(f)`` is read at the *point*: the designated worlds of a model (all of them must satisfy f),
  the actual state of a structure, and, for a structure without one, every state (validity). Each class
  also takes a point of its own kind as its second argument (world names, or a state as its true atoms),
  which the protocol leaves out because the two kinds differ.
* ``extension(f)`` is where f holds, a sized collection: world names (``frozenset[str]``) on a model,
  an :class:`~del_core.symbolic.structure.Extension` (the BDD, an exact ``count``, iterating the states
  as frozensets of true atoms) on a structure. Compare them by size, not element by element.
* ``announce(f)`` is the public announcement (the submodel; the law restricted), ``update(action)`` the
  product update with an action model. A knowledge structure takes S5 action models only
  (:class:`~del_core.symbolic.errors.NonS5ActionError` otherwise); an explicit model keeps every
  designated pair, a structure the one actual state (none when several designated events can happen),
  so after an update with several possible designated events the answers of ``holds`` differ.
* ``actions`` names the action models ``[name] f`` refers to, on every query.

Options only one backend has stay on the class (``KripkeModel.update(contract=True)``,
``BeliefStructure.upgrade``, knowledge transformers for a knowledge structure).

>>> from del_core.explicit.models import ModelBuilder
>>> m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
>>> isinstance(m, EpistemicModel), [m.holds(f) for f in ("p", "K[a] p")], m.announce("p").holds("K[a] p")
(True, [True, False], True)
"""

from __future__ import annotations

from collections.abc import Collection, Hashable, Mapping
from typing import TYPE_CHECKING, Protocol, Self, runtime_checkable

if TYPE_CHECKING:
    from del_core.explicit.events import ActionStructure
    from del_core.language.syntax import Formula

__all__ = ["EpistemicModel"]


@runtime_checkable
class EpistemicModel(Protocol):
    """What the explicit and the symbolic backends answer alike (see the module docstring)."""

    @property
    def agents(self) -> tuple[str, ...]:
        """The agents' names."""
        ...

    def __len__(self) -> int:
        """The number of worlds (states)."""
        ...

    def holds(self, formula: Formula | str, *, actions: Mapping[str, ActionStructure] | None = None) -> bool:
        """Whether ``formula`` holds at the point (designated worlds, actual state, else every state)."""
        ...

    def extension(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None
                  ) -> Collection[Hashable]:
        """The worlds (states) where ``formula`` holds."""
        ...

    def valid(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None) -> bool:
        """Whether ``formula`` holds at every world (state)."""
        ...

    def satisfiable(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None) -> bool:
        """Whether ``formula`` holds at some world (state)."""
        ...

    def announce(self, formula: Formula | str, actions: Mapping[str, ActionStructure] | None = None) -> Self:
        """After the public announcement of ``formula``."""
        ...

    def update(self, action: ActionStructure) -> Self:
        """After the product update with ``action``."""
        ...

