"""The dense fast paths for small models agree with the sparse general ones (same answers, bit for bit)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from del_core.explicit import kripke, relations
from del_core.explicit.relations import EdgeRelation, union_reachability
from tests.strategies import kripke_models, relations_over


@st.composite
def reachability_inputs(draw: st.DrawFn):
    size = draw(st.integers(1, 9))
    rels = draw(st.lists(relations_over(size), min_size=1, max_size=3))
    bad = np.array(draw(st.lists(st.booleans(), min_size=size, max_size=size)))
    alive = draw(st.none() | st.lists(st.booleans(), min_size=size, max_size=size).map(np.array))
    return rels, bad, alive


@settings(max_examples=150, deadline=None)
@given(reachability_inputs())
def test_dense_reachability_equals_the_sparse_search(data):
    rels, bad, alive = data
    dense = union_reachability(rels, bad, alive)
    saved = relations.DENSE_LIMIT
    relations.DENSE_LIMIT = 0
    try:
        sparse = union_reachability(rels, bad, alive)
    finally:
        relations.DENSE_LIMIT = saved
    assert dense.tolist() == sparse.tolist()


@settings(max_examples=100, deadline=None)
@given(kripke_models(max_worlds=7))
def test_dense_generated_submodel_equals_the_sparse_one(model):
    dense = model.generated_submodel()
    saved = kripke.DENSE_LIMIT, relations.DENSE_LIMIT
    kripke.DENSE_LIMIT = relations.DENSE_LIMIT = 0
    try:
        sparse = model.generated_submodel()
    finally:
        kripke.DENSE_LIMIT, relations.DENSE_LIMIT = saved
    assert list(dense.worlds) == list(sparse.worlds)
    assert list(dense.designated) == list(sparse.designated)


@given(st.lists(st.tuples(st.integers(0, 5), st.integers(0, 5)), max_size=20))
def test_pairs_build_the_same_relation_as_a_sparse_matrix(pairs):
    from scipy import sparse

    src = np.array([p[0] for p in pairs], dtype=np.int64)
    dst = np.array([p[1] for p in pairs], dtype=np.int64)
    built = EdgeRelation.from_pairs(src, dst, 6)
    matrix = sparse.csr_array((np.ones(len(pairs), dtype=bool), (src, dst)), shape=(6, 6))
    reference = EdgeRelation.from_sparse(matrix)
    assert built.indptr.tolist() == reference.indptr.tolist()
    assert built.indices.tolist() == reference.indices.tolist()


@settings(max_examples=150, deadline=None)
@given(kripke_models(max_worlds=8))
def test_dense_bisimulation_refinement_equals_the_hashed_one(model):
    """Same partition in every round (up to block numbering), with or without plausibility levels."""
    from del_core.explicit import bisimulation

    structure = bisimulation._structure(model)
    initial = bisimulation._valuation_classes(model, equal_ranks=True)
    dense = bisimulation._refine(structure, initial, np.random.default_rng(0))
    saved = bisimulation.DENSE_LIMIT
    bisimulation.DENSE_LIMIT = 0
    try:
        hashed = bisimulation._refine(structure, initial, np.random.default_rng(0))
    finally:
        bisimulation.DENSE_LIMIT = saved
    assert len(dense) == len(hashed)
    for a, b in zip(dense, hashed, strict=True):  # one bijection between block ids per round
        assert len(set(zip(a.tolist(), b.tolist(), strict=True))) == len(set(a.tolist())) == len(set(b.tolist()))


@given(st.lists(st.integers(-5, 5) | st.integers(-2**40, 2**40), max_size=12))
def test_dense_ranks_equal_the_inverse_of_unique(values):
    array = np.array(values, dtype=np.int64)
    expected = np.unique(array, return_inverse=True)[1].reshape(-1)
    assert relations.dense_ranks(array).tolist() == expected.tolist()


@settings(max_examples=100, deadline=None)
@given(kripke_models(max_worlds=9))
def test_valuation_kinds_equal_unique_rows(model):
    from del_core.explicit.pointed import _valuation_kinds

    atoms = sorted(model.atoms, key=str)
    table = np.stack([model.truth(a) for a in atoms], axis=1)
    _, first, kind = np.unique(table, axis=0, return_index=True, return_inverse=True)
    got_first, got_kind = _valuation_kinds(model, atoms)
    assert got_first.tolist() == first.tolist() and got_kind.tolist() == kind.reshape(-1).tolist()
