"""Epistemic grounding: the factored per-robot DEL state, the paper's one-task story, and the joint oracle."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.actions import ActionModel, private_announcement
from del_core.errors import EpiplanError, UnknownAgentError
from del_core.models import KripkeModel
from del_core.syntax import TOP, Atom, Believes, Common, Formula, Knows, Not, conjunction
from del_core.update import product_update
from robotics_adapter.epistemic import STATUSES, EpistemicState, GroundingError, UnknownAtomError, product_model

ROBOTS = ("uav1", "ugv1", "ugv2")
EXPLORING = {r: "exploring" for r in ROBOTS}
BOUNDED = settings(max_examples=min(settings().max_examples, 30), deadline=None)


def team(n_particles: int = 3, robots: tuple[str, ...] = ROBOTS, **kwargs) -> dict[str, EpistemicState]:
    states = {r: EpistemicState(r, robots, n_particles, **kwargs) for r in robots}
    for state in states.values():
        state.reset({r: "exploring" for r in robots})
        state.lose_contact(own_track=1)
    return states


def unchanged(state: EpistemicState, before: dict[str, KripkeModel]) -> bool:
    return {k: state.component(k) for k in state.sizes()} == before and all(
        state.component(k) is m for k, m in before.items())


# -- the paper's one-task story (design note, section 6 table) -----------------------------------------


@pytest.mark.parametrize("contract", [True, False])
def test_one_task_story(contract):
    states = team(contract=contract)
    uav1, ugv1, ugv2 = states["uav1"], states["ugv1"], states["ugv2"]
    # 0: start, disconnect
    assert uav1.holds("B[uav1] track(ugv2,1) & ~K[uav1] track(ugv2,1) & ~K[uav1] present(tau1)")
    assert ugv2.holds("K[ugv2] track(ugv2,1)")
    # 1: ugv2 faults to particle 2
    before = {k: uav1.component(k) for k in uav1.sizes()}
    ugv2.assign(["ugv2"], ["track(ugv2, 2)"])
    assert ugv2.holds("K[ugv2] track(ugv2,2) & K[ugv2] B[uav1] track(ugv2,1)")
    assert unchanged(uav1, before) and uav1.holds("B[uav1] track(ugv2,1)")
    # 2: uav1 finds tau1 and plans to gossip
    uav1.perceive("present(tau1)")
    uav1.assign(["uav1"], ["status(uav1, gossiping)"])
    assert uav1.holds("K[uav1] present(tau1) & K[uav1] ~K[ugv2] present(tau1) "
                      "& K[uav1] B[ugv2] status(uav1, exploring)")
    # 3: at ugv2's particle 1, no link: the paper's two equations
    uav1.perceive("~track(ugv2, 1)")
    assert uav1.holds("K[uav1] ~track(ugv2,1) & B[uav1] track(ugv2,2) & ~B[uav1] track(ugv2,1) "
                      "& K[uav1] B[ugv1] track(ugv2,1)")
    assert ugv2.holds("K[ugv2] B[uav1] track(ugv2,1)")
    # 4: uav1 and ugv2 meet
    facts = ["present(tau1)", "track(ugv2, 2)", "status(uav1, gossiping)", "status(ugv2, exploring)"]
    before = {k: ugv1.component(k) for k in ugv1.sizes()}
    # uav1's own status: uav1 thinks ugv2 is sure it explores, so it is relayed (see announce's docstring)
    assert uav1.announce(["uav1", "ugv2"], facts) == ["announce", "announce", "assign"]
    assert ugv2.announce(["uav1", "ugv2"], facts) == ["announce", "announce", "assign"]
    for state in (uav1, ugv2):
        assert state.holds("C[uav1,ugv2] (present(tau1) & track(ugv2,2))")
        assert state.holds("C[uav1,ugv2] (status(uav1, gossiping) & status(ugv2, exploring))")
        assert state.holds("M[ugv2] true & M[uav1] true")  # nobody is left with no possible world
    for state in (uav1, ugv2):
        state.assign(["uav1", "ugv2"], ["status(ugv2, returning)", "~track(ugv2, 2)"])  # returning, tracks nothing
        assert state.holds("C[uav1,ugv2] status(ugv2,returning)")
        assert state.holds("C[uav1,ugv2] ~(track(ugv2,1) | track(ugv2,2) | track(ugv2,3))")
    assert uav1.holds("B[uav1] track(ugv1,1) & K[uav1] ~K[ugv1] present(tau1)")
    assert unchanged(ugv1, before)
    # 5: uav1 meets ugv1 at ugv1's particle 1
    facts = ["present(tau1)", "track(ugv1,1)", "status(ugv1,tasking)", "status(uav1,tasking)", "status(ugv2,returning)"]
    assert uav1.announce(["uav1", "ugv1"], facts) == ["announce", "assign", "assign", "assign"]
    assert ugv1.announce(["uav1", "ugv1"], facts) == ["announce", "assign", "assign", "assign"]
    for state in (uav1, ugv1):
        assert state.holds("C[uav1,ugv1] (present(tau1) & status(ugv1,tasking) & status(uav1,tasking))")
    assert ugv1.holds("K[ugv1] status(ugv2,returning)")  # relayed
    assert ugv1.holds("K[ugv1] B[ugv2] status(ugv1, exploring)")  # and ugv2 is not told
    # 6: tau1 done
    for state in (uav1, ugv1):
        state.assign(["uav1", "ugv1"], ["done(tau1)"])
        assert state.holds("C[uav1,ugv1] done(tau1)")
    assert ugv2.holds("~K[ugv2] done(tau1) & K[ugv2] present(tau1)")
    # the factored states agree with the joint oracle on the story's formulas
    for state in states.values():
        joint = state.joint_model()
        for text in ("C[uav1,ugv1] done(tau1)", "K[uav1] B[ugv1] track(ugv2, 1)", "B[ugv2] done(tau1)",
                     "K[ugv1] status(ugv2,returning) & B[ugv2] status(uav1, exploring)",
                     "C[uav1,ugv2] (present(tau1) & status(ugv2, returning))"):
            assert joint.holds(text) == state.holds(text), (state.owner, text)
    # 7: all at base: a global announcement
    for state in states.values():
        state.reset(EXPLORING, present=["tau1"], done=["tau1"])
        assert state.holds("C[ugv1,ugv2,uav1] done(tau1)")
        assert all(state.holds(f"K[{a}] track({j},1)") for a in ROBOTS for j in ROBOTS)
        assert set(state.sizes().values()) == {1} and not state.log


def test_particle_search():
    uav1 = team()["uav1"]
    uav1.perceive("~track(ugv2,1)")
    uav1.perceive("~track(ugv2,2)")
    assert uav1.holds("B[uav1] track(ugv2,3) & ~K[uav1] track(ugv2,3) & K[uav1] B[ugv1] track(ugv2,1)")
    uav1.perceive("~track(ugv2,3)")
    assert uav1.holds("K[uav1] ~(track(ugv2,1) | track(ugv2,2) | track(ugv2,3))")
    assert uav1.holds("K[uav1] B[ugv2] B[uav1] track(ugv2,1) & K[uav1] B[ugv1] track(ugv2,1)")
    assert uav1.sizes()["ugv2"] <= 2 * (3 + 1)
    with pytest.raises(GroundingError, match="inconsistent observation"):
        uav1.perceive("track(ugv2, 2)")


@pytest.mark.parametrize("n_particles", [2, 3, 4])
@pytest.mark.parametrize("contract", [True, False])
def test_repeated_perceives_keep_two_layers(n_particles, contract):
    states = team(n_particles, contract=contract)
    uav1 = states["uav1"]
    for b in [2, 1, *range(3, n_particles + 1)]:  # out of order, then again (no-ops)
        uav1.perceive(f"~track(ugv2, {b})")
        uav1.perceive(f"~track(ugv2, {b})")
        assert uav1.sizes()["ugv2"] <= 2 * n_particles + 1
        assert uav1.component("ugv2").frame_properties("uav1").logic == "S5"
    for task in ("present(tau1)", "present(tau1)", "~done(tau1)"):
        uav1.perceive(task)
        assert uav1.sizes()["tau1"] <= 3


def test_reset_and_vocabulary_errors():
    state = EpistemicState("uav1", ROBOTS)
    for bad in ("foo", "track(ugv9, 1)", "track(ugv1, 7)", "track(ugv1, 0)", "status(ugv1, dancing)",
                "present(task1)", "done(tau0)", "present(tau1, 2)"):
        with pytest.raises(UnknownAtomError) as err:
            state.holds(f"K[uav1] {bad}")
        assert bad.split("(")[0] in str(err.value) and "known atoms" in str(err.value)
        with pytest.raises(UnknownAtomError):
            state.perceive(bad)
        with pytest.raises(KeyError):  # UnknownAtomError is also a KeyError
            state.assign(["uav1"], [bad])
    with pytest.raises(UnknownAgentError):
        state.holds("K[ugv9] present(tau1)")
    with pytest.raises(UnknownAgentError):
        state.announce(["uav1", "ugv9"], ["present(tau1)"])
    with pytest.raises(GroundingError, match="owner"):
        state.assign(["ugv1"], ["done(tau1)"])
    with pytest.raises(GroundingError, match="literal"):
        state.perceive("present(tau1) & done(tau1)")
    with pytest.raises(GroundingError, match="contradictory"):
        state.assign(["uav1"], ["status(ugv1, tasking)", "status(ugv1, failed)"])
    with pytest.raises(GroundingError, match="status for every robot"):
        state.reset({"uav1": "exploring"})
    with pytest.raises(UnknownAtomError):
        state.reset({**EXPLORING, "ugv1": "dancing"})
    with pytest.raises(UnknownAtomError):
        state.component("lab")
    assert issubclass(UnknownAtomError, EpiplanError) and issubclass(UnknownAtomError, KeyError)


def test_inconsistent_perceive():
    state = EpistemicState("uav1", ROBOTS)  # reset: everyone on particle 1, no task heard of
    with pytest.raises(GroundingError, match="inconsistent") as err:
        state.perceive("~track(ugv2, 1)")
    assert isinstance(err.value, EpiplanError)
    state.perceive("~present(tau2)")
    with pytest.raises(EpiplanError):
        state.perceive("present(tau2)")
    assert state.holds("K[uav1] ~present(tau2) & ~K[ugv1] ~present(tau2)")


def test_priors_reset_and_copy():
    state = EpistemicState("ugv1", ROBOTS)
    assert state.holds("~K[ugv1] present(tau7) & ~K[ugv1] ~present(tau7) & K[ugv1] ~done(tau7)")
    assert "tau7" not in state.sizes()  # a query does not create a component
    state.reset(EXPLORING, tracks={"ugv2": None, "uav1": 2}, present=["tau1"])
    assert state.holds("C[uav1,ugv1,ugv2] (present(tau1) & ~done(tau1) & track(uav1, 2))")
    assert state.holds("K[ugv1] ~(track(ugv2,1) | track(ugv2,2) | track(ugv2,3))")
    twin = state.copy()
    twin.perceive("present(tau2)")
    assert twin.holds("K[ugv1] present(tau2)") and not state.holds("K[ugv1] present(tau2)")
    assert len(twin.log) == 1 and not state.log
    assert state.holds("true") and not state.holds("false")  # no atom: a one-world trivial model


def test_product_limit():
    robots = tuple(f"r{i}" for i in range(8))
    state = EpistemicState("r0", robots)
    state.lose_contact()
    for j in robots[1:]:
        state.perceive(f"~track({j}, 1)")
    everyone = " & ".join(f"B[r0] track({j}, 2)" for j in robots[1:])
    assert state.holds(" & ".join(f"B[r0] track({j}, 2)" for j in robots[1:4]))
    with pytest.raises(EpiplanError, match="2,000,000"):
        state.holds(everyone + " & K[r0] track(r0, 1)")


def as_action(model: KripkeModel) -> ActionModel:
    """A component as an action model (events = worlds, post = their valuation): the "neat" product."""
    events = [f"w{i}" for i in range(model.size)]
    post = {e: {a: TOP if model.truth(a)[i] else Not(TOP) for a in model.atoms} for i, e in enumerate(events)}
    ranks = {a: r for a in model.agents if (r := model.plausibility(a)) is not None}
    return ActionModel(events, {}, {a: model.knowledge(a) for a in model.agents},
                       [events[i] for i in model.designated_indices], postconditions=post, plausibility=ranks)


def test_product_equals_update_by_component_action():
    uav1 = team()["uav1"]
    uav1.perceive("~track(ugv2, 1)")
    uav1.perceive("present(tau1)")
    uav1.announce(["uav1", "ugv1"], ["status(ugv1, tasking)", "present(tau1)"])
    first, second = uav1.component("ugv2"), uav1.component("ugv1")
    assert type(first.knowledge("ugv1")).__name__ == "EdgeRelation"  # edges are accepted as event relations
    via_update = product_update(first, as_action(second))
    via_numpy = product_model([first, second])
    for text in ("B[uav1] (track(ugv2, 2) & status(ugv1, tasking))", "C[uav1,ugv1] status(ugv1, tasking)",
                 "K[uav1] B[ugv2] (track(ugv2, 1) & status(ugv1, exploring))", "B[ugv1] B[uav1] track(ugv2, 2)"):
        assert via_update.holds(text) == via_numpy.holds(text) == uav1.holds(text), text


# -- random missions: factored state = joint oracle ----------------------------------------------------


def vocabulary(state: EpistemicState, tasks: tuple[str, ...]) -> list[Atom]:
    atoms = [Atom("track", (j, b)) for j in state.robots for b in range(1, state.n_particles + 1)]
    atoms += [Atom("status", (j, s)) for j in state.robots for s in ("exploring", "tasking", "failed")]
    return atoms + [Atom(name, (t,)) for t in tasks for name in ("present", "done")]


def formulas(atoms: list[Atom], agents: tuple[str, ...]) -> st.SearchStrategy[Formula]:
    leaves = st.sampled_from(atoms)
    group = st.lists(st.sampled_from(agents), min_size=1, max_size=len(agents), unique=True).map(tuple)

    def extend(children: st.SearchStrategy[Formula]) -> st.SearchStrategy[Formula]:
        agent = st.sampled_from(agents)
        return st.one_of(children.map(Not), st.builds(lambda a, b: a & b, children, children),
                         st.builds(Knows, agent, children), st.builds(Believes, agent, children),
                         st.builds(Common, group, children))

    return st.recursive(leaves, extend, max_leaves=3)


def satisfiable_literals(state: EpistemicState, atoms: list[Atom]) -> list[Formula]:
    found: list[Formula] = []
    for atom in atoms:
        model = state.component(state._key_of(atom))
        values = model.truth(atom)[model.designated_indices]
        found += [atom] if values.any() else []
        found += [Not(atom)] if not values.all() else []
    return found


@st.composite
def facts(draw: st.DrawFn, state: EpistemicState, tasks: tuple[str, ...]) -> list[Formula]:
    """Literals about 1-2 distinct components (at most one per component: never contradictory)."""
    keys = draw(st.lists(st.sampled_from([*state.robots, *tasks]), min_size=1, max_size=2, unique=True))
    chosen: list[Formula] = []
    for key in keys:
        if key in tasks:
            atom = Atom(draw(st.sampled_from(["present", "done"])), (key,))
        elif draw(st.booleans()):
            atom = Atom("track", (key, draw(st.integers(1, state.n_particles))))
        else:
            atom = Atom("status", (key, draw(st.sampled_from(STATUSES[:3]))))
        chosen.append(atom if draw(st.booleans()) else Not(atom))
    return chosen


def check_invariants(state: EpistemicState) -> None:
    for key, size in state.sizes().items():
        # measured over long random missions (module docstring); short ones stay within 2 * (n + 1) and 4
        assert size <= (8 if key.startswith("tau") else 4 * (state.n_particles + 1)), (key, size)
        model = state.component(key)
        # the owner's knowledge is S5 everywhere (hence on its designated cell); everyone's stays serial
        assert model.frame_properties(state.owner).logic == "S5"
        cell = model.knowledge(state.owner).labels[model.designated_indices]
        keep = np.isin(model.knowledge(state.owner).labels, cell)
        assert model.restrict(keep).frame_properties(state.owner).logic == "S5"
        for agent in state.robots:
            assert model.frame_properties(agent).serial, (key, agent)


@BOUNDED
@given(st.data())
def test_factored_state_equals_joint_oracle(data):
    n_robots = data.draw(st.sampled_from([2, 3]), label="robots")
    robots = ROBOTS[:n_robots]
    tasks = ("tau1", "tau2")[: data.draw(st.integers(1, 2), label="tasks")]
    n_particles = data.draw(st.sampled_from([2, 3]), label="particles")
    owner = data.draw(st.sampled_from(robots), label="owner")
    state = EpistemicState(owner, robots, n_particles)
    statuses = {r: data.draw(st.sampled_from(STATUSES[:3])) for r in robots}
    tracks = {r: data.draw(st.sampled_from([None, *range(1, n_particles + 1)])) for r in robots}
    state.reset(statuses, tracks, present=data.draw(st.lists(st.sampled_from(tasks), unique=True)))
    atoms = vocabulary(state, tasks)
    losses = 0
    for _ in range(data.draw(st.integers(1, 6), label="steps")):
        kind = data.draw(st.sampled_from(["lose_contact", "perceive", "perceive", "assign", "announce"]))
        if kind == "lose_contact" and losses < 4 - n_robots:  # keeps the (quadratic-edge) joint oracle fast
            losses += 1
            state.lose_contact(data.draw(st.sampled_from([None, *range(1, n_particles + 1)])))
        elif kind == "perceive" or kind == "lose_contact":
            state.perceive(data.draw(st.sampled_from(satisfiable_literals(state, atoms))))
        else:
            others = data.draw(st.lists(st.sampled_from([r for r in robots if r != owner]), unique=True))
            chosen = data.draw(facts(state, tasks))
            if kind == "assign":
                state.assign([owner, *others], chosen)
            else:
                assert set(state.announce([owner, *others], chosen)) <= {"announce", "assign", "known"}
                assert state.holds(Common((owner, *others), conjunction(chosen)))
        check_invariants(state)
    joint = state.joint_model(tasks)
    for formula in data.draw(st.lists(formulas(atoms, robots), min_size=8, max_size=8), label="formulas"):
        assert state.holds(formula) == joint.holds(formula), str(formula)


def test_announce_never_leaves_a_member_without_worlds():
    """The literal rule "announce if it holds at some designated world" would give ugv2 no possible world in
    uav1's own component (uav1 knows it gossips, uav1 thinks ugv2 is sure it explores); announce relays instead."""
    uav1 = team()["uav1"]
    uav1.assign(["uav1"], ["status(uav1, gossiping)"])
    model = uav1.component("uav1")
    naive = product_update(model, private_announcement("status(uav1, gossiping)", ["uav1", "ugv2"]))
    assert naive.holds("K[ugv2] false")  # what the naive announcement would do
    assert uav1.announce(["uav1", "ugv2"], ["status(uav1, gossiping)"]) == ["assign"]
    assert uav1.holds("C[uav1,ugv2] status(uav1, gossiping) & M[ugv2] true & B[ugv2] track(uav1, 1)")


