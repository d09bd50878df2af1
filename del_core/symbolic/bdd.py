"""The BDD layer of the symbolic backend: one manager per family of knowledge structures.

We use the ``dd`` package: ``dd.cudd`` (Cython bindings of CUDD, bundled in ``dd``'s wheels) when it
imports, else the pure-Python ``dd.autoref``; ``EPIPLAN_BDD=autoref`` (or ``cudd``) forces a choice.
Both backends answer the same questions (tested); CUDD is 3 to 25 times faster on the benchmarks
(``benchmarks/symbolic.py --backend autoref``). dd.autoref recurses once per BDD level, so a
manager on it raises Python's recursion limit for thousands of variables (see ``_deep_enough``).

Variable order
--------------
A BDD variable is declared for each atom in the order of the structure's ``vocabulary`` (the first
atom is the top of the diagrams) and CUDD's dynamic reordering is switched **off**, so the order is
the one the caller chose, every run takes the same time, and results never depend on when CUDD
decided to sift. Sifting was measured on the dining cryptographers at n = 40 (821 variables) and
costs far more than it saves there: from the order with each coin after the first of its two
cryptographers, CUDD's automatic reordering built the conjunction of ``~K[ck] (paid(1) <-> coin(1,
k))`` for 10 values of k in 3.5 s and for 20 in 29 s (the order below: all 39 in 0.023 s); one group
sifting of the whole manager took 6 s, one of its 16 heaviest variables 0.4 s, after which the next
conjuncts blew up again. :meth:`Manager.reorder` sifts once on request. The puzzles of
:mod:`del_core.examples` choose their vocabularies so that atoms that constrain each other
are neighbours: each dining cryptographer's payment bit is followed by the coins it shares with the
earlier ones; Sum and Product puts the sum's bits first, then the bits
of x and y interleaved, then the product's (its law has 12,532 nodes; 21,000-23,000 in SMCDEL's
order x, y, s, p); muddy children and the drinking logicians are symmetric, so any order is as good.
Atoms added later (event atoms of knowledge transformers, copies of atoms changed by postconditions)
are declared after all others, at the bottom of the order: they are few and each depends on the
atoms above it. Variables that exist only while a formula is evaluated (the events of ``[act] f``)
come from a pool shared by all contexts of the same depth, so evaluating many actions does not grow
the manager.

BDD variable names are internal (``v0``, ``v1``... for atoms; ``h0``, ``h1``... for the pool); the
structure maps atoms to them, so any atom the formula language can write (``muddy(1)``,
``status(ugv1, exploring)``) is a vocabulary atom.
"""

from __future__ import annotations

import logging
import os
import sys
import weakref
from collections.abc import Callable, Container, Iterable, Iterator, Mapping
from typing import Any, TypeVar

from del_core.symbolic.errors import SymbolicError

T = TypeVar("T")

__all__ = ["Manager", "backend_name", "available_backends"]

log = logging.getLogger(__name__)

Node = Any  # a dd Function (dd.cudd.Function or dd.autoref.Function)

_EXACT_LIMIT = 2.0**52  # CUDD counts in doubles: above this the count is recomputed exactly


def _dd(backend: str) -> Any:
    """The dd module of a backend, ``dd.cudd`` or ``dd.autoref`` (``ImportError`` if it does not import)."""
    if backend == "cudd":
        import dd.cudd  # compiled CUDD bindings: absent from some platforms' wheels, so tried when asked for

        return dd.cudd
    import dd.autoref  # the pure-Python fallback: imported only when chosen, or when CUDD is missing

    return dd.autoref


def available_backends() -> tuple[str, ...]:
    """The dd backends that import here, fastest first."""
    found = []
    try:
        _dd("cudd")
        found.append("cudd")
    except ImportError:  # pragma: no cover - depends on the platform's wheel
        pass
    _dd("autoref")
    found.append("autoref")
    return tuple(found)


def backend_name(preferred: str | None = None) -> str:
    """The backend a new manager uses: ``preferred``, else ``$EPIPLAN_BDD``, else the fastest available."""
    choice = preferred or os.environ.get("EPIPLAN_BDD") or None
    backends = available_backends()
    if choice is None:
        return backends[0]
    if choice not in ("cudd", "autoref"):
        raise SymbolicError(f"unknown BDD backend {choice!r}: use 'cudd' or 'autoref'")
    if choice not in backends:  # pragma: no cover - depends on the platform's wheel
        log.warning("dd.cudd does not import here; using dd.autoref")
        return "autoref"
    return choice


