"""The paper's proposed method: robots that reason with del_core while disconnected.

Each robot has a :class:`Mind`: its own epistemic state (a factored del_core model,
:class:`~robotics_adapter.epistemic.grounding.EpistemicState`), its search indices over its teammates'
particles, its plan, and the common-belief epoch it took part in. The controller hands a mind only the
views of its connected group, so nothing outside the group can leak into a decision.

One step for a connected group S:

* **Global link** (S is the whole team): the dispositions are announced to all (``reset``: every
  component rebuilt as common knowledge), search indices go back to 1, and the snapshot for the next
  epoch is kept. Exploration uses the merged map and true positions; with no frontier and no open task
  the robots go home.
* **Contact lost**: the epoch is built from the last global snapshot (:class:`CommonEpoch`) and every
  robot applies ``lose_contact`` (each teammate may now be on any of its particles).
* **Local meeting** (S changed): the members announce their statuses, tracks and tasks
  (``announce(S, Omega)``, relayed changes by group ``assign``), reset their search indices for the
  members, and re-run the allocator.
* **Perception**: a new task is ``perceive(i, present(tau))`` and triggers an allocation; a teammate
  not found at its particle (within ``comms.range_m - perception_margin_m`` of it, no link) is
  ``perceive(i, ~track(j, b))`` and the search moves to particle b + 1; after the last, j is lost.
* **Faults**: a robot whose speed factor drops to f tracks its most likely particle it can follow,
  ``min{b : f_b <= f}`` (``assign(i, track(i, b))``); at zero speed it is ``failed``.
* **Allocation**: the group's lowest-index member runs :func:`~robotics_adapter.allocation.allocate_auto` on
  what it believes: members at their positions, disconnected teammates as their remaining particles, in
  order, travel times from shortest paths on its own map. Every member follows the announced plan
  (gossip: intercept the sought robot's particles in order; task: go there and stay until done).
* **Otherwise** a disconnected robot tracks its empathy particle, which follows the common belief.
* **Meeting**: once the common map has no frontier, a robot drives straight to the meeting place (a
  slowed one goes home), waits for the teammates it expects there, and when none is left to come its
  group covers what nobody is believed to have seen and goes home; a robot alone goes home.

Decisions read the epistemic state by formulas (``K[i] ~track(j, b)``, ``B[i] track(j, b)``); the
search index is the least b that i does not know to be wrong.
"""

from robotics_adapter.methods.proposed.controller import EpistemicController
from robotics_adapter.methods.proposed.mind import Mind

__all__ = ["EpistemicController", "Mind"]
