"""Pictures of knowledge and belief structures: the explicit model when it is small, else the BDDs.

A structure of at most :data:`~del_core.symbolic.structure.PICTURE_STATES` states is drawn as its
explicit S5 model (:meth:`~del_core.symbolic.structure.KnowledgeStructure.to_model`, through
:func:`del_core.io.render.render_model`); a larger one, or any with ``bdd=True``, as the BDD of its law
with each level's observers (:meth:`~del_core.symbolic.structure.KnowledgeStructure.diagram`, through
:func:`del_core.io.diagrams.render_diagram`). Given a formula, the first shades the worlds where it holds,
the second adds the BDD of those states.

>>> import tempfile, pathlib
>>> from del_core.symbolic.structure import KnowledgeStructure
>>> ks = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"]})
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> render_structure(ks, folder / "ks.dot", formula="K[a] p").read_text().count("fillcolor")  # 2 shaded worlds
2
>>> "law & K[a] p" in render_structure(ks, folder / "bdd.dot", formula="K[a] p", bdd=True).read_text()
True
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from del_core.explicit.events import ActionStructure
from del_core.io.diagrams import render_diagram
from del_core.io.render import render_model
from del_core.language.syntax import Formula
from del_core.symbolic.belief import BeliefStructure
from del_core.symbolic.structure import PICTURE_STATES, KnowledgeStructure

__all__ = ["render_structure", "pictured_as_model"]


def pictured_as_model(ks: KnowledgeStructure | BeliefStructure, bdd: bool = False) -> bool:
    """Whether :func:`render_structure` draws ``ks`` as its explicit model (else as BDDs)."""
    return not bdd and 0 < len(ks) <= PICTURE_STATES


def render_structure(ks: KnowledgeStructure | BeliefStructure, path: str | Path, *,
                     formula: Formula | str | None = None, actions: Mapping[str, ActionStructure] | None = None,
                     bdd: bool = False, seed: int = 0) -> Path:
    """Draw ``ks`` to ``path`` (``.png``, ``.svg`` or ``.dot``): see the module docstring."""
    if pictured_as_model(ks, bdd):
        return render_model(ks.to_model(), path, seed=seed, formula=formula, actions=actions)
    return render_diagram(ks.diagram(formula, actions), path)
