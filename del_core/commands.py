"""Built-in sub-commands of ``epiplan`` (parse, check, show, render, update)."""

from __future__ import annotations

import argparse
import json

from del_core.cli import EXIT_OK

__all__ = ["REGISTRARS"]


def _cmd_parse(args: argparse.Namespace) -> int:
    from del_core.parsing import parse
    from del_core.printing import to_unicode
    from del_core.syntax import agents_of, atoms_of, modal_depth, size

    formula = parse(args.formula)
    text = to_unicode(formula) if args.unicode else str(formula)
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
        print(text)
    return EXIT_OK


def register_parse(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    p = subparsers.add_parser("parse", help="parse a formula and print its canonical form")
    p.add_argument("formula", help="formula text, e.g. 'K[a] (p -> q)'")
    p.add_argument("--unicode", action="store_true", help="print with logical symbols")
    p.add_argument("--json", action="store_true", help="print canonical text, atoms, agents, size, depth")
    p.set_defaults(handler=_cmd_parse)


REGISTRARS = [register_parse]
