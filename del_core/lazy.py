"""Names a package exports but imports on first use (PEP 562), so importing the package stays light.

>>> names, getattr_, dir_ = lazy_names("del_core", {"del_core.language.printing": ("to_unicode",)})
>>> names, getattr_("to_unicode").__name__, "to_unicode" in dir_()
(['to_unicode'], 'to_unicode', True)
"""

from __future__ import annotations

import importlib
import sys
from collections.abc import Callable, Iterable, Mapping
from typing import Any

__all__ = ["lazy_names"]


def lazy_names(package: str, sources: Mapping[str, Iterable[str]]
               ) -> tuple[list[str], Callable[[str], Any], Callable[[], list[str]]]:
    """The names of ``sources`` (module -> the names it defines; a submodule may name itself) and the
    ``__getattr__`` and ``__dir__`` of ``package`` that import them: the first use of a name imports
    its module and keeps the name in the package."""
    where = {name: module for module, names in sources.items() for name in names}

    def __getattr__(name: str) -> Any:
        if name not in where:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        module = importlib.import_module(where[name])
        value = module if where[name] == f"{package}.{name}" else getattr(module, name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *where})

    return list(where), __getattr__, __dir__
