"""Test helpers: an explicit engine for SMCDEL files, and SMCDEL's own semantics as a naive oracle.

* :class:`ExplicitStructure` has the knowledge-structure interface the query runner uses
  (``holds(formula, state, actions=)``, ``states(formula, actions=)``) on the S5 Kripke model of the
  structure, built state by state: one world per assignment of the vocabulary that satisfies the law
  (checked by epiplan's own checker), agents' partitions by the atoms they observe.
* :func:`smcdel_eval` is SMCDEL's explicit semantics (``eval`` of SMCDEL.Symbolic.S5) written out
  directly on the SMCDEL syntax tree, announcements and group announcements as SMCDEL defines them
  (a group announcement adds a fresh atom equal to the announced formula that only the group
  observes). Recursive and exponential: for small random cases only.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from itertools import product

from del_core import ModelBuilder
from del_core.language import syntax as s
from del_core.smcdel import syntax as m


def _name(state: frozenset[str]) -> str:
    return "w_" + "_".join(sorted(state)) if state else "w_"


class ExplicitStructure:
    """The S5 Kripke model of a knowledge structure, behind the structure's query interface."""

    def __init__(self, vocabulary: list[str], law: s.Formula, observables: Mapping[str, list[str]]) -> None:
        everything = [frozenset(a for a, on in zip(vocabulary, bits, strict=True) if on)
                      for bits in product([False, True], repeat=len(vocabulary))]
        agents = list(observables) or ["nobody"]
        free = ModelBuilder(agents)
        for state in everything:
            free.world(_name(state), *state)
        for agent in agents:
            free.partition(agent, [[_name(st) for st in everything]])
        all_model = free.designate(_name(everything[0])).build()
        lawful = all_model.extension(law)
        self.states_of_law = [st for st in everything if _name(st) in lawful]
        builder = ModelBuilder(agents)
        for state in self.states_of_law:
            builder.world(_name(state), *state)
        for agent in agents:
            seen = frozenset(observables.get(agent, ()))
            blocks: dict[frozenset[str], list[str]] = {}
            for state in self.states_of_law:
                blocks.setdefault(state & seen, []).append(_name(state))
            builder.partition(agent, blocks.values())
        self.model = builder.designate(_name(self.states_of_law[0])).build()

    def holds(self, formula: s.Formula, state: Iterable[str] | None = None, actions: Mapping | None = None) -> bool:
        if state is None:
            return self.model.valid(formula, actions=actions)
        return self.model.holds(formula, _name(frozenset(state)), actions=actions)

    def states(self, formula: s.Formula, actions: Mapping | None = None) -> list[frozenset[str]]:
        extension = self.model.extension(formula, actions=actions)
        return [st for st in self.states_of_law if _name(st) in extension]


# -- SMCDEL's explicit semantics ----------------------------------------------------------------------

Scene = tuple[tuple[int, ...], list[frozenset[int]], dict[str, frozenset[int]], frozenset[int]]


def _restrict(scene: Scene, keep) -> Scene:
    vocab, states, obs, s0 = scene
    return vocab, [t for t in states if keep(t)], obs, s0


def _announce(scene: Scene, group: tuple[str, ...], f: m.Form) -> Scene:
    vocab, states, obs, s0 = scene
    q = max(vocab) + 1 if vocab else 1  # SMCDEL's freshp
    new_states = [t | {q} if smcdel_eval((vocab, states, obs, t), f) else t for t in states]
    new_obs = {i: (o | {q} if i in group else o) for i, o in obs.items()}
    return (*vocab, q), new_states, new_obs, s0 | {q}


def _substitute(form: m.Form, p: int, value: m.Form) -> m.Form:
    if isinstance(form, m.Prp):
        return value if form.number == p else form
    kids = tuple(_substitute(c, p, value) for c in form.children())
    match form:
        case m.Neg():
            return m.Neg(kids[0])
        case m.Conj() | m.Disj() | m.Xor() | m.OneOf():
            return type(form)(kids)
        case m.Impl() | m.Equi():
            return type(form)(*kids)
        case m.Forall() | m.Exists():
            return type(form)(form.atoms, kids[0])
    return form  # Top, Bot (the generator quantifies boolean formulas only)


