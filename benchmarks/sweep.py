"""The Table I sweep's wall time here and on the reference machine, and whether its records are the stored ones.

Runs the held-out sweep (``epiplan sweep --teams 2,3,5,8 --worlds 15 --faults 0,1,2 --methods
ideal,proposed,flock --seed 2027``) with the same runner and worker pool, one world at a time into one
folder (the sweep resumes, so each call runs only the new world's 36 missions), and measures the
calibration factor of :mod:`calibration` on the idle machine between worlds: this machine's speed drifts
within minutes, so each world's wall time is scaled by the mean of the factors just before and just after
it. Running world by world costs a pool start and a tail per world, so the total is an upper bound on one
uninterrupted sweep's. Then every record is compared with ``docs/sweep/heldout-2027.jsonl.gz`` (sweep records
are reproducible: their ``wall_time_s`` is null), and the table with ``docs/sweep/table.md``.
Target: the 540 missions in <= 4 min wall on 2 cores on the reference machine, the same table.

    python benchmarks/sweep.py [--worlds 15] [--teams 2 3 5 8] [--methods ideal proposed flock] [--jobs 2] [--out DIR]

``--teams`` and ``--methods`` run part of each world (a mission's scenario does not depend on the other
axes), e.g. ``--worlds 1 --teams 2 --methods ideal``: three missions, a check that the code still writes
the stored records.
"""

from __future__ import annotations

import argparse
import gzip
import json
import resource
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from calibration import machine_factor

from del_core.errors import ConfigError
from robotics_adapter import Scenario
from robotics_adapter.sweep.plan import SWEEP_TIME_LIMIT_S, SweepSpec
from robotics_adapter.sweep.report import report
from robotics_adapter.sweep.runner import run_sweep
from robotics_adapter.sweep.store import read_records

DOCS = Path(__file__).resolve().parent.parent / "docs" / "sweep"
STORED = DOCS / "heldout-2027.jsonl.gz"
TARGET_S = 240.0


def _key(record: dict[str, Any]) -> str:
    return json.dumps(record["key"], sort_keys=True)


def _cpu_s() -> float:
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=15, help="the first N worlds of the 15 (default all)")
    parser.add_argument("--teams", type=int, nargs="+", default=[2, 3, 5, 8], choices=[2, 3, 5, 8])
    parser.add_argument("--methods", nargs="+", default=["ideal", "proposed", "flock"],
                        choices=["ideal", "proposed", "flock"])
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--out", type=Path, default=None, help="a new or empty folder for the sweep (default a "
                        "temporary one): missions already in a folder would not run again")
    args = parser.parse_args(argv)
    if not 1 <= args.worlds <= 15:
        parser.error(f"--worlds: the held-out sweep has worlds 1 to 15, got {args.worlds}")
    if args.jobs < 1:
        parser.error(f"--jobs: must be >= 1, got {args.jobs}")
    if args.out is not None and args.out.exists() and any(args.out.iterdir()):
        parser.error(f"--out: {args.out} is not empty (its missions would not run again)")
    out = args.out or Path(tempfile.mkdtemp(prefix="sweep-bench-"))
    teams, methods = tuple(dict.fromkeys(args.teams)), tuple(dict.fromkeys(args.methods))
    base = Scenario(time_limit_s=SWEEP_TIME_LIMIT_S)
    print(f"{'world':>5} {'missions':>8} {'wall s':>7} {'cpu s':>7} {'factor':>13} {'ref wall s':>10}", flush=True)
    total_wall = total_ref = total_cpu = 0.0
    before = machine_factor()
    for world in range(args.worlds):
        spec = SweepSpec(teams=teams, worlds=world + 1, methods=methods, seed=2027, base=base)
        ran_now: list[dict[str, Any]] = []
        cpu, start = _cpu_s(), time.perf_counter()
        try:
            run_sweep(spec, out, jobs=args.jobs, progress=False, on_record=ran_now.append)
        except ConfigError as error:
            parser.error(str(error))
        wall, used = time.perf_counter() - start, _cpu_s() - cpu
        after = machine_factor()
        ref = wall / ((before + after) / 2)
        total_wall, total_ref, total_cpu = total_wall + wall, total_ref + ref, total_cpu + used
        print(f"{world:5d} {len(ran_now):8d} {wall:7.1f} {used:7.1f} {before:6.2f}-{after:<6.2f} {ref:10.1f}",
              flush=True)
        before = after
    print(f"total: {total_wall:.0f} s wall here ({total_wall / 60:.1f} min), {total_cpu:.0f} CPU-s; "
          f"{total_ref:.0f} s ({total_ref / 60:.2f} min) on the reference machine; target {TARGET_S / 60:g} min "
          f"there: {'met' if total_ref <= TARGET_S else 'missed'}")
    ran = {_key(r): r for r in read_records(out)}
    with gzip.open(STORED, "rt", encoding="utf-8") as handle:
        stored = {_key(r): r for r in (json.loads(line) for line in handle if line.strip()) if _key(r) in ran}
    same = sum(ran[k] == stored.get(k) for k in ran)
    print(f"records: {same} of {len(ran)} identical to {STORED.name}")
    table_same = True
    if len(ran) == len(SweepSpec(seed=2027, base=base).keys()):  # (the whole sweep)
        table_same = report(out, picture=False) == (DOCS / "table.md").read_text(encoding="utf-8")
        print("table:", "identical to" if table_same else "DIFFERS from", "docs/sweep/table.md")
    else:
        print("table: not compared (part of the sweep)")
    print(f"(records in {out})")
    return 0 if same == len(ran) and table_same else 1


if __name__ == "__main__":
    sys.exit(main())
