"""Run the missions of a sweep that are not in its directory yet, in parallel, appending as they finish.

``jobs`` worker processes (a local pool) by default, or an existing ``dask.distributed`` cluster at
``dask`` (the optional ``dask`` extra). How changes nothing in what is written: each record depends only
on the sweep's seed, base scenario and the mission's key.
"""

from __future__ import annotations

import os
import traceback
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Any

from tqdm import tqdm

from del_core.errors import ConfigError
from robotics_adapter.config import Scenario
from robotics_adapter.missions import run_mission
from robotics_adapter.sweep.plan import MissionKey, SweepSpec, fingerprint, sweep_scenario
from robotics_adapter.sweep.store import Store, open_store

__all__ = ["run_sweep", "run_keyed", "longest_first"]


def run_keyed(base: Scenario, seed: int, key: MissionKey) -> dict[str, Any]:
    """One mission's record (never raises: a mission that fails is a record with its error)."""
    try:
        result = run_mission(sweep_scenario(base, seed, key), key.method)
        record: dict[str, Any] = result.to_dict(reproducible=True)
    except Exception as exc:  # noqa: BLE001 - recorded, so that one bad mission does not stop the sweep
        record = {"failed": True, "error": f"{type(exc).__name__}: {exc}",
                  "traceback": traceback.format_exc(limit=6)}
    record["key"] = key.to_dict()
    return record


def _pool(base: Scenario, seed: int, keys: list[MissionKey], jobs: int) -> Iterator[dict[str, Any]]:
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run_keyed, base, seed, key) for key in keys]
        for future in as_completed(futures):
            yield future.result()


def _dask(base: Scenario, seed: int, keys: list[MissionKey], address: str) -> Iterator[dict[str, Any]]:
    try:
        from dask.distributed import Client
        from dask.distributed import as_completed as dask_completed
    except ImportError:
        raise ConfigError('--dask needs dask.distributed: pip install "epiplan[dask]"') from None
    try:
        client = Client(address, timeout="10s")
    except OSError as exc:
        raise ConfigError(f"--dask: cannot reach the scheduler at {address!r} ({exc})") from None
    with client:
        futures = client.map(run_keyed, [base] * len(keys), [seed] * len(keys), keys, pure=False)
        for future in dask_completed(futures):
            yield future.result()


def longest_first(keys: Iterable[MissionKey]) -> list[MissionKey]:
    """The missions in the order that keeps every worker busy to the end (longest expected first: the
    flock's, which move at their slowest member's pace, then by team size and fault count), so that the
    last ones to start are short.

    >>> [(k.team_size, k.method) for k in longest_first([MissionKey(2, 0, 0, "ideal"), MissionKey(8, 0, 0, "ideal"),
    ...                                                   MissionKey(2, 0, 0, "flock")])]
    [(2, 'flock'), (8, 'ideal'), (2, 'ideal')]
    """
    return sorted(keys, key=lambda k: (k.method != "flock", -k.team_size, -k.faults, k))


def run_sweep(spec: SweepSpec, out: Path, *, jobs: int | None = None, dask: str | None = None,
              progress: bool = True, on_record: Callable[[dict[str, Any]], None] | None = None) -> Store:
    """Run every mission of ``spec`` missing from ``out``; returns the store with all records."""
    store = open_store(out, seed=spec.seed, base_hash=fingerprint(spec.base))
    pending = longest_first([key for key in spec.keys() if key not in store.done])
    jobs = jobs if jobs is not None else (os.cpu_count() or 1)
    if jobs < 1:
        raise ConfigError(f"--jobs: must be >= 1, got {jobs}")
    if not pending:
        return store
    records: Iterable[dict[str, Any]]
    if dask is not None:
        records = _dask(spec.base, spec.seed, pending, dask)
    elif jobs == 1:
        records = (run_keyed(spec.base, spec.seed, key) for key in pending)
    else:
        records = _pool(spec.base, spec.seed, pending, jobs)
    failed = 0
    with tqdm(total=len(pending), unit="mission", disable=not progress, desc="sweep") as bar:
        for record in records:
            store.append(record)
            failed += bool(record.get("failed"))
            bar.set_postfix(failed=failed, refresh=False)
            bar.update(1)
            if on_record is not None:
                on_record(record)
    return store
