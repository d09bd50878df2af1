"""The README's test command timed here and on the reference machine.

Runs ``CI=1 python -m pytest -q -n auto`` (the README's second command without its install) from the
project's root, with the calibration factor of :mod:`calibration` measured on the idle machine just before
and just after; the wall time is scaled by their mean. Prints the wall and CPU time here, the factors, the
reference-scaled wall time and pytest's last line.
Target: the whole suite in <= 3 min wall on 2 cores on the reference machine.

    python benchmarks/suite.py [--repeat 1]
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

from calibration import machine_factor

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 180.0


def _children_cpu_s() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1)
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error(f"--repeat: must be >= 1, got {args.repeat}")
    failed = False
    for _ in range(args.repeat):
        before = machine_factor()
        cpu, start = _children_cpu_s(), time.perf_counter()
        run = subprocess.run([sys.executable, "-m", "pytest", "-q", "-n", "auto"],
                             cwd=ROOT, env={**os.environ, "CI": "1"}, capture_output=True, text=True)
        wall, used = time.perf_counter() - start, _children_cpu_s() - cpu
        after = machine_factor()
        ref = wall / ((before + after) / 2)
        last = (run.stdout.strip().splitlines() or ["(no output)"])[-1]
        print(f"{wall:.0f} s wall here ({wall / 60:.2f} min), {used:.0f} CPU-s, factor {before:.2f}-{after:.2f}: "
              f"{ref:.0f} s ({ref / 60:.2f} min) on the reference machine, target {TARGET_S / 60:g} min there: "
              f"{'met' if ref <= TARGET_S else 'missed'}; pytest: {last}", flush=True)
        if run.returncode != 0:
            print(run.stdout[-5000:], run.stderr[-2000:], sep="\n")
            failed = True
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
