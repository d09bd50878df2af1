"""The API reference (``python tools/build_api.py``, pdoc) builds from the docstrings without a warning."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path

import pytest

TOOL = Path(__file__).resolve().parent.parent / "tools" / "build_api.py"


def test_the_api_reference_builds_without_warnings(tmp_path):
    if not os.environ.get("CI"):
        pytest.importorskip("pdoc")
    spec = importlib.util.spec_from_file_location("build_api", TOOL)
    assert spec is not None and spec.loader is not None
    tool = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(tool)
    assert tool.build(tmp_path, search=False) == []  # (the search index adds time, not warnings)
    pages = {p.relative_to(tmp_path).as_posix() for p in tmp_path.rglob("*.html")}
    assert {"del_core.html", "del_core/symbolic/pictures.html", "del_core/io/diagrams.html", "robotics_adapter.html",
            "epiplan/structures.html"} <= pages
    assert "render_structure" in (tmp_path / "del_core" / "symbolic" / "pictures.html").read_text(encoding="utf-8")
