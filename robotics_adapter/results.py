"""The results record of a mission and its JSON form.

The JSON is canonical (sorted keys, floats rounded to milliseconds or 4 digits), so the same seed
gives the same bytes; ``wall_time_s`` is the only measured quantity and is written as ``null`` when
``reproducible=True``.

>>> r = MissionResult(seed=1, scenario="s", controller="c", team=("uav",), completed=False,
...                   mission_time_s=2.0, time_limit_s=2.0, dt_s=0.5, steps=4, tasks=(), robots=(),
...                   coverage=((1.0, 0.25),), wall_time_s=0.1)
>>> r.to_json(reproducible=True).splitlines()[-1]
'}'
>>> '"wall_time_s": null' in r.to_json(reproducible=True)
True
"""

from __future__ import annotations

import dataclasses
import html
import json
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from del_core.errors import ConfigError
from del_core.language.parsing import as_formula
from robotics_adapter.allocation.choice import Solver
from robotics_adapter.bounds import WorkBounds
from robotics_adapter.controller import BeliefTimeline, Event
from robotics_adapter.epistemic.readings import History
from robotics_adapter.epistemic.truth import TruthRecord, truth_at

__all__ = ["TaskRecord", "RobotRecord", "FaultRecord", "FaultPlan", "MissionResult"]

COVERED = 0.95
"""The share of the true free cells known at which a mission's map counts as covered."""


@dataclass(frozen=True, slots=True)
class TaskRecord:
    """One task: identity, needs, and when it was discovered (by whom) and completed (None if not)."""

    id: int
    position: tuple[float, float]
    requires: Mapping[str, int]
    duration_s: float
    discovered_at_s: float | None
    discovered_by: int | None
    completed_at_s: float | None
    name: str = ""  # tau1, tau2, ... in the order the team discovered the tasks ("" if never)


@dataclass(frozen=True, slots=True)
class FaultRecord:
    """A fault that happened: when, and the speed factor it left."""

    time_s: float
    speed_factor: float


@dataclass(frozen=True, slots=True)
class FaultPlan:
    """A planned fault (drawn or scripted): robot name, time and speed factor, also if after the end."""

    robot: str
    time_s: float
    factor: float


@dataclass(frozen=True, slots=True)
class RobotRecord:
    """One robot: type, distance travelled, faults, whether it ended at the base, and its agent name."""

    id: int
    type: str
    distance_m: float
    faults: tuple[FaultRecord, ...]
    at_base: bool
    name: str = ""


