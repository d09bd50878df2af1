"""The command line starts light: what a one-line query loads, asked of a fresh interpreter each time."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SMALL_MODEL = Path(__file__).resolve().parents[2] / "examples" / "models" / "basic.toml"
HEAVY = {"scipy", "matplotlib", "networkx", "robotics_adapter", "lark", "tqdm", "dd", "PIL", "starlette", "uvicorn"}
PROBE = """import sys
from epiplan.cli import main
main(sys.argv[1:])
print(" ".join(sorted({name.split(".")[0] for name in sys.modules})))
"""


def _loaded(*argv: str) -> set[str]:
    """The top-level packages loaded after ``epiplan ARGV`` ran (its output's last line)."""
    done = subprocess.run([sys.executable, "-c", PROBE, *argv], capture_output=True, text=True, check=True)
    return set(done.stdout.splitlines()[-1].split())


@pytest.mark.parametrize("argv", [("--help",), ("parse", "K[a] p"), ("sweep", "--help"), ("serve", "--help")])
def test_parsing_and_help_load_no_numpy_and_nothing_heavy(argv):
    loaded = _loaded(*argv)
    assert not loaded & (HEAVY | {"numpy"}), loaded & (HEAVY | {"numpy"})
    assert "del_core" in loaded


def test_checking_a_small_model_loads_numpy_but_not_scipy_nor_the_robots():
    loaded = _loaded("check", str(SMALL_MODEL), "K[a] p")
    assert "numpy" in loaded and not loaded & HEAVY, loaded & HEAVY