def test_skipping_what_the_group_already_knows_is_exact():
    """announce/assign skip a fact that is already common knowledge in the group: applying the private
    action anyway gives a model bisimilar to the one kept (so every formula keeps its truth value)."""
    from del_core.actions import private_assignment
    from del_core.bisimulation import bisimilar

    def same(a: KripkeModel, b: KripkeModel) -> bool:  # the designated worlds match up, both ways
        da, db = a.designated, b.designated
        return all(any(bisimilar(a, x, b, y) for y in db) for x in da) and \
            all(any(bisimilar(a, x, b, y) for x in da) for y in db)

    robots = ["uav1", "ugv1", "ugv2"]
    s = EpistemicState("uav1", robots, 3)
    s.reset({r: "exploring" for r in robots})
    s.lose_contact(own_track=1)
    s.perceive("~track(ugv2, 1)")
    facts = ["present(tau1)", "status(ugv1, tasking)"]
    prior = s.component("tau1")  # not known yet: announcing it does change the model
    assert not same(product_update(prior, private_announcement("present(tau1)", ["uav1", "ugv1"])), prior)
    assert "known" not in s.announce(["uav1", "ugv1"], facts)
    before = {key: s.component(key) for key in ("tau1", "ugv1")}
    assert s.announce(["uav1", "ugv1"], facts) == ["known", "known"]
    assert all(s.component(key) is model for key, model in before.items())
    forced = product_update(before["tau1"], private_announcement("present(tau1)", ["uav1", "ugv1"]))
    assert same(forced, before["tau1"])
    s.assign(["uav1", "ugv1"], ["status(ugv1, tasking)"])  # skipped too
    assert s.component("ugv1") is before["ugv1"]
    status = {f"status(ugv1, {x})": ("true" if x == "tasking" else "false") for x in STATUSES}
    forced = product_update(before["ugv1"], private_assignment(status, ["uav1", "ugv1"]))
    assert same(forced, before["ugv1"])