_CUDD_CLASS: Any = None


def _cudd_manager_class() -> Any:
    """``dd.cudd.BDD`` remembering the cubes it quantifies over.

    dd builds the cube of the quantified variables on every ``exist``/``forall``/``and_exists`` call
    (a Python loop over the names); knowledge quantifies over the same "atoms the agent does not
    observe" again and again, thousands of them in the dining cryptographers, so the cube is kept.
    """
    global _CUDD_CLASS
    if _CUDD_CLASS is None:
        base: Any = _dd("cudd").BDD

        class CachingBDD(base):  # type: ignore[misc]
            # The cubes live in the Manager, which the BDD sees through a weak reference: a BDD that
            # held its cubes would be in a reference cycle with them, and CUDD refuses to be freed
            # by the garbage collector before its nodes are.
            owner: Any = None

            def cube(self, dvars: Any) -> Any:
                manager = None if self.owner is None else self.owner()
                if manager is not None and isinstance(dvars, set | frozenset):
                    key = frozenset(dvars)
                    found = manager._cubes.get(key)
                    if found is None:
                        found = manager._cubes[key] = base.cube(self, dvars)
                    return found
                return base.cube(self, dvars)

        _CUDD_CLASS = CachingBDD
    return _CUDD_CLASS


class Manager:
    """A dd BDD manager with epiplan's conventions: fixed variable order, exact counts, pooled variables."""

    def __init__(self, backend: str | None = None) -> None:
        self.backend = backend_name(backend)
        if self.backend == "cudd":
            # 256 MiB sets CUDD's table-growth policy (not a cap); CUDD's default 1 GiB costs 25 ms to
            # set up, which a test creating hundreds of small structures pays every time
            self.bdd: Any = _cudd_manager_class()(memory_estimate=2**28, initial_cache_size=2**16)
            self.bdd.owner = weakref.ref(self)
            self.bdd.configure(reordering=False)
            self._cudd: Any = _dd("cudd")
        else:
            self.bdd = _dd("autoref").BDD()
            self.bdd.configure(reordering=False)
            self._cudd = None
        self.true: Node = self.bdd.true
        self.false: Node = self.bdd.false
        self._next_atom_var = 0
        self._pool: list[str] = []
        self._vars: dict[str, Node] = {}
        self._cubes: dict[frozenset[str], Node] = {}  # (see _cudd_manager_class)

    # -- variables ---------------------------------------------------------------------------------
    def new_variables(self, count: int) -> list[str]:
        """Declare ``count`` fresh atom variables at the bottom of the order."""
        names = [f"v{self._next_atom_var + i}" for i in range(count)]
        self._next_atom_var += count
        self.bdd.declare(*names)
        self._deep_enough()
        return names

    def _deep_enough(self) -> None:
        """dd.autoref's operations recurse once per BDD level: with thousands of variables they need
        more than Python's default 1,000 frames. Raise the limit to 4 per variable plus 2,000 (never
        lower it); Python 3.11+ runs Python-to-Python calls without growing the C stack."""
        if self._cudd is None:
            needed = 4 * self.declared + 2000
            if sys.getrecursionlimit() < needed:
                log.info("dd.autoref: raising the recursion limit to %d for %d variables", needed, self.declared)
                sys.setrecursionlimit(needed)

    def pooled(self, start: int, count: int) -> list[str]:
        """Pool variables ``start .. start+count-1`` (declared on first use, at the bottom)."""
        while len(self._pool) < start + count:
            name = f"h{len(self._pool)}"
            self.bdd.declare(name)
            self._pool.append(name)
            self._deep_enough()
        return self._pool[start:start + count]

    def var(self, name: str) -> Node:
        node = self._vars.get(name)
        if node is None:
            node = self._vars[name] = self.bdd.var(name)
        return node

    @property
    def declared(self) -> int:
        return len(self.bdd.vars)

    def reorder(self) -> None:
        """Sift the variable order once now (CUDD's group sifting; dd.autoref's Rudell sifting, slow
        beyond a few hundred variables). Every diagram keeps its function and stays valid; only
        their sizes and the order of :meth:`assignments` and written laws change. Never automatic:
        see "Variable order" above."""
        if self.declared > 1:  # one variable has one order (and dd.autoref's sifting needs two)
            _dd(self.backend).reorder(self.bdd)

    # -- operations --------------------------------------------------------------------------------
    def exist(self, names: frozenset[str], u: Node) -> Node:
        return self.bdd.exist(names, u) if names else u

    def forall(self, names: frozenset[str], u: Node) -> Node:
        return self.bdd.forall(names, u) if names else u

    def and_exists(self, u: Node, v: Node, names: frozenset[str]) -> Node:
        r"""``\E names: u & v`` in one pass where the backend has it (CUDD's AndAbstract)."""
        if not names:
            return u & v
        if self._cudd is not None:
            return self._cudd.and_exists(u, v, names)
        return self.bdd.exist(names, u & v)

    def box(self, law: Node, u: Node, names: frozenset[str]) -> Node:
        r"""``\A names: law -> u``, i.e. ``~ \E names: law & ~u``."""
        return ~self.and_exists(law, ~u, names)

    def rename(self, u: Node, mapping: dict[str, str]) -> Node:
        return self.bdd.let(mapping, u) if mapping else u

    def cube(self, assignment: dict[str, bool]) -> Node:
        """The conjunction of literals ``name`` / ``~name``."""
        return self.bdd.cube(assignment) if assignment else self.true

    def value_at(self, u: Node, true: Container[str]) -> bool:
        """``u`` at the assignment making exactly the variables in ``true`` true (one path down)."""
        while u.var is not None:
            child = u.high if u.var in true else u.low
            u = ~child if u.negated else child  # (see cofactors)
        return bool(u == self.true)

    def support(self, u: Node) -> set[str]:
        return set(self.bdd.support(u))

    def size(self, u: Node) -> int:
        """The number of nodes of the diagram."""
        return int(u.dag_size)

    def count(self, u: Node, variables: int) -> int:
        """The number of assignments to ``variables`` variables satisfying ``u`` (its support must lie
        among them); exact at any size."""
        if u == self.false:
            return 0
        approx = self.bdd.count(u, nvars=variables)
        if approx < _EXACT_LIMIT:
            return int(round(approx))
        return self._exact_count(u) >> (self.declared - variables)

    def _exact_count(self, root: Node) -> int:
        """Satisfying assignments over every declared variable, by one pass over the nodes (iterative)."""
        n = self.declared

        def count(u: Node, low: tuple[int, int], high: tuple[int, int]) -> tuple[int, int]:
            """(assignments to the variables from u's level down, u's level)."""
            (c_low, l_low), (c_high, l_high), level = low, high, int(u.level)
            return (c_low << (l_low - level - 1)) + (c_high << (l_high - level - 1)), level

        total, level = self.fold(root, (0, n), (1, n), count)
        return total << level

    def fold(self, root: Node, false: T, true: T, combine: Callable[[Node, T, T], T]) -> T:
        """Bottom-up over the nodes of ``root``: ``combine(u, value of u's low, value of u's high)``
        once per node, the constants valued ``false`` and ``true`` (iterative: any depth)."""
        values: dict[Node, T] = {self.false: false, self.true: true}
        stack = [root]
        while stack:
            u = stack[-1]
            if u in values:
                stack.pop()
                continue
            low, high = self.cofactors(u)
            missing = [c for c in (low, high) if c not in values]
            if missing:
                stack.extend(missing)
                continue
            values[u] = combine(u, values[low], values[high])
            stack.pop()
        return values[root]

    def copy_from(self, source: Manager, u: Node, names: Mapping[str, str]) -> Node:
        """The function ``u`` of ``source``'s diagrams built in this manager, each variable ``x`` of its
        support renamed to ``names[x]`` (one ``ite`` per node, iterative: any depth).

        >>> a, b = Manager(), Manager()
        >>> x, y = a.new_variables(2)
        >>> z, w = b.new_variables(2)
        >>> b.copy_from(a, a.var(x) & ~a.var(y), {x: w, y: z}) == (b.var(w) & ~b.var(z))
        True
        """
        ite = self.bdd.ite
        return source.fold(u, self.false, self.true,
                           lambda node, low, high: ite(self.var(names[node.var]), high, low))

    def cofactors(self, u: Node) -> tuple[Node, Node]:
        """``(u with its top variable false, ... true)`` for a non-constant ``u``. Both backends use
        complement edges: ``low``/``high`` are the regular node's, so a negated edge flips them."""
        low, high = u.low, u.high
        return (~low, ~high) if u.negated else (low, high)

    def assignments(self, u: Node, names: Iterable[str]) -> Iterator[dict[str, bool]]:
        """Every assignment to ``names`` satisfying ``u`` (its support must lie among them)."""
        care = set(names)
        if u == self.false:
            return iter(())
        return self.bdd.pick_iter(u, care_vars=care)
