"""Model and action files: TOML and JSON, one schema each, read with errors that name the file, the key
and the problem.

A model file:

```toml
agents = ["a", "b"]
designated = ["w1"]
[worlds]                      # world = the atoms true in it
w1 = ["p", "status(ugv1, exploring)"]
w2 = ["p"]
w3 = []
[knowledge]
a = [["w1", "w2"], ["w3"]]    # a partition: S5
b = { edges = [["w1", "w2"], ["w2", "w2"], ["w3", "w3"], ["w1", "w1"]] }
[plausibility]                # optional, per agent: lower is more plausible
a = { w1 = 0, w2 = 1, w3 = 0 }
[belief]                      # optional, per agent: an explicit belief relation
b = { edges = [["w1", "w1"], ["w2", "w1"], ["w3", "w3"]] }
```

An action file (the schema is in :func:`action_from_dict`) lists ``events`` instead of ``worlds``.
Atoms are read with the formula grammar's atom rule, so ``status(ugv1,exploring)`` and
``status(ugv1, exploring)`` are the same atom. A file is checked completely before a model is made.
"""

from __future__ import annotations

import json
import tomllib
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from del_core.errors import ActionError, FormulaSyntaxError, ModelError, ModelFileError
from del_core.explicit.events import ActionStructure
from del_core.explicit.kripke import KripkeStructure
from del_core.explicit.models import ActionModel, KripkeModel
from del_core.explicit.relations import BlockRelation, EdgeRelation, Relation
from del_core.io.atomic import atomic_write_text
from del_core.io.documents import NestingError, loads_bounded
from del_core.language.parsing import parse, parse_atom
from del_core.language.syntax import Atom, Formula

__all__ = ["load_model", "save_model", "model_from_dict", "model_to_dict", "load_action", "load_actions",
           "save_action", "action_from_dict", "action_to_dict", "read_document", "parse_document", "write_document",
           "SchemaReader", "relation_to_data"]

MAX_RANK = 2**63 - 1  # ranks are stored as int64 (they only order worlds: updates renumber them densely)
_MODEL_KEYS = {"agents", "designated", "worlds", "knowledge", "plausibility", "belief"}


def read_document(path: str | Path) -> dict[str, Any]:
    """Read a TOML or JSON file (chosen by suffix) into a dict; syntax errors name the file."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in (".toml", ".json"):
        raise ModelFileError(str(path), "", f"unknown file type {suffix or '(none)'!r}: use .toml or .json")
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise ModelFileError(str(path), "", f"cannot read file: {exc.strerror or exc}") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelFileError(str(path), "", "the file is not UTF-8 text") from None
    return parse_document(text, suffix[1:], str(path))


def parse_document(text: str, kind: str, source: str = "<document>") -> dict[str, Any]:
    """Read TOML or JSON text (``kind`` is ``"toml"`` or ``"json"``) into a dict; errors name ``source``.

    >>> parse_document('agents = ["a"]', "toml")
    {'agents': ['a']}
    >>> parse_document("[1]", "json", "<pasted>")
    Traceback (most recent call last):
    ...
    del_core.errors.ModelFileError: <pasted>: the top level must be a table/object
    """
    if kind not in ("toml", "json"):
        raise ModelFileError(source, "", f"unknown document kind {kind!r}: use toml or json")
    try:
        data = loads_bounded(tomllib.loads if kind == "toml" else json.loads, text)
    except NestingError as exc:
        raise ModelFileError(source, "", str(exc)) from None
    except MemoryError:
        raise ModelFileError(source, "", "too large to read into memory") from None
    except tomllib.TOMLDecodeError as exc:
        raise ModelFileError(source, "", f"invalid TOML: {exc}") from None
    except json.JSONDecodeError as exc:
        problem = f"invalid JSON: {exc.msg} (line {exc.lineno}, column {exc.colno})"
        raise ModelFileError(source, "", problem) from None
    if not isinstance(data, dict):
        raise ModelFileError(source, "", "the top level must be a table/object")
    return data


def write_document(data: Mapping[str, Any], path: str | Path, *, comments: Sequence[str] = ()) -> None:
    """Write a dict as TOML or JSON (chosen by suffix); a TOML file starts with ``comments`` as ``#``
    lines (JSON has no comments: they are left out)."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".toml":
        import tomli_w

        header = "".join(f"# {line}\n" for line in comments) + ("\n" if comments else "")
        atomic_write_text(path, header + tomli_w.dumps(dict(data)))
    elif suffix == ".json":
        atomic_write_text(path, json.dumps(data, indent=2, ensure_ascii=False) + "\n")
    else:
        raise ModelFileError(str(path), "", f"unknown file type {suffix or '(none)'!r}: use .toml or .json")


