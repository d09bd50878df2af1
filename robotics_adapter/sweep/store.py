"""A sweep directory: ``sweep.json`` (what was swept) and ``missions.jsonl`` (one finished mission per line).

A line is the mission's results JSON (reproducible: no wall time) plus ``"key"``, and the sweep's
``"seed"`` and ``"base_scenario"`` (a hash): every record says which sweep it belongs to, so a resume
refuses another sweep's records even when ``sweep.json`` is gone. A mission that raised, or whose worker
died twice, is a line with ``"failed": true`` and ``"error"``. Lines are appended whole and flushed to
disk one by one, so a crash can only leave a partial *last* line: :func:`open_store` cuts it off (it is
redone), and every complete line before it is kept; blank lines are skipped. A later line for a key
replaces an earlier one (``--retry-failed`` appends the new attempt).

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> store = open_store(out, seed=1, base_hash="abc")
>>> store.append({"key": {"team_size": 2, "world": 0, "faults": 0, "method": "ideal"}, "mission_time_s": 9.5})
>>> _ = (out / "missions.jsonl").open("a").write('\\n{"key": {"team')   # a blank line, then a crash mid-line
>>> sorted(k.method for k in open_store(out, seed=1, base_hash="abc").done)
['ideal']
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from del_core.errors import ConfigError
from del_core.io.atomic import atomic_write_text
from robotics_adapter.sweep.plan import MissionKey

__all__ = ["Store", "open_store", "read_records"]

MANIFEST = "sweep.json"
RECORDS = "missions.jsonl"
FORMAT = 2
GUARD = (("seed", "--seed"), ("base_scenario", "the base scenario (hash)"))


class Store:
    """The records already in a sweep directory, and appending new ones (each stamped with the guard)."""

    def __init__(self, path: Path, done: dict[MissionKey, dict[str, Any]], guard: dict[str, Any]) -> None:
        self.path = path
        self.done = done
        self.guard = guard

    def append(self, record: dict[str, Any]) -> None:
        """Write one record as one line, flushed to disk before returning; if the write fails (a full
        disk), the file is cut back to its last whole line and the error raised."""
        record = {**record, **self.guard}
        line = json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n"
        _append_whole(self.path, line.encode("utf-8"))
        self.done[MissionKey.from_dict(record["key"])] = record


def _append_whole(path: Path, data: bytes) -> None:
    with path.open("ab") as handle:
        size = handle.tell()
        try:
            _write(handle.fileno(), data)
        except OSError as exc:  # e.g. a full disk: the file keeps its whole lines only
            handle.truncate(size)
            raise OSError(exc.errno, exc.strerror, str(path)) from None


def _write(fd: int, data: bytes) -> None:
    """Write all of ``data`` to ``fd`` and flush it to disk."""
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]
    os.fsync(fd)


def open_store(out: Path, *, seed: int, base_hash: str) -> Store:
    """Create or reopen ``out``: refuse another seed or base scenario (in ``sweep.json`` or in any
    record), drop a partial last line; ``sweep.json`` is written once every check has passed."""
    guard = {"seed": seed, "base_scenario": base_hash}
    manifest = out / MANIFEST
    vouched = manifest.exists() and _check_manifest(manifest, guard)
    path = out / RECORDS
    done = _read(path, repair=True)
    for number, record in done.values():
        _check_record(path, number, record, guard, vouched)
    out.mkdir(parents=True, exist_ok=True)
    if not manifest.exists():
        atomic_write_text(manifest, json.dumps({**guard, "format": FORMAT}, indent=2) + "\n")
    return Store(path, {key: record for key, (_, record) in done.items()}, guard)


def _check_manifest(manifest: Path, guard: dict[str, Any]) -> bool:
    """True when ``sweep.json`` names this sweep's guard; :class:`ConfigError` otherwise."""
    try:
        found = json.loads(manifest.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise ConfigError(f"{manifest}: not valid JSON ({exc.msg})") from None
    if not isinstance(found, dict):
        raise ConfigError(f"{manifest}: not a sweep manifest (expected a JSON object)")
    for key, label in GUARD:
        if found.get(key) != guard[key]:
            raise ConfigError(f"{manifest.parent} holds a sweep with {label} {found.get(key)!r}, not {guard[key]!r}: "
                              f"use another --out directory, or the same {label}")
    return True


def _check_record(path: Path, number: int, record: dict[str, Any], guard: dict[str, Any], vouched: bool) -> None:
    """A record must carry this sweep's guard (one written before records carried it: if ``sweep.json``
    vouches for it)."""
    if not vouched and not all(key in record for key, _ in GUARD):
        raise ConfigError(f"{path}: line {number} names no seed or base scenario and {MANIFEST} is missing: "
                          "cannot tell which sweep it belongs to; use another --out directory")
    for key, label in GUARD:
        if key in record and record[key] != guard[key]:
            raise ConfigError(f"{path}: line {number} is a mission of a sweep with {label} {record[key]!r}, "
                              f"not {guard[key]!r}: use another --out directory, or the same {label}")


def read_records(out: Path) -> list[dict[str, Any]]:
    """Every complete record of a sweep directory (a partial last line is ignored, not removed)."""
    path = out / RECORDS
    if not path.exists():
        raise ConfigError(f"{out}: no {RECORDS} (not a sweep directory, or nothing finished yet)")
    return [record for _, record in _read(path, repair=False).values()]


def _read(path: Path, *, repair: bool) -> dict[MissionKey, tuple[int, dict[str, Any]]]:
    """Each key's last record and its line number."""
    if not path.exists():
        return {}
    data = path.read_bytes()
    end = data.rfind(b"\n") + 1
    if end < len(data) and repair:  # a half-written last line: cut it off, the mission is redone
        with path.open("r+b") as handle:
            handle.truncate(end)
    done: dict[MissionKey, tuple[int, dict[str, Any]]] = {}
    for number, line in enumerate(data[:end].decode("utf-8", errors="replace").splitlines(), start=1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
            key = MissionKey.from_dict(record["key"])
        except (json.JSONDecodeError, KeyError, TypeError, ValueError):
            raise ConfigError(f"{path}: line {number} is not a mission record") from None
        done[key] = (number, record)
    return done
