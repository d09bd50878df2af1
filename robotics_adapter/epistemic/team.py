"""The sound reading: the team's epistemic situation as one pointed plausibility model.

A :class:`TeamModel` holds one small del_core model per component (a robot's ``track``/``status``, a
task's ``present``/``done``), each with its **actual world** designated. Every event of the mission is
applied once, as an S5 action model whose designated event is what really happened: a robot's own
observation (``perceive``), a group's announcement of what its members know, a rumour the group passes
on (a private radical upgrade: belief, not knowledge), a change the group sees (``assign``), and the
loss of sight when robots part (:func:`del_core.explicit.actions.lose_sight`). Whoever does not witness an event
cannot tell it from nothing happening, and finds nothing happening most plausible (Baltag and Smets'
action-priority update), so beliefs stay the paper's while knowledge stays S5.

Robot ``i``'s state is its view: every component with ``i``'s cell of the actual world designated.
Hence knowledge is true (the actual world is in every cell), ``K[i] K[k] phi`` implies that ``k``'s own
view has ``K[k] phi`` (S5 cells are equal along the relation), and no two robots know contradicting
literals. The model is only as true as the events: each event's precondition must hold at the actual
world, which :class:`TeamModel` checks (:class:`GroundingError` on an untruthful event).

>>> team = TeamModel(["uav1", "ugv1", "ugv2"])
>>> team.lose_contact()
>>> team.holds("uav1", "B[uav1] track(ugv2, 1) & ~K[uav1] track(ugv2, 1)")
True
>>> team.holds("ugv2", "K[ugv2] track(ugv2, 1) & K[ugv2] ~K[uav1] track(ugv2, 1)")
True
>>> team.assign(["ugv2"], ["~track(ugv2, 1)"])       # ugv2 falls behind its particle
>>> team.perceive("uav1", "~track(ugv2, 1)")        # and uav1 does not find it there
>>> team.holds("uav1", "K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & B[uav1] B[ugv1] track(ugv2, 1)")
True
>>> team.holds("ugv2", "B[ugv2] B[uav1] track(ugv2, 1) & ~K[ugv2] B[uav1] track(ugv2, 1)")
True
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from types import MappingProxyType

import numpy as np

from del_core.explicit.actions import (
    ActionModel,
    lose_sight,
    private_announcement,
    private_assignment,
    private_upgrade,
)
from del_core.explicit.factored import product_model
from del_core.explicit.models import KripkeModel
from del_core.explicit.pointed import actual_world, agent_view, first_order_form
from del_core.explicit.relations import BlockRelation
from del_core.explicit.update import product_update
from del_core.language.parsing import as_formula
from del_core.language.syntax import BOTTOM, TOP, Atom, Formula, Not, conjunction
from robotics_adapter.epistemic.atoms import STATUSES, done, present
from robotics_adapter.epistemic.vocabulary import Fact, GroundingError, UnknownAtomError, Vocabulary, is_task

__all__ = ["TeamModel", "TeamSnapshot", "Answers", "prior", "FLATTEN_ABOVE"]

FLATTEN_ABOVE = 24
"""A component that an update leaves with more worlds than this is replaced by its first-order form
(:func:`del_core.explicit.pointed.first_order_form`). Below, components are exact: every formula, at any depth,
answers as on the model the events define. (A bisimulation contraction first would keep them exact
longer, but costs more than the whole rest of an 8-robot mission's epistemic work.)"""

class Answers:
    """What a mission's snapshots share: each robot's view of each component, products of views, and
    answers, all keyed by the (immutable) component models they were computed from."""

    LIMIT = 2_048  # per table: a step asks about a hundred views and answers; more would hold dead models

    def __init__(self) -> None:
        self.views: dict[tuple[int, str], tuple[KripkeModel, KripkeModel]] = {}
        self.products: dict[tuple[object, ...], tuple[tuple[KripkeModel, ...], KripkeModel]] = {}
        self.answers: dict[tuple[str | None, Formula], tuple[tuple[KripkeModel, ...], bool]] = {}
        self.priors: dict[str, KripkeModel] = {}

    def trim(self) -> None:
        for table in (self.views, self.products, self.answers):
            if len(table) > self.LIMIT:
                table.clear()


class TeamSnapshot:
    """The team model at one moment (immutable components): asks a robot's view."""

    def __init__(self, vocabulary: Vocabulary, components: Mapping[str, KripkeModel], shared: Answers) -> None:
        self._vocabulary = vocabulary
        self._components = dict(components)
        self._shared = shared
        # answers of this snapshot by (robot, id of the formula object): a controller asks the same
        # interned formulas every step, and a snapshot never changes (the formula is kept, so ids stay valid)
        self._asked: dict[tuple[str | None, int], tuple[Formula, bool]] = {}

    @property
    def vocabulary(self) -> Vocabulary:
        """The team's vocabulary: its robots, particles and atoms."""
        return self._vocabulary

    def components(self) -> Mapping[str, KripkeModel]:
        """The components changed from the start by some event (the others are their priors)."""
        return MappingProxyType(self._components)

    def component(self, key: str) -> KripkeModel:
        """The pointed model of a robot's or a task's component (a task never mentioned: its prior)."""
        found = self._components.get(key)
        if found is not None:
            return found
        if is_task(key):
            found = self._shared.priors.get(key)
            if found is None:
                found = self._shared.priors[key] = prior(self._vocabulary.robots, key)
            return found
        raise UnknownAtomError(f"unknown component {key!r}")

    def view(self, robot: str, key: str) -> KripkeModel:
        """Component ``key`` as ``robot`` sees it: its cell of the actual world designated."""
        model = self.component(key)
        cached = self._shared.views.get((id(model), robot))
        if cached is not None and cached[0] is model:
            return cached[1]
        view = agent_view(model, robot)
        self._shared.views[(id(model), robot)] = (model, view)
        return view

    def holds(self, robot: str, formula: str | Formula) -> bool:
        """Whether ``formula`` holds throughout ``robot``'s cell (on the components it mentions)."""
        if robot not in self._vocabulary.robots:
            raise UnknownAtomError(f"unknown robot {robot!r}")
        return self._answer(robot, as_formula(formula))

    def truth(self, formula: str | Formula) -> bool:
        """Whether ``formula`` holds at the actual world."""
        return self._answer(None, as_formula(formula))

    def _answer(self, robot: str | None, f: Formula) -> bool:
        asked = self._asked.get((robot, id(f)))
        if asked is not None and asked[0] is f:
            return asked[1]
        answer = self._answer_afresh(robot, f)
        self._asked[(robot, id(f))] = (f, answer)
        return answer

    def _answer_afresh(self, robot: str | None, f: Formula) -> bool:
        keys = self._vocabulary._formula_keys(f)
        models = tuple(self.component(k) for k in keys)
        hit = self._shared.answers.get((robot, f))
        if hit is not None and len(hit[0]) == len(models) and all(a is b for a, b in zip(hit[0], models, strict=True)):
            return hit[1]
        views = models if robot is None else tuple(self.view(robot, k) for k in keys)
        answer = self._product(views, robot).holds(f)
        self._shared.answers[(robot, f)] = (models, answer)
        self._shared.trim()
        return answer

    def _product(self, models: tuple[KripkeModel, ...], robot: str | None) -> KripkeModel:
        if not models:
            one = BlockRelation(np.zeros(1, dtype=np.int64))
            return KripkeModel(["w"], self._vocabulary.robots, {}, {a: one for a in self._vocabulary.robots}, [0])
        if len(models) == 1:
            return models[0]
        key = (robot, *map(id, models))
        cached = self._shared.products.get(key)
        if cached is not None and all(a is b for a, b in zip(cached[0], models, strict=True)):
            return cached[1]
        result = product_model(models)
        self._shared.products[key] = (models, result)
        return result

    def sizes(self) -> dict[str, int]:
        """Worlds per component (robots, then the tasks mentioned)."""
        return {k: m.size for k, m in self._components.items()}


class TeamModel(Vocabulary):
    """The team's pointed model, changed by the mission's events (module docstring).

    Starts with every robot exploring on its particle 1, everyone connected, no task discovered.
    """

    def __init__(self, robots: Sequence[str], n_particles: int = 3, *, flatten_above: int | None = None) -> None:
        super().__init__(robots, n_particles)
        self.flatten_above = FLATTEN_ABOVE if flatten_above is None else flatten_above
        self._shared = Answers()
        self._components: dict[str, KripkeModel] = {}
        self._snapshot: TeamSnapshot | None = None
        self._split = False
        self.reset({r: "exploring" for r in self.robots})

    # -- reading ---------------------------------------------------------------------------------
    def snapshot(self) -> TeamSnapshot:
        """The model as it is now (cheap: components are immutable and shared)."""
        if self._snapshot is None:
            self._snapshot = TeamSnapshot(self, self._components, self._shared)
        return self._snapshot

    def holds(self, robot: str, formula: str | Formula) -> bool:
        """Whether ``formula`` holds in ``robot``'s view now."""
        return self.snapshot().holds(robot, formula)

    def truth(self, formula: str | Formula) -> bool:
        """Whether ``formula`` holds at the actual world now."""
        return self.snapshot().truth(formula)

    def component(self, key: str) -> KripkeModel:
        return self.snapshot().component(key)

    # -- events ----------------------------------------------------------------------------------
    def reset(self, statuses: Mapping[str, str], tracks: Mapping[str, int | None] | None = None,
              present_tasks: Iterable[str] = (), done_tasks: Iterable[str] = ()) -> None:
        """The whole team is connected and announces everything (``announce(Omega)``): each component
        becomes its one actual world, commonly known; tasks not announced go back to their prior."""
        missing = [r for r in self.robots if r not in statuses]
        if missing:
            raise GroundingError(f"reset needs a status for every robot, missing {', '.join(missing)}")
        tracks = tracks or {}
        one = BlockRelation(np.zeros(1, dtype=np.int64))
        blocks = {a: one for a in self.robots}
        components: dict[str, KripkeModel] = {}
        for robot in self.robots:
            if statuses[robot] not in STATUSES:
                raise UnknownAtomError(f"unknown status {statuses[robot]!r}: one of {', '.join(STATUSES)}")
            b = tracks.get(robot, 1)
            valuation = {self._status(robot, s): np.array([s == statuses[robot]]) for s in STATUSES}
            valuation.update({self._track(robot, k): np.array([k == b]) for k in range(1, self.n_particles + 1)})
            components[robot] = KripkeModel([robot], self.robots, valuation, blocks, [0])
        finished = set(done_tasks)
        for task in dict.fromkeys([*present_tasks, *finished]):
            if not is_task(task):
                raise UnknownAtomError(f"unknown task {task!r}")
            components[task] = KripkeModel([task], self.robots, {present(task): np.array([True]),
                                                                 done(task): np.array([task in finished])},
                                           blocks, [0])
        self._components = components
        self._split = False
        self._snapshot = None

    def lose_contact(self) -> None:
        """The team, connected until now, breaks up: every robot loses sight of every other's track (it
        may be on any particle or none, most plausibly its first). Once per break-up: later calls before
        the next :meth:`reset` do nothing (each robot reports the same break-up)."""
        if self._split:
            return
        self._split = True
        for robot in self.robots:
            watchers = [r for r in self.robots if r != robot]
            if watchers:
                self._apply(robot, self._lose_sight(robot, watchers, 1))

    def part(self, watchers: Iterable[str], gone: Mapping[str, int]) -> None:
        """``watchers`` (who were together) lose sight of the teammates in ``gone``: each may now be on the
        particle it announced (``gone[j]``, most plausible), a later one, or none."""
        members = self._members(watchers)
        for robot, first in gone.items():
            if robot in members:
                raise GroundingError(f"part: {robot} cannot lose sight of itself")
            if not 1 <= first <= self.n_particles:
                raise GroundingError(f"part: particle {first} of {robot} is out of range")
            self._apply(robot, self._lose_sight(robot, members, first))

    def perceive(self, robot: str, fact: Fact) -> None:
        """``robot`` alone observes a true literal (a soft private announcement: the others cannot tell
        it from nothing happening)."""
        key, atom, positive = self._literal(fact)
        literal: Formula = atom if positive else Not(atom)
        self._require_true(key, [(atom, positive)], f"{robot} perceives {literal}")
        self._apply(key, private_announcement(literal, self._members([robot]), name="perceive", soft=True))

    def announce(self, group: Iterable[str], facts: Iterable[Fact]) -> None:
        """The connected group shares true literals it knows: common knowledge among the members."""
        members = self._members(group)
        for key, literals in self._by_component(facts).items():
            self._completion(key, literals)  # refuses contradicting facts
            self._require_true(key, literals, f"{', '.join(members)} announce")
            if _valid(self.component(key), literals):
                continue  # true everywhere: the announcement changes nothing (up to bisimulation)
            conj = _conjunction(literals)
            self._apply(key, private_announcement(conj, members, name="announce", soft=True))

    def upgrade(self, group: Iterable[str], facts: Iterable[Fact]) -> None:
        """The group passes on what some member heard or saw earlier (true or not by now): the members
        come to believe it (a private radical upgrade), nobody comes to know it."""
        members = self._members(group)
        for key, literals in self._by_component(facts).items():
            self._completion(key, literals)
            if _valid(self.component(key), literals):
                continue
            conj = _conjunction(literals)
            self._apply(key, private_upgrade(conj, members, name="relay"))

    def discover(self, group: Sequence[str], tasks: Sequence[str]) -> None:
        """The group sees tasks: one the team had not found is an ontic change (its name now refers to
        something); one found by other robots already is an observation."""
        new = [t for t in tasks if not self.truth(present(t))]
        if new:
            self.assign(group, [present(t) for t in new])
        seen = [present(t) for t in tasks if t not in new]
        if seen and len(group) == 1:
            for fact in seen:
                self.perceive(group[0], fact)
        elif seen:
            self.announce(group, seen)

    def meet(self, group: Sequence[str], known: Sequence[Fact], heard: Sequence[Fact]) -> None:
        """A group forms: the members announce what they know (``known``: their own status and track,
        the tasks found and done) and pass on what they heard of the others (``heard``: belief)."""
        self.announce(group, known)
        if heard:
            self.upgrade(group, heard)

    def assign(self, group: Iterable[str], facts: Iterable[Fact]) -> None:
        """A change the group sees (a new status or track, a task found or done); status and track are
        one-hot (every ``~track(j, b)``: on no particle)."""
        members = self._members(group)
        for key, literals in self._by_component(facts).items():
            assignment = self._completion(key, literals)
            values = [(a, f == TOP) for a, f in assignment.items()]
            model = self.component(key)
            if _valid(model, values):
                continue
            if not _false_at_actual(model, values):  # already so: the group sees it
                self._apply(key, private_announcement(_conjunction(values), members, name="assign", soft=True))
                continue
            self._apply(key, private_assignment(assignment, members, name="assign", soft=True))

    # -- helpers ---------------------------------------------------------------------------------
    def _lose_sight(self, robot: str, watchers: Sequence[str], first: int) -> ActionModel:
        n = self.n_particles
        outcomes: list[dict[Atom, Formula]] = [
            {self._track(robot, k): TOP if k == b else BOTTOM for k in range(1, n + 1)} for b in range(first, n + 1)]
        outcomes.append({self._track(robot, k): BOTTOM for k in range(1, n + 1)})
        return lose_sight(watchers, outcomes, keepers=[robot], name="lose_contact")

    def _require_true(self, key: str, literals: Sequence[tuple[Atom, bool]], what: str) -> None:
        model = self.component(key)
        false = _false_at_actual(model, literals)
        if false:
            raise GroundingError(f"untruthful event: {what} {', '.join(map(str, false))}, which is false")

    def _apply(self, key: str, action: ActionModel) -> None:
        updated = product_update(self.component(key), action)
        if updated.size > self.flatten_above:
            updated = first_order_form(updated)
        self._components[key] = updated
        self._snapshot = None

    def sizes(self) -> dict[str, int]:
        """Worlds per component (robots, then the tasks mentioned)."""
        return self.snapshot().sizes()


def _conjunction(literals: Iterable[tuple[Atom, bool]]) -> Formula:
    return conjunction([a if v else Not(a) for a, v in literals])


def _false_at_actual(model: KripkeModel, literals: Iterable[tuple[Atom, bool]]) -> list[Formula]:
    """The literals that are false at the model's actual world."""
    actual = actual_world(model)
    return [a if v else Not(a) for a, v in literals if bool(model.truth(a)[actual]) != v]


def _valid(model: KripkeModel, literals: Iterable[tuple[Atom, bool]]) -> bool:
    return all(bool(np.all(model.truth(a) == v)) for a, v in literals)


def prior(robots: tuple[str, ...], task: str) -> KripkeModel:
    """A task no event has mentioned: not discovered (actual), discovered, or discovered and done; nobody
    can tell; not done is more plausible than done."""
    block = BlockRelation(np.zeros(3, dtype=np.int64))
    valuation = {present(task): np.array([False, True, True]), done(task): np.array([False, False, True])}
    ranks = np.array([0, 0, 1])
    return KripkeModel(["absent", "present", "done"], robots, valuation, {a: block for a in robots}, [0],
                       {a: ranks for a in robots})
