"""The checker's fast path for small static formulas gives the general labelling's answers, bit for bit."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

from del_core import UnknownAgentError, parse
from del_core.explicit import shallow
from del_core.explicit.checking import evaluate
from del_core.explicit.shallow import shallow_value
from tests.strategies import kripke_models, s5_models, shallow_formulas, static_formulas


def _general(model, formula):
    saved = shallow.SHALLOW_LIMIT
    shallow.SHALLOW_LIMIT = 0  # every formula declined: the labelling
    try:
        return evaluate(model, formula)
    finally:
        shallow.SHALLOW_LIMIT = saved


def _agree(model, formula) -> bool:
    fast = shallow_value(model, formula)
    if fast is None:
        return False
    general = _general(model, formula)
    assert fast.dtype == general.dtype and fast.shape == general.shape
    assert fast.tolist() == general.tolist()
    return True


@settings(max_examples=300, deadline=None)
@given(kripke_models(max_worlds=7), shallow_formulas())
def test_fast_path_agrees_with_the_labelling(model, formula):
    _agree(model, formula)


@settings(max_examples=150, deadline=None)
@given(s5_models(max_worlds=7), static_formulas(max_leaves=6))
def test_fast_path_agrees_or_declines_on_any_static_formula(model, formula):
    _agree(model, formula)


def test_what_the_fast_path_declines():
    from del_core.examples import muddy_children

    m = muddy_children.model(3, muddy=[1, 2])
    assert _agree(m, parse("B[c1] ~m1 & K[c2] (m1 | m2)"))
    for text in ("C[c1,c2] m1", "[!m1] K[c2] m1", "B[c1]{m2} m1", "SB[c1] m1", "K[zed] m1",
                 " & ".join(f"K[c1] m{i % 3 + 1}" for i in range(9))):
        assert shallow_value(m, parse(text)) is None
    with pytest.raises(UnknownAgentError, match="unknown agent"):
        evaluate(m, parse("K[zed] m1"))
    assert evaluate(m, parse("m1 | ~m1")).all() and np.array_equal(evaluate(m, parse("m1")), m.truth("m1"))
