"""An SMCDEL file as epiplan's knowledge-structure file (TOML or JSON), formulas in epiplan's language.

The structure file has the keys of the symbolic backend's structures::

    vocabulary = ["p1", "p2", "p3"]        # SMCDEL's atom n is p<n>, in VARS order
    law = "true"                           # the LAW, as epiplan text
    [observables]                          # OBS, in file order
    alice = ["p2", "p3"]

SMCDEL files have no actual state (each ``TRUE?`` names its own), so no ``state`` key is written.
The queries are not part of a structure: a TOML file lists them in comments at the top, in epiplan's
language, so a reader loses nothing and a strict reader sees only the structure's keys; JSON has no
comments, so a JSON file holds the structure alone. A group announcement ``[i ! f]`` is an action
model in epiplan, so a query with one names the action (``[smcdel_announce_1:yes] ...``) and a
comment says which semi-private announcement it is.

>>> from del_core.smcdel.parsing import parse_smcdel
>>> doc = structure_document(parse_smcdel("VARS 1,2 LAW ~(1 & 2) OBS a: 1 b: 2"))
>>> doc
{'vocabulary': ['p1', 'p2'], 'law': '~(p1 & p2)', 'observables': {'a': ['p1'], 'b': ['p2']}}
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from del_core.io.files import write_document
from del_core.language import syntax as s
from del_core.language.parsing import parse
from del_core.smcdel.parsing import SmcdelFile, SmcdelFileError, load_smcdel
from del_core.smcdel.translate import EpiplanStructure, translate_file

__all__ = ["structure_document", "to_structure_file", "convert_smcdel_file"]


def _text(formula: s.Formula, parsed: SmcdelFile, key: str) -> str:
    text = str(formula)
    try:
        back = parse(text)
    except ValueError:
        back = None
    if back != formula:  # a safety net: the printer and the parser are meant to round-trip every formula
        raise SmcdelFileError(parsed.path, key, f"cannot be written in epiplan's language: {text!r} does not "
                              "read back as the same formula")
    return text


def _observables(translated: EpiplanStructure) -> dict[str, list[str]]:
    return {agent: list(dict.fromkeys(atoms)) for agent, atoms in translated.observables.items()}


def structure_document(parsed: SmcdelFile, translated: EpiplanStructure | None = None) -> dict[str, Any]:
    """The knowledge-structure file's data: ``vocabulary``, ``law`` (text), ``observables`` (from
    ``translated``, the file's translation, when it is at hand)."""
    translated = translated or translate_file(parsed)
    return {
        "vocabulary": translated.vocabulary,
        "law": _text(translated.law, parsed, "LAW"),
        "observables": _observables(translated),
    }


def _query_comments(parsed: SmcdelFile, translated: EpiplanStructure) -> list[str]:
    if not translated.queries:
        return []
    lines = ["The queries of the SMCDEL file, in epiplan's language:"]
    for query in translated.queries:
        text = _text(query.formula, parsed, query.kind)
        if query.kind == "TRUE?":
            state = ", ".join(sorted(query.state or (), key=lambda a: int(a[1:])))
            lines.append(f"  TRUE? at state [{state}]: {text}")
        elif query.kind == "VALID?":
            lines.append(f"  VALID? (at every state): {text}")
        else:
            lines.append(f"  WHERE? (the states where it holds): {text}")
    for name, action in translated.actions.items():
        pre = action.precondition("yes")
        group = ", ".join(a for a in action.agents)
        lines.append(f"  where {name} is the semi-private announcement of {pre} to {group} "
                     "(del_core.explicit.actions.semi_private_announcement)")
    return lines


def to_structure_file(parsed: SmcdelFile, path: str | Path) -> None:
    """Write epiplan's knowledge-structure file for a parsed SMCDEL file (``.toml`` or ``.json``); a TOML
    file lists the SMCDEL file's queries, in epiplan's language, as comments."""
    path = Path(path)
    if path.suffix.lower() not in (".toml", ".json"):
        raise SmcdelFileError(str(path), "", f"unknown file type {path.suffix or '(none)'!r}: use .toml or .json")
    source = parsed.path or "SMCDEL text"
    header = [f"Knowledge structure converted from {source} by epiplan (SMCDEL's atom n is p<n>)."]
    translated = translate_file(parsed)
    header += _query_comments(parsed, translated)
    write_document(structure_document(parsed, translated), path, comments=header)


def convert_smcdel_file(path: str | Path, out: str | Path) -> None:
    """``epiplan convert FILE.smcdel.txt -o FILE.toml``: read, check, translate and write."""
    to_structure_file(load_smcdel(path), out)
