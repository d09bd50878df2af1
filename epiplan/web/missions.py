"""Missions for the web explorer: run in worker threads, watched by polling, asked after the run.

A mission is an example scenario (by name), a method and a seed, run as ``epiplan sim run`` runs it
(:func:`robotics_adapter.methods.method_scenario`, a :class:`~robotics_adapter.simulator.Simulator`
recording frames, :func:`~robotics_adapter.methods.make_controller`). A run longer than the time
limit (wall clock) is stopped from its progress callback. Questions are read and checked by the
command line's own :func:`epiplan.sim.question` and :func:`epiplan.sim.check_questions` and answered
by :meth:`~robotics_adapter.results.MissionResult.ask`, as ``--ask`` is.
"""

from __future__ import annotations

import dataclasses
import itertools
import logging
import threading
import time
from collections import OrderedDict
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Literal

from del_core.errors import ConfigError, EpiplanError
from epiplan.web.examples import Catalogue

if TYPE_CHECKING:
    from robotics_adapter.config import Scenario
    from robotics_adapter.results import MissionResult
    from robotics_adapter.simulator import Frame, Simulator

__all__ = ["Job", "Missions", "FRAME_EVERY_S", "methods"]

log = logging.getLogger(__name__)

FRAME_EVERY_S = 0.2
"""Simulated seconds between the recorded frames the time slider shows."""

Status = Literal["queued", "running", "done", "failed"]


def methods() -> list[str]:
    """The names of the team strategies (``epiplan sim run --method``)."""
    from robotics_adapter.methods import METHODS

    return sorted(METHODS)


class _TimeUp(Exception):
    """Raised from a mission's progress callback when it has run longer than the time limit."""


@dataclass
class Job:
    """One mission: what was asked, its status and progress, and when done its result and pictures' data."""

    id: str
    mission: str
    method: str
    seed: int
    status: Status = "queued"
    progress: float = 0.0  # share of the scenario's time limit simulated so far
    error: str = ""
    scenario: Scenario | None = field(default=None, repr=False)
    result: MissionResult | None = field(default=None, repr=False)
    frames: dict[str, Any] | None = field(default=None, repr=False)

    def status_dict(self) -> dict[str, Any]:
        """``{"id", "mission", "method", "seed", "status", "progress"}``, ``"error"`` when failed and
        ``"results"`` (the results JSON of ``sim run --json``) when done."""
        out: dict[str, Any] = {"id": self.id, "mission": self.mission, "method": self.method, "seed": self.seed,
                               "status": self.status, "progress": round(self.progress, 3)}
        if self.error:
            out["error"] = self.error
        if self.result is not None:
            out["results"] = self.result.to_dict()
        return out


def _colour(rgba: tuple[float, float, float, float]) -> str:
    return "#" + "".join(f"{round(255 * c):02x}" for c in rgba[:3])


def _frames_data(sim: Simulator, scenario: Scenario) -> dict[str, Any]:
    """The world and every recorded frame as plain data for the page's map."""
    from robotics_adapter.config import robot_names
    from robotics_adapter.render import robot_colors

    world = sim.world
    width, height = world.grid.size_m
    team = scenario.team

    def frame(f: Frame) -> dict[str, Any]:
        overlay = f.overlay
        return {
            "t": round(f.time_s, 3),
            "positions": [[round(float(x), 2), round(float(y), 2)] for x, y in f.positions],
            "links": [list(link) for link in f.links],
            "discovered": list(f.discovered),
            "completed": list(f.completed),
            "speed": [round(s, 2) for s in f.speed_factors],
            "particles": None if overlay is None or overlay.particles is None
            else [[[round(float(x), 2), round(float(y), 2)] for x, y in robot] for robot in overlay.particles],
            "meeting": None if overlay is None or overlay.meeting is None
            else [round(float(v), 2) for v in overlay.meeting],
            "statuses": [] if overlay is None else list(overlay.statuses),
            "beliefs": [] if overlay is None else list(overlay.beliefs),
        }

    return {
        "width": width, "height": height,
        "obstacles": [[[round(float(x), 2), round(float(y), 2)] for x, y in poly] for poly in world.obstacles],
        "base": [round(float(v), 2) for v in world.base_xy], "base_radius": world.base_radius_m,
        "tasks": [[round(float(v), 2) for v in task.position] for task in world.tasks],
        "task_radius": scenario.tasks.radius_m,
        "robots": [{"name": name, "type": kind, "colour": _colour(colour),
                    "aerial": "aerial" in scenario.robot_types[kind].capabilities}
                   for name, kind, colour in zip(robot_names(team), team, robot_colors(len(team)), strict=True)],
        "frames": [frame(f) for f in sim.frames],
    }


