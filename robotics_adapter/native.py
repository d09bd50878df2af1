"""The package's C kernels, loaded with ctypes: the grid A* (``_astar.c``), the LiDAR ray casting
(``_lidar.c``), the potential field (``_apf.c``), a path's margin cells (``_margin.c``) and its smoothing
(``_smooth.c``), each a step-for-step replica of its Python statement (``planning._search``,
``sensing.Lidar._cast``, ``control._field``, ``navigation.Navigator._follow_python``,
``planning._smooth_python``), giving the same answers.

``hatch_build.py`` compiles them into one library, ``_native.clib`` (plain C, no Python headers; not ``.so``,
which the import system would take for an extension module), at every wheel build. Where it was not built (no
C compiler at install), :data:`LIBRARY` is ``None`` and the Python statements run instead.
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np

from robotics_adapter.geometry import GridSpec

__all__ = ["LIBRARY", "VERSION", "available", "fits"]

_I64, _PTR, _BYTES, _F64 = ctypes.c_int64, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_double


VERSION = 1
"""What ``native_version()`` of the library must answer: raised whenever a kernel's signature or meaning
changes, so that a library left from an older build is not called (the Python code runs instead)."""


def _load() -> ctypes.CDLL | None:
    path = Path(__file__).with_name("_native.clib")
    if not path.exists():
        return None
    try:
        library = ctypes.CDLL(str(path))
        library.native_version.restype = _I64
        if library.native_version() != VERSION:
            return None
    except (OSError, AttributeError):  # (not loadable, or from a build before the version)
        return None
    library.astar_search.restype = _I64
    library.astar_search.argtypes = [_BYTES] + [_I64] * 6 + [_PTR]
    library.apf_velocity.restype = _I64
    library.apf_velocity.argtypes = [_PTR, _I64, _I64, *[_F64] * 9, _PTR, _PTR]
    library.path_margin.restype = _I64
    library.path_margin.argtypes = [_PTR, _I64, _I64, _I64, _F64, _F64, _PTR, _I64, _PTR, _PTR, _I64, _PTR]
    library.smooth_path.restype = _I64
    library.smooth_path.argtypes = [_PTR, _I64, _PTR, _I64, _I64, _F64, _I64, _PTR]
    library.lidar_cast.restype = _I64
    library.lidar_cast.argtypes = [_PTR, _PTR, _I64, _I64, _I64, _F64, _PTR, _PTR, _I64, _I64, _PTR,
                                   _I64, _PTR, _PTR, _PTR, _PTR]
    return library


LIBRARY: ctypes.CDLL | None = _load()
"""The loaded kernels, or ``None`` where they were not built."""


def fits(grid_array: np.ndarray, grid: GridSpec) -> bool:
    """Whether a C kernel may read ``grid_array`` as ``grid``'s cells: a C-ordered boolean array of its shape."""
    return grid_array.dtype == bool and grid_array.flags.c_contiguous and grid_array.shape == (grid.rows, grid.cols)


def available() -> bool:
    """Whether the C kernels were built (on a mission's work, 3-9x faster than their Python statements)."""
    return LIBRARY is not None
