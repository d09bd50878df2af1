"""Log-odds occupancy grids: exact Bayes, convergence, merging, and frontier detection."""

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from robotics_adapter.config import MappingConfig
from robotics_adapter.geometry import GridSpec
from robotics_adapter.mapping import TeamMaps, frontier_mask, logit, merge_log_odds

CONFIG = MappingConfig()


def _bayes(p_hit: float, p_miss: float, hits: list[bool]) -> float:
    """The posterior of 'occupied' from a 0.5 prior, by Bayes' rule on the inverse sensor model."""
    odds = 1.0
    for h in hits:
        p = p_hit if h else p_miss
        odds *= p / (1 - p)
    return odds / (1 + odds)


@given(st.lists(st.booleans(), min_size=1, max_size=12))
def test_log_odds_update_is_exact_bayes_within_the_clamp(hits):
    maps = TeamMaps(GridSpec(1, 1, 1.0), 1, MappingConfig(clamp_log_odds=50.0))
    none, cell = np.array([], dtype=int), np.array([0])
    for h in hits:
        maps.update(free=none if h else cell, hit=cell if h else none)
    got = float(maps.view(0).probability[0, 0])
    assert np.isclose(got, _bayes(CONFIG.p_hit, CONFIG.p_miss, hits), rtol=1e-4)


def test_repeated_noisy_observations_converge_to_the_truth():
    rng = np.random.default_rng(0)
    maps = TeamMaps(GridSpec(1, 2, 1.0), 1, CONFIG)
    for _ in range(200):  # cell 0 occupied, cell 1 free; the sensor is right 80 % of the time
        says = [rng.random() < 0.8, rng.random() >= 0.8]
        maps.update(free=np.array([k for k in (0, 1) if not says[k]], dtype=int),
                    hit=np.array([k for k in (0, 1) if says[k]], dtype=int))
    p = maps.view(0).probability[0]
    assert p[0] > 0.99 and p[1] < 0.01
    assert maps.view(0).occupied[0, 0] and maps.view(0).free[0, 1]
    assert np.all(np.abs(maps.log_odds) <= CONFIG.clamp_log_odds + 1e-6)


def test_one_observation_makes_a_cell_known():
    maps = TeamMaps(GridSpec(1, 3, 1.0), 1, CONFIG)
    assert maps.view(0).unknown.all()
    maps.update(free=np.array([0]), hit=np.array([1]))
    assert maps.view(0).known.tolist() == [[True, True, False]]
    assert logit(CONFIG.p_known) < logit(CONFIG.p_hit)


def test_merge_is_idempotent_commutative_and_keeps_confidence():
    rng = np.random.default_rng(1)
    a, b = rng.normal(0, 2, size=(2, 5, 5))
    ab, ba = merge_log_odds(np.stack([a, b])), merge_log_odds(np.stack([b, a]))
    assert np.array_equal(ab, ba)
    assert np.array_equal(merge_log_odds(np.stack([ab, a])), ab)
    assert np.all(np.abs(ab) >= np.maximum(np.abs(a), np.abs(b)) - 1e-12)


def test_team_merge_shares_the_map_within_a_group_only():
    maps = TeamMaps(GridSpec(2, 2, 1.0), 3, CONFIG)
    maps.update(free=np.array([0]), hit=np.array([4 + 3]))  # robot 0 sees cell 0 free, robot 1 sees cell 3 occupied
    maps.merge([0, 1])
    assert maps.view(0).free[0, 0] and maps.view(0).occupied[1, 1]
    assert np.array_equal(maps.log_odds[0], maps.log_odds[1])
    assert maps.view(2).unknown.all()


def test_frontier_on_a_hand_made_map():
    free = np.array([[1, 1, 1, 0],
                     [1, 1, 1, 0],
                     [1, 1, 1, 0],
                     [0, 0, 0, 0]], dtype=bool)
    unknown = np.zeros((4, 4), dtype=bool)
    unknown[:, 3] = True
    unknown[3, 0] = True  # row 3 is otherwise known occupied
    expected = np.array([[0, 0, 1, 0],
                         [0, 0, 1, 0],
                         [1, 0, 1, 0],
                         [0, 0, 0, 0]], dtype=bool)
    assert np.array_equal(frontier_mask(free, unknown), expected)


@given(st.integers(0, 2**32 - 1))
def test_frontier_matches_its_definition(seed):
    rng = np.random.default_rng(seed)
    state = rng.integers(0, 3, size=(7, 9))  # 0 unknown, 1 free, 2 occupied
    free, unknown = state == 1, state == 0
    got = frontier_mask(free, unknown)
    for r in range(7):
        for c in range(9):
            near = any(0 <= r + dr < 7 and 0 <= c + dc < 9 and unknown[r + dr, c + dc]
                       for dr, dc in ((0, 1), (1, 0), (0, -1), (-1, 0)))
            assert got[r, c] == (free[r, c] and near)


def test_merge_keeps_the_most_confident_value_ties_to_the_larger():
    """The merge by its definition: the value of largest magnitude, of two opposite ones the positive."""
    rng = np.random.default_rng(3)
    stack = rng.choice(np.float32([-6.0, -0.8473, 0.0, 0.8473, 6.0, 2.5, -2.5]), size=(5, 40, 40))
    stack[2:] += rng.normal(0.0, 1.0, size=(3, 40, 40)).astype(np.float32)
    pick = np.abs(stack)
    for k in range(1, 6):
        merged = merge_log_odds(stack[:k])
        assert merged.dtype == np.float32
        assert np.array_equal(merged, np.where(pick[:k] == pick[:k].max(axis=0), stack[:k], -np.inf).max(axis=0))


def test_one_cell_is_a_frontier_as_the_whole_mask_says():
    rng = np.random.default_rng(4)
    threshold = logit(CONFIG.p_known)
    values = np.float32([-6.0, -threshold, -0.4, 0.0, threshold, 2.0])
    grid = GridSpec(9, 11, 1.0)
    for _ in range(20):
        omap = TeamMaps(grid, 1, CONFIG).view(0)
        omap.log_odds[:] = rng.choice(values, size=grid.shape)
        mask = omap.frontiers()
        assert [omap.is_frontier((r, c)) for r in range(9) for c in range(11)] == mask.reshape(-1).tolist()
