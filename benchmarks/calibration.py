"""How fast this machine is against the one the speed targets were set on.

Speed targets (``50x real time``, ``100 ms``) hold on the reference machine, the 2-core machine of
2026-12-19. Elsewhere a figure is judged by the same program's time divided by :func:`machine_factor`:
this fixed workload's time here over its time there. The workload mixes what the simulator does (a
heap-driven grid search in pure Python and many small numpy operations); never change it, or the
reference time below no longer applies.

``REFERENCE_S`` was not measured on the reference machine (it was gone when the calibration was written):
it is this workload's best time on the machine of 2026-12-24 (115 ms, run after the program below)
divided by 3.1, the ratio of one program's speeds on the two machines (the 8-robot missions of
``benchmarks/epistemic.py`` table 2 with the code of 2026-12-19, commit ea8852c: 26.1x real time there,
8.4x here). Run it beside the figure it judges: this machine's speed drifts (the same workload took
115 to 200 ms within minutes).

    python benchmarks/calibration.py
"""

from __future__ import annotations

import heapq
import math
import time

import numpy as np

REFERENCE_S = 0.037
"""The workload's best wall time on the reference machine (estimated, see the module docstring)."""


def _grid_search(size: int = 70) -> float:
    blocked = np.random.default_rng(0).random((size, size)) < 0.25
    blocked[0, 0] = blocked[-1, -1] = False
    open_cells = (~blocked).ravel().tolist()
    cost = [math.inf] * (size * size)
    cost[0] = 0.0
    heap = [(0.0, 0)]
    while heap:
        d, cur = heapq.heappop(heap)
        if d > cost[cur]:
            continue
        r, c = divmod(cur, size)
        for dr, dc, w in ((0, 1, 1.0), (1, 0, 1.0), (0, -1, 1.0), (-1, 0, 1.0), (1, 1, 1.4142), (-1, -1, 1.4142)):
            rr, cc = r + dr, c + dc
            if 0 <= rr < size and 0 <= cc < size and open_cells[rr * size + cc] and d + w < cost[rr * size + cc]:
                cost[rr * size + cc] = d + w
                heapq.heappush(heap, (d + w, rr * size + cc))
    return cost[-1]


def _small_arrays(n: int = 3000) -> float:
    rng = np.random.default_rng(1)
    window = rng.random((9, 9)) < 0.3
    total = 0.0
    for i in range(n):
        rows, cols = np.nonzero(window)
        away = np.stack([cols + 0.5, rows + 0.5], axis=-1) - (i % 9)
        d = np.maximum(np.hypot(away[:, 0], away[:, 1]), 1e-3)
        total += float(d.min())
    return total


def workload() -> float:
    """The fixed workload (its result only keeps the work from being optimised away)."""
    return _grid_search() + _small_arrays()


def workload_time(repeat: int = 5) -> float:
    """Best wall time of :func:`workload` over ``repeat`` runs."""
    best = math.inf
    for _ in range(repeat):
        start = time.perf_counter()
        workload()
        best = min(best, time.perf_counter() - start)
    return best


def machine_factor(repeat: int = 5) -> float:
    """How many times slower this machine is than the reference (1.0 there; > 1 when slower)."""
    return workload_time(repeat) / REFERENCE_S


def main() -> None:
    t = workload_time()
    print(f"calibration workload: {t * 1000:.1f} ms here, {REFERENCE_S * 1000:.1f} ms on the reference machine "
          f"(estimated): factor {t / REFERENCE_S:.2f}")


if __name__ == "__main__":
    main()
