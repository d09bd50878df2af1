"""The logic sub-commands of ``epiplan``: parse, check, show, render, update, convert (on knowledge
structures and SMCDEL files, check, show and render hand over to :mod:`epiplan.structures`).

Registering them imports none of their work: each handler imports the modules it needs when it runs
(``parse`` needs only the parser and the printers, no numpy; ``check`` on a model the explicit checker,
on a knowledge structure the BDDs, on an SMCDEL file the SMCDEL reader).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from del_core.errors import ConfigError
from del_core.language.syntax import agents_of, atoms_of, modal_depth, size  # light: loaded with del_core
from epiplan.exitcodes import EXIT_FALSE, EXIT_OK
from epiplan.structures import check_structure, input_kind, render_structure, show_structure

if TYPE_CHECKING:
    from del_core.explicit.events import ActionStructure

__all__ = ["REGISTRARS", "read_formula", "add_formula_arguments"]

log = logging.getLogger(__name__)


def read_formula(args: argparse.Namespace) -> str | None:
    """The formula's text: the ``formula`` argument, or the file ``-f`` names (``-`` for stdin), for a
    formula longer than the system's limit on arguments; None if neither is given."""
    if args.formula_file is None:
        return args.formula
    if args.formula is not None:
        raise ConfigError("give the formula as an argument or with -f, not both")
    if args.formula_file == "-":
        return sys.stdin.read()
    try:
        return Path(args.formula_file).read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ConfigError(f"-f {args.formula_file}: not UTF-8 text (byte {exc.start})") from None


def add_formula_arguments(p: argparse.ArgumentParser, help: str) -> None:
    """The optional ``formula`` argument, and ``-f FILE`` / ``-f -`` to read it from a file or stdin."""
    p.add_argument("formula", nargs="?", help=help)
    p.add_argument("-f", "--formula-file", metavar="FILE",
                   help="read the formula from FILE ('-' for stdin) instead of the command line")


def _cmd_parse(args: argparse.Namespace) -> int:
    from del_core.language.parsing import parse
    from del_core.language.printing import to_unicode

    text = read_formula(args)
    if text is None:
        raise ConfigError("give a formula, or -f FILE ('-' for stdin)")
    formula = parse(text)
    if args.json:
        print(json.dumps({
            "canonical": str(formula),
            "unicode": to_unicode(formula),
            "atoms": sorted(str(a) for a in atoms_of(formula)),
            "agents": sorted(agents_of(formula)),
            "size": size(formula),
            "modal_depth": modal_depth(formula),
        }, indent=2, ensure_ascii=False))
    else:
        print(to_unicode(formula) if args.unicode else str(formula))
    return EXIT_OK


def register_parse(subparsers: Any) -> None:
    p = subparsers.add_parser("parse", help="parse a formula and print its canonical form")
    add_formula_arguments(p, "formula text, e.g. 'K[a] (p -> q)'")
    p.add_argument("--unicode", action="store_true", help="print with logical symbols")
    p.add_argument("--json", action="store_true", help="print canonical text, atoms, agents, size, depth")
    p.set_defaults(handler=_cmd_parse)


def _load_actions(paths: list[str] | None) -> dict[str, ActionStructure]:
    from del_core.io.files import load_actions

    found: dict[str, ActionStructure] = {}
    for path in paths or ():
        found.update(load_actions(path))
    return found


def _check_symbolic(args: argparse.Namespace, formula: str | None) -> int | None:
    """``check`` on an SMCDEL file (its own queries) or a knowledge-structure file; None for a model."""
    from del_core.smcdel.detect import looks_like_smcdel
    from del_core.symbolic.files import is_structure_file

    if looks_like_smcdel(args.model):
        from del_core.smcdel.run import run_smcdel_file

        if formula is not None or args.explain or args.explain_true or args.world or args.json:
            raise ConfigError(f"{args.model}: an SMCDEL file carries its own queries: give no formula or options")
        print("\n".join(run_smcdel_file(args.model)))
        return EXIT_OK
    if not is_structure_file(args.model):
        return None
    if formula is None:
        raise ConfigError("check: give a formula to check on the knowledge structure")
    return check_structure(args, formula, _load_actions(args.actions))


