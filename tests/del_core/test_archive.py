"""The model archive gives back what it was given, and one digest per content."""

from __future__ import annotations

import copy
import pickle

import numpy as np
from hypothesis import given, settings

from del_core.io.archive import ModelArchive
from tests.strategies import kripke_models


def _same(a, b) -> None:
    assert list(a.worlds) == list(b.worlds) and a.agents == b.agents and a.atoms == b.atoms
    assert a.designated_indices.tolist() == b.designated_indices.tolist()
    for atom in a.atoms:
        assert a.truth(atom).tolist() == b.truth(atom).tolist()
    for agent in a.agents:
        assert a.knowledge(agent).pairs()[0].tolist() == b.knowledge(agent).pairs()[0].tolist()
        assert a.knowledge(agent).pairs()[1].tolist() == b.knowledge(agent).pairs()[1].tolist()
        ra, rb = a.plausibility(agent), b.plausibility(agent)
        assert (ra is None) == (rb is None) and (ra is None or (ra.tolist() == rb.tolist() and ra.dtype == rb.dtype))
        assert a.belief(agent).pairs()[1].tolist() == b.belief(agent).pairs()[1].tolist()


@settings(max_examples=60, deadline=None)
@given(kripke_models(max_worlds=6))
def test_round_trip_and_one_digest_per_content(model):
    archive = ModelArchive(decoded=0)  # every get decodes
    key = archive.put(model)
    back = archive.get(key)
    _same(back, model)
    assert not any(v.flags.writeable for v in back.valuation.values())  # read-only, as models keep them
    assert archive.put(copy.deepcopy(model)) == key and archive.put(back) == key
    assert len(archive) == 1
    assert pickle.loads(pickle.dumps(back)).holds("true")


def test_other_arrays_keep_numpy_pickling():
    archive = ModelArchive()
    odd = {"fortran": np.asfortranarray(np.arange(6).reshape(2, 3)), "objects": np.array([None, "x"])}
    back = archive.get(archive.put(odd))
    assert back["fortran"].tolist() == odd["fortran"].tolist() and back["objects"].tolist() == [None, "x"]
