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

from del_core.syntax import Atom

__all__ = ["STATUSES", "track", "status", "present", "done"]

STATUSES: tuple[str, ...] = ("exploring", "gossiping", "tasking", "meeting", "returning", "failed")


def track(robot: str, particle: int) -> Atom:
    """``track(robot, particle)``: the robot is on its belief particle (1 = most likely)."""
    return Atom("track", (robot, particle))


def status(robot: str, value: str) -> Atom:
    """``status(robot, value)``, value one of :data:`STATUSES`."""
    return Atom("status", (robot, value))


def present(task: str) -> Atom:
    """``present(tauK)``: the team's K-th task has been discovered."""
    return Atom("present", (task,))


def done(task: str) -> Atom:
    """``done(tauK)``: the team's K-th task is completed."""
    return Atom("done", (task,))
