"""The paper's proposed method: robots that reason with del_core while disconnected.

Each robot has a :class:`Mind`: its view of the mission's team model
(:class:`~robotics_adapter.epistemic.readings.MissionKnowledge`: one pointed del_core model of the team,
changed once by every event, so that what a robot knows is true), its search over its teammates'
particles, its plan, and the common-belief epoch it took part in. The controller hands a mind only the
views of its connected group, and a mind reads only its own robot's view of the team model.

One step for a connected group S:

* **Global link** (S is the whole team): the dispositions are announced to all (``reset``: every
  component rebuilt as its actual world, commonly known), and the snapshot for the next epoch is kept.
  Exploration uses the merged map and true positions; with no frontier and no open task the robots go
  home.
* **Contact lost**: the epoch is built from the last global snapshot (:class:`CommonEpoch`) and every
  robot loses sight of every other's track (``lose_sight``: each may now be on any of its particles);
  members leaving a local group lose sight of each other from the particle each announced.
* **Local meeting** (S changed): the members announce what they know (their statuses, tracks, the tasks
  found and done) and pass on, as belief, what they heard of absent teammates, and re-run the allocator.
* **Perception**: a new task is ``perceive(i, present(tau))`` and triggers an allocation; a teammate
  not found at its particle (within ``comms.range_m - perception_margin_m`` of it, no link) is
  ``perceive(i, ~track(j, b))`` and the search moves to particle b + 1; after the last, j is lost.
* **Faults**: a robot whose speed factor drops to f steers by its most likely particle it can follow,
  ``min{b : f_b <= f}``; at zero speed it is ``failed``. ``track(i, b)`` is true while it explores by
  particle b within the perception margin of it, and its group sees each change (``assign``).
* **Allocation**: the group's lowest-index member runs the scenario's allocator (by default
  :func:`~robotics_adapter.allocation.allocate_auto`; ``paper-ga``: the paper's plain GA) on what it
  believes: members at their positions, disconnected teammates as their remaining particles, in
  order, travel times from shortest paths on its own map. Every member follows the announced plan
  (gossip: intercept the sought robot's particles in order; task: go there and stay until done).
* **Otherwise** a disconnected robot tracks its empathy particle, which follows the common belief.
* **Meeting**: once the common map has no frontier, a robot drives straight to the meeting place (a
  slowed one goes home), waits for the teammates it expects there, and when none is left to come its
  group covers what nobody is believed to have seen and goes home; a robot alone goes home.

Decisions read beliefs by formulas (``B[i] ~track(j, b)``, ``B[i] status(j, returning)``); the search
index is the least b that i does not believe to be wrong. Beliefs are the same in both readings of ``K``.
"""

from robotics_adapter.methods.proposed.controller import EpistemicController
from robotics_adapter.methods.proposed.mind import Mind

__all__ = ["EpistemicController", "Mind"]
