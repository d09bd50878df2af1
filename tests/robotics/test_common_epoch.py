"""What the common belief says each teammate has seen, against an independent replay of its route."""

from __future__ import annotations

import numpy as np
import pytest

from robotics_adapter.config import Scenario, WorldConfig
from robotics_adapter.epistemic.common import _RAYS, CommonEpoch
from robotics_adapter.sensing import cast_rays
from robotics_adapter.simulator import Simulator


@pytest.mark.parametrize(("seed", "b"), [(0, None), (1, None), (2, None), (0, 1), (1, 0)])
def test_a_particle_has_seen_what_the_route_shows_up_to_it(seed: int, b: int | None) -> None:
    sim = Simulator(Scenario(world=WorldConfig(width_m=30, height_m=30, obstacles_min=2, obstacles_max=4)), seed=seed)
    info = sim.info
    epoch = CommonEpoch.from_snapshot(info, 0.0, sim.positions, sim.speeds, sim.maps.log_odds[0])
    occupied = epoch.map.occupied.copy()  # (predicted scans only add free cells: the obstacles stay put)
    cells = info.grid.rows * info.grid.cols
    before = [epoch.seen_by(j, b) for j in range(len(info.team))]
    epoch.advance_to(12.0)
    assert np.array_equal(epoch.map.occupied, occupied)
    for j in range(len(info.team)):
        seen = epoch.seen_by(j, b)
        reach = min(epoch.travelled[j], epoch.factors[-1 if b is None else b] * epoch.speeds[j] * 12.0)
        route = np.array([xy for xy, s in zip(epoch._trail_xy[j], epoch._trail_s[j], strict=True) if s <= reach + 1e-9])
        replay = np.zeros(cells, dtype=bool)
        replay[cast_rays(occupied, info.grid, route, info.lidar_range_m, _RAYS, 0.5).free % cells] = True
        assert np.array_equal(seen.reshape(-1), replay)
        assert (seen >= before[j]).all() and seen.sum() > before[j].sum()  # it grows as the particle moves on
        assert epoch.map.free[seen].all()                                    # and is free on the common map
