"""The exceptions of epiplan: one root, each subclass also a builtin where natural.

>>> issubclass(FormulaSyntaxError, ValueError)
True
"""

from __future__ import annotations

__all__ = [
    "EpiplanError",
    "FormulaSyntaxError",
    "InvalidFormulaError",
    "ModelError",
    "ModelFileError",
    "UnknownAgentError",
    "UnknownWorldError",
    "ActionError",
    "ConfigError",
]


class EpiplanError(Exception):
    """Root of every error raised on purpose by epiplan."""


class FormulaSyntaxError(EpiplanError, ValueError):
    """A formula's text does not follow the grammar.

    Carries where (``line``, ``column``, both 1-based), the ``found`` token, the ``expected``
    tokens in human words, and a caret ``snippet`` of the offending line.
    """

    def __init__(
        self,
        message: str,
        *,
        line: int,
        column: int,
        found: str,
        expected: tuple[str, ...] = (),
        snippet: str = "",
    ) -> None:
        self.line = line
        self.column = column
        self.found = found
        self.expected = tuple(expected)
        self.snippet = snippet
        self.reason = message
        super().__init__(self._render())

    def _render(self) -> str:
        text = f"line {self.line}, column {self.column}: {self.reason}"
        if self.snippet:
            text += "\n" + self.snippet
        return text


class InvalidFormulaError(EpiplanError, ValueError):
    """A formula built in Python holds something the language cannot write (e.g. a bad atom name)."""


class ModelError(EpiplanError, ValueError):
    """A Kripke or action model is malformed (unknown world, bad relation, bad rank...)."""


class UnknownAgentError(ModelError, KeyError):
    """A formula or query names an agent the model does not have."""

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0]) if self.args else ""


class UnknownWorldError(ModelError, KeyError):
    """A query names a world the model does not have."""

    def __str__(self) -> str:
        return str(self.args[0]) if self.args else ""


class ModelFileError(ModelError):
    """A model, action or mission file cannot be read: names the file, the key and the problem."""

    def __init__(self, path: str, key: str, problem: str) -> None:
        self.path = path
        self.key = key
        self.problem = problem
        where = f"{path}: " if path else ""
        at = f"key {key!r}: " if key else ""
        super().__init__(f"{where}{at}{problem}")


class ActionError(ModelError):
    """An action model is malformed or an unknown action is named in a formula."""


class ConfigError(EpiplanError, ValueError):
    """A scenario or mission configuration has a bad key or value."""
