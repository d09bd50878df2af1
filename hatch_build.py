"""Build hook: compile the simulator's C kernels (``robotics_adapter/_astar.c``, ``_lidar.c``, ``_apf.c``,
``_margin.c``, ``_smooth.c``: A*, the LiDAR, the potential field, a path's margin and its smoothing) into one
library, ``robotics_adapter/_native.clib`` (their shared helpers are in ``_native.h``).

The library is plain C loaded with ctypes (``robotics_adapter.native``; no Python headers needed), built next
to its sources so that the source tree (tests, editable installs) and the wheel both have it. Its suffix is not
``.so``: the import system (and pdoc's walk of the package) would take it for an extension module. Without a C
compiler the build goes on and the package runs the kernels' Python statements, which give the same answers.
"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

from hatchling.builders.hooks.plugin.interface import BuildHookInterface

SOURCES = [Path("robotics_adapter") / name for name in ("_astar.c", "_lidar.c", "_apf.c", "_margin.c", "_smooth.c")]
LIBRARY = Path("robotics_adapter") / "_native.clib"
FLAGS = ["-O2", "-ffp-contract=off", "-shared", "-fPIC"]  # no fused multiply-add: the same doubles as Python


def compile_kernels(root: Path) -> Path | None:
    """Compile the library under ``root``; its path, or ``None`` (with a warning) if it cannot be built."""
    compiler = shlex.split(os.environ.get("CC", "cc"))
    target = root / LIBRARY
    partial = target.with_suffix(".clib.part")
    try:
        sources = [str(root / source) for source in SOURCES]
        subprocess.run([*compiler, *FLAGS, "-o", str(partial), *sources, "-lm"], check=True, capture_output=True,
                       text=True, timeout=120)
        partial.replace(target)  # (atomic: a reader never loads half a library)
    except (OSError, subprocess.SubprocessError) as error:
        detail = getattr(error, "stderr", "") or str(error)
        print(f"epiplan: no C kernels ({detail.strip().splitlines()[-1] if detail.strip() else error}); "
              "the simulator runs its Python code (the same answers, slower)", file=sys.stderr)
        partial.unlink(missing_ok=True)
        return None
    return target


class CustomBuildHook(BuildHookInterface):  # type: ignore[misc]
    def initialize(self, version: str, build_data: dict[str, Any]) -> None:
        if self.target_name != "wheel":
            return
        built = compile_kernels(Path(self.root))
        if built is None:
            return
        build_data["pure_python"] = False
        build_data["infer_tag"] = True
        if version != "editable":  # (an editable install reads it from the source tree)
            build_data["force_include"][str(built)] = str(LIBRARY)
