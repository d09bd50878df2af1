"""``check``, ``show`` and ``render`` on knowledge- and belief-structure files and SMCDEL files.

The logic sub-commands (:mod:`epiplan.commands`) ask :func:`input_kind` what a file is and hand
structures and SMCDEL files here; an SMCDEL file stands for the structure its ``VARS``, ``LAW`` and
``OBS`` declare (``check`` alone answers its queries instead). Knowledge and belief structures are
checked and drawn by the same code: what it asks of them (``holds``, ``extension``, ``to_model``,
``diagram``) both answer alike; only ``show`` says what is different (observed atoms, relations).
Nothing heavy is imported until a handler runs: the BDDs on loading a structure, matplotlib on
drawing one.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any, Literal

from del_core.errors import ConfigError
from epiplan.exitcodes import EXIT_FALSE, EXIT_OK

if TYPE_CHECKING:
    from del_core.explicit.events import ActionStructure
    from del_core.symbolic.belief import BeliefStructure
    from del_core.symbolic.files import Structure

__all__ = ["InputKind", "input_kind", "load_any_structure", "check_structure", "show_structure", "render_structure"]

log = logging.getLogger(__name__)

InputKind = Literal["model", "action", "structure", "smcdel"]


def input_kind(path: str) -> InputKind:
    """What a file argument is: an SMCDEL file (by its name or first word), else by its keys a
    knowledge structure (``vocabulary``), an action model (``events``) or a model."""
    from del_core.io.files import read_document
    from del_core.smcdel.detect import looks_like_smcdel

    if looks_like_smcdel(path):
        return "smcdel"
    data = read_document(Path(path))
    if "vocabulary" in data and "worlds" not in data:
        return "structure"
    return "action" if "events" in data else "model"


def load_any_structure(path: str, kind: InputKind) -> Structure:
    """The knowledge or belief structure of a structure file, or the knowledge structure of an SMCDEL file."""
    if kind == "smcdel":
        from del_core.smcdel.run import load_smcdel_structure

        return load_smcdel_structure(path)
    from del_core.symbolic.files import load_any_structure as load

    return load(path)


def _state(text: str | None) -> list[str] | None:
    return None if text is None else [a.strip() for a in text.split(",") if a.strip()]


def check_structure(args: argparse.Namespace, formula: str, actions: dict[str, ActionStructure]) -> int:
    """``epiplan check STRUCTURE FORMULA [--state P,Q] [--json] [--explain] [--explain-true]``.

    The explanations are the explicit model's (:func:`del_core.explicit.explain.explain` on
    :meth:`~del_core.symbolic.KnowledgeStructure.to_model`), at the state checked, or when validity
    is asked at the first state where the formula fails (with ``--explain-true``, where it holds).
    """
    from del_core.symbolic.files import answer_structure

    if args.world:
        raise ConfigError("check: --world is for model files; on a knowledge structure use --state")
    start = time.perf_counter()
    ks = load_any_structure(args.model, "structure")
    answer = answer_structure(ks, formula, actions=actions, state=_state(args.state))
    log.info("loaded %s and checked the formula symbolically in %.3f s", args.model, time.perf_counter() - start)
    trees = []
    if args.explain or args.explain_true:
        from del_core.explicit.explain import explain
        from del_core.symbolic import StructureSizeError

        try:
            model = ks.to_model()
        except StructureSizeError as exc:
            raise ConfigError(f"check --explain reads the explicit model: {exc}") from None
        if answer.state is not None:
            worlds = [answer.world(answer.state)] if (args.explain_true if answer.holds else args.explain) else []
        else:  # validity: the first state where it fails (and where it holds)
            vector = model.truth_vector(answer.formula, actions)
            worlds = [model.worlds[int(vector.argmin())]] if args.explain and not vector.all() else []
            worlds += [model.worlds[int(vector.argmax())]] if args.explain_true and vector.any() else []
        trees = [explain(model, answer.formula, world) for world in worlds]
    if args.json:
        print(json.dumps({**answer.to_dict(), **({"explanations": [t.to_dict() for t in trees]} if trees else {})},
                         indent=2))
    else:
        print("\n".join(answer.lines()))
        for tree in trees:
            print(tree)
    return EXIT_OK if answer.holds else EXIT_FALSE


def show_structure(args: argparse.Namespace, kind: InputKind) -> int:
    """``epiplan show STRUCTURE|SMCDEL [--json]``: atoms, states, agents and what each observes, the law."""
    from del_core.symbolic.belief import BeliefStructure

    ks = load_any_structure(args.model, kind)
    if isinstance(ks, BeliefStructure):
        return _show_belief(args, ks)
    law = ks.law_formula if ks.law_formula is not None else ks.formula_of(ks.law)
    info: dict[str, Any] = {
        "states": len(ks),
        "agents": list(ks.agents),
        "atoms": [str(a) for a in ks.vocabulary],
        "law": str(law),
        "law_bdd_nodes": ks.manager.size(ks.law),
        "observables": {agent: [str(a) for a in atoms] for agent, atoms in ks.observables.items()},
        "state": None if ks.state is None else sorted(ks.state, key=[str(a) for a in ks.vocabulary].index),
        "knowledge": {agent: "S5" for agent in ks.agents},
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return EXIT_OK
    what = "an SMCDEL file's knowledge structure" if kind == "smcdel" else "knowledge structure"
    print(f"{what}: {info['states']} states, {len(ks.agents)} agents, {len(info['atoms'])} atoms")
    print(f"atoms: {', '.join(info['atoms']) or '(none)'}")
    nodes = info["law_bdd_nodes"]
    print(f"law: {info['law']} (a BDD of {nodes} node{'' if nodes == 1 else 's'})")
    print(f"state: {', '.join(info['state']) or '(no atom true)'}" if info["state"] is not None else
          "state: (none given: every state)")
    for agent, atoms in info["observables"].items():
        print(f"knowledge {agent}: S5, observes {', '.join(atoms) or 'nothing'}")
    return EXIT_OK


def render_structure(args: argparse.Namespace, kind: InputKind, actions: dict[str, ActionStructure]) -> int:
    """``epiplan render STRUCTURE|SMCDEL -o OUT [--formula F] [--bdd]``: see :mod:`del_core.symbolic.pictures`."""
    from del_core.symbolic.pictures import pictured_as_model
    from del_core.symbolic.pictures import render_structure as draw

    ks = load_any_structure(args.model, kind)
    out = draw(ks, args.output, formula=args.formula, actions=actions, bdd=args.bdd, seed=args.seed)
    what = "the explicit model" if pictured_as_model(ks, args.bdd) else "the BDDs"
    print(f"wrote {out} ({what} of {len(ks)} states)")
    return EXIT_OK


def _show_belief(args: argparse.Namespace, bs: BeliefStructure) -> int:
    """``show`` on a belief-structure file: atoms, states, the law, the state, each agent's relations as the
    explicit model's frame properties (read on :meth:`~del_core.symbolic.BeliefStructure.to_model`)."""
    from del_core.symbolic import StructureSizeError

    order = [str(a) for a in bs.vocabulary]
    try:
        model = bs.to_model()
    except StructureSizeError:
        model = None
    info: dict[str, Any] = {
        "states": len(bs),
        "agents": list(bs.agents),
        "atoms": order,
        "law_bdd_nodes": bs.manager.size(bs.law),
        "state": None if bs.state is None else sorted(bs.state, key=order.index),
        "knowledge": {a: None if model is None else model.frame_properties(a).to_dict()["logic"] for a in bs.agents},
        "belief": {a: "plausibility" if bs.plausibility(a) is not None else
                   None if model is None else model.frame_properties(a, belief=True).to_dict()["logic"]
                   for a in bs.agents if bs.belief(a) is not None or bs.plausibility(a) is not None},
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return EXIT_OK
    nodes = info["law_bdd_nodes"]
    print(f"belief structure: {info['states']} states, {len(bs.agents)} agents, {len(order)} atoms")
    print(f"atoms: {', '.join(order) or '(none)'}")
    print(f"law: a BDD of {nodes} node{'' if nodes == 1 else 's'}")
    print(f"state: {', '.join(info['state']) or '(no atom true)'}" if info["state"] is not None else
          "state: (none given: every state)")
    for relation in ("knowledge", "belief"):
        for agent, logic in info[relation].items():
            print(f"{relation} {agent}: {logic or 'a relation (too many states to read its frame)'}")
    return EXIT_OK
