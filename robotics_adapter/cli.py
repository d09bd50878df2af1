"""The ``epiplan sim`` sub-commands (registered through the ``epiplan.commands`` entry point).

``epiplan sim run [SCENARIO.toml] [--seed N] [--team uav,ugv,ugv] [--gif OUT.gif] [--json OUT.json]``
runs one mission with the reference controller (the paper's defaults without a scenario file),
prints a summary, and exits 0 once the mission has run (whether or not it completed: see
``completed`` in the JSON); bad input exits 2 with a one-line message.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from pathlib import Path

from tqdm import tqdm

from del_core.errors import ConfigError
from robotics_adapter.config import Scenario, load_scenario
from robotics_adapter.reference import ReferenceController
from robotics_adapter.simulator import Simulator

__all__ = ["register", "run_command"]


def register(subparsers: argparse._SubParsersAction[argparse.ArgumentParser]) -> None:
    """Add ``epiplan sim run`` to the command line."""
    sim = subparsers.add_parser("sim", help="run simulated robot missions")

    def show_help(args: argparse.Namespace) -> int:
        sim.print_help()
        return 2

    sim.set_defaults(handler=show_help)
    commands = sim.add_subparsers(dest="sim_command", metavar="SIM_COMMAND")
    run = commands.add_parser("run", help="run one mission with the reference controller",
                              description="Run one seeded mission and print its summary.")
    run.add_argument("scenario", nargs="?", type=Path, help="scenario TOML file (default: the paper's values)")
    run.add_argument("--seed", type=int, help="random seed (default: the scenario's)")
    run.add_argument("--team", help="comma-separated robot types, e.g. uav,ugv,ugv")
    run.add_argument("--faults", type=int, choices=(0, 1, 2), help="number of faults (default: the scenario's)")
    run.add_argument("--global-comms", action="store_true", help="everyone hears everyone (the ideal setting)")
    run.add_argument("--gif", type=Path, metavar="OUT", help="write an animation (.gif, or .mp4 with ffmpeg)")
    run.add_argument("--frame-every", type=float, default=1.0, metavar="S",
                     help="simulated seconds between animation frames (default 1)")
    run.add_argument("--json", type=Path, metavar="OUT", help="write the results JSON ('-' for stdout)")
    run.add_argument("--reproducible", action="store_true",
                     help="write wall_time_s as null so the same seed gives byte-identical JSON")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.set_defaults(handler=run_command)


def _scenario(args: argparse.Namespace) -> Scenario:
    scenario = load_scenario(args.scenario) if args.scenario else Scenario()
    if args.team is not None:
        names = tuple(t.strip() for t in args.team.split(","))
        if not all(names):
            raise ConfigError(f"--team: expected comma-separated robot type names, got {args.team!r}")
        scenario = scenario.with_team(names)
    if args.seed is not None:
        if args.seed < 0:
            raise ConfigError("--seed: must be >= 0")
        scenario = scenario.with_seed(args.seed)
    if args.faults is not None:
        scenario = dataclasses.replace(scenario, faults=dataclasses.replace(scenario.faults, count=args.faults))
    if args.global_comms:
        scenario = dataclasses.replace(scenario, comms=dataclasses.replace(scenario.comms, global_=True))
    return scenario


def _check_output(option: str, path: Path) -> None:
    """Fail before the mission runs if ``path`` cannot be written as a file."""
    if path.is_dir():
        raise ConfigError(f"{option}: {path} is a directory")
    if not path.parent.is_dir():
        raise ConfigError(f"{option}: directory {path.parent} does not exist")


def run_command(args: argparse.Namespace) -> int:
    """Handler of ``epiplan sim run``."""
    scenario = _scenario(args)
    if args.gif is not None:
        from robotics_adapter.render import check_animation_path  # matplotlib only when drawing

        check_animation_path(args.gif)
        _check_output("--gif", args.gif)
    if not 0 < args.frame_every < math.inf:
        raise ConfigError(f"--frame-every: must be a finite number > 0, got {args.frame_every!r}")
    if args.json is not None and str(args.json) != "-":
        _check_output("--json", args.json)
    try:  # generating the world can still reject the scenario (e.g. no room for the obstacles)
        sim = Simulator(scenario, frame_every_s=args.frame_every if args.gif else None)
    except ConfigError as exc:
        raise ConfigError(f"{args.scenario}: {exc}" if args.scenario else str(exc)) from None
    with tqdm(total=round(scenario.time_limit_s), unit="sim s", disable=True if args.no_progress else None,
              desc=f"{scenario.name} seed {scenario.seed}", file=sys.stderr, leave=False) as bar:
        result = sim.run(ReferenceController(), progress=lambda t: bar.update(round(t) - bar.n))
    done = sum(t.completed_at_s is not None for t in result.tasks)
    out = sys.stderr if args.json is not None and str(args.json) == "-" else sys.stdout
    print(f"scenario {scenario.name}, seed {result.seed}, team {','.join(result.team)}: "
          f"{'completed' if result.completed else 'not completed'} in {result.mission_time_s:.1f} s simulated "
          f"({done}/{len(result.tasks)} tasks, coverage {result.coverage[-1][1]:.0%}, "
          f"{result.wall_time_s:.1f} s wall)", file=out)
    if args.json is not None:
        text = result.to_json(reproducible=args.reproducible)
        if str(args.json) == "-":
            sys.stdout.write(text)
        else:
            args.json.write_text(text, encoding="utf-8")
    if args.gif is not None:
        from robotics_adapter.render import write_animation

        write_animation(args.gif, sim.world, sim.frames, scenario)
        print(f"wrote {args.gif} ({len(sim.frames)} frames)", file=out)
    return 0
