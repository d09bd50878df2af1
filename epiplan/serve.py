"""``epiplan serve [--host 127.0.0.1] [--port 8000]``: the web explorer (:mod:`epiplan.web`).

Registering the command imports nothing of the web stack; without the ``web`` extra the command says
so in one line and exits 2.
"""

from __future__ import annotations

import argparse
from typing import Any

from del_core.errors import ConfigError
from epiplan.exitcodes import EXIT_OK

__all__ = ["register", "serve_command"]


def register(subparsers: Any) -> None:
    """Add ``epiplan serve`` to the command line."""
    p = subparsers.add_parser("serve", help="the web explorer of models and missions (needs epiplan[web])",
                              description="Serve the Models page (/) and the Mission page (/missions) and their "
                                          "JSON API until Ctrl-C.")
    p.add_argument("--host", default="127.0.0.1", help="address to bind (default 127.0.0.1: this machine only)")
    p.add_argument("--port", type=int, default=8000, help="port (default 8000)")
    p.set_defaults(handler=serve_command)


def serve_command(args: argparse.Namespace) -> int:
    """Handler of ``epiplan serve``."""
    try:
        import uvicorn

        from epiplan.web.app import create_app
    except ImportError as exc:
        raise ConfigError(f"the web explorer needs the web extra (pip install 'epiplan[web]'): "
                          f"no module named {exc.name!r}") from None
    if not 0 <= args.port <= 65535:
        raise ConfigError(f"--port: must be 0 to 65535, got {args.port}")
    print(f"epiplan serve: http://{args.host}:{args.port}/ (models) and /missions; Ctrl-C stops")
    uvicorn.run(create_app(), host=args.host, port=args.port, log_level="warning")
    return EXIT_OK