class SchemaReader:
    """Typed access to a document's keys; every problem becomes a :class:`ModelFileError`."""

    def __init__(self, source: str) -> None:
        self.source = source

    def fail(self, key: str, problem: str) -> ModelFileError:
        return ModelFileError(self.source, key, problem)

    def only_keys(self, table: Mapping[str, Any], allowed: set[str], where: str = "") -> None:
        unknown = sorted(set(table) - allowed)
        if unknown:
            raise self.fail(f"{where}{unknown[0]}", f"unknown key (allowed: {', '.join(sorted(allowed))})")

    def table(self, value: Any, key: str) -> dict[str, Any]:
        if not isinstance(value, dict):
            raise self.fail(key, f"must be a table, got {_kind(value)}")
        return value

    def names(self, value: Any, key: str, *, non_empty: bool = True) -> list[str]:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise self.fail(key, f"must be a list of names, got {_kind(value)}")
        if non_empty and not value:
            raise self.fail(key, "must not be empty")
        seen: set[str] = set()
        for v in value:
            if v in seen:
                raise self.fail(key, f"{v!r} is listed twice")
            seen.add(v)
        return value

    def atoms(self, value: Any, key: str) -> list[Atom]:
        if not isinstance(value, list):
            raise self.fail(key, f"must be a list of atoms, got {_kind(value)}")
        atoms = []
        for i, text in enumerate(value):
            if not isinstance(text, str):
                raise self.fail(f"{key}[{i}]", f"an atom must be text, got {_kind(text)}")
            try:
                atoms.append(parse_atom(text))
            except FormulaSyntaxError as exc:
                raise self.fail(f"{key}[{i}]", f"bad atom {text!r}: {exc.reason}") from None
        return atoms

    def world_ref(self, value: Any, key: str, index: Mapping[str, int]) -> int:
        if not isinstance(value, str) or value not in index:
            raise self.fail(key, f"unknown world {value!r}")
        return index[value]

    def relation(self, value: Any, key: str, index: Mapping[str, int], *, allow_partition: bool = True,
                 what: str = "world") -> Relation:
        """A partition (list of blocks) or ``{edges = [[from, to], ...]}``, over the names in ``index``."""
        n = len(index)
        if isinstance(value, list):
            if not allow_partition:
                raise self.fail(key, "must be a table {edges = [[from, to], ...]}")
            labels = np.full(n, -1, dtype=np.int64)
            for b, block in enumerate(value):
                if not isinstance(block, list) or not block:
                    raise self.fail(f"{key}[{b}]", f"a block must be a non-empty list of {what}s")
                for name in block:
                    if not isinstance(name, str) or name not in index:
                        raise self.fail(f"{key}[{b}]", f"unknown {what} {name!r}")
                    if labels[index[name]] >= 0:
                        raise self.fail(key, f"{what} {name!r} is in two blocks")
                    labels[index[name]] = b
            missing = [name for name, i in index.items() if labels[i] < 0]
            if missing:
                raise self.fail(key, f"{what} {missing[0]!r} is in no block (a partition must cover every {what})")
            return BlockRelation(labels)
        if isinstance(value, dict):
            self.only_keys(value, {"edges"}, f"{key}.")
            edges = value.get("edges")
            if not isinstance(edges, list):
                raise self.fail(f"{key}.edges", f"must be a list of [from, to] pairs, got {_kind(edges)}")
            pairs = np.zeros((len(edges), 2), dtype=np.int64)
            for e, edge in enumerate(edges):
                if not (isinstance(edge, list) and len(edge) == 2):
                    raise self.fail(f"{key}.edges[{e}]", "an edge must be a [from, to] pair")
                for side in (0, 1):
                    name = edge[side]
                    if not isinstance(name, str) or name not in index:
                        raise self.fail(f"{key}.edges[{e}]", f"edge to an unknown {what} {name!r}")
                    pairs[e, side] = index[name]
            return EdgeRelation.from_pairs(pairs[:, 0], pairs[:, 1], n)
        raise self.fail(key, "must be a list of blocks (a partition) or a table {edges = [[from, to], ...]}")

    def ranks(self, value: Any, key: str, index: Mapping[str, int], what: str = "world") -> np.ndarray:
        table = self.table(value, key)
        ranks = np.zeros(len(index), dtype=np.int64)
        for name, rank in table.items():
            if name not in index:
                raise self.fail(f"{key}.{name}", f"unknown {what} {name!r}")
            if isinstance(rank, bool) or not isinstance(rank, int):
                raise self.fail(f"{key}.{name}", f"a rank must be an integer, got {_kind(rank)} {rank!r}")
            if abs(rank) > MAX_RANK:
                raise self.fail(f"{key}.{name}", f"rank {rank} is out of range (|rank| <= {MAX_RANK})")
            ranks[index[name]] = rank
        missing = [name for name in index if name not in table]
        if missing:
            raise self.fail(key, f"no rank for {what} {missing[0]!r} (rank every {what})")
        return ranks

    def per_agent(self, data: Mapping[str, Any], section: str, agents: Sequence[str],
                  read: Callable[[Any, str], Any]) -> dict[str, Any]:
        table = self.table(data.get(section, {}), section)
        result = {}
        for agent, value in table.items():
            if agent not in agents:
                raise self.fail(f"{section}.{agent}", f"unknown agent {agent!r} (agents: {', '.join(agents)})")
            result[agent] = read(value, f"{section}.{agent}")
        return result


