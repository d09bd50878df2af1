"""The robots' atoms, built as formula nodes, and what each one means in the world.

* ``track(j, b)``: robot ``j`` is steering by its belief particle ``b`` of the current epoch *and is
  within* ``perception_margin_m`` *of it* (while the whole team is connected the particles are the
  robots themselves, so a robot that has not failed is on its track). This is the meaning perception
  needs: a robot within ``comms.range_m - perception_margin_m`` of particle ``b`` that hears nothing
  from ``j`` knows ``~track(j, b)``, because ``j`` would be in range if it were there.
* ``status(j, s)``: ``j``'s own status (one of :data:`STATUSES`).
* ``present(tauK)``: the team has discovered its K-th task (tasks are named in the order the team first
  saw them, so before that the name refers to nothing).
* ``done(tauK)``: that task is completed.

>>> str(track("ugv2", 2) & ~status("uav1", "failed")), str(done("tau1"))
('track(ugv2, 2) & ~status(uav1, failed)', 'done(tau1)')
"""

from __future__ import annotations

from enum import StrEnum

from del_core.language.syntax import Atom, Formula, Not

__all__ = ["Status", "STATUSES", "track", "status", "present", "done", "on_particle"]


class Status(StrEnum):
    """What a robot is doing: exploring (by its particle when apart), gossiping (looking for a teammate
    to tell it a plan), tasking, meeting (at the common meeting place), returning home, failed."""

    EXPLORING = "exploring"
    GOSSIPING = "gossiping"
    TASKING = "tasking"
    MEETING = "meeting"
    RETURNING = "returning"
    FAILED = "failed"


STATUSES: tuple[str, ...] = tuple(s.value for s in Status)


def track(robot: str, particle: int) -> Atom:
    """``track(robot, particle)``: the robot is on its belief particle (1 = most likely)."""
    return Atom("track", (robot, particle))


def status(robot: str, value: str) -> Atom:
    """``status(robot, value)``, value one of :data:`STATUSES`."""
    return Atom("status", (robot, str(value)))


def on_particle(robot: str, particle: int | None, particles: int) -> list[Formula]:
    """The literals saying that ``robot`` is on ``particle`` (``None``: on none of its ``particles``).

    >>> [str(f) for f in on_particle("ugv1", None, 2)]
    ['~track(ugv1, 1)', '~track(ugv1, 2)']
    """
    if particle is not None:
        return [track(robot, particle)]
    return [Not(track(robot, b)) for b in range(1, particles + 1)]


def present(task: str) -> Atom:
    """``present(tauK)``: the team's K-th task has been discovered."""
    return Atom("present", (task,))


def done(task: str) -> Atom:
    """``done(tauK)``: the team's K-th task is completed."""
    return Atom("done", (task,))
