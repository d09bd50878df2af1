"""Fingerprints of fixed missions, to show that a speed-up changes no result: ``python tools/golden_missions.py``.

Runs the example stories and seeded paper missions (3 and 8 robots, faults) with every method, and prints
the SHA-256 of each mission's reproducible results JSON (what ``epiplan sim run --json --reproducible``
writes). ``--save FILE`` keeps the fingerprints, ``--check FILE`` compares with saved ones and exits 1,
naming the missions, if any differ. Run ``--save`` on the commit before a change and ``--check`` after.

    python tools/golden_missions.py --save /tmp/before.json     # on the old commit
    python tools/golden_missions.py --check /tmp/before.json    # on the new one
"""

from __future__ import annotations

import argparse
import hashlib
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
EIGHT = ("uav", "uav", "uav", "ugv", "ugv", "ugv", "ugv", "ugv")
FIVE = ("uav", "uav", "ugv", "ugv", "ugv")
MISSIONS: dict[str, tuple[str | None, str, dict]] = {  # name: (example file or None, method, changes)
    "one_task-proposed": ("one_task", "proposed", {}),
    "two_tasks-proposed": ("two_tasks", "proposed", {}),
    "lab-proposed": ("lab", "proposed", {}),
    "lab-flock": ("lab", "flock", {}),
    "two_faults-flock": ("two_faults", "flock", {}),
    "seed11-8-proposed": (None, "proposed", {"seed": 11, "team": EIGHT}),
    "seed11-8-ideal": (None, "ideal", {"seed": 11, "team": EIGHT}),
    "seed11-8-flock": (None, "flock", {"seed": 11, "team": EIGHT}),
    "seed5-2faults-proposed": (None, "proposed", {"seed": 5, "faults": 2}),
    "seed5-2faults-ideal": (None, "ideal", {"seed": 5, "faults": 2}),
    "seed5-2faults-flock": (None, "flock", {"seed": 5, "faults": 2}),
    "seed7-5-1fault-flock": (None, "flock", {"seed": 7, "team": FIVE, "faults": 1}),
    "seed7-5-1fault-reference": (None, "reference", {"seed": 7, "team": FIVE, "faults": 1}),
}


def fingerprint(name: str) -> str:
    """The SHA-256 of one mission's reproducible results JSON."""
    import dataclasses

    from robotics_adapter import Scenario, load_scenario, run_mission

    example, method, changes = MISSIONS[name]
    scenario = load_scenario(ROOT / "examples" / "missions" / f"{example}.toml") if example else Scenario()
    seed = changes.get("seed")
    if "team" in changes:
        scenario = dataclasses.replace(scenario, team=changes["team"])
    if "faults" in changes:
        scenario = dataclasses.replace(scenario, faults=dataclasses.replace(scenario.faults, count=changes["faults"]))
    result = run_mission(scenario, method, seed=seed)
    text = json.dumps(result.to_dict(reproducible=True), sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group()
    group.add_argument("--save", type=Path, metavar="FILE")
    group.add_argument("--check", type=Path, metavar="FILE")
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args(argv)
    names = list(MISSIONS)
    with ProcessPoolExecutor(args.jobs) as pool:
        prints = dict(zip(names, pool.map(fingerprint, names), strict=True))
    for name, digest in prints.items():
        print(f"{digest[:16]}  {name}")
    if args.save:
        args.save.write_text(json.dumps(prints, indent=1) + "\n", encoding="utf-8")
    if args.check:
        saved = json.loads(args.check.read_text(encoding="utf-8"))
        changed = [n for n in names if saved.get(n) != prints[n]]
        print(f"{len(names) - len(changed)} of {len(names)} missions identical" +
              (f"; changed: {', '.join(changed)}" if changed else ""))
        return 1 if changed else 0
    return 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main())
