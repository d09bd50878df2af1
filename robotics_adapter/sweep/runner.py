"""Run the missions of a sweep that are not in its directory yet, in parallel, appending as they finish.

``jobs`` worker processes (:mod:`.workers`) by default, in this process for ``jobs=1``, or an existing
``dask.distributed`` cluster at ``dask`` (the optional ``dask`` extra). How changes nothing in what is
written: each record depends only on the sweep's seed, base scenario and the mission's key. The
directory is locked for the whole run (:mod:`.lock`); arguments are checked before anything is created.
"""

from __future__ import annotations

import contextlib
import functools
import os
import socket
import sys
import time
import traceback
from collections.abc import Callable, Generator, Iterable
from pathlib import Path
from typing import IO, Any

from tqdm import tqdm

from del_core.errors import ConfigError
from robotics_adapter.config import Scenario
from robotics_adapter.missions import run_mission
from robotics_adapter.sweep.lock import hold
from robotics_adapter.sweep.plan import MissionKey, SweepSpec, fingerprint, sweep_scenario
from robotics_adapter.sweep.store import Store, open_store
from robotics_adapter.sweep.workers import TRIES, run_in_workers

__all__ = ["run_sweep", "run_keyed", "longest_first", "Interrupted", "Progress"]


class Interrupted(Exception):
    """Ctrl-C during a sweep: what was finished is on disk, the rest is redone on resume."""

    def __init__(self, done: int, total: int) -> None:
        super().__init__(f"interrupted: {done} of {total} done; rerun to resume")
        self.done, self.total = done, total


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


def _dask_client(address: str) -> Any:
    """A client of the scheduler at ``address`` (:class:`ConfigError` if dask is missing or it is unreachable)."""
    try:
        from dask.distributed import Client
    except ImportError:
        raise ConfigError('--dask needs dask.distributed: pip install "epiplan[dask]"') from None
    _refuse_closed_port(address)
    try:
        return Client(address, timeout="10s")
    except OSError as exc:
        raise ConfigError(f"--dask: cannot reach the scheduler at {address!r} ({exc})") from None


def _refuse_closed_port(address: str) -> None:
    """A ``tcp://host:port`` that refuses a connection, said at once (dask would retry for its whole timeout).

    >>> _refuse_closed_port("tcp://127.0.0.1:9")
    Traceback (most recent call last):
    del_core.errors.ConfigError: --dask: cannot reach the scheduler at 'tcp://127.0.0.1:9' (connection refused)
    """
    host, _, port = address.removeprefix("tcp://").rpartition(":")
    if not address.startswith("tcp://") or not port.isdigit():
        return  # another protocol or no port: dask's own connect says what is wrong
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=2.0).close()
    except ConnectionRefusedError:
        raise ConfigError(f"--dask: cannot reach the scheduler at {address!r} (connection refused)") from None
    except OSError:
        return  # unreachable or slow to answer: dask tries for its timeout and reports it


def _dask(client: Any, base: Scenario, seed: int, keys: list[MissionKey]) -> Generator[dict[str, Any], None, None]:
    from dask.distributed import as_completed as dask_completed

    # a mission never raises (run_keyed records its error), so what fails here is the cluster: a worker
    # lost under the task (dask reschedules it, then gives up with KilledWorker) or a lost connection
    futures = client.map(run_keyed, [base] * len(keys), [seed] * len(keys), keys, pure=False, retries=TRIES - 1)
    key_of = {future.key: key for future, key in zip(futures, keys, strict=True)}
    for future in dask_completed(futures):
        try:
            yield future.result()
        except Exception as exc:  # noqa: BLE001 - one lost mission must not end the sweep
            yield {"key": key_of[future.key].to_dict(), "failed": True,
                   "error": f"{type(exc).__name__} on the dask cluster: {exc}"}


