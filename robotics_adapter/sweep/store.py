"""A sweep directory: ``sweep.json`` (what was swept) and ``missions.jsonl`` (one finished mission per line).

A line is the mission's results JSON (reproducible: no wall time) plus ``"key"``; a mission that raised
is a line with ``"key"``, ``"failed": true`` and ``"error"``. Lines are appended whole and flushed to
disk one by one, so a crash can only leave a partial *last* line: :func:`open_store` cuts it off (it is
redone), and every complete line before it is kept.

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp())
>>> store = open_store(out, seed=1, base_hash="abc")
>>> store.append({"key": {"team_size": 2, "world": 0, "faults": 0, "method": "ideal"}, "mission_time_s": 9.5})
>>> _ = (out / "missions.jsonl").open("a").write('{"key": {"team')   # a crash mid-line
>>> sorted(k.method for k in open_store(out, seed=1, base_hash="abc").done)
['ideal']
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

from del_core.errors import ConfigError
from robotics_adapter.sweep.plan import MissionKey

__all__ = ["Store", "open_store", "read_records"]

MANIFEST = "sweep.json"
RECORDS = "missions.jsonl"


class Store:
    """The records already in a sweep directory, and appending new ones."""

    def __init__(self, path: Path, done: dict[MissionKey, dict[str, Any]]) -> None:
        self.path = path
        self.done = done

    def append(self, record: dict[str, Any]) -> None:
        """Write one record as one line, flushed to disk before returning."""
        line = json.dumps(record, sort_keys=True, separators=(",", ":")) + "\n"
        with self.path.open("a", encoding="utf-8") as handle:
            handle.write(line)
            handle.flush()
            os.fsync(handle.fileno())
        self.done[MissionKey.from_dict(record["key"])] = record


def open_store(out: Path, *, seed: int, base_hash: str) -> Store:
    """Create or reopen ``out``: refuse another seed or base scenario, drop a partial last line."""
    out.mkdir(parents=True, exist_ok=True)
    manifest = out / MANIFEST
    wanted = {"seed": seed, "base_scenario": base_hash, "format": 1}
    if manifest.exists():
        try:
            found = json.loads(manifest.read_text(encoding="utf-8"))
        except json.JSONDecodeError as exc:
            raise ConfigError(f"{manifest}: not valid JSON ({exc.msg})") from None
        for key, label in (("seed", "--seed"), ("base_scenario", "the base scenario (hash)")):
            if found.get(key) != wanted[key]:
                raise ConfigError(f"{out} holds a sweep with {label} {found.get(key)!r}, not {wanted[key]!r}: "
                                  f"use another --out directory, or the same {label}")
    else:
        manifest.write_text(json.dumps(wanted, indent=2) + "\n", encoding="utf-8")
    path = out / RECORDS
    return Store(path, _read(path, repair=True))


def read_records(out: Path) -> list[dict[str, Any]]:
    """Every complete record of a sweep directory (a partial last line is ignored, not removed)."""
    path = out / RECORDS
    if not path.exists():
        raise ConfigError(f"{out}: no {RECORDS} (not a sweep directory, or nothing finished yet)")
    return list(_read(path, repair=False).values())


def _read(path: Path, *, repair: bool) -> dict[MissionKey, dict[str, Any]]:
    if not path.exists():
        return {}
    data = path.read_bytes()
    end = data.rfind(b"\n") + 1
    if end < len(data) and repair:  # a half-written last line: cut it off, the mission is redone
        with path.open("r+b") as handle:
            handle.truncate(end)
    done: dict[MissionKey, dict[str, Any]] = {}
    for number, line in enumerate(data[:end].decode("utf-8").splitlines(), start=1):
        try:
            record = json.loads(line)
            key = MissionKey.from_dict(record["key"])
        except (json.JSONDecodeError, KeyError, TypeError, ValueError):
            raise ConfigError(f"{path}: line {number} is not a mission record") from None
        done[key] = record
    return done