def _kind(value: Any) -> str:
    return {dict: "a table", list: "a list", str: "text", bool: "a boolean", int: "an integer",
            float: "a number", type(None): "nothing"}.get(type(value), type(value).__name__)


def model_from_dict(data: Mapping[str, Any], source: str = "<model>") -> KripkeModel:
    """Build a model from the file schema; raises :class:`ModelFileError` naming ``source`` and the key."""
    r = SchemaReader(source)
    r.only_keys(data, _MODEL_KEYS)
    for required in ("agents", "worlds", "knowledge", "designated"):
        if required not in data:
            raise r.fail(required, "missing key")
    agents = r.names(data["agents"], "agents")
    worlds = r.table(data["worlds"], "worlds")
    if not worlds:
        raise r.fail("worlds", "a model needs at least one world")
    names = list(worlds)
    index = {name: i for i, name in enumerate(names)}
    true_atoms = {name: r.atoms(atoms, f"worlds.{name}") for name, atoms in worlds.items()}
    designated = [r.world_ref(w, "designated", index) for w in r.names(data["designated"], "designated")]
    knowledge = r.per_agent(data, "knowledge", agents, lambda v, k: r.relation(v, k, index))
    missing = [a for a in agents if a not in knowledge]
    if missing:
        raise r.fail(f"knowledge.{missing[0]}", f"agent {missing[0]!r} has no knowledge relation")
    plausibility = r.per_agent(data, "plausibility", agents, lambda v, k: r.ranks(v, k, index))
    belief = r.per_agent(data, "belief", agents,
                         lambda v, k: r.relation(v, k, index, allow_partition=True))
    both = sorted(set(plausibility) & set(belief))
    if both:
        raise r.fail(f"belief.{both[0]}", f"agent {both[0]!r} has both plausibility ranks and a belief relation")
    all_atoms = sorted({a for atoms in true_atoms.values() for a in atoms}, key=str)
    valuation = {}
    for atom in all_atoms:
        vec = np.zeros(len(names), dtype=bool)
        for name, atoms in true_atoms.items():
            if atom in atoms:
                vec[index[name]] = True
        valuation[atom] = vec
    try:
        return KripkeModel(names, agents, valuation, knowledge, designated, plausibility, belief)
    except ModelError as exc:  # pragma: no cover - the reader checks everything the model checks
        raise r.fail("", str(exc)) from None


