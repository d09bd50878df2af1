"""Atoms and states as users give them to a structure: text or atoms, checked against a vocabulary and a law.

Shared by :class:`~del_core.symbolic.structure.KnowledgeStructure` and
:class:`~del_core.symbolic.belief.BeliefStructure`, so both say the same one-line error for the same input.

>>> str(as_atom("muddy(1)", "vocabulary"))
'muddy(1)'
>>> sorted(map(str, as_state(["p", "q"], {Atom("p"), Atom("q")}, lambda atoms: True)))
['p', 'q']
>>> as_state(["r"], {Atom("p")}, lambda atoms: True)
Traceback (most recent call last):
del_core.symbolic.errors.VocabularyError: state: atom 'r' is not in the vocabulary
"""

from __future__ import annotations

from collections.abc import Callable, Container, Iterable

from del_core.errors import FormulaSyntaxError
from del_core.language import syntax as s
from del_core.language.parsing import parse_atom
from del_core.language.syntax import Atom
from del_core.symbolic.errors import StateError, VocabularyError

__all__ = ["as_atom", "as_state"]


def as_atom(value: object, where: str) -> s.Atom:
    """``value`` as an atom (text is parsed); :class:`VocabularyError` naming ``where`` otherwise."""
    if isinstance(value, s.Atom):
        return value
    if not isinstance(value, str):
        raise VocabularyError(f"{where}: an atom must be text, got {type(value).__name__}")
    try:
        return parse_atom(value)
    except FormulaSyntaxError as exc:
        raise VocabularyError(f"{where}: {value!r} is not an atom ({exc.reason})") from None


def as_state(state: Iterable[s.Atom | str], vocabulary: Container[Atom],
             satisfies_law: Callable[[frozenset[Atom]], bool], where: str = "state") -> frozenset[Atom]:
    """The set of true atoms ``state``, each in ``vocabulary``, satisfying the law (:class:`StateError` or
    :class:`VocabularyError` naming ``where`` otherwise)."""
    if isinstance(state, str | s.Atom):
        raise StateError(f"{where}: give the set of true atoms, not one atom or text")
    atoms = frozenset(as_atom(a, where) for a in state)
    for atom in sorted(atoms, key=str):
        if atom not in vocabulary:
            raise VocabularyError(f"{where}: atom {str(atom)!r} is not in the vocabulary")
    if not satisfies_law(atoms):
        shown = ", ".join(sorted(str(a) for a in atoms)) or "no atom true"
        raise StateError(f"{where} {{{shown}}} does not satisfy the law")
    return atoms
