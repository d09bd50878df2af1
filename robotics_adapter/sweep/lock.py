"""One sweep per directory at a time: an advisory lock (``flock``) on ``DIR/sweep.lock``.

The kernel drops the lock when its holder's process ends, however it ends (``kill -9`` included), so a
crashed sweep never leaves a stale lock; the file stays, holding the last holder's pid, host and start
time, which a refused sweep reports. POSIX only (``fcntl``), as the rest of the sweep's process handling.

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> with hold(out):
...     try:
...         with hold(out):
...             pass
...     except ConfigError as exc:
...         print("in use by another sweep (pid" in str(exc))
True
"""

from __future__ import annotations

import contextlib
import datetime
import fcntl
import json
import os
import socket
from collections.abc import Iterator
from pathlib import Path

from del_core.errors import ConfigError

__all__ = ["hold", "LOCK"]

LOCK = "sweep.lock"


@contextlib.contextmanager
def hold(out: Path) -> Iterator[None]:
    """Hold the lock of ``out`` (an existing directory) for the block; :class:`ConfigError` naming
    the holder if another process has it."""
    fd = os.open(out / LOCK, os.O_RDWR | os.O_CREAT, 0o666)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            raise ConfigError(f"{out} is in use by another sweep ({_holder(fd)}): wait for it to end, "
                              "or use another --out directory") from None
        _sign(fd)
        yield
    finally:
        os.close(fd)  # releases the lock


def _sign(fd: int) -> None:
    """Write who holds the lock into the lock file."""
    since = datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds")
    text = json.dumps({"pid": os.getpid(), "host": socket.gethostname(), "since": since})
    os.ftruncate(fd, 0)
    os.pwrite(fd, text.encode(), 0)


def _holder(fd: int) -> str:
    """Who holds the lock, as its file says."""
    try:
        found = json.loads(os.pread(fd, 4096, 0) or b"{}")
        return f"pid {found['pid']} on {found['host']} since {found['since']}"
    except (ValueError, KeyError, TypeError):
        return "a process that has not signed the lock yet"
