"""del_core: a Dynamic Epistemic Logic engine (formulas, Kripke models, model checking, updates).

>>> from del_core import parse
>>> f = parse("K[a] p -> ~B[b] q")
>>> str(f), sorted(agents_of(f))
('K[a] p -> ~B[b] q', ['a', 'b'])
"""

__version__ = "0.1.0"

from del_core import errors as _errors  # noqa: E402
from del_core import syntax as _syntax  # noqa: E402
from del_core.errors import *  # noqa: E402,F403
from del_core.parsing import as_formula, parse, parse_atom  # noqa: E402
from del_core.printing import to_text, to_unicode  # noqa: E402
from del_core.syntax import *  # noqa: E402,F403

__all__ = [
    "__version__",
    "parse",
    "parse_atom",
    "as_formula",
    "to_text",
    "to_unicode",
    *_errors.__all__,
    *_syntax.__all__,
]
