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
from pathlib import Path
from typing import Any

from del_core.errors import EpiplanError, FormulaSyntaxError, ModelFileError
from del_core.files import read_document, write_document
from del_core.parsing import parse
from del_core.symbolic.errors import LawError, StateError, VocabularyError
from del_core.symbolic.structure import Actions, KnowledgeStructure

__all__ = ["load_structure", "structure_from_dict", "structure_to_dict", "save_structure", "is_structure_file",
           "is_structure_document", "check_structure_file"]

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
    ks = load_structure(path, backend=backend)
    formula = parse(formula_text)
    chosen = ks.state if state is None else ks.with_state(state).state
    extension = ks.extension(formula, actions)
    total = len(ks)
    order = {str(a): i for i, a in enumerate(ks.vocabulary)}

    def show(s: frozenset[str]) -> str:
        return "{" + ", ".join(sorted(s, key=order.__getitem__)) + "}"

    if chosen is not None:
        holds = ks.holds(formula, chosen, actions)
        lines = [f"at state {show(chosen)}: {'true' if holds else 'false'}"]
    else:
        holds = extension.count == total
        lines = [f"valid on all {total} states: {'true' if holds else 'false'}"]
    lines.append(f"extension: {extension.count} of {total} states")
    if 0 < extension.count <= 20:
        lines.extend("  " + show(state) for state in extension)
    return holds, "\n".join(lines)