def load_model(path: str | Path) -> KripkeModel:
    """Read a model file (``.toml`` or ``.json``)."""
    return model_from_dict(read_document(path), str(path))


def relation_to_data(relation: Relation, names: Sequence[str]) -> list[list[str]] | dict[str, list[list[str]]]:
    """A relation in file form: blocks for a partition, ``{edges: ...}`` otherwise."""
    if isinstance(relation, BlockRelation) and relation.is_partition():
        blocks: dict[int, list[str]] = {}
        for i, label in enumerate(relation.labels.tolist()):
            blocks.setdefault(label, []).append(names[i])
        return list(blocks.values())
    src, dst = relation.pairs()
    order = np.lexsort((dst, src))
    return {"edges": [[names[s], names[d]] for s, d in zip(src[order].tolist(), dst[order].tolist(), strict=True)]}


def model_to_dict(model: KripkeStructure) -> dict[str, Any]:
    """The model in the file schema (``model_from_dict(model_to_dict(m))`` rebuilds it)."""
    names = list(model.worlds)
    valuation = model.valuation
    atoms_sorted = sorted(valuation, key=str)
    worlds = {name: [str(a) for a in atoms_sorted if valuation[a][i]] for i, name in enumerate(names)}
    data: dict[str, Any] = {
        "agents": list(model.agents),
        "designated": list(model.designated),
        "worlds": worlds,
        "knowledge": {a: relation_to_data(model.knowledge(a), names) for a in model.agents},
    }
    ranks = {a: vec for a in model.agents if (vec := model.plausibility(a)) is not None}
    if ranks:
        data["plausibility"] = {a: {names[i]: int(r) for i, r in enumerate(vec.tolist())} for a, vec in ranks.items()}
    belief = {a: model.explicit_belief(a) for a in model.agents if model.explicit_belief(a) is not None}
    if belief:
        data["belief"] = {a: relation_to_data(rel, names) for a, rel in belief.items() if rel is not None}
    return data


def save_model(model: KripkeStructure, path: str | Path) -> None:
    """Write a model file (``.toml`` or ``.json``, by suffix)."""
    write_document(model_to_dict(model), path)


# -- action files -----------------------------------------------------------------------------------

_ACTION_KEYS = {"name", "events", "designated", "precondition", "postcondition", "relations", "others",
                "plausibility"}


