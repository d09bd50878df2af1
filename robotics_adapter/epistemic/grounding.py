"""Epistemic grounding of a robot team: each robot's beliefs as a factored set of small DEL models.

A robot's epistemic state (:class:`EpistemicState`) is a *product* of small del_core
:class:`~del_core.models.KripkeModel` components: one per subject robot ``j`` (atoms ``track(j, b)``,
``b = 1..n_particles``, and ``status(j, s)``, ``s`` in :data:`STATUSES`) and one per task ``tauK``
(atoms ``present(tauK)``, ``done(tauK)``). Every component has all robots as agents. The state changes
only by del_core product updates (:func:`del_core.update.product_update`) with the default (KD45:
"the others believe nothing happened") private actions of :mod:`del_core.actions`, each touching one
component. Because pre- and postconditions mention only that component's atoms, a component update
commutes with the product: the factored state equals the joint product model updated by the same
sequence (:meth:`EpistemicState.joint_model` is that oracle).

The paper's search over particles (design note, section 6):

>>> s = EpistemicState("uav1", ["uav1", "ugv1", "ugv2"], n_particles=3)
>>> s.reset({"uav1": "exploring", "ugv1": "exploring", "ugv2": "exploring"})
>>> s.lose_contact(own_track=1)
>>> s.holds("B[uav1] track(ugv2, 1) & ~K[uav1] track(ugv2, 1) & ~K[uav1] present(tau1)")
True
>>> s.perceive("~track(ugv2, 1)")
>>> s.holds("K[uav1] ~track(ugv2, 1) & B[uav1] track(ugv2, 2) & K[uav1] B[ugv1] track(ugv2, 1)")
True
>>> s.sizes()["ugv2"]  # i's candidates {2, 3, none} and the common layer {1, 2, 3, none}
7
>>> s.announce(["uav1", "ugv2"], ["track(ugv2, 2)", "status(ugv1, tasking)"])
['announce', 'assign']

**Products.** The product of models over disjoint atoms has the pairs of worlds as worlds, each agent's
relation the product of its relations (a partition when both are), the designated pairs of designated
worlds, and as plausibility the **sum** of the factors' ranks (an agent without ranks in a factor counts
0 there). Under the sum (as under any order built from per-factor keys), the most plausible part of a
product cell is the product of the factors' most plausible parts, so ``B`` is exact; ``K`` and ``C``
are exact because every agent's relation in every component stays serial (see :meth:`announce`).
:meth:`EpistemicState.holds` and the oracle's initial product use this same construction.

**Sizes.** With ``contract=True`` (default) a component that grows past ``4 * (n_particles + 1)``
worlds after an update is reduced by :func:`contract` (a plausibility-bisimulation quotient; truth of
every formula is kept; below that size contracting costs more than it saves); without it,
repeated ``lose_contact`` calls multiply the layers (18 worlds instead of 6 in a two-particle example).
Measured and tested: after ``lose_contact``, any number of perceives keeps a component at most
``2 * n_particles + 1`` worlds (the two layers: the owner's candidates and the common layer; within the
design note's ``2 * (n_particles + 1)``), with or without contraction. Under random mixed sequences
(3 robots, up to 80 actions of every kind, contraction on) subject components stayed at most
``4 * (n_particles + 1)`` worlds (the owner's own at most ``3 * n_particles + 4``) and task components at
most 8: private actions for different groups add views, which contraction merges once equal.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Hashable, Iterable, Mapping, Sequence

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from del_core.actions import ActionModel, private_announcement, private_assignment
from del_core.actions import perceive as perceive_action
from del_core.bisimulation import bisimulation_classes, bisimulation_contraction
from del_core.errors import UnknownAgentError
from del_core.factored import MAX_PRODUCT_WORLDS, product_model
from del_core.models import KripkeModel, SubsetNames
from del_core.parsing import as_formula
from del_core.relations import DENSE_LIMIT, BlockRelation, EdgeRelation, Relation, dense_closure, dense_union
from del_core.syntax import BOTTOM, TOP, And, Atom, Common, Formula, Not, conjunction
from del_core.update import product_update
from robotics_adapter.epistemic.atoms import STATUSES
from robotics_adapter.epistemic.vocabulary import Fact, GroundingError, UnknownAtomError, Vocabulary, is_task

__all__ = [
    "STATUSES",
    "MAX_PRODUCT_WORLDS",
    "UnknownAtomError",
    "GroundingError",
    "EpistemicState",
    "product_model",
]

_SHARED: dict[tuple[object, ...], KripkeModel] = {}
"""Single-world components and task priors, shared between robots' states (models are immutable)."""
_UPDATES: OrderedDict[tuple[object, ...], tuple[KripkeModel, KripkeModel]] = OrderedDict()
"""(component, action) -> updated component: robots that hold the same component and apply the same
action (every robot's ``lose_contact`` of teammate j after a reset, a group's announcement) share it."""
_UPDATE_CACHE_SIZE = 20_000
_ANSWERS: OrderedDict[tuple[object, ...], tuple[tuple[KripkeModel, ...], bool]] = OrderedDict()
"""(formula, components it mentions) -> answer, shared by robots that hold the same components."""
_ANSWER_CACHE_SIZE = 50_000


