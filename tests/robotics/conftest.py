"""Under pytest-xdist, the workers share the scripted stories through a folder beside their temporary
folders (see ``tests/robotics/stories.py``)."""

from __future__ import annotations

import os

import pytest

from tests.robotics import stories


@pytest.fixture(scope="session", autouse=True)
def _stories_shared_by_the_workers(tmp_path_factory: pytest.TempPathFactory) -> None:
    if os.environ.get("PYTEST_XDIST_WORKER"):
        stories.SHARED = tmp_path_factory.getbasetemp().parent / "stories"