def action_from_dict(data: Mapping[str, Any], source: str = "<action>", name: str | None = None) -> ActionModel:
    """Build an action model from the file schema (same conventions as model files).

    ```toml
    name = "peek"                       # optional: default is the file's stem
    events = ["e", "skip"]
    designated = ["e"]
    [precondition]                      # formulas; missing events: true
    e = "p"
    [postcondition]                     # optional: atom = formula, read in the old world
    e = { "done(ugv1)" = "true" }
    [relations]                         # per agent: blocks (partition) or { edges = [...] }
    a = [["e"], ["skip"]]
    others = { edges = [["e", "skip"], ["skip", "skip"]] }   # optional: every agent not listed
    [plausibility]                      # optional, per agent: lower is more plausible
    a = { e = 0, skip = 1 }
    ```
    """
    r = SchemaReader(source)
    r.only_keys(data, _ACTION_KEYS)
    for required in ("events", "designated"):
        if required not in data:
            raise r.fail(required, "missing key")
    events = r.names(data["events"], "events")
    index = {e: i for i, e in enumerate(events)}
    designated = r.names(data["designated"], "designated")
    unknown = [e for e in designated if e not in index]
    if unknown:
        raise r.fail("designated", f"unknown event {unknown[0]!r}")

    def formula(value: Any, key: str) -> Formula:
        if not isinstance(value, str):
            raise r.fail(key, f"a formula must be text, got {type(value).__name__}")
        try:
            return parse(value)
        except FormulaSyntaxError as exc:
            raise r.fail(key, f"bad formula: {exc}") from None

    pre_table = r.table(data.get("precondition", {}), "precondition")
    pre = {}
    for event, text in pre_table.items():
        if event not in index:
            raise r.fail(f"precondition.{event}", f"unknown event {event!r}")
        pre[event] = formula(text, f"precondition.{event}")
    post_table = r.table(data.get("postcondition", {}), "postcondition")
    post: dict[str, dict[Atom, Formula]] = {}
    for event, assignment in post_table.items():
        if event not in index:
            raise r.fail(f"postcondition.{event}", f"unknown event {event!r}")
        table = r.table(assignment, f"postcondition.{event}")
        post[event] = {}
        for atom_text, value in table.items():
            [atom] = r.atoms([atom_text], f"postcondition.{event}")
            post[event][atom] = formula(value, f"postcondition.{event}.{atom_text}")
    relations_table = r.table(data.get("relations", {}), "relations")
    relations = {agent: r.relation(value, f"relations.{agent}", index, what="event")
                 for agent, value in relations_table.items()}
    others = relations.pop("others", None)
    if "others" in data:
        if others is not None:
            raise r.fail("others", "give 'others' once, at the top level or under [relations]")
        others = r.relation(data["others"], "others", index, what="event")
    ranks_table = r.table(data.get("plausibility", {}), "plausibility")
    ranks = {agent: r.ranks(value, f"plausibility.{agent}", index, what="event")
             for agent, value in ranks_table.items()}
    action_name = data.get("name", name or "action")
    if not isinstance(action_name, str) or not action_name.isidentifier():
        raise r.fail("name", f"an action name must be an identifier, got {action_name!r}")
    try:
        return ActionModel(events, pre, relations, designated, post, ranks, others, name=action_name)
    except ActionError as exc:
        raise r.fail("", str(exc)) from None


def action_to_dict(action: ActionStructure) -> dict[str, Any]:
    """The action in the file schema (``action_from_dict(action_to_dict(a))`` rebuilds it)."""
    names = list(action.events)
    data: dict[str, Any] = {"name": action.name, "events": names, "designated": list(action.designated)}
    data["precondition"] = {e: str(action.precondition(e)) for e in names}
    post = {e: {str(a): str(f) for a, f in action.postcondition(e).items()} for e in names if action.postcondition(e)}
    if post:
        data["postcondition"] = post
    relations = {a: relation_to_data(action.relation(a), names) for a in action.agents}
    if action.others is not None:
        relations["others"] = relation_to_data(action.others, names)
    data["relations"] = relations
    ranks = {a: {e: int(r) for e, r in zip(names, vec.tolist(), strict=True)}
             for a in action.ranked if (vec := action.plausibility(a)) is not None}  # "others": the others' ranks
    if ranks:
        data["plausibility"] = ranks
    return data


def load_action(path: str | Path) -> ActionModel:
    """Read an action file (``.toml`` or ``.json``); its name defaults to the file's stem."""
    path = Path(path)
    return action_from_dict(read_document(path), str(path), name=path.stem if path.stem.isidentifier() else None)


def load_actions(path: str | Path) -> dict[str, ActionStructure]:
    """``{name: action}`` for one action file (for ``[name] phi`` in formulas)."""
    action = load_action(path)
    return {action.name: action, **action.requires}


def save_action(action: ActionStructure, path: str | Path) -> None:
    """Write an action file (``.toml`` or ``.json``)."""
    if action.requires:
        raise ModelFileError(str(path), "", "a composed action refers to other actions and cannot be saved alone")
    write_document(action_to_dict(action), path)
