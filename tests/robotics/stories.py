"""The paper's scripted stories (``examples/missions/<name>.toml``) run with the proposed method once per
test session, shared by every test that asks them (``test_missions_scripted.py``, ``test_team_symbolic.py``,
``test_tasks_known.py``).

Under pytest-xdist the first worker that needs a story runs it and pickles the result into the folder
``tests/robotics/conftest.py`` sets (:data:`SHARED`, beside the workers' temporary folders); a worker that
needs it meanwhile waits on the story's lock file and loads it, so each story runs once per session.
"""

from __future__ import annotations

import fcntl
import os
import pickle
from pathlib import Path

from robotics_adapter import MissionResult, load_scenario, run_mission

MISSIONS = Path(__file__).resolve().parents[2] / "examples" / "missions"

SHARED: Path | None = None
"""Where the workers of one session share the stories they ran (None: this process keeps them alone)."""

_RUNS: dict[str, MissionResult] = {}


def _run(name: str) -> MissionResult:
    return run_mission(load_scenario(MISSIONS / f"{name}.toml"), "proposed")


def _shared(name: str, folder: Path) -> MissionResult:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"{name}.pickle"
    with (folder / f"{name}.lock").open("w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file closes
        if path.exists():
            with path.open("rb") as handle:
                result: MissionResult = pickle.load(handle)
            return result
        result = _run(name)
        partial = path.with_suffix(f".{os.getpid()}.partial")
        partial.write_bytes(pickle.dumps(result))
        partial.replace(path)
        return result


def story(name: str) -> MissionResult:
    """The story run once in the sound reading (ask another with ``story(name).in_reading(...)``)."""
    if name not in _RUNS:
        _RUNS[name] = _run(name) if SHARED is None else _shared(name, SHARED)
    return _RUNS[name]