def longest_first(keys: Iterable[MissionKey]) -> list[MissionKey]:
    """The missions in the order that keeps every worker busy to the end (longest expected first: the
    flock's, which move at their slowest member's pace, then by team size and fault count), so that the
    last ones to start are short.

    >>> [(k.team_size, k.method) for k in longest_first([MissionKey(2, 0, 0, "ideal"), MissionKey(8, 0, 0, "ideal"),
    ...                                                   MissionKey(2, 0, 0, "flock")])]
    [(2, 'flock'), (8, 'ideal'), (2, 'ideal')]
    """
    return sorted(keys, key=lambda k: (k.method != "flock", -k.team_size, -k.faults, k))


class Progress:
    """Missions done so far, on ``stream``: a tqdm bar on a terminal, else a plain line every tenth of
    the sweep (or every minute, whichever comes first) and at the end, so logs get no carriage returns."""

    def __init__(self, total: int, *, enabled: bool = True, stream: IO[str] | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self.total, self.done, self.failed = total, 0, 0
        self.enabled = enabled
        terminal = enabled and self.stream.isatty()
        self.bar = tqdm(total=total, unit="mission", desc="sweep", file=self.stream) if terminal else None
        self.every = max(1, total // 10)
        self.last = time.monotonic()

    def step(self, failed: bool) -> None:
        """One more mission done (``failed`` if it failed)."""
        self.done += 1
        self.failed += failed
        if self.bar is not None:
            self.bar.set_postfix(failed=self.failed, refresh=False)
            self.bar.update(1)
        elif self.enabled and (self.done % self.every == 0 or self.done == self.total
                               or time.monotonic() - self.last >= 60):
            print(f"sweep: {self.done}/{self.total} missions done ({self.failed} failed)", file=self.stream,
                  flush=True)
            self.last = time.monotonic()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _pending(spec: SweepSpec, store: Store, retry_failed: bool) -> list[MissionKey]:
    """The missions to run: those without a record, and with ``retry_failed`` those that failed."""
    return longest_first([key for key in spec.keys() if key not in store.done
                          or (retry_failed and store.done[key].get("failed"))])


def _records(spec: SweepSpec, keys: list[MissionKey], jobs: int,
             client: Any) -> Generator[dict[str, Any], None, None]:
    if client is not None:
        return _dask(client, spec.base, spec.seed, keys)
    mission = functools.partial(run_keyed, spec.base, spec.seed)
    if jobs == 1:
        return (mission(key) for key in keys)
    return run_in_workers(mission, keys, jobs)


def run_sweep(spec: SweepSpec, out: Path, *, jobs: int | None = None, dask: str | None = None,
              progress: bool = True, retry_failed: bool = False,
              on_record: Callable[[dict[str, Any]], None] | None = None) -> Store:
    """Run every mission of ``spec`` missing from ``out`` (and failed ones, with ``retry_failed``);
    returns the store with all records. :class:`ConfigError` if ``out`` is another sweep's or in use,
    :class:`Interrupted` on Ctrl-C, ``OSError`` if a record cannot be written (the file stays whole)."""
    jobs = jobs if jobs is not None else (os.cpu_count() or 1)
    if jobs < 1:
        raise ConfigError(f"--jobs: must be >= 1, got {jobs}")
    client = _dask_client(dask) if dask is not None else None
    out.mkdir(parents=True, exist_ok=True)
    with hold(out), client if client is not None else contextlib.nullcontext():
        store = open_store(out, seed=spec.seed, base_hash=fingerprint(spec.base))
        pending = _pending(spec, store, retry_failed)
        if not pending:
            return store
        bar = Progress(len(pending), enabled=progress)
        try:
            with contextlib.closing(_records(spec, pending, jobs, client)) as records:
                for record in records:
                    store.append(record)
                    bar.step(bool(record.get("failed")))
                    if on_record is not None:
                        on_record(record)
        except KeyboardInterrupt:
            raise Interrupted(sum(key in store.done for key in spec.keys()), len(spec.keys())) from None
        finally:
            bar.close()
    return store
