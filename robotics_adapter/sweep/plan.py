"""The grid of a sweep and the scenario of each mission in it.

Every mission is named by a :class:`MissionKey` (team size, world index, fault count, method). Its
scenario depends on the sweep's seed, team size and world only through one seeded generator, and on
the fault count, never on the method: every method meets the same world, team, tasks and fault times.

>>> spec = SweepSpec(teams=(2, 3), worlds=2, faults=(0, 1), methods=("ideal", "proposed"), seed=7)
>>> len(spec.keys()), spec.keys()[0]
(16, MissionKey(team_size=2, world=0, faults=0, method='ideal'))
>>> a = sweep_scenario(spec.base, 7, MissionKey(3, 1, 1, "ideal"))
>>> a == sweep_scenario(spec.base, 7, MissionKey(3, 1, 1, "flock"))
True
>>> sorted(set(a.team)) == ["uav", "ugv"]
True
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from del_core.errors import ConfigError
from robotics_adapter.config import Scenario
from robotics_adapter.methods import METHODS

__all__ = ["MissionKey", "SweepSpec", "sweep_scenario", "fingerprint", "SWEEP_TIME_LIMIT_S"]

SWEEP_TIME_LIMIT_S = 1500.0
"""The default base scenario's time limit: a flock held to a UGV at 20 % of its speed needs it."""


@dataclass(frozen=True, slots=True, order=True)
class MissionKey:
    """One mission of a sweep."""

    team_size: int
    world: int
    faults: int
    method: str

    def to_dict(self) -> dict[str, Any]:
        return {"team_size": self.team_size, "world": self.world, "faults": self.faults, "method": self.method}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> MissionKey:
        return cls(int(data["team_size"]), int(data["world"]), int(data["faults"]), str(data["method"]))


@dataclass(frozen=True, slots=True)
class SweepSpec:
    """Which missions a sweep runs: the axes, the seed and the base scenario they vary."""

    teams: tuple[int, ...] = (2, 3, 5, 8)
    worlds: int = 15
    faults: tuple[int, ...] = (0, 1, 2)
    methods: tuple[str, ...] = ("ideal", "proposed", "flock")
    seed: int = 0
    base: Scenario = field(default_factory=Scenario)

    def __post_init__(self) -> None:
        if not self.teams or any(t < 2 for t in self.teams):
            raise ConfigError(f"--teams: team sizes must be >= 2 (a UAV and a UGV at least), got {list(self.teams)}")
        if self.worlds < 1:
            raise ConfigError(f"--worlds: must be >= 1, got {self.worlds}")
        if not self.faults or any(f not in (0, 1, 2) for f in self.faults):
            raise ConfigError(f"--faults: each fault count must be 0, 1 or 2, got {list(self.faults)}")
        unknown = [m for m in self.methods if m not in METHODS]
        if not self.methods or unknown:
            raise ConfigError(f"--methods: unknown method(s) {', '.join(unknown) or '(none given)'} "
                              f"(known: {', '.join(sorted(METHODS))})")
        if self.seed < 0:
            raise ConfigError(f"--seed: must be >= 0, got {self.seed}")
        if any(f > min(self.teams) for f in self.faults):
            raise ConfigError("--faults: more faults than robots in the smallest team")

    def keys(self) -> list[MissionKey]:
        """Every mission, in a fixed order (team size, world, faults, method)."""
        return [MissionKey(t, w, f, m) for t in sorted(set(self.teams)) for w in range(self.worlds)
                for f in sorted(set(self.faults)) for m in self.methods]


def sweep_scenario(base: Scenario, seed: int, key: MissionKey) -> Scenario:
    """The scenario of one mission: a random UAV/UGV make-up with at least one of each (UAVs listed
    first, so they are uav1, uav2...), the world, and the fault count; the method is not used. World k
    is the same for every team size (its seed depends on the sweep's seed and k only), as the paper
    runs each team in the same 15 environments."""
    rng = np.random.default_rng([seed, key.team_size, key.world])
    uavs = 1 + int(rng.binomial(key.team_size - 2, 0.5))
    team = ("uav",) * uavs + ("ugv",) * (key.team_size - uavs)
    world_seed = int(np.random.default_rng([seed, key.world]).integers(2**31))
    faults = dataclasses.replace(base.faults, count=key.faults, placed=())
    return dataclasses.replace(base, team=team, seed=world_seed, faults=faults,
                               name=f"sweep-{key.team_size}-{key.world}-{key.faults}")


def fingerprint(base: Scenario) -> str:
    """A short hash of a base scenario (a sweep directory must keep the same one)."""
    text = json.dumps(_plain(base), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _plain(value: Any) -> Any:
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        # (an option left at None is left out, so adding one keeps the hashes of older sweeps)
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if not (f.default is None and getattr(value, f.name) is None)}
    if isinstance(value, dict) or hasattr(value, "items"):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    if isinstance(value, enum.Enum):
        return value.value
    return value