def _assignment_key(assignment: Mapping[Atom, Formula]) -> tuple[tuple[str, str], ...]:
    return tuple(sorted((str(a), str(f)) for a, f in assignment.items()))


def _literal_truth(model: KripkeModel, literals: Iterable[tuple[Atom, bool]]) -> np.ndarray:
    """Where a conjunction of literals holds (numpy over the valuation, no checker pass)."""
    truth = np.ones(model.size, dtype=bool)
    for atom, positive in literals:
        truth &= model.truth(atom) == positive
    return truth


def _commonly_known(model: KripkeModel, members: Sequence[str], literals: Sequence[tuple[Atom, bool]]) -> bool:
    """Whether the literals hold, and are common knowledge among ``members``, at every designated world:
    then a private announcement or assignment of them to the group yields a bisimilar model (the
    members' part is a copy of what they could already reach, the others go to the unchanged copy), so
    it can be skipped. Components are small: the worlds the group can reach (0 or more steps) are found
    by a dense fixed point, and the literals must hold at all of them."""
    truth = _literal_truth(model, literals)
    if model.size > DENSE_LIMIT:  # pragma: no cover - components stay far smaller
        conj = conjunction([a if positive else Not(a) for a, positive in literals])
        common = And(conj, Common(tuple(members), conj))
        return bool(model.truth_vector(common)[model.designated_indices].all())
    start = np.zeros(model.size, dtype=bool)
    start[model.designated_indices] = True
    reached = dense_closure(dense_union((model.knowledge(a) for a in members), model.size), start)
    return bool(truth[reached].all())


def _serial(relation: Relation) -> bool:
    if isinstance(relation, BlockRelation):
        if relation.targets is None:
            return True
        return relation.frame_properties().serial
    assert isinstance(relation, EdgeRelation)
    return bool(np.all(np.diff(relation.indptr) > 0))


# -- contraction that lets plausibility-bisimilar worlds of different rank merge -------------------------


def _class_ranks(relation: Relation, ranks: np.ndarray, ids: np.ndarray, size: int) -> np.ndarray | None:
    """One rank per bisimulation class that orders every world's successor classes as ``ranks`` did (a
    class counts with its most plausible member among the successors), or ``None`` if there is none.

    Bisimilar worlds have the same successor classes at the same levels, so only different worlds can
    disagree; then the caller falls back to del_core's contraction.
    """
    src, dst = relation.pairs()
    cls, rank = ids[dst], ranks[dst]
    order = np.lexsort((rank, cls, src))
    src, cls, rank = src[order], cls[order], rank[order]
    first_of_class = np.r_[True, (src[1:] != src[:-1]) | (cls[1:] != cls[:-1])]
    src, cls, rank = src[first_of_class], cls[first_of_class], rank[first_of_class]  # per (world, class): min
    order = np.lexsort((rank, src))
    src, cls, rank = src[order], cls[order], rank[order]
    same = src[1:] == src[:-1]  # consecutive successor classes of one world, in rank order
    lower_cls, higher_cls = cls[:-1][same], cls[1:][same]
    tie = (rank[1:] == rank[:-1])[same]
    equal = sparse.coo_array((np.ones(int(tie.sum())), (lower_cls[tie], higher_cls[tie])), shape=(size, size))
    groups, group = csgraph.connected_components(equal, directed=False)
    lower, higher = group[lower_cls[~tie]], group[higher_cls[~tie]]
    if np.any(lower == higher):
        return None
    level = np.zeros(groups, dtype=np.int64)
    for _ in range(groups + 1):  # longest path in the "strictly more plausible" graph
        new = level.copy()
        np.maximum.at(new, higher, level[lower] + 1)
        if np.array_equal(new, level):
            return level[group]
        level = new
    return None  # a cycle


