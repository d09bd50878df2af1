"""Files written whole or not at all: a temporary file in the same folder, flushed to disk, then renamed.

A crash (or a full disk) while writing leaves the previous file, or none, never a truncated one: the
rename (``os.replace``) is atomic on POSIX and Windows when both names are in one folder. The temporary
file keeps the target's suffix, so writers that choose a format by suffix (matplotlib, pillow) work on it.

>>> import tempfile, pathlib
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> _ = atomic_write_text(folder / "a.txt", "hello\\n")
>>> (folder / "a.txt").read_text(), sorted(p.name for p in folder.iterdir())
('hello\\n', ['a.txt'])
>>> with atomic_path(folder / "b.png") as temporary:
...     _ = temporary.write_bytes(b"png"); temporary.suffix
'.png'
>>> (folder / "b.png").read_bytes()
b'png'
"""

from __future__ import annotations

import contextlib
import os
import secrets
import stat
from collections.abc import Iterator
from pathlib import Path

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text"]


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; when the block ends without error, make it ``path``
    (flushed to disk first); on an error remove it and leave ``path`` as it was."""
    target = Path(os.path.realpath(path))  # through a symbolic link, as writing in place would go
    temporary = target.with_name(f".{target.name}.{secrets.token_hex(4)}.tmp{target.suffix}")
    os.close(os.open(temporary, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))  # mode as the umask says
    try:
        _keep_mode(target, temporary)
        yield temporary
        _sync(temporary)
        os.replace(temporary, target)
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
    _sync_folder(target.parent)


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; return ``path``."""
    with atomic_path(path) as temporary:
        temporary.write_bytes(data)
    return Path(path)


def atomic_write_text(path: str | Path, text: str, encoding: str = "utf-8") -> Path:
    """Write ``text`` to ``path`` atomically; return ``path``."""
    return atomic_write_bytes(path, text.encode(encoding))


def _keep_mode(target: Path, temporary: Path) -> None:
    """An existing file's permissions survive its replacement."""
    with contextlib.suppress(FileNotFoundError):
        os.chmod(temporary, stat.S_IMODE(target.stat().st_mode))


def _sync(path: Path, flags: int = os.O_RDWR) -> None:
    fd = os.open(path, flags)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _sync_folder(folder: Path) -> None:
    """Make the rename itself durable (POSIX); folders cannot be opened for this on Windows."""
    with contextlib.suppress(OSError):
        _sync(folder, os.O_RDONLY)
