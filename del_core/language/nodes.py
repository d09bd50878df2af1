"""Immutable trees with value semantics at any depth: the base of epiplan's formula nodes
(:mod:`del_core.language.syntax`) and of SMCDEL's (:mod:`del_core.smcdel.syntax`).

A node's hash is computed once, when it is built, from its type, its label (the non-node data: an
agent, an atom name...) and its children's hashes; equality compares with an explicit stack, so a
formula nested a million deep hashes and compares without recursion.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True, slots=True, eq=False)
... class Leaf(Node):
...     name: str
...     def _label(self): return (self.name,)
>>> Leaf("p") == Leaf("p"), hash(Leaf("p")) == hash(Leaf("p")), Leaf("p") == Leaf("q")
(True, True, False)
"""

from __future__ import annotations

from typing import Any

__all__ = ["Node"]


class Node:
    """Base of tree nodes: subclasses are frozen dataclasses (``eq=False``) that say their
    :meth:`children` and :meth:`_label`."""

    __slots__ = ("_hash",)
    _hash: int

    def children(self) -> tuple[Node, ...]:
        """The direct sub-trees, left to right."""
        return ()

    def _label(self) -> tuple[Any, ...]:
        """The node's non-node data, used by equality and hashing."""
        return ()

    def __post_init__(self) -> None:
        self._seal()

    def _seal(self) -> None:
        """Compute the hash (once: the node is immutable)."""
        child_hashes = tuple(c._hash for c in self.children())
        object.__setattr__(self, "_hash", hash((type(self).__name__, self._label(), child_hashes)))

    def __hash__(self) -> int:
        return self._hash

    def __eq__(self, other: object) -> bool:
        if self is other:
            return True
        if not isinstance(other, Node):
            return NotImplemented
        stack: list[tuple[Node, Node]] = [(self, other)]
        while stack:
            a, b = stack.pop()
            if a is b:
                continue
            if type(a) is not type(b) or a._hash != b._hash or a._label() != b._label():
                return False
            stack.extend(zip(a.children(), b.children(), strict=True))
        return True

    def __ne__(self, other: object) -> bool:
        result = self.__eq__(other)
        return result if result is NotImplemented else not result