def contract(model: KripkeModel) -> KripkeModel:
    """The quotient by the coarsest plausibility bisimulation (truth of every formula, conditional
    belief included, is kept).

    Unlike :func:`del_core.bisimulation.bisimulation_contraction`, worlds with different ranks for an
    agent whose knowledge is not a partition may merge: each class gets a rank that orders every world's
    successors as before (falls back to del_core's contraction when no such ranks exist).
    """
    ids = bisimulation_classes(model)
    size = int(ids.max()) + 1
    if size == model.size:
        return model
    if any(model.explicit_belief(a) is not None for a in model.agents):
        return bisimulation_contraction(model)
    _, representatives = np.unique(ids, return_index=True)
    knowledge: dict[str, Relation] = {}
    plausibility: dict[str, np.ndarray] = {}
    done: dict[tuple[int, int], str] = {}  # agents with the same relation and ranks share the quotient
    for agent in model.agents:
        relation = model.knowledge(agent)
        ranks = model.plausibility(agent)
        twin = done.get((id(relation), id(ranks)))
        if twin is not None:
            knowledge[agent] = knowledge[twin]
            if twin in plausibility:
                plausibility[agent] = plausibility[twin]
            continue
        done[(id(relation), id(ranks))] = agent
        if isinstance(relation, BlockRelation) and relation.is_partition():
            graph = sparse.coo_array((np.ones(ids.size), (ids, size + relation.labels)),
                                     shape=(size + relation.block_count,) * 2)
            knowledge[agent] = BlockRelation(csgraph.connected_components(graph, directed=False)[1][:size])
            if ranks is not None:  # as del_core: the number of classes at least as plausible in the cell
                src, dst = relation.pairs()
                keep = ranks[dst] <= ranks[src]
                pairs = np.unique(np.stack([ids[src[keep]], ids[dst[keep]]], axis=1), axis=0)
                plausibility[agent] = np.bincount(pairs[:, 0], minlength=size).astype(np.int64)
            continue
        src, dst = relation.pairs()
        knowledge[agent] = EdgeRelation.from_pairs(ids[src], ids[dst], size)
        if ranks is not None:
            found = _class_ranks(relation, ranks, ids, size)
            if found is None:
                return bisimulation_contraction(model)
            plausibility[agent] = found
    valuation = {a: model.truth(a)[representatives] for a in model.atoms}
    designated = np.unique(ids[model.designated_indices])
    return KripkeModel(SubsetNames(model.worlds, representatives), model.agents, valuation, knowledge,
                       designated, plausibility)


# -- the factored state ------------------------------------------------------------------------------


