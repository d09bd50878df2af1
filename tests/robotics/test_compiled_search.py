"""The C grid search (``robotics_adapter/_astar.c``, built by ``hatch_build.py``) gives the Python search's
paths: the same path on every grid, ties included, and ``None`` exactly when there is none."""

from __future__ import annotations

import os

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robotics_adapter import planning
from robotics_adapter.config import Scenario
from robotics_adapter.planning import _compiled_search, _search, compiled_search_available, inflate, joined
from robotics_adapter.world import generate_world

if not compiled_search_available():
    if os.environ.get("CI"):  # CI builds it: its absence there is a broken build, not a skip
        pytest.fail("the C grid search was not built (see hatch_build.py)", pytrace=False)
    pytest.skip("the C grid search was not built (no C compiler when epiplan was installed)",
                allow_module_level=True)


def _python(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    return _search(blocked, start, goal) if joined(blocked, start, goal) else None


def _compiled(blocked: np.ndarray, start: tuple[int, int], goal: tuple[int, int]) -> list[tuple[int, int]] | None:
    return _compiled_search(np.ascontiguousarray(blocked, dtype=bool).tobytes(), blocked.shape, start, goal)


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 40), st.integers(1, 40), st.floats(0.0, 0.6), st.integers(0, 2**32 - 1), st.data())
def test_the_c_search_finds_the_python_searchs_path(rows, cols, density, seed, data):
    rng = np.random.default_rng(seed)
    blocked = rng.random((rows, cols)) < density
    if data.draw(st.booleans()):  # open ground with long equal-cost ties
        blocked[:] = False
    cell = st.tuples(st.integers(0, rows - 1), st.integers(0, cols - 1))
    start, goal = data.draw(cell), data.draw(cell)  # (either may be blocked, as a robot in a margin is)
    assert _compiled(blocked, start, goal) == _python(blocked, start, goal)


@pytest.mark.parametrize("seed", range(6))
def test_on_inflated_mission_maps_the_c_search_finds_the_python_searchs_path(seed):
    world = generate_world(Scenario(seed=seed), np.random.default_rng(seed), np.random.default_rng(seed + 1))
    blocked = inflate(world.occupied, 2.5)
    rng = np.random.default_rng(seed)
    free = np.argwhere(~blocked)
    for k in rng.choice(len(free), size=(12, 2)):
        start, goal = (tuple(int(v) for v in free[i]) for i in k)
        assert _compiled(blocked, start, goal) == _python(blocked, start, goal)


def test_astar_uses_the_c_search_where_it_was_built():
    assert planning.native.LIBRARY is not None and planning.compiled_search_available()
