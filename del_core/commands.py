"""Built-in sub-commands of ``epiplan``: parse, check, show, render, update."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from del_core.cli import EXIT_FALSE, EXIT_OK
from del_core.errors import ConfigError

__all__ = ["REGISTRARS"]

Subparsers = "argparse._SubParsersAction[argparse.ArgumentParser]"


def _cmd_parse(args: argparse.Namespace) -> int:
    from del_core.parsing import parse
    from del_core.printing import to_unicode
    from del_core.syntax import agents_of, atoms_of, modal_depth, size

    formula = parse(args.formula)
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
    p.add_argument("formula", help="formula text, e.g. 'K[a] (p -> q)'")
    p.add_argument("--unicode", action="store_true", help="print with logical symbols")
    p.add_argument("--json", action="store_true", help="print canonical text, atoms, agents, size, depth")
    p.set_defaults(handler=_cmd_parse)


def _load_actions(paths: list[str] | None) -> dict[str, Any]:
    if not paths:
        return {}
    from del_core.actions import load_actions

    found: dict[str, Any] = {}
    for path in paths:
        found.update(load_actions(path))
    return found


def _cmd_check(args: argparse.Namespace) -> int:
    from del_core.files import load_model
    from del_core.parsing import parse
    from del_core.syntax import atoms_of

    model = load_model(args.model)
    formula = parse(args.formula)
    actions = _load_actions(args.actions)
    vector = model.truth_vector(formula, actions=actions)
    assigned = frozenset().union(*(a.assigned_atoms() for a in (actions or {}).values()))
    for atom in sorted(atoms_of(formula) - model.atoms - assigned, key=str):
        print(f"note: atom {atom} occurs in no world of {args.model} (it is false everywhere)", file=sys.stderr)
    worlds = args.world or list(model.designated)
    results = {w: bool(vector[model.index(w)]) for w in worlds}
    extension = [model.worlds[i] for i in range(model.size) if vector[i]]
    holds = all(results.values())
    trees = []
    if args.explain or args.explain_true:
        from del_core.explain import explain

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
    p = subparsers.add_parser("check", help="check a formula on a model file",
                              description="Exit status 0 if the formula holds at every requested world, "
                                          "1 if not, 2 on bad input.")
    p.add_argument("model", help="model file (.toml or .json)")
    p.add_argument("formula", help="formula text")
    p.add_argument("--world", action="append", metavar="W", help="world to check (repeatable; default: designated)")
    p.add_argument("--actions", action="append", metavar="FILE",
                   help="action-model file for [act] modalities (repeatable); the file's stem names the action")
    p.add_argument("--explain", action="store_true", help="print why the formula fails at each requested world")
    p.add_argument("--explain-true", action="store_true", help="... and why it holds where it holds")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(handler=_cmd_check)


def _is_action_file(path: str) -> bool:
    """Whether a model-or-action file argument is an action model (it lists ``events``)."""
    from del_core.files import read_document

    return "events" in read_document(Path(path))


def _show_action(args: argparse.Namespace) -> int:
    from del_core.actions import load_action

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
    from del_core.files import load_model

    if _is_action_file(args.model):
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
    for kind in ("knowledge", "belief"):
        for agent, props in info[kind].items():
            flags = ", ".join(k for k, v in props.items() if v is True)
            print(f"{kind} {agent}: {props['logic']} ({flags or 'no frame property'})")
    return EXIT_OK


def register_show(subparsers: Any) -> None:
    p = subparsers.add_parser("show", help="summarise a model or action file: sizes, agents, frame properties")
    p.add_argument("model", help="model or action-model file (.toml or .json)")
    p.add_argument("--json", action="store_true", help="machine-readable output")
    p.set_defaults(handler=_cmd_show)


def _cmd_render(args: argparse.Namespace) -> int:
    from del_core.actions import load_action
    from del_core.files import load_model
    from del_core.render import render_action, render_model

    if _is_action_file(args.model):
        out = render_action(load_action(args.model), args.output, seed=args.seed)
    else:
        out = render_model(load_model(args.model), args.output, seed=args.seed)
    print(f"wrote {out}")
    return EXIT_OK


def register_render(subparsers: Any) -> None:
    p = subparsers.add_parser("render", help="draw a model or an action model (png, svg or dot)")
    p.add_argument("model", help="model or action-model file (.toml or .json)")
    p.add_argument("-o", "--output", required=True, help="OUT.png, OUT.svg or OUT.dot")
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
    from del_core.actions import load_action
    from del_core.files import load_model, save_model
    from del_core.parsing import parse
    from del_core.update import product_update
    from del_core.upgrades import conservative_upgrade, radical_upgrade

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


REGISTRARS = [register_parse, register_check, register_show, register_render, register_update]