class EpistemicState(Vocabulary):
    """One robot's (the ``owner``'s) factored epistemic state; see the module docstring.

    Starts as after ``reset`` with every robot exploring on its particle 1 and no task heard of.
    ``contract`` reduces every component by bisimulation after each update (keeps them small under
    repeated ``lose_contact``; truth of every formula is unchanged).
    """

    def __init__(self, owner: str, robots: Sequence[str], n_particles: int = 3, *, contract: bool = True) -> None:
        super().__init__(robots, n_particles)
        names = self.robots
        if owner not in names:
            raise UnknownAgentError(f"owner {owner!r} is not one of the robots {', '.join(names)}")
        self.owner = owner
        self.contract = contract
        self._components: dict[str, KripkeModel] = {}
        self._initial: dict[str, KripkeModel] = {}
        self._log: list[tuple[str, ActionModel]] = []
        self._priors: dict[str, KripkeModel] = {}
        self._products: dict[tuple[str, ...], tuple[tuple[KripkeModel, ...], KripkeModel]] = {}
        self._answers: dict[str | Formula, tuple[tuple[str, ...], tuple[KripkeModel, ...], bool]] = {}
        one = BlockRelation(np.zeros(1, dtype=np.int64))  # one object for all: updates share the work
        self._blocks_one = {a: one for a in names}
        self.reset({r: "exploring" for r in names})

    def _group(self, group: Iterable[str]) -> tuple[str, ...]:
        members = self._members(group)
        if self.owner not in members:
            raise GroundingError(f"the group {list(members)} must contain the state's owner {self.owner!r}")
        return members

    # -- components ------------------------------------------------------------------------------
    def _prior(self, task: str) -> KripkeModel:
        """A task never heard of: present / ~present, done false, nobody can tell, both designated."""
        found = self._priors.get(task)
        if found is None:
            found = _SHARED.get((self.robots, "prior", task))
        if found is None:
            block = BlockRelation(np.zeros(2, dtype=np.int64))
            blocks = {a: block for a in self.robots}
            valuation = {Atom("present", (task,)): np.array([True, False]),
                         Atom("done", (task,)): np.array([False, False])}
            found = KripkeModel(["present", "absent"], self.robots, valuation, blocks, [0, 1])
            _SHARED[(self.robots, "prior", task)] = found
        self._priors[task] = found
        return found

    def _single_world(self, name: str, valuation: Mapping[Atom, bool]) -> KripkeModel:
        key = (self.robots, name, tuple(sorted((str(a), v) for a, v in valuation.items())))
        found = _SHARED.get(key)
        if found is None:
            found = KripkeModel([name], self.robots, {a: np.array([v]) for a, v in valuation.items()},
                                self._blocks_one, [0])
            _SHARED[key] = found
        return found

    def component(self, key: str) -> KripkeModel:
        """The component of a robot (its track and status) or of a task (its prior if never heard of)."""
        if key in self.robots:
            return self._components[key]
        if isinstance(key, str) and is_task(key):
            return self._components.get(key) or self._prior(key)
        raise UnknownAtomError(f"unknown component {key!r}: the components are the robots "
                               f"{', '.join(self.robots)} and the tasks tauK (K >= 1)")

    def sizes(self) -> dict[str, int]:
        """Worlds per component (robots, then the tasks heard of)."""
        return {key: self._components[key].size for key in self._keys()}

    def _keys(self) -> list[str]:
        tasks = sorted((k for k in self._components if k not in self.robots), key=lambda t: int(t[3:]))
        return [*self.robots, *tasks]

    def _updated(self, model: KripkeModel, action: ActionModel, memo: Hashable) -> KripkeModel:
        """``model`` updated by ``action`` (named exactly by ``memo``), contracted once it outgrows twice
        the two-layer shape, 4 (n + 1) worlds (below that, contraction costs more than it saves). The same
        update of the same (immutable, shared) component in another robot's state is computed once."""
        cache_key = (id(model), self.contract, memo)
        hit = _UPDATES.get(cache_key)
        if hit is not None and hit[0] is model:
            _UPDATES.move_to_end(cache_key)
            return hit[1]
        updated = product_update(model, action)
        if self.contract and updated.size > 4 * (self.n_particles + 1):
            updated = contract(updated)
        _UPDATES[cache_key] = (model, updated)
        if len(_UPDATES) > _UPDATE_CACHE_SIZE:
            _UPDATES.popitem(last=False)
        return updated

    def _adopt(self, key: str, action: ActionModel, model: KripkeModel) -> None:
        self._components[key] = model
        self._log.append((key, action))

    def _apply(self, key: str, action: ActionModel, memo: Hashable) -> None:
        self._adopt(key, action, self._updated(self.component(key), action, memo))

    # -- actions ---------------------------------------------------------------------------------
    def reset(self, statuses: Mapping[str, str], tracks: Mapping[str, int | None] | None = None,
              present: Iterable[str] = (), done: Iterable[str] = ()) -> None:
        """The global announcement ``announce(Omega)``: every component becomes one world, known to all.

        Robot ``j``: ``status(j, statuses[j])`` and ``track(j, tracks[j])`` (default 1; ``None``: tracks
        nothing). Each task in ``present`` (or ``done``: a done task is present) is present, done iff in
        ``done``; every other task goes back to its prior. Clears the action log (a new epoch).
        """
        missing = [r for r in self.robots if r not in statuses]
        if missing:
            raise GroundingError(f"reset needs a status for every robot, missing {', '.join(missing)}")
        extra = sorted(set(statuses) - set(self.robots)) + sorted(set(tracks or {}) - set(self.robots))
        if extra:
            raise UnknownAgentError(f"reset names unknown robot(s) {', '.join(map(repr, extra))}; "
                                    f"the robots are {', '.join(self.robots)}")
        tracks = tracks or {}
        components: dict[str, KripkeModel] = {}
        for robot in self.robots:
            status = statuses[robot]
            self._key_of(self._status(robot, status))  # UnknownAtomError for a bad status
            track = tracks.get(robot, 1)
            if track is not None:
                self._key_of(self._track(robot, track))
            valuation = {self._status(robot, s): s == status for s in STATUSES}
            valuation.update({self._track(robot, b): b == track for b in range(1, self.n_particles + 1)})
            components[robot] = self._single_world(robot, valuation)
        done_set = set(done)
        for task in dict.fromkeys([*present, *done]):
            self._key_of(Atom("present", (task,)))
            components[task] = self._single_world(task, {Atom("present", (task,)): True,
                                                         Atom("done", (task,)): task in done_set})
        self._components = components
        self._initial = dict(components)
        self._log = []
        self._products = {}
        self._answers = {}

    def _lose_contact_action(self, robot: str, own_track: int | None, owner_component: bool,
                             first: int = 1) -> ActionModel:
        n = self.n_particles
        tracks = list(range(first, n + 1))
        events = [f"e{b}" for b in tracks] + ["e_none"]
        post = {f"e{k}": {self._track(robot, b): TOP if b == k else BOTTOM for b in range(1, n + 1)}
                for k in tracks}
        post["e_none"] = {self._track(robot, b): BOTTOM for b in range(1, n + 1)}
        ranks = list(range(len(events)))  # particle order from ``first``: b - first, none last
        designated = ([f"e{own_track}" if own_track is not None else "e_none"] if owner_component else events)
        return ActionModel(events, {}, {robot: BlockRelation(np.arange(len(events)))}, designated,
                           postconditions=post, plausibility={"others": ranks, robot: ranks},
                           others=BlockRelation(np.zeros(len(events), dtype=np.int64)), name="lose_contact")

    def lose_contact(self, own_track: int | None = 1, robots: Iterable[str] | None = None,
                     first: Mapping[str, int] | None = None) -> None:
        """The team disconnects: each robot ``j`` comes to be near one of its particles (or none); ``j``
        knows which, the others believe particle 1, then 2, ... (every component, the owner's too, where
        the designated event is the owner's current track ``own_track``, ``None``: tracks nothing).

        ``robots`` limits this to some subjects (contact lost with teammates met in a local group), and
        ``first`` gives, per subject, the particle it announced: the candidates are that one (most
        plausible), the later ones, or none (search indices only increase within an epoch)."""
        if own_track is not None:
            self._key_of(self._track(self.owner, own_track))
        chosen = list(self.robots if robots is None else robots)
        for robot in chosen:
            if robot not in self.robots:
                raise UnknownAgentError(f"unknown robot {robot!r}")
            start = (first or {}).get(robot, 1)
            if not 1 <= start <= self.n_particles:
                raise GroundingError(f"lose_contact: particle {start} of {robot} is out of range")
            own = robot == self.owner
            action = self._lose_contact_action(robot, own_track, own, start)
            self._apply(robot, action, ("lose_contact", robot, own, own_track if own else None, start))

    def perceive(self, fact: Fact) -> None:
        """The owner privately observes a literal (``~track(j, b)``, ``present(tau)``...):
        :func:`del_core.actions.perceive` on the one component the literal is about.

        Raises :class:`GroundingError` if the literal is false at every designated world (the owner
        was sure of the opposite: an inconsistent observation).
        """
        key, atom, positive = self._literal(fact)
        literal: Formula = atom if positive else Not(atom)
        model = self.component(key)
        if not np.any(model.truth(atom)[model.designated_indices] == positive):
            raise GroundingError(f"inconsistent observation: {self.owner} perceives {literal}, but it is false at "
                                 f"every world {self.owner} takes as actual in component {key!r}")
        self._apply(key, perceive_action(self.owner, literal), ("perceive", self.owner, str(literal)))

    def announce(self, group: Iterable[str], facts: Iterable[Fact]) -> list[str]:
        """The connected group (the owner in it) shares literals: they become common knowledge in the
        group, outsiders are unaware. Returns the kind of action used per component touched.

        Per component: a private announcement of the conjunction of its literals when it holds at some
        designated world *and* leaves every member's relation serial; otherwise (the owner did not know
        of the change, or the owner thinks some member is sure of the opposite -- announcing would leave
        that member with no possible world) a private assignment of the literals (one-hot completed, as
        for :meth:`assign`): a relayed fact.
        """
        members = self._group(group)
        grouped = self._by_component(facts)
        for key, literals in grouped.items():
            self._completion(key, literals)  # contradictory facts are refused before anything changes
        kinds: list[str] = []
        for key, literals in grouped.items():
            model = self.component(key)
            conj = conjunction([a if positive else Not(a) for a, positive in literals])
            if _commonly_known(model, members, literals):
                kinds.append("known")  # already common knowledge in the group: the update is the identity
                continue                # up to bisimulation, so it is skipped
            if _literal_truth(model, literals)[model.designated_indices].any():
                action = private_announcement(conj, members, name="announce")
                updated = self._updated(model, action, ("announce", members, str(conj)))
                if all(_serial(updated.knowledge(a)) for a in members):  # (a quotient keeps seriality)
                    self._adopt(key, action, updated)
                    kinds.append("announce")
                    continue
            completion = self._completion(key, literals)
            self._apply(key, private_assignment(completion, members, name="relay"),
                        ("relay", members, _assignment_key(completion)))
            kinds.append("assign")
        return kinds

    def assign(self, group: Iterable[str], facts: Iterable[Fact]) -> None:
        """A private ontic change seen by ``group`` (the owner in it): a fault ``track(ugv2, 2)``, a new
        status, ``done(tau1)``. Status and track are one-hot; every ``~track(j, b)``: on no particle."""
        members = self._group(group)
        grouped = self._by_component(facts)
        completions = {key: self._completion(key, literals) for key, literals in grouped.items()}
        for key, assignment in completions.items():
            model = self.component(key)
            if _commonly_known(model, members, [(a, f == TOP) for a, f in assignment.items()]):
                continue  # nothing changes for the group, and the others believe nothing happened anyway
            self._apply(key, private_assignment(assignment, members, name="assign"),
                        ("assign", members, _assignment_key(assignment)))

    # -- queries ---------------------------------------------------------------------------------
    def _product_of(self, keys: Sequence[str]) -> KripkeModel:
        models = tuple(self.component(k) for k in keys)
        if not models:
            return KripkeModel(["w"], self.robots, {}, self._blocks_one, [0])
        if len(models) == 1:
            return models[0]
        cached = self._products.get(tuple(keys))
        if cached is not None and all(a is b for a, b in zip(cached[0], models, strict=True)):
            return cached[1]
        result = product_model(models)
        if len(self._products) > 64:
            self._products.clear()
        self._products[tuple(keys)] = (models, result)
        return result

    def holds(self, formula: str | Formula) -> bool:
        """Truth at every designated world, on the product of just the components the formula mentions.

        An answer is remembered until one of the components it mentions changes (a controller asks the
        same questions every step, and most updates touch one component), and shared with every robot
        that holds the same components."""
        entry = self._answers.get(formula)
        if entry is not None and all(self.component(k) is m for k, m in zip(entry[0], entry[1], strict=True)):
            return entry[2]
        f = as_formula(formula)
        keys = self._formula_keys(f)
        models = tuple(self.component(k) for k in keys)
        shared_key = (f, *map(id, models))
        hit = _ANSWERS.get(shared_key)
        if hit is not None and all(a is b for a, b in zip(hit[0], models, strict=True)):
            answer = hit[1]
        else:
            answer = self._product_of(keys).holds(f)
            _ANSWERS[shared_key] = (models, answer)
            if len(_ANSWERS) > _ANSWER_CACHE_SIZE:
                _ANSWERS.popitem(last=False)
        self._answers[formula] = (keys, models, answer)
        return answer

    def joint_model(self, tasks: Iterable[str] = ()) -> KripkeModel:
        """The test oracle: the product of the components right after the last reset (and the priors of
        the tasks heard of since, and of ``tasks``), updated by every logged action in order, uncontracted.

        A task never heard of is not in the joint model unless named in ``tasks`` (its atoms are then
        false everywhere, while :meth:`holds` uses its prior).
        """
        keys = self._keys()
        for task in tasks:
            self._key_of(Atom("present", (task,)))
            if task not in keys:
                keys.append(task)
        joint = product_model([self._initial.get(k) or self._prior(k) for k in keys])
        for _, action in self._log:
            joint = product_update(joint, action)
        return joint

    @property
    def log(self) -> tuple[tuple[str, ActionModel], ...]:
        """``(component, action)`` for every update since the last reset, in order."""
        return tuple(self._log)

    def copy(self) -> EpistemicState:
        """An independent copy (cheap: models are immutable and shared)."""
        new = object.__new__(EpistemicState)
        new.__dict__.update(self.__dict__)
        new._components = dict(self._components)
        new._log = list(self._log)
        new._products = {}
        new._answers = {}
        return new

    def __repr__(self) -> str:
        return f"EpistemicState(owner={self.owner!r}, sizes={self.sizes()})"
