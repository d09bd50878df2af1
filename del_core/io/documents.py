"""Reading TOML and JSON text with a bound on nesting, so a hostile file is a one-line error.

Python's ``json`` and ``tomllib`` parse nested arrays and tables by recursion: a 100,000-deep JSON
array raises :class:`RecursionError` in the parser, and one just under Python's recursion limit
parses but breaks whatever walks it next (a ``repr`` in an error message, a converter). So every
reader parses through :func:`loads_bounded`: the parser's own ``RecursionError`` and any document
nested deeper than :data:`MAX_NESTING` both become :class:`NestingError`, which the reader turns into
its own error naming the file.

>>> loads_bounded(lambda text: [[[]]], "")
[[[]]]
>>> loads_bounded(lambda text: eval(text), "[" * 200 + "]" * 200)
Traceback (most recent call last):
...
del_core.io.documents.NestingError: nested too deeply (more than 64 levels of arrays and tables)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

__all__ = ["MAX_NESTING", "NestingError", "loads_bounded", "nesting_exceeds"]

MAX_NESTING = 64
"""Deepest nesting of arrays and tables a model, action, structure or mission file may have (the
deepest real file nests 4 levels)."""


class NestingError(ValueError):
    """A document nests arrays or tables deeper than :data:`MAX_NESTING` (or than the parser can)."""

    def __init__(self) -> None:
        super().__init__(f"nested too deeply (more than {MAX_NESTING} levels of arrays and tables)")


def nesting_exceeds(value: Any, limit: int = MAX_NESTING) -> bool:
    """Whether ``value`` nests lists and mappings more than ``limit`` levels deep (no recursion).

    >>> nesting_exceeds([[1]], 2), nesting_exceeds([[1]], 1), nesting_exceeds({"a": [{}]}, 2)
    (False, True, False)
    """
    level: list[Any] = [value]
    for _ in range(limit + 1):
        level = [child for item in level for child in _children(item)]
        if not level:
            return False
    return True


def _children(value: Any) -> list[Any]:
    """The items of a list or the values of a mapping; nothing for a scalar."""
    if isinstance(value, Mapping):
        return list(value.values())
    if isinstance(value, list | tuple):
        return list(value)
    return []


def loads_bounded(loads: Callable[[str], Any], text: str) -> Any:
    """``loads(text)``, raising :class:`NestingError` if the text nests too deeply to parse or to use."""
    try:
        data = loads(text)
    except RecursionError:
        raise NestingError() from None
    if nesting_exceeds(data):
        raise NestingError()
    return data
