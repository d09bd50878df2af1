"""The ``epiplan sim`` sub-commands (registered through the ``epiplan.commands`` entry point)."""

from __future__ import annotations

import argparse


def register(subparsers: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    """Add ``epiplan sim ...`` to the command line."""
    sim = subparsers.add_parser("sim", help="run simulated robot missions")
    sim.set_defaults(handler=lambda args: (sim.print_help(), 2)[1])
    sim.add_subparsers(dest="sim_command", metavar="SIM_COMMAND")
