"""Answering an SMCDEL file's queries, in SMCDEL's order and words.

For each query, in file order, the ``smcdel`` program prints a question, the answer and an empty line:

.. code-block:: text

    Is (K alice (2 & 3) & ~Kw alice 1) true at [1,2,3]?
    True

    Is (~Kw alice 1 & ~Kw bob 2) valid on F?
    False

    At which states is ~[! ((1 | 2) | 3)] ~Kw alice 1 true?
    [1]

The formula is echoed with SMCDEL's printer (:func:`~del_core.smcdel.syntax.pp_form`), a state as
the Haskell list of its true atoms, and ``WHERE?`` lists the states in the order SMCDEL's
``whereViaBdd`` gives: the satisfying paths of the reduced ordered BDD (atoms ordered by number),
each path's true branch first, and the atoms a path skips completed false-first in ``VARS`` order
(:func:`smcdel_state_order` reproduces it from the set of states). The program's banner and its
closing ``Doei!`` are not part of the answers and are not printed. ``UPDATE! f`` (newer SMCDEL) prints
nothing: the later queries are asked of the structure after the public announcement of f (asked here
as ``[!f] q`` for ``VALID?`` and ``TRUE?``, and ``<!f> q`` for ``WHERE?``, on the original structure).

The queries are answered by an *engine*: by default :class:`del_core.symbolic.KnowledgeStructure`
(``KnowledgeStructure(vocabulary, law, observables)`` with ``holds(formula, state)`` and
``states(formula)``); any factory with that shape can be passed instead (the tests pass an
explicit Kripke model built state by state).
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

from del_core.language import syntax as s
from del_core.smcdel import syntax as m
from del_core.smcdel.parsing import SmcdelFile, SmcdelFileError, load_smcdel
from del_core.smcdel.translate import EpiplanStructure, atom_number, translate_file
from del_core.symbolic.structure import KnowledgeStructure

__all__ = ["load_smcdel_structure", "run_smcdel", "run_smcdel_file",
           "smcdel_state_order", "show_state", "holds_boolean", "EngineFactory"]

EngineFactory = Callable[[list[str], Any, dict[str, list[str]]], Any]


def show_state(atoms: Iterable[int]) -> str:
    """A state as Haskell shows a list of integers: ``[1,2,3]``, ``[]``."""
    return "[" + ",".join(str(a) for a in atoms) + "]"


def holds_boolean(formula: s.Formula, true_atoms: Iterable[str]) -> bool:
    """The value of a boolean epiplan formula (no modalities) where exactly ``true_atoms`` hold.

    >>> from del_core.smcdel.parsing import parse_smcdel_formula
    >>> from del_core.smcdel.translate import to_epiplan
    >>> holds_boolean(to_epiplan(parse_smcdel_formula("ONEOF (1, 2) & XOR (1, 2, 3)")), {"p1", "p3"})
    False
    """
    truth = frozenset(true_atoms)

    def value(node: s.Formula, kids: tuple[bool, ...]) -> bool:
        match node:
            case s.Top():
                return True
            case s.Bottom():
                return False
            case s.Atom():
                return str(node) in truth
            case s.Not():
                return not kids[0]
            case s.And():
                return kids[0] and kids[1]
            case s.Or():
                return kids[0] or kids[1]
            case s.Implies():
                return (not kids[0]) or kids[1]
            case s.Iff():
                return kids[0] == kids[1]
        raise ValueError(f"{type(node).__name__} is not a boolean connective")

    return s.fold(formula, value)


# -- the order of WHERE? ---------------------------------------------------------------------------


def _depends(states: set[tuple[bool, ...]], k: int) -> bool:
    high = {t[:k] + t[k + 1:] for t in states if t[k]}
    low = {t[:k] + t[k + 1:] for t in states if not t[k]}
    return high != low


def _paths(states: set[tuple[bool, ...]], variables: tuple[int, ...]) -> list[list[tuple[int, bool]]]:
    """The satisfying paths of the reduced ordered BDD of a function (given by its satisfying
    assignments over ``variables``, in BDD order), true branch first, iteratively."""
    result: list[list[tuple[int, bool]]] = []
    # work items: (function as a set of suffixes, its variables, the path so far)
    stack: list[tuple[set[tuple[bool, ...]], tuple[int, ...], list[tuple[int, bool]]]] = [(states, variables, [])]
    while stack:
        current, names, path = stack.pop()
        if not current:
            continue
        if len(current) == 2 ** len(names):
            result.append(path)
            continue
        k = next(i for i in range(len(names)) if _depends(current, i))
        projected = {t[k:] for t in current}
        high = {t[1:] for t in projected if t[0]}
        low = {t[1:] for t in projected if not t[0]}
        rest = names[k + 1:]
        stack.append((low, rest, [*path, (names[k], False)]))
        stack.append((high, rest, [*path, (names[k], True)]))
    return result


def smcdel_state_order(vocabulary: Sequence[int], states: Iterable[Iterable[int]]) -> list[list[int]]:
    """The states (sets of true atoms) in the order SMCDEL's ``WHERE?`` prints them, each sorted.

    SMCDEL (with HasCacBDD) lists ``allSatsWith vocabulary (law & f)``: the paths of the BDD, whose
    variables are ordered by atom number, then-branch first; each path is completed with the atoms it
    does not test, in ``VARS`` order, false before true.

    >>> smcdel_state_order([1, 2, 3], [set(), {1}])
    [[], [1]]
    >>> smcdel_state_order([1, 2, 3], [{1}, {2}, {3}])  # then-branches first: 1, then 2, then 3
    [[1], [2], [3]]
    >>> smcdel_state_order([1, 2, 3], [{1, 2}, {1, 2, 3}, {3}, {2, 3}])  # (1 & 2) | (~1 & 3)
    [[1, 2], [1, 2, 3], [3], [2, 3]]
    """
    order = tuple(sorted(set(vocabulary)))
    assignments = {tuple(a in chosen for a in order) for chosen in (frozenset(st) for st in states)}
    listed: list[list[int]] = []
    for path in _paths(assignments, order):
        fixed = dict(path)
        missing = [v for v in dict.fromkeys(vocabulary) if v not in fixed]
        # completeAss: the first missing atom varies slowest, false first
        for mask in range(2 ** len(missing)):
            values = dict(fixed)
            for i, v in enumerate(missing):
                values[v] = bool(mask >> (len(missing) - 1 - i) & 1)
            listed.append(sorted(v for v, on in values.items() if on))
    return listed


# -- running ---------------------------------------------------------------------------------------


def _takes_actions(method: Any) -> bool:
    try:
        parameters = inspect.signature(method).parameters
    except (TypeError, ValueError):  # pragma: no cover - builtins without signatures
        return False
    return "actions" in parameters or any(p.kind is p.VAR_KEYWORD for p in parameters.values())


def run_smcdel(parsed: SmcdelFile, engine: EngineFactory | None = None) -> list[str]:
    """The output lines of the file's queries (question, answer(s), empty line per query).

    ``engine(vocabulary, law, observables)`` builds the structure (default:
    :class:`~del_core.symbolic.structure.KnowledgeStructure`); its ``holds(formula, state=None)``
    and ``states(formula)`` answer (both get ``actions=`` when a query has group announcements).
    """
    translated: EpiplanStructure = translate_file(parsed)
    factory: EngineFactory = engine or KnowledgeStructure
    structure = factory(translated.vocabulary, translated.law, translated.observables)
    extra: dict[str, Any] = {}
    if translated.actions:
        if not _takes_actions(structure.holds):
            raise SmcdelFileError(parsed.path, "", "group announcements [i ! f] need an engine whose holds() "
                                  "takes actions=")
        extra["actions"] = dict(translated.actions)
    lines: list[str] = []
    updates: list[s.Formula] = []  # UPDATE! so far: the later queries ask after announcing them in turn
    for query in translated.queries:
        source = query.source
        shown = m.pp_form(source.formula)
        if query.kind == "UPDATE!":
            updates.append(query.formula)
            continue
        if query.kind == "TRUE?":
            assert source.state is not None and query.state is not None
            if not holds_boolean(translated.law, query.state) or (
                    updates and not structure.holds(_after(updates, s.TOP, s.AnnounceDual), query.state, **extra)):
                broken = "the LAW" + (" and the UPDATE!s before it" if updates else "")
                raise SmcdelFileError(parsed.path, "TRUE?", f"the state {{{','.join(map(str, source.state))}}} "
                                      f"breaks {broken}", line=source.line, column=source.column)
            lines.append(f"Is {shown} true at {show_state(source.state)}?")
            formula = _after(updates, query.formula, s.Announce)
            lines.append(str(bool(structure.holds(formula, query.state, **extra))))
        elif query.kind == "VALID?":
            lines.append(f"Is {shown} valid on F?")
            formula = _after(updates, query.formula, s.Announce)
            lines.append(str(bool(structure.holds(formula, None, **extra))))
        else:
            lines.append(f"At which states is {shown} true?")
            found = structure.states(_after(updates, query.formula, s.AnnounceDual), **extra)
            numbered = [{atom_number(a) for a in state} for state in found]
            lines.extend(show_state(st) for st in smcdel_state_order(parsed.vocabulary, numbered))
        lines.append("")
    return lines


def _after(updates: list[s.Formula], formula: s.Formula, announce: type[s.Announce] | type[s.AnnounceDual]
           ) -> s.Formula:
    """``[!u1][!u2]... f`` (or with ``<!..>``): the query asked of the structure the updates made.

    ``VALID? f`` there is ``VALID? [!u1]...[!un] f`` here, ``WHERE? f`` lists the states of
    ``<!u1>...<!un> f``, and a ``TRUE?`` state must satisfy ``<!u1>...<!un> true``.
    """
    for update in reversed(updates):
        formula = announce(update, formula)
    return formula


def run_smcdel_file(path: str | Path, engine: EngineFactory | None = None) -> list[str]:
    """Parse an SMCDEL file and answer its queries: the lines ``smcdel FILE`` prints for them.

    The lead's ``epiplan check FILE.smcdel.txt`` prints these lines (``"\\n".join``) and exits 0.
    """
    return run_smcdel(load_smcdel(path), engine)


def load_smcdel_structure(path: str | Path) -> KnowledgeStructure:
    """The knowledge structure an SMCDEL file declares (``VARS``, ``LAW``, ``OBS``; its queries unasked).

    >>> ks = load_smcdel_structure("examples/smcdel/muddy_readme.smcdel.txt")
    >>> len(ks), ks.agents
    (8, ('alice', 'bob', 'carol'))
    """
    translated = translate_file(load_smcdel(path))
    return KnowledgeStructure(translated.vocabulary, translated.law, translated.observables)
