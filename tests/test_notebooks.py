"""The notebook gallery (examples/notebooks) runs from top to bottom, so it cannot rot.

Each notebook is executed in a fresh kernel (nbclient) from its own folder, as a reader opens it. Without
nbclient (not in the test extra's environment) the tests are skipped, except under ``CI=1``, where a
missing nbclient is a failure.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "examples" / "notebooks").glob("*.ipynb"))


def _nbclient():
    if os.environ.get("CI"):
        import nbclient
        import nbformat
    else:
        nbclient = pytest.importorskip("nbclient")
        nbformat = pytest.importorskip("nbformat")
    return nbclient, nbformat


def test_the_gallery_has_the_four_stories():
    assert [p.stem for p in NOTEBOOKS] == ["belief_revision", "muddy_children", "one_task_mission", "table_one"]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs(path):
    nbclient, nbformat = _nbclient()
    notebook = nbformat.read(path, as_version=4)
    assert not any(cell.get("outputs") for cell in notebook.cells), "commit notebooks without outputs"
    nbclient.NotebookClient(notebook, timeout=120, kernel_name="python3",
                            resources={"metadata": {"path": str(path.parent)}}).execute()
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    shown = {kind for o in outputs for kind in o.get("data", {})}
    assert shown & {"image/svg+xml", "image/png", "text/html", "text/markdown"}, shown  # it shows pictures
