"""Errors of the symbolic backend, all :class:`~del_core.errors.EpiplanError`\\ s (the CLI exits 2 on them).

>>> issubclass(VocabularyError, KeyError), issubclass(LawError, ValueError)
(True, True)
"""

from __future__ import annotations

from del_core.errors import ActionError, ModelError

__all__ = ["SymbolicError", "VocabularyError", "LawError", "UnsupportedOperatorError", "NonS5ActionError",
           "StateError", "StructureSizeError", "PlausibilityError"]


class SymbolicError(ModelError):
    """Root of the symbolic backend's errors (a knowledge structure is a model: a ``ModelError``)."""


class VocabularyError(SymbolicError, KeyError):
    """An atom outside the structure's vocabulary (in the law, the observables, a formula or a state),
    or a malformed vocabulary (a duplicate atom, a name that is not an atom)."""

    def __str__(self) -> str:  # KeyError would otherwise quote the message
        return str(self.args[0]) if self.args else ""


class LawError(SymbolicError):
    """The state law is not a boolean formula (it has a modality) or has no state."""


class UnsupportedOperatorError(SymbolicError):
    """A formula uses an operator that has no meaning on knowledge structures (plausibility, upgrades)."""


class NonS5ActionError(SymbolicError, ActionError):
    """An action model that is not S5 (a relation that is not a partition; plausibility ranks read by B)."""


class StateError(SymbolicError):
    """A state that is not a state of the structure (it breaks the law)."""


class StructureSizeError(SymbolicError):
    """A structure too large to turn into an explicit model."""


class PlausibilityError(SymbolicError):
    """A plausibility order that cannot be had: upgrading an agent whose relation is not known to be an
    equivalence (it has no information cells), or ranks with a belief relation for one agent."""