def _cmd_check(args: argparse.Namespace) -> int:
    from del_core.explicit.explain import explain
    from del_core.io.files import load_model
    from del_core.language.parsing import parse

    text = read_formula(args)
    symbolic = _check_symbolic(args, text)
    if symbolic is not None:
        return symbolic
    if args.state is not None:
        raise ConfigError("check: --state is for knowledge-structure files (use --world on a model)")
    if text is None:
        raise ConfigError("check: give a formula to check on the model")
    start = time.perf_counter()
    model = load_model(args.model)
    log.info("loaded %s: %d worlds, agents %s, %d atoms (%.3f s)", args.model, model.size,
             ", ".join(model.agents) or "(none)", len(model.atoms), time.perf_counter() - start)
    formula = parse(text)
    log.info("formula %s: size %d, modal depth %d", formula, size(formula), modal_depth(formula))
    actions = _load_actions(args.actions)
    start = time.perf_counter()
    vector = model.truth_vector(formula, actions=actions)
    log.info("checked at every world in %.3f s", time.perf_counter() - start)
    assigned = frozenset().union(*(a.assigned_atoms() for a in (actions or {}).values()))
    for atom in sorted(atoms_of(formula) - model.atoms - assigned, key=str):
        print(f"note: atom {atom} occurs in no world of {args.model} (it is false everywhere)", file=sys.stderr)
    worlds = args.world or list(model.designated)
    results = {w: bool(vector[model.index(w)]) for w in worlds}
    extension = [model.worlds[i] for i in range(model.size) if vector[i]]
    holds = all(results.values())
    trees = []
    if args.explain or args.explain_true:
        trees = [explain(model, formula, w) for w, value in results.items()
                 if (not value and args.explain) or (value and args.explain_true)]
    if args.json:
        print(json.dumps({"formula": str(formula), "holds": holds, "worlds": results, "extension": extension,
                          **({"explanations": [t.to_dict() for t in trees]} if trees else {})}, indent=2))
    else:
        for world, value in results.items():
            print(f"{world}: {'true' if value else 'false'}")
        print(f"extension ({len(extension)} of {model.size}): {', '.join(extension) if extension else '(empty)'}")
        for tree in trees:
            print(tree)
    return EXIT_OK if holds else EXIT_FALSE


def register_check(subparsers: Any) -> None:
    p = subparsers.add_parser("check", help="check a formula on a model or knowledge-structure file, or run an "
                                            "SMCDEL file's queries",
                              description="Exit status 0 if the formula holds at every requested world (or "
                                          "state), 1 if not, 2 on bad input. A knowledge-structure file "
                                          "(vocabulary, law, observables) is checked symbolically (BDDs); an "
                                          "SMCDEL file (FILE.smcdel.txt) answers its own queries in order.")
    p.add_argument("model", help="model or knowledge-structure file (.toml or .json), or an SMCDEL .smcdel.txt")
    add_formula_arguments(p, "formula text (not for SMCDEL files)")
    p.add_argument("--state", metavar="P,Q", help="knowledge structures: the true atoms of the state to check "
                                                   "(default: the file's state, else every state)")
    p.add_argument("--world", action="append", metavar="W", help="world to check (repeatable; default: designated)")
    p.add_argument("--actions", action="append", metavar="FILE",
                   help="action-model file for [act] modalities (repeatable); the file's stem names the action")
    p.add_argument("--explain", action="store_true", help="print why the formula fails at each requested world "
                                                          "(on a structure: at its state, or at a state where it "
                                                          "fails, read on the explicit model)")
    p.add_argument("--explain-true", action="store_true", help="... and why it holds where it holds")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(handler=_cmd_check)


