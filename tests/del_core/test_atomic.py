"""Atomic writes: a writer that fails half-way leaves the previous file whole and no temporary file."""

from __future__ import annotations

import errno
import os

import pytest

from del_core.examples import muddy_children
from del_core.io.atomic import atomic_path, atomic_write_text
from del_core.io.files import load_model, save_model


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    target = tmp_path / "out.json"
    atomic_write_text(target, "old\n")
    with pytest.raises(OSError, match="No space"), atomic_path(target) as temporary:
        temporary.write_text("ne")
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
    assert target.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["out.json"]


def test_a_replaced_file_keeps_its_permissions_and_links_are_followed(tmp_path):
    target = tmp_path / "model.toml"
    save_model(muddy_children.model(2, [1]), target)
    os.chmod(target, 0o640)
    link = tmp_path / "link.toml"
    link.symlink_to(target)
    save_model(muddy_children.model(2, [1]), link)
    assert link.is_symlink() and (target.stat().st_mode & 0o777) == 0o640
    assert load_model(target).size == 4
