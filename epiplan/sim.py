"""The ``epiplan sim`` sub-commands.

``epiplan sim run [SCENARIO.toml] [--method proposed] [--allocator auto|paper-ga] [--seed N] [--team
uav,ugv,ugv] [--ask "uav1@42: F"] [--gif OUT.gif] [--json OUT.json]`` runs one mission (the paper's defaults
without a scenario file), prints a summary and one ``true``/``false`` line per question, and exits 0 when
the mission completed, 1 when it did not; bad input (a scenario key, an unknown robot or a bad formula in
``--ask``, a time outside the mission) exits 2 with a one-line message.

Registering the command imports nothing of the robots: the handler imports the simulator when it runs,
and the method names are read from :data:`robotics_adapter.methods.METHODS` only when argparse asks
(to check ``--method`` or to print ``sim run --help``).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import TYPE_CHECKING, Any, TextIO

from del_core.errors import ConfigError, UnknownAgentError
from del_core.language.syntax import Formula, modal_depth
from epiplan.exitcodes import EXIT_BAD_INPUT, EXIT_FALSE, EXIT_OK

if TYPE_CHECKING:
    from robotics_adapter.config import Scenario
    from robotics_adapter.results import MissionResult
    from robotics_adapter.simulator import Simulator

__all__ = ["register", "run_command", "parse_question", "question", "parse_truth_question", "check_questions",
           "why_not_completed"]


class _MethodNames:
    """The names of the team strategies, looked up when argparse first reads them.

    >>> "proposed" in _MethodNames(), list(_MethodNames())
    (True, ['flock', 'ideal', 'proposed', 'reference'])
    """

    def _names(self) -> list[str]:
        from robotics_adapter.methods import METHODS  # the controllers: only when a method is named

        return sorted(METHODS)

    def __contains__(self, name: object) -> bool:
        return name in self._names()

    def __iter__(self) -> Iterator[str]:
        return iter(self._names())


def register(subparsers: Any) -> None:
    """Add ``epiplan sim run`` to the command line."""
    sim = subparsers.add_parser("sim", help="run simulated robot missions")

    def show_help(args: argparse.Namespace) -> int:
        sim.print_help()
        return EXIT_BAD_INPUT

    sim.set_defaults(handler=show_help)
    commands = sim.add_subparsers(dest="sim_command", metavar="SIM_COMMAND")
    run = commands.add_parser("run", help="run one mission (default method: proposed)",
                              description="Run one seeded mission, print its summary and answer questions.")
    run.add_argument("scenario", nargs="?", type=Path, help="scenario TOML file (default: the paper's values)")
    run.add_argument("--method", default="proposed", choices=_MethodNames(), metavar="METHOD",
                     help="the team's strategy: %(choices)s (default: proposed, the paper's epistemic method)")
    run.add_argument("--ask", action="append", default=[], metavar="ROBOT@TIME: FORMULA",
                     help="ask a formula of ROBOT's epistemic state at TIME s (repeatable), "
                          "e.g. 'uav1@42: B[uav1] track(ugv2, 2)'")
    run.add_argument("--truth", action="append", default=[], metavar="TIME: FORMULA",
                     help="ask whether a formula without modalities is true in the world at TIME s "
                          "(repeatable), e.g. '37: done(tau1)'")
    run.add_argument("--allocator", metavar="NAME",
                     help="which allocator the robots run: auto (exact enumeration when small, else the GA with local "
                          "search) or paper-ga (the paper's plain GA) (default: the scenario's, auto)")
    run.add_argument("--knowledge", choices=("sound", "paper"),
                     help="how robots' K reads: sound (default: true knowledge, what was heard is belief) "
                          "or paper (the paper's KD45 reading)")
    run.add_argument("-v", "--verbose", action="count", default=argparse.SUPPRESS,
                     help="log the mission's events (also as epiplan -v sim run)")
    run.add_argument("--seed", type=int, help="random seed (default: the scenario's)")
    run.add_argument("--team", help="comma-separated robot types, e.g. uav,ugv,ugv")
    run.add_argument("--faults", type=int, choices=(0, 1, 2), help="number of faults (default: the scenario's)")
    run.add_argument("--tasks-known", type=int, metavar="N",
                     help="the team knows there are N tasks: once it knows N done it goes home")
    run.add_argument("--global-comms", action="store_true", help="everyone hears everyone (the ideal setting)")
    run.add_argument("--gif", type=Path, metavar="OUT", help="write an animation (.gif, or .mp4 with ffmpeg)")
    run.add_argument("--png", type=Path, metavar="OUT", help="write a still picture of the mission at its end (or "
                                                              "--at), with a legend (.png or .svg)")
    run.add_argument("--at", type=str, metavar="T",
                     help="with --png: the picture just after T s (the first step after it, so the events at T are in "
                          "it) instead of the end")
    run.add_argument("--robot", metavar="R", help="draw the belief and empathy particles of robot R in --png and "
                                                  "--gif (default: the first robot)")
    run.add_argument("--frame-every", type=float, default=1.0, metavar="S",
                     help="simulated seconds between animation frames (default 1)")
    run.add_argument("--json", type=Path, metavar="OUT", help="write the results JSON ('-' for stdout)")
    run.add_argument("--reproducible", action="store_true",
                     help="write wall_time_s as null so the same seed gives byte-identical JSON")
    run.add_argument("--no-progress", action="store_true", help="no progress bar")
    run.set_defaults(handler=run_command)


def _scenario(args: argparse.Namespace) -> Scenario:
    from robotics_adapter.config import Scenario, load_scenario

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
    if args.tasks_known is not None:
        try:
            scenario = dataclasses.replace(scenario, tasks_known=args.tasks_known)
        except ConfigError as exc:
            raise ConfigError(str(exc).replace("key 'tasks_known'", "--tasks-known")) from None
    if args.global_comms:
        scenario = dataclasses.replace(scenario, comms=dataclasses.replace(scenario.comms, global_=True))
    if args.knowledge is not None:
        scenario = scenario.with_knowledge(args.knowledge)
    if args.allocator is not None:
        from robotics_adapter.allocation import Allocator

        scenario = scenario.with_allocator(Allocator.parse(args.allocator, "--allocator"))
    return scenario


def _check_output(option: str, path: Path) -> None:
    """Fail before the mission runs if ``path`` cannot be written as a file."""
    if path.is_dir():
        raise ConfigError(f"{option}: {path} is a directory")
    if not path.parent.is_dir():
        raise ConfigError(f"{option}: directory {path.parent} does not exist")


def _seconds(option: str, text: str) -> float:
    """A time in seconds given to ``option``: a finite number >= 0, else a one-line error."""
    try:
        time_s = float(text)
    except ValueError:
        raise ConfigError(f"{option}: the time must be a number of seconds, got {text.strip()!r}") from None
    if not math.isfinite(time_s) or time_s < 0:
        raise ConfigError(f"{option}: the time must be a finite number >= 0, got {text.strip()!r}")
    return time_s


def parse_question(text: str, names: tuple[str, ...]) -> tuple[str, float, Formula]:
    """``"uav1@42: B[uav1] track(ugv2, 2)"`` -> ``("uav1", 42.0, formula)``; errors are one line.

    >>> parse_question("uav1@4.5: K[uav1] present(tau1)", ("uav1", "ugv1"))[:2]
    ('uav1', 4.5)
    """
    head, sep, formula_text = text.partition(":")
    robot, at, time_text = head.partition("@")
    if not sep or not at:
        raise ConfigError(f"--ask: expected ROBOT@TIME: FORMULA, got {text!r}")
    return question(robot, time_text, formula_text, names)


def question(robot: str, time_text: str, formula_text: str, names: tuple[str, ...]) -> tuple[str, float, Formula]:
    """The parts of an ``--ask`` question, read and checked as :func:`parse_question` does (the web
    explorer's questions come in parts).

    >>> question("ugv2", "10.6", "B[ugv2] track(ugv2, 1)", ("uav1", "ugv2"))[:2]
    ('ugv2', 10.6)
    """
    from del_core.language.parsing import parse

    robot = robot.strip()
    if robot not in names:
        raise ConfigError(f"--ask: unknown robot {robot!r} (the team is {', '.join(names)})")
    return robot, _seconds("--ask", time_text), parse(formula_text)


def parse_truth_question(text: str) -> tuple[float, Formula]:
    """``"37: done(tau1)"`` -> ``(37.0, formula)``: a formula without modalities; errors are one line.

    >>> parse_truth_question("4.5: present(tau1) & ~done(tau1)")[0]
    4.5
    """
    from del_core.language.parsing import parse

    time_text, sep, formula_text = text.partition(":")
    if not sep:
        raise ConfigError(f"--truth: expected TIME: FORMULA, got {text!r}")
    time_s = _seconds("--truth", time_text)
    formula = parse(formula_text)
    if modal_depth(formula) > 0:
        raise ConfigError(f"--truth: the world's truth is asked of formulas without modalities, got {formula}")
    return time_s, formula


def check_questions(scenario: Scenario, questions: list[tuple[str, float, Formula]],
                    truths: list[tuple[float, Formula]]) -> None:
    """Fail before the mission runs on a question asked after the time limit, or of an atom or agent
    outside the team's vocabulary (a time after the mission's end is known only once it has run)."""
    from robotics_adapter.config import robot_names
    from robotics_adapter.epistemic.vocabulary import UnknownAtomError, Vocabulary

    vocabulary = Vocabulary(robot_names(scenario.team), n_particles=scenario.epistemic.particles)
    asked = [("--ask", t, f) for _, t, f in questions] + [("--truth", t, f) for t, f in truths]
    for option, time_s, formula in asked:
        if time_s > scenario.time_limit_s:
            raise ConfigError(f"{option}: time {time_s:g} s lies outside the mission (0 to its time limit, "
                              f"{scenario.time_limit_s:g} s)")
        try:
            vocabulary.components_of(formula)
        except (UnknownAtomError, UnknownAgentError) as exc:
            raise ConfigError(f"{option}: {exc}") from None


def why_not_completed(result: MissionResult) -> str:
    """Why a mission did not complete: the time limit, the tasks not done, the robots not at the base.

    Robots stopped by a fault (speed 0) are not expected home.
    """
    from robotics_adapter.results import COVERED

    undone = [t.name or "undiscovered" for t in result.tasks if t.completed_at_s is None]
    away = [r.name for r in result.robots
            if not r.at_base and not (r.faults and r.faults[-1].speed_factor <= 0)]
    reasons = [f"time limit {result.time_limit_s:g} s reached"]
    covered = max((c for _, c in result.coverage), default=0.0)
    if covered < COVERED:
        reasons.append(f"map {covered:.0%} covered (a mission covers {COVERED:.0%} unless tasks_known is set)")
    if undone:
        reasons.append(f"tasks not done: {', '.join(undone)}")
    if away:
        reasons.append(f"not at the base: {', '.join(away)}")
    return "; ".join(reasons)


def _pictures(args: argparse.Namespace, sim: Simulator, scenario: Scenario, at: float | None, out: TextIO) -> None:
    """Write ``--gif`` and ``--png`` of a mission that has run, with the particles of ``--robot``."""
    from robotics_adapter.config import robot_names
    from robotics_adapter.render import save_frame, write_animation

    names = robot_names(scenario.team)
    particles = any(f.overlay is not None and f.overlay.views for f in sim.frames)
    if args.robot is not None and not particles:
        raise ConfigError(f"--robot: method {args.method!r} keeps no particles to draw")
    robot = names.index(args.robot or names[0]) if particles else None
    if args.gif is not None:
        write_animation(args.gif, sim.world, sim.frames, scenario, robot=robot)
        print(f"wrote {args.gif} ({len(sim.frames)} frames)", file=out)
    if args.png is not None:
        if at is not None and at > sim.time_s + 1e-9:
            raise ConfigError(f"--at: time {at:g} s lies after the mission's end ({sim.time_s:g} s)")
        frame = sim.frames[-1] if at is None else next((f for f in sim.frames if f.time_s > at + 1e-9), sim.frames[-1])
        save_frame(args.png, sim.world, frame, scenario, robot=robot)
        print(f"wrote {args.png} (t = {frame.time_s:g} s)", file=out)


def run_command(args: argparse.Namespace) -> int:
    """Handler of ``epiplan sim run``."""
    from tqdm import tqdm

    from robotics_adapter.config import robot_names
    from robotics_adapter.methods import make_controller, method_scenario
    from robotics_adapter.simulator import Simulator

    scenario = _scenario(args)
    names = robot_names(scenario.team)
    questions = [parse_question(q, names) for q in args.ask]
    truths = [parse_truth_question(q) for q in args.truth]
    if args.gif is not None:
        from robotics_adapter.render import check_animation_path  # matplotlib only when drawing

        check_animation_path(args.gif)
        _check_output("--gif", args.gif)
    if args.robot is not None and args.robot not in names:
        raise ConfigError(f"--robot: unknown robot {args.robot!r} (the team is {', '.join(names)})")
    at = None if args.at is None else _seconds("--at", args.at)
    if at is not None and args.png is None:
        raise ConfigError("--at: gives the time of the --png picture; add --png OUT.png")
    if at is not None and at > scenario.time_limit_s:
        raise ConfigError(f"--at: time {at:g} s lies outside the mission (0 to its time limit, "
                          f"{scenario.time_limit_s:g} s)")
    if args.png is not None:
        if args.png.suffix.lower() not in (".png", ".svg"):
            raise ConfigError(f"--png: {args.png}: pictures are written as .png or .svg")
        _check_output("--png", args.png)
    if not 0 < args.frame_every < math.inf:
        raise ConfigError(f"--frame-every: must be a finite number > 0, got {args.frame_every!r}")
    if args.json is not None and str(args.json) != "-":
        _check_output("--json", args.json)
    scenario = method_scenario(args.method, scenario)
    check_questions(scenario, questions, truths)
    drawn = args.gif is not None or args.png is not None
    try:  # generating the world can still reject the scenario (e.g. no room for the obstacles)
        sim = Simulator(scenario, frame_every_s=args.frame_every if drawn else None,
                        frame_at_s=() if at is None else (at,))
    except ConfigError as exc:
        raise ConfigError(f"{args.scenario}: {exc}" if args.scenario else str(exc)) from None
    with tqdm(total=round(scenario.time_limit_s), unit="sim s", disable=True if args.no_progress else None,
              desc=f"{scenario.name} seed {scenario.seed}", file=sys.stderr, leave=False) as bar:
        result = sim.run(make_controller(args.method), progress=lambda t: bar.update(round(t) - bar.n))
    result = dataclasses.replace(result, method=args.method)
    answers = [result.ask(robot, time_s, formula) for robot, time_s, formula in questions]
    facts = [result.truth(time_s, formula) for time_s, formula in truths]
    done = sum(t.completed_at_s is not None for t in result.tasks)
    out = sys.stderr if args.json is not None and str(args.json) == "-" else sys.stdout
    print(f"scenario {scenario.name}, method {args.method}, seed {result.seed}, team {','.join(result.team)}: "
          f"{'completed' if result.completed else 'not completed'} in {result.mission_time_s:.1f} s simulated "
          f"({done}/{len(result.tasks)} tasks, coverage {result.coverage[-1][1]:.0%}, "
          f"{result.wall_time_s:.1f} s wall)", file=out)
    if not result.completed:
        print(f"not completed: {why_not_completed(result)}", file=out)
    if args.json is not None:
        text = result.to_json(reproducible=args.reproducible)
        if str(args.json) == "-":
            sys.stdout.write(text)
        else:
            from del_core.io.atomic import atomic_write_text

            atomic_write_text(args.json, text)
    if args.gif is not None or args.png is not None:
        _pictures(args, sim, scenario, at, out)
    if args.verbose:
        for event in result.events:
            print(f"  t={event.time_s:7.1f}  {event.action:12s} {','.join(event.robots):18s} {event.text}", file=out)
    for (robot, time_s, formula), answer in zip(questions, answers, strict=True):
        print(f"{robot}@{time_s:g}: {formula}: {'true' if answer else 'false'}", file=out)
    for (time_s, formula), fact in zip(truths, facts, strict=True):
        print(f"world@{time_s:g}: {formula}: {'true' if fact else 'false'}", file=out)
    return EXIT_OK if result.completed else EXIT_FALSE
