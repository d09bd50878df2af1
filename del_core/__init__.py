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
from del_core.errors import *  # noqa: F403
from del_core.language import syntax as _syntax
from del_core.language.syntax import *  # noqa: F403
from del_core.lazy import lazy_names

if TYPE_CHECKING:  # what the lazy names are, for type checkers
    from del_core import examples
    from del_core.backend import EpistemicModel
    from del_core.explicit.checking import evaluate
    from del_core.explicit.models import KripkeModel, ModelBuilder
    from del_core.explicit.relations import BlockRelation, EdgeRelation, FrameProperties, Relation
    from del_core.explicit.update import conservative_upgrade, radical_upgrade
    from del_core.io.files import load_model, model_from_dict, model_to_dict, save_model
    from del_core.io.render import model_to_dot, render_model
    from del_core.language.parsing import as_formula, parse, parse_atom
    from del_core.language.printing import to_latex, to_text, to_unicode

__version__ = "0.1.0"

_LAZY, __getattr__, __dir__ = lazy_names(__name__, {
    "del_core.language.parsing": ("parse", "parse_atom", "as_formula"),
    "del_core.language.printing": ("to_text", "to_unicode", "to_latex"),
    "del_core.explicit.models": ("KripkeModel", "ModelBuilder"),
    "del_core.backend": ("EpistemicModel",),
    "del_core.explicit.relations": ("Relation", "BlockRelation", "EdgeRelation", "FrameProperties"),
    "del_core.explicit.checking": ("evaluate",),
    "del_core.io.files": ("load_model", "save_model", "model_from_dict", "model_to_dict"),
    "del_core.io.render": ("render_model", "model_to_dot"),
    "del_core.examples": ("examples",),
    "del_core.explicit.update": ("radical_upgrade", "conservative_upgrade"),
})

__all__ = ["__version__", *_LAZY, *_errors.__all__, *_syntax.__all__]
