"""``del_core/language/parser_tables.py`` is what ``tools/generate_parsers.py`` writes from today's grammars (the
parsing tests check that its tables parse, and fail, as the grammars say)."""

from __future__ import annotations

import hashlib
import runpy
from pathlib import Path

import pytest

from del_core.language import parser_tables

ROOT = Path(__file__).resolve().parents[2]
STALE = "grammars changed: run python tools/generate_parsers.py and commit del_core/language/parser_tables.py"


def test_the_tables_were_generated_from_the_grammars_as_they_are():
    grammars = sorted(path.name for path in (ROOT / "grammars").glob("*.lark"))
    assert sorted(parser_tables.GRAMMAR_SHA256) == grammars
    for name, digest in parser_tables.GRAMMAR_SHA256.items():
        text = (ROOT / "grammars" / name).read_text(encoding="utf-8")
        assert hashlib.sha256(text.encode("utf-8")).hexdigest() == digest, f"{name}: {STALE}"


def _without_tables(text: str) -> list[str]:
    return [line for line in text.splitlines() if not line.startswith(("FORMULA = ", "SMCDEL = "))]


def test_the_tool_writes_the_committed_module_up_to_the_numbering_of_the_tables():
    """Lark numbers tokens and states in set order, so two runs of the tool may write different but
    equivalent tables: the rest of the module (the runtime, the grammars' hashes) must be the same."""
    lark = pytest.importorskip("lark")
    if lark.__version__ != parser_tables.__version__:
        pytest.skip(f"tables written with Lark {parser_tables.__version__}, Lark {lark.__version__} installed")
    generate = runpy.run_path(str(ROOT / "tools" / "generate_parsers.py"))["generate"]
    committed = (ROOT / "del_core" / "language" / "parser_tables.py").read_text(encoding="utf-8")
    assert _without_tables(generate()) == _without_tables(committed), STALE
