"""Knowledge structures: S5 models as a vocabulary, a state law (a BDD) and what each agent observes.

A knowledge structure ``F = (V, theta, O_1..O_n)`` (van Benthem, van Eijck, Gattinger and Su,
*Symbolic model checking for Dynamic Epistemic Logic*, 2015; SMCDEL) stands for the S5 model whose
worlds are the *states*, the sets of atoms of ``V`` that satisfy the law ``theta``, and in which agent
i cannot tell two states apart iff they agree on the atoms i observes (``O_i``). Public announcements
change only the law; knowledge is one quantification over the atoms an agent does not observe. So
muddy children with 40 children (2^40 states) or 400 drinking logicians are small diagrams.

>>> ks = KnowledgeStructure(["m1", "m2", "m3"], "true", {"c1": ["m2", "m3"], "c2": ["m1", "m3"], "c3": ["m1", "m2"]})
>>> ks.holds("~K[c1] m1", {"m1", "m2"})
True
>>> after = ks.announce("m1 | m2 | m3").announce("~Kw[c1] m1 & ~Kw[c2] m2 & ~Kw[c3] m3")
>>> after.holds("K[c1] m1 & K[c2] m2", {"m1", "m2"}), after.extension("true").count
(True, 4)
>>> [sorted(state) for state in after.states("K[c1] m1 & K[c2] m2")]
[['m1', 'm2']]
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping
from itertools import islice
from typing import TYPE_CHECKING, Any

from del_core.errors import ActionError, FormulaSyntaxError
from del_core.explicit.events import ActionStructure
from del_core.io.diagrams import Diagram, diagram_svg
from del_core.language import syntax as s
from del_core.language.parsing import as_formula
from del_core.symbolic.bdd import Manager, Node
from del_core.symbolic.conversion import StructureData, explicit_model, structure_data
from del_core.symbolic.diagram import bdd_diagram
from del_core.symbolic.errors import LawError, StateError, StructureSizeError, SymbolicError, VocabularyError
from del_core.symbolic.frames import Context, Frame
from del_core.symbolic.laws import bdd_formula
from del_core.symbolic.pointed import PointedEvaluation
from del_core.symbolic.product import Product
from del_core.symbolic.states import as_atom, as_state
from del_core.symbolic.transformers import KnowledgeTransformer, as_transformer
from del_core.symbolic.translate import Evaluator, check_formula, nodes

if TYPE_CHECKING:
    from del_core.explicit.models import KripkeModel

__all__ = ["KnowledgeStructure", "Extension", "PICTURE_STATES"]

PICTURE_STATES = 16  # a structure with at most this many states is pictured as its explicit model

State = frozenset[str]
Actions = Mapping[str, ActionStructure | KnowledgeTransformer]

_BOOLEAN = (s.Atom, s.Top, s.Bottom, s.Not, s.BinaryOperator)
_MEMO_LIMIT = 200_000  # stored sub-formula values per structure before they are dropped


class Extension:
    """Where a formula holds: the BDD of its states (``law & ||f||``) and their number.

    ``bdd`` is a ``dd`` function over the structure's variables; ``count`` is exact at any size;
    iterating gives the states (sorted as :meth:`KnowledgeStructure.states` does).
    """

    __slots__ = ("bdd", "count", "_structure")

    def __init__(self, structure: KnowledgeStructure, bdd: Node) -> None:
        self._structure = structure
        self.bdd = bdd
        self.count = structure._count(bdd)

    def __len__(self) -> int:
        return self.count

    def __bool__(self) -> bool:
        return self.count > 0

    def __iter__(self) -> Iterator[State]:
        return iter(self._structure._states_of(self.bdd))

    def __contains__(self, state: object) -> bool:
        return self._structure._member(self.bdd, state)  # type: ignore[arg-type]

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Extension):
            return NotImplemented
        return self._structure._manager is other._structure._manager and self.bdd == other.bdd

    def __hash__(self) -> int:
        return hash(self.bdd)

    def __repr__(self) -> str:
        return f"Extension({self.count} states)"


class KnowledgeStructure:
    """An S5 model as ``(vocabulary, law, observables)``; see the module docstring.

    Parameters
    ----------
    vocabulary:
        The atoms, as the formula language writes them (``p``, ``m1``, ``muddy(1)``); their order is the
        BDD variable order (first = top), see :mod:`del_core.symbolic.bdd`.
    law:
        A formula without modalities over the vocabulary (text or AST): the states are the sets of
        atoms satisfying it.
    observables:
        ``{agent: [atoms]}``: agent i cannot tell apart states that agree on its atoms.
    state:
        Optional actual state (the atoms true in it), used by files and :meth:`to_model`.
    backend:
        ``"cudd"`` or ``"autoref"`` (default: CUDD when it imports; ``$EPIPLAN_BDD`` overrides).

    Raises :class:`~del_core.symbolic.errors.VocabularyError` for an atom outside the vocabulary (in the
    law or the observables) and :class:`~del_core.symbolic.errors.LawError` for a law with a modality.
    """

    _state: frozenset[s.Atom] | None

    def __init__(self, vocabulary: Iterable[s.Atom | str], law: s.Formula | str,
                 observables: Mapping[str, Iterable[s.Atom | str]], *,
                 state: Iterable[s.Atom | str] | None = None, backend: str | None = None) -> None:
        if isinstance(vocabulary, str):
            raise VocabularyError("the vocabulary must be a list of atoms, not one text")
        atoms = [as_atom(a, "vocabulary") for a in vocabulary]
        seen: set[s.Atom] = set()
        for atom in atoms:
            if atom in seen:
                raise VocabularyError(f"vocabulary: atom {str(atom)!r} is listed twice")
            seen.add(atom)
        manager = Manager(backend)
        names = manager.new_variables(len(atoms))
        index = dict(zip(atoms, names, strict=True))
        observed: dict[str, frozenset[str]] = {}
        if not isinstance(observables, Mapping):
            raise VocabularyError("observables must map each agent to a list of atoms")
        for agent, items in observables.items():
            if not isinstance(agent, str) or not agent.isidentifier() or not agent.isascii():
                raise VocabularyError(f"observables: agent names must be identifiers, got {agent!r}")
            if isinstance(items, str):
                raise VocabularyError(f"observables of {agent!r}: give a list of atoms, not one text")
            found = set()
            for item in items:
                atom = as_atom(item, f"observables of {agent!r}")
                if atom not in index:
                    raise VocabularyError(f"observables of {agent!r}: atom {str(atom)!r} is not in the vocabulary")
                found.add(index[atom])
            observed[agent] = frozenset(found)
        frame = Frame(index, frozenset(names), observed)
        try:
            law_formula = as_formula(law)
        except FormulaSyntaxError as exc:
            raise LawError(f"law: {exc}") from None
        order = nodes(law_formula)
        for node in order:
            if not isinstance(node, _BOOLEAN):
                raise LawError(f"the law must be a boolean formula, but it has the modality {node}")
            if isinstance(node, s.Atom) and node not in index:
                raise VocabularyError(f"law: atom {str(node)!r} is not in the vocabulary")
        evaluator = Evaluator(manager)
        root = evaluator.context(frame, manager.true)
        law_bdd = evaluator.truth(law_formula, root, order)
        self._setup(manager, tuple(atoms), frame, law_bdd, law_formula, evaluator)
        self._state = None if state is None else self._as_state(state, "state")

    @classmethod
    def from_states(cls, vocabulary: Iterable[s.Atom | str], states: Iterable[Iterable[s.Atom | str]],
                    observables: Mapping[str, Iterable[s.Atom | str]], *,
                    state: Iterable[s.Atom | str] | None = None, backend: str | None = None) -> KnowledgeStructure:
        """The structure whose states are exactly ``states`` (each the set of its true atoms): the law
        is built as a BDD directly, without a formula (``law_formula`` is ``None``).

        >>> ks = KnowledgeStructure.from_states(["p", "q"], [[], ["p", "q"]], {"a": ["p"]})
        >>> len(ks), ks.holds("K[a] (p <-> q)")
        (2, True)
        """
        ks = cls(vocabulary, s.TOP, observables, backend=backend)
        m = ks._manager
        law = m.false
        for row in states:
            if isinstance(row, str | s.Atom):
                raise StateError("states: give each state as a list of atoms, not one atom or text")
            atoms = frozenset(as_atom(a, "states") for a in row)
            for atom in sorted(atoms, key=str):
                if atom not in ks._frame.atoms:
                    raise VocabularyError(f"states: atom {str(atom)!r} is not in the vocabulary")
            law |= m.cube(ks._cube_of(atoms))
        ks._setup(m, ks._vocabulary, ks._frame, law, None, Evaluator(m))
        ks._state = None if state is None else ks._as_state(state, "state")
        return ks

    # -- construction helpers -------------------------------------------------------------------------
    def _setup(self, manager: Manager, vocabulary: tuple[s.Atom, ...], frame: Frame, law: Node,
               law_formula: s.Formula | None, evaluator: Evaluator | None = None) -> None:
        self._manager = manager
        self._vocabulary = vocabulary
        self._frame = frame
        self._law = law
        self._law_formula = law_formula
        self._evaluator = evaluator or Evaluator(manager)
        self._root: Context = self._evaluator.context(frame, law)
        self._state = None

    @classmethod
    def _derived(cls, parent: KnowledgeStructure, law: Node, law_formula: s.Formula | None,
                 *, vocabulary: tuple[s.Atom, ...] | None = None, frame: Frame | None = None,
                 state: frozenset[s.Atom] | None = None) -> KnowledgeStructure:
        ks = cls.__new__(cls)
        same_frame = frame is None
        ks._setup(parent._manager, vocabulary or parent._vocabulary, frame or parent._frame, law, law_formula,
                  parent._evaluator if same_frame else None)
        ks._state = state
        return ks

    # -- views --------------------------------------------------------------------------------------
    @property
    def vocabulary(self) -> tuple[s.Atom, ...]:
        """The atoms, in BDD variable order (as declared: :meth:`Manager.reorder` changes the diagrams' order)."""
        return self._vocabulary

    @property
    def agents(self) -> tuple[str, ...]:
        return self._frame.agents

    @property
    def observables(self) -> dict[str, tuple[s.Atom, ...]]:
        """``{agent: atoms it observes}``, in vocabulary order."""
        return {agent: tuple(a for a in self._vocabulary if self._frame.atoms[a] in seen)
                for agent, seen in self._frame.observed.items()}

    @property
    def law(self) -> Node:
        """The state law as a BDD (a ``dd`` function)."""
        return self._law

    @property
    def law_formula(self) -> s.Formula | None:
        """The law as a formula when it is known as one (``None`` after announcements with modalities)."""
        return self._law_formula

    @property
    def state(self) -> State | None:
        """The actual state, if one was given."""
        return None if self._state is None else frozenset(str(a) for a in self._state)

    @property
    def backend(self) -> str:
        return self._manager.backend

    @property
    def manager(self) -> Manager:
        return self._manager

    def __len__(self) -> int:
        """The number of states."""
        return self._count(self._law)

    def __repr__(self) -> str:
        return (f"KnowledgeStructure({len(self._vocabulary)} atoms, {len(self)} states, "
                f"agents={list(self.agents)}, backend={self.backend!r})")

    # -- states ---------------------------------------------------------------------------------------
    def _as_state(self, state: Iterable[s.Atom | str], where: str = "state") -> frozenset[s.Atom]:
        return as_state(state, self._frame.atoms, lambda atoms: self._member(self._law, atoms), where)

    def _cube_of(self, atoms: frozenset[s.Atom]) -> dict[str, bool]:
        return {self._frame.atoms[a]: a in atoms for a in self._vocabulary}

    def _variables_of(self, atoms: frozenset[s.Atom]) -> frozenset[str]:
        """The BDD variables of vocabulary atoms."""
        return frozenset(self._frame.atoms[a] for a in atoms)

    def _member(self, bdd: Node, state: Iterable[s.Atom | str]) -> bool:
        atoms = frozenset(as_atom(a, "state") for a in state)
        if any(a not in self._frame.atoms for a in atoms):
            return False
        return self._manager.value_at(bdd, self._variables_of(atoms))

    def _count(self, bdd: Node) -> int:
        return self._manager.count(bdd & self._law, len(self._frame.variables))

    def _states_of(self, bdd: Node) -> list[State]:
        names = [self._frame.atoms[a] for a in self._vocabulary]
        atom_of = {v: str(a) for a, v in self._frame.atoms.items()}
        position = {v: i for i, v in enumerate(names)}
        found = []
        for assignment in self._manager.assignments(bdd & self._law, names):
            true = sorted((v for v, value in assignment.items() if value), key=position.__getitem__)
            found.append((tuple(position[v] for v in true), frozenset(atom_of[v] for v in true)))
        found.sort(key=lambda item: (len(item[0]), item[0]))
        return [state for _, state in found]

    # -- queries --------------------------------------------------------------------------------------
    def _prepare(self, formula: s.Formula | str, actions: Actions | None
                 ) -> tuple[s.Formula, Evaluator, list[s.Formula]]:
        f = as_formula(formula)
        transformers = _transformers(actions)
        for t in transformers.values():
            extended = Frame({**self._frame.atoms, **{a: "" for a in t.event_atoms}}, self._frame.variables,
                             self._frame.observed)
            for g in t.formulas():
                check_formula(g, extended, transformers, where=f"action {t.name!r}")
            for agent in self.agents:
                t.observed_by(agent)
        order = nodes(f)
        check_formula(f, self._frame, transformers, order=order)
        if not transformers:
            if self._evaluator.size > _MEMO_LIMIT:
                self._evaluator.forget()
            return f, self._evaluator, order
        return f, Evaluator(self._manager, transformers), order

    def truth(self, formula: s.Formula | str, actions: Actions | None = None) -> Node:
        """``||formula||``, a BDD over the vocabulary (meaningful on the states of the law)."""
        f, evaluator, order = self._prepare(formula, actions)
        root = evaluator.context(self._frame, self._law)
        return evaluator.truth(f, root, order)

    def extension(self, formula: s.Formula | str, actions: Actions | None = None) -> Extension:
        """The states where ``formula`` holds, as a BDD with their ``count``."""
        return Extension(self, self.truth(formula, actions) & self._law)

    def holds(self, formula: s.Formula | str, state: Iterable[s.Atom | str] | None = None,
              actions: Actions | None = None) -> bool:
        """Whether ``formula`` holds at ``state`` (the set of true atoms; it must satisfy the law), by
        default at the actual :attr:`state`, and with neither at every state of the law (validity), as
        :meth:`BeliefStructure.holds <del_core.symbolic.belief.BeliefStructure.holds>` and
        :meth:`KripkeModel.holds <del_core.explicit.models.KripkeModel.holds>` (the designated worlds) read it.

        At a state, the connectives and announcements are evaluated there and only the modal
        sub-formulas become BDDs (:mod:`del_core.symbolic.pointed`); validity needs the whole BDD.

        ``actions`` names the action models (or knowledge transformers) ``[name] f`` refers to.

        >>> ks = KnowledgeStructure(["p"], "true", {"a": []}, state=["p"])
        >>> ks.holds("p"), ks.holds("p", []), ks.valid("p")
        (True, False, False)
        """
        if state is None and self._state is None:
            return self.valid(formula, actions)
        atoms = self._state if state is None else self._as_state(state)
        assert atoms is not None
        f, evaluator, _ = self._prepare(formula, actions)
        root = evaluator.context(self._frame, self._law)
        return PointedEvaluation(evaluator, self._variables_of(atoms)).holds(f, root)

    def valid(self, formula: s.Formula | str, actions: Actions | None = None) -> bool:
        """Whether ``formula`` holds at every state."""
        truth = self.truth(formula, actions)
        return bool(self._manager.box(self._law, truth, frozenset()) == self._manager.true)

    def satisfiable(self, formula: s.Formula | str, actions: Actions | None = None) -> bool:
        """Whether ``formula`` holds at some state."""
        return bool((self.truth(formula, actions) & self._law) != self._manager.false)

    def states(self, formula: s.Formula | str = s.TOP, actions: Actions | None = None) -> list[State]:
        """The states where ``formula`` holds, each the frozenset of its true atoms' texts, sorted by
        size and then by the vocabulary positions of their atoms (as SMCDEL's ``WHERE?`` lists them)."""
        return self._states_of(self.truth(formula, actions))

    def with_state(self, state: Iterable[s.Atom | str] | None) -> KnowledgeStructure:
        """The same structure with another actual state (``None``: none)."""
        chosen = None if state is None else self._as_state(state, "state")
        return KnowledgeStructure._derived(self, self._law, self._law_formula, state=chosen)

    # -- updates --------------------------------------------------------------------------------------
    def announce(self, formula: s.Formula | str, actions: Actions | None = None) -> KnowledgeStructure:
        """The structure after the public announcement of ``formula``: the law becomes ``law & ||f||``.

        The actual state (if any) is kept when ``formula`` holds there; otherwise it is dropped.
        """
        f = as_formula(formula)
        truth = self.truth(f, actions)
        law = self._law & truth
        boolean = all(isinstance(n, _BOOLEAN) for n in s.walk(f))
        law_formula = None if self._law_formula is None or not boolean else s.And(self._law_formula, f)
        state = self._state if self._state is not None and self._member(truth, self._state) else None
        return KnowledgeStructure._derived(self, law, law_formula, state=state)

    def update(self, action: ActionStructure | KnowledgeTransformer,
               actions: Actions | None = None) -> KnowledgeStructure:
        """The product ``F x X`` with an S5 action model (or knowledge transformer): every event, with
        the event atoms (``_ev(action, k)``; ``_ev(action, k, 1)``... if those are taken already) and
        the old values of changed atoms (``_was_p`` for ``p``) added to the vocabulary, at the bottom
        of the variable order. The product update of :func:`del_core.explicit.update.product_update` on the
        explicit side (before keeping only what the designated events reach). With an actual state, the
        new one is the pair of it and the one designated event that can happen there (none if several
        can; :class:`~del_core.errors.ActionError` if none can), as
        :meth:`BeliefStructure.update <del_core.symbolic.belief.BeliefStructure.update>` finds it.

        >>> from del_core.explicit.actions import announce_whether
        >>> after = KnowledgeStructure(["p", "q"], "true", {"a": ["p"]}, state=["p"]).update(announce_whether("q"))
        >>> sorted(after.state), after.holds("~q & K[a] ~q")
        (['_ev(announce_whether, 0)', 'p'], True)
        """
        t = as_transformer(action)
        taken = set(self._frame.atoms) | set(t.event_atoms)
        renamed: dict[s.Atom, s.Atom] = {}
        for atom in t.event_atoms:
            if atom in self._frame.atoms:  # e.g. the same action twice: number the new event atoms
                k = 1
                while s.Atom(atom.name, (*atom.args, k)) in taken:
                    k += 1
                renamed[atom] = s.Atom(atom.name, (*atom.args, k))
                taken.add(renamed[atom])
        if renamed:
            t = t.renamed(renamed)
        named = dict(actions or {})
        named[t.name] = t
        probe = s.ActionBox(t.name, None, s.TOP)
        _, evaluator, _ = self._prepare(probe, named)
        root = evaluator.context(self._frame, self._law)
        event_ctx = evaluator.event_context(t.name, root)
        for g in t.formulas():
            evaluator.truth(g, event_ctx)
        prod, _ = evaluator.product(t.name, root)
        new_frame = prod.frame
        atoms = dict(self._frame.atoms)
        vocabulary = list(self._vocabulary)
        hidden_names = [event_ctx.frame.atoms[a] for a in t.event_atoms]
        for atom, var in zip(t.event_atoms, hidden_names, strict=True):
            atoms[atom] = var  # (renamed above when taken)
            vocabulary.append(atom)
        for changed, var in prod.copies:
            atom = s.Atom("_was_" + changed.name, changed.args)
            while atom in taken:
                atom = s.Atom("_" + atom.name, atom.args)
            taken.add(atom)
            atoms[atom] = var
            vocabulary.append(atom)
        # the structure's own frame: pool variables are now atoms, so the pool restarts above them
        frame = Frame(atoms, new_frame.variables, new_frame.observed, new_frame.pool)
        state = None if self._state is None else self._state_after(t.name, prod, atoms, vocabulary)
        return KnowledgeStructure._derived(self, prod.law, None, vocabulary=tuple(vocabulary), frame=frame,
                                           state=state)

    def _state_after(self, name: str, prod: Product, atoms: Mapping[s.Atom, str],
                     vocabulary: list[s.Atom]) -> frozenset[s.Atom] | None:
        """The actual state after the action ``name`` whose product is ``prod``: the one state of the
        product law with the old state's values (the changed atoms' in their copies) and a designated
        event; ``None`` if there are several."""
        assert self._state is not None
        old_value = dict(prod.copies)
        fixed = {old_value.get(a, self._frame.atoms[a]): a in self._state for a in self._vocabulary}
        here = prod.law & prod.designated & self._manager.cube(fixed)
        found = list(islice(self._manager.assignments(here, [atoms[a] for a in vocabulary]), 2))
        if not found:
            raise ActionError(f"action {name!r} cannot happen: no designated event's precondition holds at the "
                              "actual state")
        if len(found) > 1:
            return None
        return frozenset(a for a in vocabulary if found[0][atoms[a]])

    # -- pictures -------------------------------------------------------------------------------------
    def diagram(self, formula: s.Formula | str | None = None, actions: Actions | None = None) -> Diagram:
        """The BDD of the law (and, given a formula, of the states where it holds) as a picture's data,
        each level marked with the agents that observe its atom (:mod:`del_core.symbolic.diagram`).

        >>> d = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"]}).diagram("K[a] p")
        >>> [name for name, _ in d.roots], len(d), d.ruler()
        (['law', 'law & K[a] p'], 3, ['p  (seen by a)', 'q  (seen by nobody)'])
        """
        roots = [("law", self._law)]
        if formula is not None:
            f = as_formula(formula)
            roots.append((f"law & {f}", self.truth(f, actions) & self._law))
        atoms = {self._frame.atoms[a]: str(a) for a in self._vocabulary}
        observed = {agent: tuple(seen) for agent, seen in self._frame.observed.items()}
        return bdd_diagram(self._manager, roots, atoms, observed,
                           notes=[f"{len(self)} states of {len(self._vocabulary)} atoms"])

    def _repr_svg_(self) -> str:
        """For Jupyter: the explicit model's picture up to :data:`PICTURE_STATES` states, else the law's BDD."""
        if 0 < len(self) <= PICTURE_STATES:
            svg = self.to_model()._repr_svg_()
            if svg is not None:
                return svg
        return diagram_svg(self.diagram())

    # -- conversion -----------------------------------------------------------------------------------
    def formula_of(self, bdd: Node, *, max_size: int = 200_000) -> s.Formula:
        """A BDD over the vocabulary written as a formula (:func:`del_core.symbolic.laws.bdd_formula`).

        >>> ks = KnowledgeStructure(["p", "q"], "p <-> q", {})
        >>> str(ks.formula_of(ks.law)), str(ks.formula_of(ks.manager.true))
        ('p & q | ~p & ~q', 'true')
        """
        atoms = {self._frame.atoms[a]: a for a in self._vocabulary}
        return bdd_formula(self._manager, bdd, atoms, max_size=max_size)

    def to_model(self, *, max_states: int = 1 << 16) -> KripkeModel:
        """The explicit S5 model: a world per state (named by its true atoms, ``{}`` for none), agent i's
        partition by the values of its observed atoms, the actual state designated (or every state);
        see :func:`del_core.symbolic.conversion.explicit_model`.

        >>> m = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"]}, state=["p"]).to_model()
        >>> list(m.worlds), m.designated, m.holds("~K[a] q & K[a] p")
        (['{p}', '{q}', '{p,q}'], ('{p}',), True)
        """
        count = len(self)
        if count > max_states:
            raise StructureSizeError(f"the structure has {count} states; to_model builds at most {max_states} "
                                     "(pass max_states= to allow more)")
        if count == 0:
            raise SymbolicError("the law has no state: an explicit model needs at least one world")
        return explicit_model(self._vocabulary, self.states(), self.observables, actual=self.state)

    @classmethod
    def from_model(cls, model: KripkeModel, *, backend: str | None = None) -> KnowledgeStructure:
        """The knowledge structure of an S5 model (see :func:`del_core.symbolic.conversion.structure_data`).
        The designated world, if there is exactly one, becomes the actual state.

        >>> from del_core.examples import muddy_children
        >>> ks = KnowledgeStructure.from_model(muddy_children.model(3, [1, 2]))
        >>> [str(a) for a in ks.vocabulary], sorted(map(str, ks.observables["c1"])), sorted(ks.state)
        (['m1', 'm2', 'm3'], ['m2', 'm3'], ['m1', 'm2'])
        """
        return cls._from_data(structure_data(model), backend)

    @classmethod
    def from_model_states(cls, model: KripkeModel, *, backend: str | None = None
                          ) -> tuple[KnowledgeStructure, list[frozenset[str]]]:
        """:meth:`from_model`, and the state of each world (in world index order)."""
        data = structure_data(model)
        return cls._from_data(data, backend), [frozenset(str(a) for a in row) for row in data.states]

    @classmethod
    def _from_data(cls, data: StructureData, backend: str | None) -> KnowledgeStructure:
        return cls.from_states(data.vocabulary, data.states, data.observables, state=data.state, backend=backend)


def _transformers(actions: Actions | None) -> dict[str, KnowledgeTransformer]:
    if not actions:
        return {}
    found: dict[str, KnowledgeTransformer] = {}
    stack: list[tuple[str, Any]] = list(actions.items())
    while stack:
        name, action = stack.pop()
        t = as_transformer(action)
        if name in found:
            continue
        found[name] = t
        stack.extend(t.requires.items())
    return found
