"""How models change: the product update with an action model, and soft upgrades with a formula.

The checker evaluates the action's conditions (or the upgrade's formula) on the model;
:mod:`del_core.explicit.product` and :mod:`del_core.explicit.upgrades` build the new model from those truth vectors.

* :func:`product_update` -- ``M ⊗ A``, kept to what the designated pairs can reach (see
  :mod:`del_core.explicit.product` for the product itself);
* :func:`radical_upgrade` (``⇑psi``) and :func:`conservative_upgrade` (``↑psi``) for every agent: knowledge
  unchanged, plausibility reordered within each information cell (see :mod:`del_core.explicit.upgrades`).

Every function returns a model of the class it was given.

>>> from del_core.explicit.actions import public_announcement
>>> from del_core.examples import muddy_children
>>> m = product_update(muddy_children.model(3, [1, 2]), public_announcement("m1 | m2 | m3"))
>>> m.size, m.holds("K[c3] ~m3")
(7, False)
>>> radical_upgrade(muddy_children.model(3, [1, 2]), "m3").holds("B[c3] m3 & ~K[c3] m3")
True
"""

from __future__ import annotations

from typing import TypeVar

from del_core.errors import ActionError
from del_core.explicit.bisimulation import bisimulation_contraction
from del_core.explicit.checking import evaluate
from del_core.explicit.events import ActionStructure
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.product import full_product
from del_core.explicit.upgrades import upgraded
from del_core.language.parsing import as_formula
from del_core.language.syntax import Formula

__all__ = ["product_update", "radical_upgrade", "conservative_upgrade"]

M = TypeVar("M", bound=KripkeStructure)


def product_update(model: M, action: ActionStructure, *, contract: bool = False) -> M:
    """``model ⊗ action``, restricted to what is reachable from the designated pairs.

    Raises :class:`ActionError` when no designated event can happen at a designated world.
    With ``contract=True`` the result is also reduced by bisimulation contraction.
    """
    missing = [a for a in model.agents if a not in action.agents and action.others is None]
    if missing:
        raise ActionError(f"action {action.name!r} has no relation for agent(s) {', '.join(missing)}")
    truth = {f: evaluate(model, f, actions=action.requires) for f in action.formulas()}
    full = full_product(model, action, truth)
    if full is None or not full[0].designated_indices.size:
        raise ActionError(f"action {action.name!r} cannot happen: no designated event's precondition holds "
                          "at a designated world")
    result = full[0].generated_submodel()
    return bisimulation_contraction(result) if contract else result


def radical_upgrade(model: M, psi: Formula | str) -> M:
    """``⇑psi`` for every agent: in each information cell, the psi-worlds first (see the module docstring)."""
    return upgraded(model, evaluate(model, as_formula(psi)), "radical")


def conservative_upgrade(model: M, psi: Formula | str) -> M:
    """``↑psi`` for every agent: in each cell, the best psi-worlds first (see the module docstring)."""
    return upgraded(model, evaluate(model, as_formula(psi)), "conservative")
