"""Telling an SMCDEL file from epiplan's own files by its name or first word, without parsing it (so the
command line chooses a reader before loading any).
"""

from __future__ import annotations

from pathlib import Path

__all__ = ["looks_like_smcdel"]


def looks_like_smcdel(path: str | Path) -> bool:
    """Whether a file is meant as SMCDEL input: its name ends in ``.smcdel.txt``, or it is a ``.txt`` file
    whose first word (after ``--`` comments) is ``VARS``. For the command line to choose a reader.

    >>> looks_like_smcdel("Examples/MuddyChildren.smcdel.txt"), looks_like_smcdel("model.toml")
    (True, False)
    """
    path = Path(path)
    if path.name.lower().endswith(".smcdel.txt"):
        return True
    if path.suffix.lower() != ".txt":
        return False
    try:
        with path.open(encoding="utf-8", errors="replace") as handle:
            head = handle.read(4096)
    except OSError:
        return False
    for line in head.splitlines():
        words = line.split("--", 1)[0].split()
        if words:
            return words[0] == "VARS" or (words[0].startswith("VARS") and not words[0][4:5].isalnum())
    return False