def _show_action(args: argparse.Namespace) -> int:
    from del_core.io.files import load_action

    action = load_action(args.model)
    relations = {a: action.relation(a).frame_properties().to_dict() for a in action.agents}
    if action.others is not None:
        relations["(others)"] = action.others.frame_properties().to_dict()
    info: dict[str, Any] = {
        "action": action.name,
        "events": {e: {"pre": str(action.precondition(e)),
                       "post": {str(a): str(f) for a, f in action.postcondition(e).items()}}
                   for e in action.events},
        "designated": list(action.designated),
        "relations": relations,
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return EXIT_OK
    print(f"action {action.name}: {len(action.events)} events, designated {', '.join(action.designated)}")
    for event, parts in info["events"].items():
        post = ", ".join(f"{a} := {f}" for a, f in parts["post"].items())
        print(f"  {event}: pre {parts['pre']}" + (f"; post {post}" if post else ""))
    for agent, props in relations.items():
        flags = ", ".join(k for k, v in props.items() if v is True)
        print(f"relation {agent}: {props['logic']} ({flags or 'no frame property'})")
    return EXIT_OK


def _cmd_show(args: argparse.Namespace) -> int:
    from del_core.io.files import load_model

    kind = input_kind(args.model)
    if kind in ("structure", "smcdel"):
        return show_structure(args, kind)
    if kind == "action":
        return _show_action(args)
    model = load_model(args.model)
    info: dict[str, Any] = {
        "worlds": model.size,
        "agents": list(model.agents),
        "atoms": sorted(str(a) for a in model.atoms),
        "designated": list(model.designated),
        "knowledge": {a: model.frame_properties(a).to_dict() for a in model.agents},
        "belief": {a: model.frame_properties(a, belief=True).to_dict() for a in model.agents
                   if model.plausibility(a) is not None or model.explicit_belief(a) is not None},
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return EXIT_OK
    print(f"{info['worlds']} worlds, {len(model.agents)} agents, {len(info['atoms'])} atoms")
    print(f"designated: {', '.join(info['designated']) or '(none)'}")
    print(f"atoms: {', '.join(info['atoms']) or '(none)'}")
    for relation in ("knowledge", "belief"):
        for agent, props in info[relation].items():
            flags = ", ".join(k for k, v in props.items() if v is True)
            print(f"{relation} {agent}: {props['logic']} ({flags or 'no frame property'})")
    return EXIT_OK


def register_show(subparsers: Any) -> None:
    p = subparsers.add_parser("show", help="summarise a model, action, knowledge-structure or SMCDEL file: sizes, "
                                           "agents, frame properties")
    p.add_argument("model", help="model, action-model or knowledge-structure file (.toml or .json), or an SMCDEL "
                                 ".smcdel.txt")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(handler=_cmd_show)


def _cmd_render(args: argparse.Namespace) -> int:
    from del_core.io.files import load_action, load_model
    from del_core.io.render import render_action, render_model
    from del_core.language.parsing import parse

    kind = input_kind(args.model)
    if args.formula is not None:
        parse(args.formula)  # a bad formula fails before anything is loaded or drawn
    if kind in ("structure", "smcdel"):
        return render_structure(args, kind, _load_actions(args.actions))
    if args.bdd:
        raise ConfigError("render: --bdd draws knowledge structures and SMCDEL files, not explicit models")
    if kind == "action":
        if args.formula is not None or args.actions:
            raise ConfigError("render: --formula and --actions shade the worlds of a model, not the events of an "
                              "action model")
        out = render_action(load_action(args.model), args.output, seed=args.seed)
    else:
        out = render_model(load_model(args.model), args.output, seed=args.seed, formula=args.formula,
                           actions=_load_actions(args.actions))
    print(f"wrote {out}")
    return EXIT_OK


def register_render(subparsers: Any) -> None:
    p = subparsers.add_parser("render", help="draw a model, an action model, a knowledge structure or an SMCDEL "
                                             "file's structure (png, svg or dot)",
                              description="A knowledge structure (or an SMCDEL file) of at most 16 states is drawn "
                                          "as its explicit model, a larger one (or any with --bdd) as the BDD of "
                                          "its law, each level marked with the agents that observe its atom.")
    p.add_argument("model", help="model, action-model or knowledge-structure file (.toml or .json), or an SMCDEL "
                                 ".smcdel.txt")
    p.add_argument("-o", "--output", required=True, help="OUT.png, OUT.svg or OUT.dot")
    p.add_argument("--formula", metavar="F", help="shade the worlds where F holds (with --bdd: add the BDD of "
                                                  "the states where F holds)")
    p.add_argument("--actions", action="append", metavar="FILE",
                   help="action-model file for [act] modalities in --formula (repeatable)")
    p.add_argument("--bdd", action="store_true", help="draw a knowledge structure's BDDs even when it is small")
    p.add_argument("--seed", type=int, default=0, help="layout seed")
    p.set_defaults(handler=_cmd_render)


def _upgrade_spec(text: str) -> tuple[str, str]:
    """``"^^psi"`` / ``"⇑psi"`` -> ("radical", psi); ``"^psi"`` / ``"↑psi"`` -> ("conservative", psi)."""
    spec = text.strip()
    for prefix, kind in (("^^", "radical"), ("⇑", "radical"), ("^", "conservative"), ("↑", "conservative")):
        if spec.startswith(prefix) and spec[len(prefix):].strip():
            return kind, spec[len(prefix):]
    raise ConfigError(f"--upgrade: expected ^^FORMULA (radical) or ^FORMULA (conservative), got {text!r}")


def _cmd_update(args: argparse.Namespace) -> int:
    from del_core.explicit.update import conservative_upgrade, product_update, radical_upgrade
    from del_core.io.files import load_action, load_model, save_model
    from del_core.language.parsing import parse

    if not args.actions and not args.upgrade:
        raise ConfigError("give at least one action file or --upgrade")
    upgrades = [(kind, parse(formula)) for kind, formula in map(_upgrade_spec, args.upgrade)]
    model = load_model(args.model)
    result = model
    for path in args.actions:  # in order, then the upgrades in order
        result = product_update(result, load_action(path), contract=args.contract)
    for kind, formula in upgrades:
        result = (radical_upgrade if kind == "radical" else conservative_upgrade)(result, formula)
    save_model(result, args.output)
    print(f"wrote {args.output}: {result.size} worlds (from {model.size}), designated {', '.join(result.designated)}")
    return EXIT_OK


def register_update(subparsers: Any) -> None:
    p = subparsers.add_parser("update", help="product updates of a model file with action files, and upgrades")
    p.add_argument("model", help="model file (.toml or .json)")
    p.add_argument("actions", nargs="*", help="action-model files (.toml or .json), applied in order")
    p.add_argument("--upgrade", action="append", default=[], metavar="^^F|^F",
                   help="a radical (^^F) or conservative (^F) upgrade with formula F, after the actions; repeatable")
    p.add_argument("-o", "--output", required=True, help="where to write the updated model (.toml or .json)")
    p.add_argument("--contract", action="store_true", help="reduce the result by bisimulation contraction")
    p.set_defaults(handler=_cmd_update)


def _cmd_convert(args: argparse.Namespace) -> int:
    from del_core.smcdel.convert import convert_smcdel_file
    from del_core.smcdel.detect import looks_like_smcdel

    if not looks_like_smcdel(args.file):
        raise ConfigError(f"{args.file}: convert reads SMCDEL files (FILE.smcdel.txt, starting with VARS)")
    convert_smcdel_file(args.file, args.output)
    print(f"wrote {args.output}")
    return EXIT_OK


def register_convert(subparsers: Any) -> None:
    p = subparsers.add_parser("convert", help="write an SMCDEL file as an epiplan knowledge-structure file")
    p.add_argument("file", help="SMCDEL input (FILE.smcdel.txt)")
    p.add_argument("-o", "--output", required=True, help="OUT.toml or OUT.json (its queries become comments)")
    p.set_defaults(handler=_cmd_convert)


REGISTRARS = [register_parse, register_check, register_show, register_render, register_update, register_convert]