def smcdel_eval(scene: Scene, form: m.Form) -> bool:
    vocab, states, obs, s0 = scene

    def at(t: frozenset[int], f: m.Form, sc: Scene | None = None) -> bool:
        base = sc or scene
        return smcdel_eval((base[0], base[1], base[2], t), f)

    def same(i_atoms: frozenset[int]) -> list[frozenset[int]]:
        return [t for t in states if t & i_atoms == s0 & i_atoms]

    def closure(group: tuple[str, ...]) -> list[frozenset[int]]:
        reached = {s0}
        frontier = [s0]
        while frontier:
            u = frontier.pop()
            for i in group:
                for t in states:
                    if t not in reached and t & obs[i] == u & obs[i]:
                        reached.add(t)
                        frontier.append(t)
        return list(reached)

    match form:
        case m.Top():
            return True
        case m.Bot():
            return False
        case m.Prp(number=n):
            return n in s0
        case m.Neg(operand=f):
            return not smcdel_eval(scene, f)
        case m.Conj(operands=fs):
            return all(smcdel_eval(scene, f) for f in fs)
        case m.Disj(operands=fs):
            return any(smcdel_eval(scene, f) for f in fs)
        case m.Xor(operands=fs):
            return sum(smcdel_eval(scene, f) for f in fs) % 2 == 1
        case m.OneOf(operands=fs):
            return sum(smcdel_eval(scene, f) for f in fs) == 1
        case m.Impl(left=f, right=g):
            return not smcdel_eval(scene, f) or smcdel_eval(scene, g)
        case m.Equi(left=f, right=g):
            return smcdel_eval(scene, f) == smcdel_eval(scene, g)
        case m.Forall(atoms=ps, operand=f) | m.Exists(atoms=ps, operand=f):
            for p in ps:
                parts = (_substitute(f, p, m.Top()), _substitute(f, p, m.Bot()))
                f = m.Conj(parts) if isinstance(form, m.Forall) else m.Disj(parts)
            return smcdel_eval(scene, f)
        case m.K(agent=i, operand=f):
            return all(at(t, f) for t in same(obs[i]))
        case m.Kw(agent=i, operand=f):
            return len({at(t, f) for t in same(obs[i])}) <= 1
        case m.Ck(agents=g, operand=f):
            return all(at(t, f) for t in closure(g))
        case m.Ckw(agents=g, operand=f):
            return len({at(t, f) for t in closure(g)}) <= 1
        case m.Dk(agents=g, operand=f):
            return all(at(t, f) for t in same(frozenset().union(*(obs[i] for i in g))))
        case m.Dkw(agents=g, operand=f):
            return len({at(t, f) for t in same(frozenset().union(*(obs[i] for i in g)))}) <= 1
        case m.PubAnnounce(announced=f, operand=g):
            return not smcdel_eval(scene, f) or smcdel_eval(_restrict(scene, lambda t: at(t, f)), g)
        case m.PubAnnounceDia(announced=f, operand=g):
            return smcdel_eval(scene, f) and smcdel_eval(_restrict(scene, lambda t: at(t, f)), g)
        case m.PubAnnounceW(announced=f, operand=g) | m.PubAnnounceWDia(announced=f, operand=g):
            value = smcdel_eval(scene, f)
            return smcdel_eval(_restrict(scene, lambda t: at(t, f) == value), g)
        case m.Announce(agents=grp, announced=f, operand=g):
            return not smcdel_eval(scene, f) or smcdel_eval(_announce(scene, grp, f), g)
        case m.AnnounceDia(agents=grp, announced=f, operand=g):
            return smcdel_eval(scene, f) and smcdel_eval(_announce(scene, grp, f), g)
        case m.AnnounceW(agents=grp, announced=f, operand=g) | m.AnnounceWDia(agents=grp, announced=f, operand=g):
            told = f if smcdel_eval(scene, f) else m.Neg(f)
            return smcdel_eval(_announce(scene, grp, told), g)
    raise TypeError(type(form).__name__)


def reference_states(parsed_vocab: tuple[int, ...], law: m.Form) -> list[frozenset[int]]:
    """The states of a law (SMCDEL's statesOf), by brute force."""
    everything = [frozenset(a for a, on in zip(parsed_vocab, bits, strict=True) if on)
                  for bits in product([False, True], repeat=len(parsed_vocab))]
    return [t for t in everything if smcdel_eval((parsed_vocab, [], {}, t), law)]
