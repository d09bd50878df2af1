# ruff: noqa: F401 - the imports under TYPE_CHECKING name the lazy exports for type checkers
"""del_core: a Dynamic Epistemic Logic engine (formulas, Kripke models, model checking, updates).

>>> from del_core import ModelBuilder, parse
>>> f = parse("K[a] p -> ~B[b] q")
>>> str(f), sorted(agents_of(f))
('K[a] p -> ~B[b] q', ['a', 'b'])
>>> m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
>>> m.holds("p & ~K[a] p & [!p] K[a] p")
True

``import del_core`` loads only the formula nodes and the errors; every other name of the API is
imported on first use (PEP 562), so a program that only parses never loads numpy or scipy:

>>> import del_core
>>> del_core.to_unicode(del_core.parse("K[a] (p -> q)"))
'K[a] (p → q)'
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from del_core import errors as _errors
from del_core import syntax as _syntax
from del_core.errors import *  # noqa: F403
from del_core.lazy import lazy_names
from del_core.syntax import *  # noqa: F403

if TYPE_CHECKING:  # what the lazy names are, for type checkers
    from del_core import puzzles
    from del_core.backend import EpistemicModel
    from del_core.checking import evaluate
    from del_core.files import load_model, model_from_dict, model_to_dict, save_model
    from del_core.models import KripkeModel, ModelBuilder
    from del_core.parsing import as_formula, parse, parse_atom
    from del_core.printing import to_latex, to_text, to_unicode
    from del_core.relations import BlockRelation, EdgeRelation, FrameProperties, Relation
    from del_core.render import model_to_dot, render_model
    from del_core.update import conservative_upgrade, radical_upgrade

__version__ = "0.1.0"

_LAZY, __getattr__, __dir__ = lazy_names(__name__, {
    "del_core.parsing": ("parse", "parse_atom", "as_formula"),
    "del_core.printing": ("to_text", "to_unicode", "to_latex"),
    "del_core.models": ("KripkeModel", "ModelBuilder"),
    "del_core.backend": ("EpistemicModel",),
    "del_core.relations": ("Relation", "BlockRelation", "EdgeRelation", "FrameProperties"),
    "del_core.checking": ("evaluate",),
    "del_core.files": ("load_model", "save_model", "model_from_dict", "model_to_dict"),
    "del_core.render": ("render_model", "model_to_dot"),
    "del_core.puzzles": ("puzzles",),
    "del_core.update": ("radical_upgrade", "conservative_upgrade"),
})

__all__ = ["__version__", *_LAZY, *_errors.__all__, *_syntax.__all__]
