"""Plans in words and as steps: the allocator's plan turned into each robot's steps, promises
merged at meetings, and the texts of the event list."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from del_core.language.syntax import Formula, Not
from robotics_adapter.allocation import Allocation, Gossip, PerformTask
from robotics_adapter.controller import Command

if TYPE_CHECKING:
    from robotics_adapter.methods.proposed.mind import Mind

__all__ = ["goal_command", "merge_promises", "without_idle_gossip", "plan_text", "assignment_text"]


def goal_command(xy: np.ndarray) -> Command:
    return Command(goal=(float(xy[0]), float(xy[1])))


def merge_promises(minds: list[Mind]) -> dict[str, dict[str, tuple[float, bool]]]:
    """The members' knowledge of who was told what: per task and robot, the latest word."""
    merged: dict[str, dict[str, tuple[float, bool]]] = {}
    for m in minds:
        for tau, words in m.promises.items():
            into = merged.setdefault(tau, {})
            for robot, word in words.items():
                if robot not in into or word[0] > into[robot][0]:
                    into[robot] = word
    return merged


def without_idle_gossip(steps: Mapping[str, tuple[Any, ...]]) -> dict[str, tuple[Any, ...]]:
    """Drop gossip steps to robots that get no task in the plan (nothing to tell them)."""
    busy = {robot for robot, items in steps.items() if any(isinstance(x, PerformTask) for x in items)}
    return {robot: tuple(x for x in items if not (isinstance(x, Gossip) and x.robot not in busy))
            for robot, items in steps.items()}


def plan_text(plan: Allocation, first: Mapping[str, int], steps: Mapping[str, tuple[Any, ...]]) -> str:
    """The plan in words, particles numbered as in formulas (1 = most likely):
    ``uav1: gossip ugv2 (particles 1-2), task tau1; ugv2: task tau1``."""
    parts = []
    for p in plan.plans:
        words = []
        for s in steps.get(p.robot, ()):
            if isinstance(s, Gossip):
                b = first.get(s.robot, 1)
                last = b + s.particle
                span = f"particle {b}" if last == b else f"particles {b}-{last}"
                words.append(f"gossip {s.robot} ({span})")
            else:
                words.append(str(s))
        parts.append(f"{p.robot}: {', '.join(words) or 'explore'}")
    return "; ".join(parts)


def assignment_text(facts: Sequence[Formula]) -> str:
    """Literals as the event text of an assignment: ``status(uav1, gossiping) := true, ...``."""
    return ", ".join(f"{f.operand} := false" if isinstance(f, Not) else f"{f} := true" for f in facts)
