"""The local workers of a sweep: processes that each run one mission at a time over their own pipe.

Why not ``concurrent.futures.ProcessPoolExecutor``: when one of its workers dies (the out-of-memory
killer sends SIGKILL) every pending future fails with ``BrokenProcessPool`` and nobody knows which
mission killed it; its workers cannot be stopped at once on Ctrl-C; and they wait for ever when their
parent is killed. Here the parent knows the mission each worker holds, so a dead worker's mission alone
is retried, once, in a fresh worker, then recorded as failed with the reason; the others go on.

* Workers ignore SIGINT (Ctrl-C reaches the whole process group): the parent decides, and kills them.
* A worker ends within half a second of its parent's death: a thread polls ``os.getppid()``, which
  changes when the parent dies (to init or a subreaper). Chosen over Linux's ``PR_SET_PDEATHSIG``:
  portable to every POSIX system, needs no ``ctypes``, and does not fire when merely the *thread* that
  started the worker ends.
"""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable, Generator, Iterable
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Any

from robotics_adapter.sweep.plan import MissionKey

__all__ = ["run_in_workers", "Mission", "TRIES"]

Mission = Callable[[MissionKey], dict[str, Any]]
"""Runs one mission and returns its record (never raises: an error is a record)."""

TRIES = 2
"""A mission whose worker dies is run this many times in all before it is recorded as failed."""

_PARENT_POLL_S = 0.25


@dataclass(slots=True)
class _Worker:
    process: BaseProcess
    conn: Connection
    key: MissionKey | None = None
    """The mission it holds, if any."""


def run_in_workers(mission: Mission, keys: Iterable[MissionKey],
                   jobs: int) -> Generator[dict[str, Any], None, None]:
    """Run ``mission`` on every key in up to ``jobs`` worker processes; yield each record as it comes.
    Closing the iterator (or an exception in the consumer, e.g. Ctrl-C) kills every worker at once."""
    queue = deque(keys)
    tries: dict[MissionKey, int] = {}
    workers: list[_Worker] = []
    try:
        while queue or any(w.key is not None for w in workers):
            while queue and len(workers) < jobs:
                workers.append(_start(mission))
            for worker in workers:
                if worker.key is None and queue:
                    worker.key = queue.popleft()
                    tries[worker.key] = tries.get(worker.key, 0) + 1
                    worker.conn.send(worker.key)
            for worker in _ready(workers):
                key, record = _collect(worker)
                if record is not None:
                    yield record
                    continue
                workers.remove(worker)
                if tries[key] < TRIES:
                    queue.append(key)
                else:
                    yield _died(key, worker.process.exitcode)
    finally:
        _stop(workers)


def _ready(workers: list[_Worker]) -> list[_Worker]:
    """The busy workers with a result, or dead (their pipe at end of file)."""
    busy = {w.conn: w for w in workers if w.key is not None}
    return [busy[conn] for conn in wait(list(busy))]  # type: ignore[index]


def _collect(worker: _Worker) -> tuple[MissionKey, dict[str, Any] | None]:
    """The worker's mission and its record, or ``None`` if the worker died (then it is reaped)."""
    key, worker.key = worker.key, None
    assert key is not None
    try:
        return key, worker.conn.recv()
    except (EOFError, OSError):
        worker.process.join(timeout=5)
        worker.conn.close()
        return key, None


def _died(key: MissionKey, exitcode: int | None) -> dict[str, Any]:
    """The record of a mission whose worker died on every try."""
    if exitcode is not None and exitcode < 0:
        how = f"was killed by {signal.Signals(-exitcode).name}"
        if -exitcode == signal.SIGKILL:
            how += " (as the out-of-memory killer does)"
    else:
        how = f"exited with status {exitcode}"
    return {"key": key.to_dict(), "failed": True, "error": f"WorkerDied: its worker process {how}, {TRIES} times"}


def _start(mission: Mission) -> _Worker:
    """A new worker process, waiting for missions on its pipe."""
    parent_end, child_end = multiprocessing.Pipe()
    process = multiprocessing.get_context().Process(target=_serve, args=(child_end, os.getpid(), mission),
                                                    daemon=True)
    process.start()
    child_end.close()  # only the worker holds it now: its death is an end of file on parent_end
    return _Worker(process, parent_end)


def _stop(workers: list[_Worker]) -> None:
    """Kill every worker (their missions are lost: they are redone on resume) and reap them."""
    for worker in workers:
        worker.process.kill()
    for worker in workers:
        worker.process.join(timeout=5)
        worker.conn.close()


def _serve(conn: Connection, parent: int, mission: Mission) -> None:
    """A worker's life: run each mission key received, send back its record, until the pipe closes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_follow, args=(parent,), daemon=True).start()
    while True:
        try:
            key = conn.recv()
        except EOFError:
            return
        conn.send(mission(key))


def _follow(parent: int) -> None:
    """End this process as soon as its parent is gone."""
    while os.getppid() == parent:
        time.sleep(_PARENT_POLL_S)
    os._exit(1)
