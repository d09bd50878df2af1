"""The ``epiplan`` command line.

Each sub-command lives in a small ``register(subparsers)`` function that adds its parser and sets
``handler``. Registering imports nothing heavy: every handler imports the libraries it needs when it
runs, so ``epiplan parse`` never loads numpy, and ``epiplan --help`` loads neither library's engine.

Exit status (:mod:`epiplan.exitcodes`): 0 success (for queries: the formula holds), 1 the queried
formula does not hold, 2 bad input (a clear one-line message on stderr, never a traceback).

>>> main(["--version"])  # doctest: +ELLIPSIS
epiplan ...
0
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence

from del_core import __version__
from del_core.errors import EpiplanError
from epiplan import commands, serve, sim, sweep
from epiplan.exitcodes import EXIT_BAD_INPUT, EXIT_INTERRUPTED

__all__ = ["main", "build_parser"]

REGISTRARS = [*commands.REGISTRARS, sim.register, sweep.register, serve.register]


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, with every sub-command."""
    parser = argparse.ArgumentParser(
        prog="epiplan",
        description="Dynamic epistemic logic and epistemic planning for heterogeneous robot teams.",
    )
    parser.add_argument("--version", action="version", version=f"epiplan {__version__}")
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for register in REGISTRARS:
        register(subparsers)
    _verbose_everywhere(parser)
    return parser


def _verbose_everywhere(parser: argparse.ArgumentParser) -> None:
    """Accept ``-v``/``--verbose`` after every sub-command too (``epiplan parse p -v``).

    Sub-commands' ``-v`` default to "not given" (``SUPPRESS``), so they never undo ``epiplan -v``.
    """
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                if "-v" not in sub._option_string_actions:
                    sub.add_argument("-v", "--verbose", action="store_true", default=argparse.SUPPRESS,
                                     help="log progress to stderr")
                _verbose_everywhere(sub)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line with ``argv`` (default: ``sys.argv[1:]``) and return the exit status."""
    try:
        return _run(argv)
    except KeyboardInterrupt:  # Ctrl-C before a command's own handling (while it starts)
        print("epiplan: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(list(argv) if argv is not None else None)
    except SystemExit as exc:  # argparse: --help, --version (0) or usage errors (2)
        return int(exc.code) if isinstance(exc.code, int) else EXIT_BAD_INPUT
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    handler = getattr(args, "handler", None)
    if handler is None:
        parser.print_help()
        return EXIT_BAD_INPUT
    try:
        return int(handler(args))
    except EpiplanError as exc:
        print(f"epiplan {args.command}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as exc:
        print(f"epiplan {args.command}: error: {exc.strerror or exc}: {exc.filename or ''}".rstrip(": "),
              file=sys.stderr)
        return EXIT_BAD_INPUT
    except MemoryError:
        print(f"epiplan {args.command}: error: out of memory: the input is too large for this machine",
              file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:  # Ctrl-C outside a sweep's own handling: whatever was written is whole
        print(f"epiplan {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
