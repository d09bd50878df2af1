"""The exit statuses of the ``epiplan`` command, for every sub-command."""

from __future__ import annotations

__all__ = ["EXIT_OK", "EXIT_FALSE", "EXIT_BAD_INPUT", "EXIT_INTERRUPTED"]

EXIT_OK = 0
"""Success; for a query, the formula holds."""
EXIT_FALSE = 1
"""The queried formula does not hold (for a mission: it did not complete)."""
EXIT_BAD_INPUT = 2
"""Bad input: a one-line message on stderr, never a traceback."""
EXIT_INTERRUPTED = 130
"""Ctrl-C (128 + SIGINT, as shells report it): a one-line message, what was finished kept."""
