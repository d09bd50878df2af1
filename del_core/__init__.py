"""del_core: a Dynamic Epistemic Logic engine (formulas, Kripke models, model checking, updates)."""

__version__ = "0.1.0"

from del_core.errors import *  # noqa: E402,F403
from del_core.errors import __all__ as _errors_all  # noqa: E402

__all__ = ["__version__", *_errors_all]
