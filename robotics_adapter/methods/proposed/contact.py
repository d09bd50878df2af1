"""Contact: the whole team connected (announce everything, keep the snapshot), apart (the common
belief's epoch, losing sight of teammates), and meetings (announce what is known, pass on what was heard)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from del_core.language.syntax import Formula, Not
from robotics_adapter.allocation import Gossip, PerformTask
from robotics_adapter.controller import Group, KnownTask
from robotics_adapter.epistemic.atoms import Status, on_particle, status, track
from robotics_adapter.epistemic.atoms import done as done_
from robotics_adapter.epistemic.atoms import present as present_
from robotics_adapter.epistemic.common import CommonEpoch
from robotics_adapter.methods.proposed.mind import Mind
from robotics_adapter.methods.proposed.plans import (
    merge_promises,
)
from robotics_adapter.methods.proposed.search import search
from robotics_adapter.methods.proposed.steering import update_statuses
from robotics_adapter.methods.proposed.tasking import allocate, has_open_tasks, hear_done, hear_tasks, plan_legs
from robotics_adapter.methods.proposed.tracks import refresh_tracks

if TYPE_CHECKING:
    from robotics_adapter.methods.proposed.controller import EpistemicController

__all__ = ["step_connected", "announce_everything", "step_apart", "lose_contact", "has_news", "part", "meet",
           "shared_misses"]


def step_connected(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group, *,
                   slowed: bool = False) -> None:
    """A step of the whole team together: hear tasks and news, re-plan when the set of tasks, the team's
    contact or a member's speed (``slowed``: a fault everyone sees) changed, and announce everything."""
    views = [group[m.index] for m in minds]
    changed = slowed or any(m.epoch is not None or not m.group for m in minds)
    new_tasks = hear_tasks(ctrl, minds, views)
    done = hear_done(ctrl, minds, views)
    for m in minds:
        if m.epoch is not None:  # what the common epoch found unreachable, the whole team now knows
            m.dead |= m.epoch.dead
        m.epoch = None
        m.meeting_since = None
        m.fallback = False
    refresh_tracks(ctrl, time_s, minds, group)
    planned = {s.task for m in minds for s in m.plan if isinstance(s, PerformTask)}
    orphans = frozenset(t.name for t in minds[0].open_tasks() if t.name not in planned)  # e.g. given up
    orphaned = bool(orphans) and orphans != ctrl._orphans  # (once per set: some may be unstaffable)
    ctrl._orphans = orphans
    if new_tasks or done or changed or orphaned:
        if has_open_tasks(ctrl, minds[0]) and (new_tasks or changed or orphaned):
            allocate(ctrl, time_s, minds, group)
        update_statuses(ctrl, time_s, minds, group, log=False)
        announce_everything(ctrl, time_s, minds)
    else:
        before = [m.status for m in minds]
        update_statuses(ctrl, time_s, minds, group, log=False)
        if [m.status for m in minds] != before:
            announce_everything(ctrl, time_s, minds)
    positions = np.array([v.position for v in views])
    speeds = np.array([v.speed_mps * v.speed_factor for v in views])
    plans = [plan_legs(ctrl, m, group[m.index]) for m in minds]
    ctrl._snapshot = (time_s, positions, speeds, np.array(views[0].map.log_odds), plans)


def announce_everything(ctrl: EpistemicController, time_s: float, minds: list[Mind]) -> None:
    statuses = {m.name: m.status for m in minds}
    tracks = {m.name: (1 if m.status != Status.FAILED else None) for m in minds}
    for m in minds:
        m.track = m.on_track = tracks[m.name]
    present = sorted(minds[0].tasks)
    done = sorted(minds[0].done)
    ctrl.knowledge.reset(statuses, tracks, present, done)
    omega: list[Formula] = [status(n, s) for n, s in statuses.items()]
    omega += [present_(t) for t in present] + [done_(t) for t in done]
    ctrl._event(time_s, minds, "reset", " & ".join(map(str, omega)))


def step_apart(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group) -> None:
    for m in minds:
        if m.epoch is None:
            lose_contact(ctrl, time_s, m)
    epoch = minds[0].epoch
    assert epoch is not None
    epoch.advance_to(time_s)
    members = tuple(m.index for m in minds)
    views = [group[m.index] for m in minds]
    part(ctrl, time_s, minds, members)
    refresh_tracks(ctrl, time_s, minds, group)
    met = len(minds) > 1 and any(m.group != members for m in minds)
    news = met and has_news(ctrl, minds)
    if met:
        meet(ctrl, time_s, minds, group)
    new = hear_tasks(ctrl, minds, views)
    done = hear_done(ctrl, minds, views)
    lost_someone = False
    for m in minds:
        lost_someone |= search(ctrl, time_s, m, group)
    if (new or news or lost_someone) and has_open_tasks(ctrl, minds[0]):
        allocate(ctrl, time_s, minds, group)
    elif done:
        for m in minds:
            m.plan = [s for s in m.plan if not (isinstance(s, PerformTask) and s.task in m.done)]
    update_statuses(ctrl, time_s, minds, group)


