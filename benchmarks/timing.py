"""The best of a few runs, the figure the benchmarks print (the least disturbed by other work).

>>> seconds, value = best(2, lambda: 6 * 7)
>>> value, seconds >= 0.0
(42, True)
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import TypeVar

T = TypeVar("T")


def best(repeat: int, run: Callable[[], T]) -> tuple[float, T]:
    """The least wall time of ``repeat`` (at least one) calls of ``run``, and what the last call gave."""
    times = []
    for _ in range(max(repeat, 1)):
        start = time.perf_counter()
        result = run()
        times.append(time.perf_counter() - start)
    return min(times), result
