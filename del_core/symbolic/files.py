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

A *belief-structure* file (:class:`~del_core.symbolic.belief.BeliefStructure`: any relations, belief,
plausibility) has the same ``vocabulary``, ``law`` and ``state`` and, instead of ``observables``, a
table per agent: its ``relation`` (required; what ``K`` follows), a boolean formula over the atoms
(the state it relates) and their primed names (``p_`` for ``p``: the state related to), an optional
``belief`` relation (what ``B``, ``Bd`` and ``CB`` follow) or an optional ``plausibility`` list of
boolean formulas, most plausible first (a state's rank is the index of the first one true there):

```toml
vocabulary = ["basket"]
state = []                           # the marble is in the box
[agents.sally]
relation = "true"                    # she cannot tell the two states apart
belief = "basket_"                   # she believes it is where she left it
[agents.anne]
relation = "basket <-> basket_"      # she saw it moved
```

A structure file is told from a model file by its ``vocabulary`` key (model files have ``worlds``), a
belief-structure file from a knowledge-structure file by its ``agents`` table.
Errors are :class:`~del_core.errors.ModelFileError`\\ s naming the file, the key and the problem.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from del_core.errors import EpiplanError, FormulaSyntaxError, ModelFileError
from del_core.explicit.events import ActionStructure
from del_core.io.files import read_document, write_document
from del_core.language.parsing import parse
from del_core.language.syntax import Formula
from del_core.symbolic.belief import BeliefStructure
from del_core.symbolic.conversion import world_name
from del_core.symbolic.errors import LawError, PlausibilityError, StateError, VocabularyError
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["load_structure", "structure_from_dict", "structure_to_dict", "save_structure", "is_structure_file",
           "is_structure_document", "is_belief_document", "belief_structure_from_dict", "load_any_structure",
           "Structure", "check_structure_file", "answer_structure", "StructureAnswer"]

_KEYS = {"vocabulary", "law", "observables", "state"}
_BELIEF_KEYS = {"vocabulary", "law", "state", "agents"}
_AGENT_KEYS = {"relation", "belief", "plausibility"}

Structure = KnowledgeStructure | BeliefStructure
"""What a structure file holds."""
S = TypeVar("S", KnowledgeStructure, BeliefStructure)


def is_structure_document(data: Mapping[str, Any]) -> bool:
    """Whether a document is a knowledge-structure file (it has ``vocabulary`` and no ``worlds``)."""
    return "vocabulary" in data and "worlds" not in data


def is_belief_document(data: Mapping[str, Any]) -> bool:
    """Whether a structure document is a belief-structure file (it has an ``agents`` table)."""
    return is_structure_document(data) and "agents" in data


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
    return ks if state is None else _with_state(ks, state, source)


def _with_state(structure: S, state: list[str], source: str) -> S:
    """``structure`` with its actual state, a bad state said as the file's ``state`` key."""
    try:
        return structure.with_state(state)
    except (VocabularyError, StateError) as exc:
        raise ModelFileError(source, "state", str(exc)) from None


def _formula_text(value: Any, source: str, key: str) -> str:
    if not isinstance(value, str):
        raise ModelFileError(source, key, f"a formula must be text, got {type(value).__name__}")
    try:
        parse(value)
    except FormulaSyntaxError as exc:
        raise ModelFileError(source, key, f"bad formula: {exc}") from None
    return value


def belief_structure_from_dict(data: Mapping[str, Any], source: str = "<structure>", *,
                               backend: str | None = None) -> BeliefStructure:
    """A belief structure from the file schema (see the module docstring).

    >>> bs = belief_structure_from_dict({"vocabulary": ["p"], "state": [], "agents": {"a": {"relation": "p_"}}})
    >>> bs.holds("~p & B[a] p & K[a] p"), len(bs)
    (True, 2)
    """
    unknown = sorted(set(data) - _BELIEF_KEYS)
    if unknown:
        known = ", ".join(sorted(_BELIEF_KEYS))
        raise ModelFileError(source, unknown[0], f"unknown key in a belief-structure file (known: {known})")
    if "vocabulary" not in data:
        raise ModelFileError(source, "vocabulary", "missing key")
    vocabulary = _texts(data["vocabulary"], source, "vocabulary")
    law = _formula_text(data.get("law", "true"), source, "law")
    agents = data["agents"]
    if not isinstance(agents, dict) or not agents:
        raise ModelFileError(source, "agents", "must be a table of agents, each with its relation")
    relations: dict[str, str] = {}
    beliefs: dict[str, str] = {}
    plausibility: dict[str, list[str]] = {}
    for agent, spec in agents.items():
        where = f"agents.{agent}"
        if not isinstance(spec, dict):
            raise ModelFileError(source, where, 'must be a table: relation = "FORMULA" (and belief or plausibility)')
        extra = sorted(set(spec) - _AGENT_KEYS)
        if extra:
            raise ModelFileError(source, f"{where}.{extra[0]}",
                                 f"unknown key (known: {', '.join(sorted(_AGENT_KEYS))})")
        if "relation" not in spec:
            raise ModelFileError(source, f"{where}.relation", "missing key")
        if "belief" in spec and "plausibility" in spec:
            raise ModelFileError(source, where, "give a belief relation or a plausibility order, not both")
        relations[agent] = _formula_text(spec["relation"], source, f"{where}.relation")
        if "belief" in spec:
            beliefs[agent] = _formula_text(spec["belief"], source, f"{where}.belief")
        if "plausibility" in spec:
            levels = spec["plausibility"]
            if not isinstance(levels, list):
                raise ModelFileError(source, f"{where}.plausibility",
                                     "must be a list of formulas, most plausible first")
            plausibility[agent] = [_formula_text(f, source, f"{where}.plausibility") for f in levels]
    state = None if "state" not in data else _texts(data["state"], source, "state")
    try:
        bs = BeliefStructure(vocabulary, law, relations, beliefs=beliefs, plausibility=plausibility, backend=backend)
    except (LawError, VocabularyError, PlausibilityError) as exc:
        raise ModelFileError(source, _belief_key(str(exc)), str(exc)) from None
    return bs if state is None else _with_state(bs, state, source)


def _belief_key(message: str) -> str:
    """The file key a :class:`BeliefStructure` error is about, read off the start of its message."""
    for start, key in (("the law", "law"), ("the relation of ", "relation"), ("the belief relation of ", "belief"),
                       ("plausibility of ", "plausibility"), ("relations: ", "agents")):
        if message.startswith(start):
            if key in ("law", "agents"):
                return key
            agent = message[len(start):].split("'")[1]
            return f"agents.{agent}.{key}"
    return "vocabulary"


def load_structure(path: str | Path, *, backend: str | None = None) -> KnowledgeStructure:
    """Read a knowledge-structure file (``.toml`` or ``.json``)."""
    path = Path(path)
    return structure_from_dict(read_document(path), str(path), backend=backend)


def load_any_structure(path: str | Path, *, backend: str | None = None) -> Structure:
    """Read a knowledge- or belief-structure file (``.toml`` or ``.json``), told apart by ``agents``."""
    path = Path(path)
    data = read_document(path)
    if is_belief_document(data):
        return belief_structure_from_dict(data, str(path), backend=backend)
    return structure_from_dict(data, str(path), backend=backend)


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


def answer_structure(ks: Structure, formula: Formula | str, *, actions: Mapping[str, ActionStructure] | None = None,
                     state: list[str] | None = None) -> StructureAnswer:
    """Check ``formula`` on ``ks`` (a knowledge or belief structure) at ``state`` (default: the
    structure's state, else every state).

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


def check_structure_file(path: str | Path, formula_text: str, *, actions: Mapping[str, ActionStructure] | None = None,
                         state: list[str] | None = None, backend: str | None = None) -> tuple[bool, str]:
    """What ``epiplan check STRUCTURE.toml FORMULA`` answers on a knowledge- or belief-structure file:
    whether the formula holds at the file's
    ``state`` (or at ``state`` if given, or at every state when neither is), and the lines to print.

    Raises :class:`~del_core.errors.EpiplanError` (exit 2) on a bad file, formula or state.

    >>> import tempfile, pathlib
    >>> folder = pathlib.Path(tempfile.mkdtemp())
    >>> _ = (folder / "ks.toml").write_text('vocabulary = ["p", "q"]\\nstate = ["p"]\\n[observables]\\na = ["p"]\\n')
    >>> holds, text = check_structure_file(folder / "ks.toml", "K[a] p & ~K[a] q")
    >>> holds, text.splitlines()[0]
    (True, 'at state {p}: true')
    """
    answer = answer_structure(load_any_structure(path, backend=backend), formula_text, actions=actions, state=state)
    return answer.holds, "\n".join(answer.lines())
