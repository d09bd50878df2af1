"""Knowledge-structure files (TOML or JSON), and the check the command line runs on them.

```toml
vocabulary = ["m1", "m2", "m3"]      # atoms, in BDD variable order (predicates allowed: "muddy(1)")
law = "m1 | m2 | m3"                 # optional (default: true), a formula without modalities
state = ["m1", "m2"]                 # optional: the actual state, the atoms true in it
[observables]                        # agent = the atoms it observes
c1 = ["m2", "m3"]
c2 = ["m1", "m3"]
c3 = ["m1", "m2"]
```

A structure file is told from a model file by its ``vocabulary`` key (model files have ``worlds``).
Errors are :class:`~del_core.errors.ModelFileError`\\ s naming the file, the key and the problem.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from del_core.errors import EpiplanError, FormulaSyntaxError, ModelFileError
from del_core.files import read_document, write_document
from del_core.parsing import parse
from del_core.symbolic.conversion import world_name
from del_core.symbolic.errors import LawError, StateError, VocabularyError
from del_core.symbolic.structure import Actions, KnowledgeStructure
from del_core.syntax import Formula

__all__ = ["load_structure", "structure_from_dict", "structure_to_dict", "save_structure", "is_structure_file",
           "is_structure_document", "check_structure_file", "answer_structure", "StructureAnswer"]

_KEYS = {"vocabulary", "law", "observables", "state"}


def is_structure_document(data: Mapping[str, Any]) -> bool:
    """Whether a document is a knowledge-structure file (it has ``vocabulary`` and no ``worlds``)."""
    return "vocabulary" in data and "worlds" not in data


def is_structure_file(path: str | Path) -> bool:
    """Whether a readable TOML/JSON file is a knowledge-structure file (``False`` for anything else)."""
    try:
        return is_structure_document(read_document(path))
    except EpiplanError:
        return False


def _texts(value: Any, source: str, key: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise ModelFileError(source, key, "must be a list of atoms (text)")
    return list(value)


def structure_from_dict(data: Mapping[str, Any], source: str = "<structure>", *,
                        backend: str | None = None) -> KnowledgeStructure:
    """A knowledge structure from the file schema (see the module docstring)."""
    unknown = sorted(set(data) - _KEYS)
    if unknown:
        raise ModelFileError(source, unknown[0], f"unknown key (known: {', '.join(sorted(_KEYS))})")
    if "vocabulary" not in data:
        raise ModelFileError(source, "vocabulary", "missing key")
    vocabulary = _texts(data["vocabulary"], source, "vocabulary")
    law_text = data.get("law", "true")
    if not isinstance(law_text, str):
        raise ModelFileError(source, "law", f"a formula must be text, got {type(law_text).__name__}")
    try:
        law = parse(law_text)
    except FormulaSyntaxError as exc:
        raise ModelFileError(source, "law", f"bad formula: {exc}") from None
    observables_data = data.get("observables", {})
    if not isinstance(observables_data, dict):
        raise ModelFileError(source, "observables", "must be a table: agent = [atoms]")
    observables = {agent: _texts(v, source, f"observables.{agent}") for agent, v in observables_data.items()}
    state = None if "state" not in data else _texts(data["state"], source, "state")
    try:
        ks = KnowledgeStructure(vocabulary, law, observables, backend=backend)
    except LawError as exc:
        raise ModelFileError(source, "law", str(exc)) from None
    except VocabularyError as exc:
        text = str(exc)
        key = "vocabulary"
        if text.startswith("law"):
            key = "law"
        elif text.startswith("observables of "):
            agent = text[len("observables of "):].split(":")[0].strip("'\"")
            key = f"observables.{agent}"
        elif text.startswith("observables"):
            key = "observables"
        raise ModelFileError(source, key, text) from None
    if state is not None:
        try:
            ks = ks.with_state(state)
        except (VocabularyError, StateError) as exc:
            raise ModelFileError(source, "state", str(exc)) from None
    return ks


def load_structure(path: str | Path, *, backend: str | None = None) -> KnowledgeStructure:
    """Read a knowledge-structure file (``.toml`` or ``.json``)."""
    path = Path(path)
    return structure_from_dict(read_document(path), str(path), backend=backend)


def structure_to_dict(ks: KnowledgeStructure) -> dict[str, Any]:
    """The structure in the file schema. The law is written as the formula it was given as (or the
    announcements' conjunction); a law known only as a BDD is written as a formula read off the BDD."""
    law = ks.law_formula if ks.law_formula is not None else ks.formula_of(ks.law)
    data: dict[str, Any] = {"vocabulary": [str(a) for a in ks.vocabulary], "law": str(law),
                            "observables": {agent: [str(a) for a in atoms] for agent, atoms in ks.observables.items()}}
    if ks.state is not None:
        order = {str(a): i for i, a in enumerate(ks.vocabulary)}
        data["state"] = sorted(ks.state, key=order.__getitem__)
    return data


def save_structure(ks: KnowledgeStructure, path: str | Path) -> None:
    """Write a knowledge-structure file (``.toml`` or ``.json``)."""
    write_document(structure_to_dict(ks), path)


@dataclass(frozen=True)
class StructureAnswer:
    """What a formula does on a structure: whether it holds at ``state`` (the set of its true atoms, or
    at every state when ``None``), and its extension (``count`` states of ``total``; their list when at
    most :data:`LISTED_STATES`)."""

    formula: Formula
    holds: bool
    state: frozenset[str] | None
    count: int
    total: int
    extension: tuple[frozenset[str], ...] | None
    vocabulary: tuple[str, ...]

    def show(self, state: frozenset[str]) -> str:
        """A state as text: ``{m1, m2}``, atoms in vocabulary order."""
        order = {a: i for i, a in enumerate(self.vocabulary)}
        return "{" + ", ".join(sorted(state, key=order.__getitem__)) + "}"

    def world(self, state: frozenset[str]) -> str:
        """A state as its world's name in the explicit model (``{m1,m2}``), as ``--explain`` and pictures name it."""
        return world_name(state, {a: i for i, a in enumerate(self.vocabulary)})

    def lines(self) -> list[str]:
        """What ``epiplan check`` prints."""
        if self.state is not None:
            lines = [f"at state {self.show(self.state)}: {'true' if self.holds else 'false'}"]
        else:
            lines = [f"valid on all {self.total} states: {'true' if self.holds else 'false'}"]
        lines.append(f"extension: {self.count} of {self.total} states")
        if self.extension is not None and len(self.extension) <= 20:
            lines.extend("  " + self.show(state) for state in self.extension)
        return lines

    def to_dict(self) -> dict[str, Any]:
        """``{"formula", "holds", "worlds": {world: bool}, "extension": [worlds] or null, "extension_size",
        "states"}`` (JSON-ready, states named as the explicit model's worlds; ``worlds`` holds the state
        checked, empty when validity was asked)."""
        return {"formula": str(self.formula), "holds": self.holds,
                "worlds": {} if self.state is None else {self.world(self.state): self.holds},
                "extension": None if self.extension is None else [self.world(s) for s in self.extension],
                "extension_size": self.count, "states": self.total}


LISTED_STATES = 1000


def answer_structure(ks: KnowledgeStructure, formula: Formula | str, *, actions: Actions | None = None,
                     state: list[str] | None = None) -> StructureAnswer:
    """Check ``formula`` on ``ks`` at ``state`` (default: the structure's state, else every state).

    >>> ks = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"]}, state=["q"])
    >>> answer = answer_structure(ks, "K[a] q")
    >>> answer.holds, answer.lines(), answer.to_dict()["worlds"]
    (True, ['at state {q}: true', 'extension: 1 of 3 states', '  {q}'], {'{q}': True})
    """
    f = parse(formula) if isinstance(formula, str) else formula
    chosen = ks.state if state is None else ks.with_state(state).state
    extension = ks.extension(f, actions)
    total = len(ks)
    holds = ks.holds(f, chosen, actions) if chosen is not None else extension.count == total
    listed = tuple(extension) if extension.count <= LISTED_STATES else None
    return StructureAnswer(f, holds, chosen, extension.count, total, listed, tuple(str(a) for a in ks.vocabulary))


def check_structure_file(path: str | Path, formula_text: str, *, actions: Actions | None = None,
                         state: list[str] | None = None, backend: str | None = None) -> tuple[bool, str]:
    """What ``epiplan check STRUCTURE.toml FORMULA`` answers: whether the formula holds at the file's
    ``state`` (or at ``state`` if given, or at every state when neither is), and the lines to print.

    Raises :class:`~del_core.errors.EpiplanError` (exit 2) on a bad file, formula or state.

    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "ks.toml").write_text('vocabulary = ["p", "q"]\\nstate = ["p"]\\n[observables]\\na = ["p"]\\n')
    >>> holds, text = check_structure_file(folder / "ks.toml", "K[a] p & ~K[a] q")
    >>> holds, text.splitlines()[0]
    (True, 'at state {p}: true')
    """
    answer = answer_structure(load_structure(path, backend=backend), formula_text, actions=actions, state=state)
    return answer.holds, "\n".join(answer.lines())
