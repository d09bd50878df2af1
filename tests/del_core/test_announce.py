"""``KripkeModel.announce``: the public announcement ``[!f]`` as a method, like ``KnowledgeStructure.announce``."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

from del_core.errors import ModelError
from del_core.language import syntax as s
from tests.strategies import kripke_models, static_formulas


@given(kripke_models(), static_formulas(), static_formulas())
def test_announce_then_ask_is_the_announcement_modality(model, announced, then):
    truth = model.truth_vector(announced)
    expected = model.truth_vector(s.Announce(announced, then))
    if truth.any():
        after = model.announce(announced)
        kept = np.flatnonzero(truth)
        assert list(after.worlds) == [model.worlds[int(i)] for i in kept]
        assert np.array_equal(after.truth_vector(then), expected[kept])
    assert expected[~truth].all()  # [!f] g holds vacuously where f fails


@given(kripke_models())
def test_announcing_a_falsehood_everywhere_is_a_model_error(model):
    with pytest.raises(ModelError, match="holds at no world"):
        model.announce(s.BOTTOM)


def test_the_muddy_children_father_announcement():
    from del_core.examples import muddy_children

    model = muddy_children.model(3, [1, 2])
    after = model.announce("m1 | m2 | m3")
    assert after.size == model.size - 1 and after.holds("~K[c1] m1 & ~K[c2] m2")
