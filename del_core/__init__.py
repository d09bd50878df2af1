"""del_core: a Dynamic Epistemic Logic engine (formulas, Kripke models, model checking, updates).

>>> from del_core import ModelBuilder, parse
>>> f = parse("K[a] p -> ~B[b] q")
>>> str(f), sorted(agents_of(f))
('K[a] p -> ~B[b] q', ['a', 'b'])
>>> m = ModelBuilder(["a"]).world("w1", "p").world("w2").partition("a", [["w1", "w2"]]).designate("w1").build()
>>> m.holds("p & ~K[a] p & [!p] K[a] p")
True
"""

__version__ = "0.1.0"

from del_core import errors as _errors  # noqa: E402
from del_core import puzzles  # noqa: E402,F401
from del_core import syntax as _syntax  # noqa: E402
from del_core.checking import evaluate  # noqa: E402
from del_core.errors import *  # noqa: E402,F403
from del_core.files import load_model, model_from_dict, model_to_dict, save_model  # noqa: E402
from del_core.models import KripkeModel, ModelBuilder  # noqa: E402
from del_core.parsing import as_formula, parse, parse_atom  # noqa: E402
from del_core.printing import to_latex, to_text, to_unicode  # noqa: E402
from del_core.relations import BlockRelation, EdgeRelation, FrameProperties, Relation  # noqa: E402
from del_core.render import model_to_dot, render_model  # noqa: E402
from del_core.syntax import *  # noqa: E402,F403
from del_core.update import conservative_upgrade, radical_upgrade  # noqa: E402

__all__ = [
    "__version__",
    "parse", "parse_atom", "as_formula", "to_text", "to_unicode", "to_latex",
    "KripkeModel", "ModelBuilder", "Relation", "BlockRelation", "EdgeRelation", "FrameProperties",
    "evaluate", "load_model", "save_model", "model_from_dict", "model_to_dict", "render_model", "model_to_dot",
    "puzzles", "radical_upgrade", "conservative_upgrade",
    *_errors.__all__,
    *_syntax.__all__,
]
