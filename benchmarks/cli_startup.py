"""How long a person waits for the ``epiplan`` command: the median wall time of one-line queries,
next to the interpreter's own start-up (``python -c pass``).

Each command runs in a fresh process of this interpreter, the commands taking turns so that a busy
machine slows them alike, after one untimed warm-up run of each: ``python -m epiplan`` started in this
checkout (so it runs this checkout's code), and the ``epiplan`` console script beside the interpreter
when there is one that works (it runs the installed code: in a venv with a wheel of this checkout, the
user's case).

Run: ``python benchmarks/cli_startup.py [--repeat N]``. Prints the median and fastest seconds per command
and the median as a multiple of ``python -c pass``. (With ``PYTHONDONTWRITEBYTECODE`` set, every run
compiles the sources again; an installed wheel has its bytecode.)
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SMALL_MODEL = ROOT / "examples" / "models" / "basic.toml"
QUERIES = {  # label -> the command's arguments
    "parse 'K[a] p'": ["parse", "K[a] p"],
    f"check {SMALL_MODEL.name} 'K[a] p'": ["check", str(SMALL_MODEL), "K[a] p"],
    "--help": ["--help"],
}


def _console_script() -> list[str] | None:
    """The ``epiplan`` script installed with this interpreter, if it answers ``--help``."""
    script = Path(sys.executable).parent / "epiplan"
    if not script.is_file():
        return None
    done = subprocess.run([str(script), "--help"], capture_output=True, text=True)
    return [str(script)] if done.returncode == 0 else None


def _wall(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=True, cwd=ROOT)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=11, help="timed runs per command (default 11)")
    args = parser.parse_args()
    runners = {"python -m epiplan": [sys.executable, "-m", "epiplan"]}
    script = _console_script()
    if script is not None:
        runners["epiplan (console script)"] = script
    commands = {"python -c pass": [sys.executable, "-c", "pass"]}
    commands.update({f"{name} {label}": [*runner, *argv] for name, runner in runners.items()
                     for label, argv in QUERIES.items()})
    times: dict[str, list[float]] = {label: [] for label in commands}
    for command in commands.values():
        _wall(command)
    for _ in range(args.repeat):
        for label, command in commands.items():
            times[label].append(_wall(command))
    baseline = statistics.median(times["python -c pass"])
    bytecode = "off (PYTHONDONTWRITEBYTECODE)" if os.environ.get("PYTHONDONTWRITEBYTECODE") else "on"
    print(f"{args.repeat} runs each, {sys.executable}, bytecode cache {bytecode}")
    print(f"{'command':<62} {'median s':>9} {'min s':>7} {'x pass':>7}")
    for label, values in times.items():
        median = statistics.median(values)
        print(f"{label:<62} {median:>9.3f} {min(values):>7.3f} {median / baseline:>7.1f}")
    if script is None:
        print("(no epiplan console script of this code beside the interpreter: install the package to time it)")


if __name__ == "__main__":
    main()
