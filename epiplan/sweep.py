"""``epiplan sweep``: run the comparison of methods, resumably, and ``epiplan sweep report DIR``.

    epiplan sweep [--teams 2,3,5,8] [--worlds 15] [--faults 0,1,2] [--methods ideal,proposed,flock]
                  [--seed N] [--scenario BASE.toml] [--allocator auto|paper-ga] [--jobs N | --dask ADDRESS]
                  [--retry-failed] --out DIR
    epiplan sweep report DIR

Exit status 0, 2 on bad input (or DIR held by another sweep, or a record that cannot be written), 130 on
Ctrl-C (one line: what is done stays, a rerun resumes). Registering the command imports nothing of the
robots; each handler imports the sweep when it runs.
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
from pathlib import Path
from typing import Any

from del_core.errors import ConfigError
from epiplan.exitcodes import EXIT_INTERRUPTED, EXIT_OK

__all__ = ["register", "sweep_command", "report_command"]


def _ints(option: str):  # type: ignore[no-untyped-def]
    def parse(text: str) -> tuple[int, ...]:
        try:
            return tuple(int(x) for x in text.split(",") if x.strip())
        except ValueError:
            raise argparse.ArgumentTypeError(f"{option}: expected comma-separated integers, got {text!r}") from None
    return parse


def register(subparsers: Any) -> None:
    """Add ``epiplan sweep`` to the command line."""
    sweep = subparsers.add_parser("sweep", help="run many missions and compare methods (Table I)",
                                  description="Run one mission per (team size, world, fault count, method), "
                                              "append each to DIR/missions.jsonl, then print Table I.")
    sweep.add_argument("--teams", type=_ints("--teams"), default=(2, 3, 5, 8), help="team sizes (default 2,3,5,8)")
    sweep.add_argument("--worlds", type=int, default=15, help="random worlds per team size (default 15)")
    sweep.add_argument("--faults", type=_ints("--faults"), default=(0, 1, 2), help="fault counts (default 0,1,2)")
    sweep.add_argument("--methods", default="ideal,proposed,flock", help="methods (default ideal,proposed,flock)")
    sweep.add_argument("--seed", type=int, default=0, help="the sweep's seed (default 0)")
    sweep.add_argument("--scenario", type=Path, help="base scenario TOML (default: the paper's values)")
    sweep.add_argument("--allocator", metavar="NAME",
                       help="which allocator the robots run: auto (exact enumeration when small, else the GA "
                            "with local search) or paper-ga (the paper's plain GA) (default: the scenario's, auto)")
    sweep.add_argument("--jobs", type=int, help="worker processes (default: the CPU count)")
    sweep.add_argument("--dask", metavar="ADDRESS", help="run on the dask.distributed scheduler at ADDRESS")
    sweep.add_argument("--out", type=Path, help="the sweep directory (resumed if it exists)")
    sweep.add_argument("--retry-failed", action="store_true", help="run again the missions recorded as failed")
    sweep.add_argument("--no-progress", action="store_true",
                       help="no progress (default: a bar on a terminal, else a line every tenth of the sweep)")
    sweep.set_defaults(handler=sweep_command)
    commands = sweep.add_subparsers(dest="sweep_command", metavar="SWEEP_COMMAND")
    rep = commands.add_parser("report", help="write DIR/table.md and DIR/comparison.png, print the table")
    rep.add_argument("dir", type=Path, help="a sweep directory")
    rep.set_defaults(handler=report_command)


def report_command(args: argparse.Namespace) -> int:
    """Handler of ``epiplan sweep report DIR``."""
    from robotics_adapter.sweep.report import report

    if not args.dir.is_dir():
        raise ConfigError(f"sweep report: {args.dir} is not a directory")
    print(report(args.dir), end="")
    print(f"wrote {args.dir / 'table.md'} and {args.dir / 'comparison.png'}")
    return EXIT_OK


def sweep_command(args: argparse.Namespace) -> int:
    """Handler of ``epiplan sweep``."""
    from robotics_adapter.config import Scenario, load_scenario
    from robotics_adapter.sweep.plan import SWEEP_TIME_LIMIT_S, SweepSpec
    from robotics_adapter.sweep.report import report
    from robotics_adapter.sweep.runner import Interrupted, run_sweep

    if args.out is None:
        raise ConfigError("sweep: --out DIR is required (or: epiplan sweep report DIR)")
    if args.jobs is not None and args.dask is not None:
        raise ConfigError("sweep: give --jobs or --dask, not both")
    # the default base gives every mission 1500 s: a flock held to a UGV at 20 % of its speed needs it
    base = load_scenario(args.scenario) if args.scenario else Scenario(time_limit_s=SWEEP_TIME_LIMIT_S)
    base = dataclasses.replace(base, world=dataclasses.replace(base.world, obstacles=(), starts_m=()),
                               tasks=dataclasses.replace(base.tasks, placed=()))
    if args.allocator is not None:
        from robotics_adapter.allocation import Allocator

        base = base.with_allocator(Allocator.parse(args.allocator, "--allocator"))
    methods = tuple(m.strip() for m in args.methods.split(",") if m.strip())
    spec = SweepSpec(teams=args.teams, worlds=args.worlds, faults=args.faults, methods=methods, seed=args.seed,
                     base=base)
    try:
        store = run_sweep(spec, args.out, jobs=args.jobs, dask=args.dask, progress=not args.no_progress,
                          retry_failed=args.retry_failed)
    except Interrupted as exc:
        print(f"epiplan sweep: {exc}", file=sys.stderr)
        return EXIT_INTERRUPTED
    failed = sum(bool(r.get("failed")) for r in store.done.values())
    print(f"{len(store.done)} missions in {args.out / 'missions.jsonl'} ({failed} raised an error)")
    print(report(args.out), end="")
    return EXIT_OK