class Missions:
    """The missions of one server: at most ``workers`` run at once, ``queue`` more wait, the last
    ``keep`` finished ones stay to be asked. Every method is safe to call from any thread."""

    def __init__(self, catalogue: Catalogue, *, time_limit_s: float = 120.0, workers: int = 1,
                 queue: int = 8, keep: int = 16) -> None:
        self.catalogue = catalogue
        self.time_limit_s = time_limit_s
        self._queue = queue
        self._keep = keep
        self._jobs: OrderedDict[str, Job] = OrderedDict()
        self._lock = threading.Lock()
        self._ids = itertools.count(1)
        self._pool = ThreadPoolExecutor(max_workers=workers, thread_name_prefix="epiplan-mission")

    def submit(self, mission: str, method: str, seed: int | None) -> Job:
        """Check the request, queue the mission and return its job (bad input: :class:`ConfigError`)."""
        from robotics_adapter.config import load_scenario
        from robotics_adapter.methods import method_scenario

        path = self.catalogue.mission(mission)
        if method not in methods():
            raise ConfigError(f"--method: invalid choice: {method!r} (choose from {', '.join(methods())})")
        scenario = load_scenario(path)
        if seed is not None:
            if seed < 0:
                raise ConfigError("--seed: must be >= 0")
            scenario = scenario.with_seed(seed)
        scenario = method_scenario(method, scenario)
        with self._lock:
            waiting = sum(job.status in ("queued", "running") for job in self._jobs.values())
            if waiting >= self._queue:
                raise ConfigError(f"{waiting} missions are waiting or running: try again when one is done")
            job = Job(str(next(self._ids)), mission, method, scenario.seed, scenario=scenario)
            self._jobs[job.id] = job
            self._forget_old()
        self._pool.submit(self._run, job)
        return job

    def _forget_old(self) -> None:
        finished = [k for k, j in self._jobs.items() if j.status in ("done", "failed")]
        for key in finished[:max(len(finished) - self._keep, 0)]:
            del self._jobs[key]

    def get(self, job_id: str) -> Job | None:
        """The job with this id, if the server still has it."""
        with self._lock:
            return self._jobs.get(job_id)

    def _run(self, job: Job) -> None:
        from robotics_adapter.methods import make_controller
        from robotics_adapter.simulator import Simulator

        scenario = job.scenario
        assert scenario is not None
        job.status = "running"
        started = time.perf_counter()

        def progress(t: float) -> None:
            job.progress = min(t / scenario.time_limit_s, 1.0)
            if time.perf_counter() - started > self.time_limit_s:
                raise _TimeUp

        try:
            sim = Simulator(scenario, frame_every_s=FRAME_EVERY_S)
            result = sim.run(make_controller(job.method), progress=progress)
            job.result = dataclasses.replace(result, method=job.method)
            job.frames = _frames_data(sim, scenario)
            job.progress = 1.0
            job.status = "done"
        except _TimeUp:
            job.error = f"the mission ran longer than the server's time limit of {self.time_limit_s:g} s"
            job.status = "failed"
        except EpiplanError as exc:
            job.error = str(exc)
            job.status = "failed"
        except Exception:  # a bug: logged here, one line for the page
            log.exception("mission %s failed", job.id)
            job.error = "internal error while running the mission (see the server's log)"
            job.status = "failed"

    def ask(self, job: Job, robot: str, time_text: str, formula_text: str) -> bool:
        """Whether ``formula_text`` holds in ``robot``'s state at ``time_text`` s, as ``--ask`` answers."""
        from epiplan.sim import check_questions, question
        from robotics_adapter.config import robot_names

        if job.result is None or job.scenario is None:
            raise ConfigError(f"mission {job.id} is {job.status}: ask it when it is done")
        asked = question(robot, time_text, formula_text, robot_names(job.scenario.team))
        check_questions(job.scenario, [asked], [])
        return job.result.ask(*asked)

    def shutdown(self) -> None:
        """Stop taking missions and let the running ones finish."""
        self._pool.shutdown(wait=False, cancel_futures=True)