def lose_contact(ctrl: EpistemicController, time_s: float, m: Mind) -> None:
    t0, positions, speeds, log_odds, plans = ctrl._snapshot
    epoch = ctrl._epochs.get(t0)
    if epoch is None:
        epoch = CommonEpoch.from_snapshot(ctrl.info, t0, positions, speeds, log_odds, plans)
        ctrl._epochs = {t0: epoch}
    m.epoch = epoch
    m.fallback = False
    m.meeting_since = None
    m.heard = {}
    m.met_track = {}
    ctrl.knowledge.lose_contact()
    ctrl._event(time_s, [m], "lose_contact", f"~K[{m.name}] track(j, b) for every teammate j")


def has_news(ctrl: EpistemicController, minds: list[Mind]) -> bool:
    """Whether a meeting brings the group something to re-plan for: a task or a finished task that
    some member has not heard of, or a member that another member was sent to gossip."""
    tasks = set().union(*(m.tasks for m in minds))
    done = set().union(*(m.done for m in minds))
    names = {m.name for m in minds}
    return any(set(m.tasks) != tasks or m.done != done for m in minds) or any(
        isinstance(s, Gossip) and s.robot in names for m in minds for s in m.plan)


def part(ctrl: EpistemicController, time_s: float, minds: list[Mind], members: tuple[int, ...]) -> None:
    """Teammates of the last local group that are out of reach now: the members who were with them
    lose sight of them, from the particle each steered by at the meeting (it may have changed since)."""
    watchers: dict[tuple[tuple[int, ...], tuple[tuple[str, int], ...]], list[Mind]] = {}
    for m in minds:
        gone = [j for j in m.group if j not in members and j != m.index and len(m.group) < m.n]
        first = {ctrl.info.names[j]: m.met_track.get(j) for j in gone}
        known = tuple(sorted((name, b) for name, b in first.items() if b is not None))
        if known:
            watchers.setdefault((m.group, known), []).append(m)
    for (_, known), who in watchers.items():
        gone_first = dict(known)
        ctrl.knowledge.part([w.name for w in who], gone_first)
        names = ",".join(w.name for w in who)
        ctrl._event(time_s, who, "lose_contact", " & ".join(f"~K[{names}] track({n}, {b})"
                                                             for n, b in known))


def meet(ctrl: EpistemicController, time_s: float, minds: list[Mind], group: Group) -> None:
    names = [m.name for m in minds]
    facts: list[Formula] = []
    for m in minds:
        facts.append(status(m.name, m.status))
        facts += on_particle(m.name, m.on_track, m.nb)
    tasks: dict[str, KnownTask] = {}
    done: set[str] = set()
    heard: dict[int, tuple[float, str]] = {}
    for m in minds:
        tasks.update(m.tasks)
        done |= m.done
        for j, (t, s) in m.heard.items():
            if j not in group and (j not in heard or t > heard[j][0]):
                heard[j] = (t, s)
    facts += [present_(t) for t in sorted(tasks)] + [done_(t) for t in sorted(done)]
    rumours: list[Formula] = [status(ctrl.info.names[j], s) for j, (_, s) in sorted(heard.items())]
    rumours += shared_misses(ctrl, minds, group)
    promises = merge_promises(minds)
    away: dict[int, tuple[float, np.ndarray]] = {}  # where absent teammates are working, relayed
    for m in minds:
        for j, (until, xy) in m.away.items():
            if j not in group and (j not in away or until > away[j][0]):
                away[j] = (until, xy)
    for m in minds:
        m.away.update(away)
        m.promises = {tau: dict(who) for tau, who in promises.items()}
        m.tasks.update(tasks)
        m.done |= done
        m.heard.update(heard)
        for other in minds:
            if other is not m:
                m.heard[other.index] = (time_s, other.status)
                m.met_track[other.index] = other.track
    ctrl.knowledge.meet(names, facts, rumours)
    ctrl._event(time_s, minds, "announce", " & ".join(map(str, facts + rumours)))


def shared_misses(ctrl: EpistemicController, minds: list[Mind], group: Group) -> list[Formula]:
    """What the members know of where absent teammates are not, shared: every particle before the
    furthest search index of any member (``~track(j, b)``; all of them for a teammate one lost)."""
    facts: list[Formula] = []
    for j in range(ctrl.minds[0].n):
        if j in group:
            continue
        indices = [m.search_index(j) for m in minds]
        furthest = max(ctrl.minds[0].nb + 1 if b is None else b for b in indices)
        if any(b != furthest for b in indices):
            facts += [Not(track(ctrl.info.names[j], b)) for b in range(1, furthest)]
    return facts