@dataclass(frozen=True, slots=True)
class MissionResult:
    """A whole mission; ``completed`` means every task done and every robot that can move back at the base."""

    seed: int
    scenario: str
    controller: str
    team: tuple[str, ...]
    completed: bool
    mission_time_s: float
    time_limit_s: float
    dt_s: float
    steps: int
    tasks: tuple[TaskRecord, ...]
    robots: tuple[RobotRecord, ...]
    coverage: tuple[tuple[float, float], ...]
    wall_time_s: float
    method: str = ""
    connected_fraction: float = 1.0  # share of steps on which the communication graph was connected
    fault_plan: tuple[FaultPlan, ...] = ()
    events: tuple[Event, ...] = ()
    bounds: WorkBounds | None = None
    """The floors of the work time (:mod:`robotics_adapter.bounds`): the true free area over the team's
    swath rate, the fastest robot's reach of the covered share, the tasks' nearest capable runs."""
    plans_by_solver: Mapping[Solver, int] = field(default_factory=dict)  # plans made by each allocation solver
    beliefs: BeliefTimeline | None = field(default=None, compare=False, repr=False)
    truth_record: TruthRecord | None = field(default=None, compare=False, repr=False)

    def ask(self, robot: str, time_s: float, formula: Any) -> bool:
        """Whether ``formula`` holds in ``robot``'s epistemic state after every event with time <= ``time_s``.

        Errors (one line each): a formula that does not parse (:class:`~del_core.errors.FormulaSyntaxError`),
        an unknown robot, a time outside the mission, an atom the robots do not use, or a method that keeps
        no epistemic states (:class:`~del_core.errors.ConfigError` / ``UnknownAtomError``).
        """
        parsed = as_formula(formula)
        names = [r.name for r in self.robots]
        if robot not in names:
            raise ConfigError(f"unknown robot {robot!r} (the team is {', '.join(names)})")
        if not 0.0 <= float(time_s) <= self.mission_time_s + 1e-9:
            raise ConfigError(f"time {time_s:g} s lies outside the mission (0 to {self.mission_time_s:g} s)")
        if self.beliefs is None:
            raise ConfigError(f"method {self.method or self.controller!r} keeps no epistemic states to ask")
        return self.beliefs.holds(robot, float(time_s), parsed)

    def in_reading(self, knowledge: str) -> MissionResult:
        """The same mission with its robots' states asked in another reading of ``K`` (``"sound"`` or
        ``"paper"``): the robots act on beliefs, which the readings share, so the mission is the same.

        >>> import dataclasses
        >>> from robotics_adapter import load_scenario, run_mission
        >>> scenario = dataclasses.replace(load_scenario("examples/missions/one_task.toml"), time_limit_s=7.0)
        >>> sound = run_mission(scenario, "proposed")
        >>> question = "K[uav1] track(ugv2, 1)"
        >>> sound.ask("uav1", 6.0, question), sound.in_reading("paper").ask("uav1", 6.0, question)
        (False, True)
        """
        if not isinstance(self.beliefs, History):
            raise ConfigError(f"method {self.method or self.controller!r} keeps no epistemic states to ask")
        return dataclasses.replace(self, beliefs=self.beliefs.in_reading(knowledge))

    def truth(self, time_s: float, formula: Any) -> bool:
        """Whether a formula without modalities is true in the world at ``time_s``: the robots' statuses
        and tracks as their controller had them, ``present``/``done`` from the tasks' discovery and
        completion times (the meanings are in :mod:`robotics_adapter.epistemic.atoms`).

        Errors as for :meth:`ask`, and a formula with a modality is a :class:`~del_core.errors.ConfigError`.
        """
        parsed = as_formula(formula)
        if not 0.0 <= float(time_s) <= self.mission_time_s + 1e-9:
            raise ConfigError(f"time {time_s:g} s lies outside the mission (0 to {self.mission_time_s:g} s)")
        if self.truth_record is None:
            raise ConfigError(f"method {self.method or self.controller!r} keeps no record of statuses and tracks")
        tasks = {t.name: (t.discovered_at_s, t.completed_at_s) for t in self.tasks if t.name}
        return truth_at(self.truth_record, tasks, float(time_s), parsed)

    def _repr_html_(self) -> str:
        """For Jupyter: the summary ``epiplan sim run`` prints, as a table, then the event list."""
        done = sum(t.completed_at_s is not None for t in self.tasks)
        rows = [("mission", f"{self.scenario}, method {self.method or self.controller}, seed {self.seed}"),
                ("team", ", ".join(r.name or r.type for r in self.robots)),
                ("completed", f"{'yes' if self.completed else 'no'}, in {self.mission_time_s:.1f} s simulated"),
                ("tasks done", f"{done} of {len(self.tasks)}"),
                ("coverage", f"{self.coverage[-1][1]:.0%}" if self.coverage else "-"),
                ("events", str(len(self.events)))]
        head = "".join(f"<tr><th style='text-align:left'>{k}</th><td style='text-align:left'>{html.escape(v)}</td>"
                       "</tr>" for k, v in rows)
        events = "".join(f"<tr><td>{e.time_s:.1f}</td><td>{html.escape(e.action)}</td>"
                         f"<td>{html.escape(', '.join(e.robots))}</td><td style='text-align:left'>"
                         f"{html.escape(e.text)}</td></tr>" for e in self.events)
        table = f"<table>{head}</table>"
        if events:
            table += ("<details><summary>events</summary><table><tr><th>t (s)</th><th>action</th><th>robots</th>"
                      f"<th>what</th></tr>{events}</table></details>")
        return table

    @property
    def tasks_done_s(self) -> float | None:
        """When the last task was done (0 with no tasks; None if one never was)."""
        ends = [t.completed_at_s for t in self.tasks]
        return None if None in ends else max((e for e in ends if e is not None), default=0.0)

    def covered_s(self, threshold: float = COVERED) -> float | None:
        """When the team first knew ``threshold`` of the true free cells (None if it never did)."""
        return next((t for t, c in self.coverage if c >= threshold - 1e-9), None)

    @property
    def work_time_s(self) -> float | None:
        """When the work was done: every task done and the map covered (:data:`COVERED`); None if not.

        The paper's Table I compares this "coverage time": its missions end as "all robots route to base".
        """
        done, covered = self.tasks_done_s, self.covered_s()
        return None if done is None or covered is None else max(done, covered)

    def to_dict(self, reproducible: bool = False) -> dict[str, Any]:
        """Plain data for JSON (times in s rounded to ms, distances to mm, coverage to 4 digits)."""
        return {
            "seed": self.seed,
            "scenario": self.scenario,
            "controller": self.controller,
            "method": self.method or self.controller,
            "fault_plan": [{"robot": f.robot, "time_s": _ms(f.time_s), "factor": f.factor} for f in self.fault_plan],
            "events": [e.to_dict() for e in self.events],
            "team": list(self.team),
            "completed": self.completed,
            "mission_time_s": _ms(self.mission_time_s),
            "time_limit_s": _ms(self.time_limit_s),
            "dt_s": _ms(self.dt_s),
            "steps": self.steps,
            "connected_fraction": round(self.connected_fraction, 4),
            "tasks": [
                {
                    "id": t.id,
                    "name": t.name,
                    "position": [_ms(t.position[0]), _ms(t.position[1])],
                    "requires": dict(sorted(t.requires.items())),
                    "duration_s": _ms(t.duration_s),
                    "discovered_at_s": _ms(t.discovered_at_s),
                    "discovered_by": t.discovered_by,
                    "completed_at_s": _ms(t.completed_at_s),
                }
                for t in self.tasks
            ],
            "robots": [
                {
                    "id": r.id,
                    "name": r.name,
                    "type": r.type,
                    "distance_m": _ms(r.distance_m),
                    "faults": [{"time_s": _ms(f.time_s), "speed_factor": f.speed_factor} for f in r.faults],
                    "at_base": r.at_base,
                }
                for r in self.robots
            ],
            "coverage": [[_ms(t), round(c, 4)] for t, c in self.coverage],
            "times": {"tasks_done_s": _ms(self.tasks_done_s), "covered_s": _ms(self.covered_s()),
                      "covered_threshold": COVERED, "work_s": _ms(self.work_time_s),
                      "home_s": _ms(self.mission_time_s) if self.completed else None,
                      **_bounds(self.bounds)},
            "wall_time_s": None if reproducible else round(self.wall_time_s, 3),
            "plans_by_solver": {s.value: n for s, n in sorted(self.plans_by_solver.items(), key=lambda x: x[0].value)},
        }

    def to_json(self, reproducible: bool = False) -> str:
        """Indented JSON with sorted keys; byte-identical for the same seed when ``reproducible``."""
        return json.dumps(self.to_dict(reproducible), indent=2, sort_keys=True) + "\n"


def _ms(value: float | None) -> float | None:
    return None if value is None else round(float(value), 3)


def _bounds(bounds: WorkBounds | None) -> dict[str, float | None]:
    """The record's floors: ``coverage_bound_s`` (the area's), ``reach_bound_s``, ``tasks_bound_s`` and
    their maximum ``work_bound_s``."""
    if bounds is None:
        return {"coverage_bound_s": None, "reach_bound_s": None, "tasks_bound_s": None, "work_bound_s": None}
    return {"coverage_bound_s": _ms(bounds.area_s), "reach_bound_s": _ms(bounds.reach_s),
            "tasks_bound_s": _ms(bounds.tasks_s), "work_bound_s": _ms(bounds.work_s)}
