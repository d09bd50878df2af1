"""The command line, through ``main(argv)``."""

import json
import subprocess
import sys

from epiplan.cli import main


def test_version(capsys):
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.startswith("epiplan ")


def test_help(capsys):
    assert main(["--help"]) == 0
    out = capsys.readouterr().out
    assert "parse" in out and "sim" in out


def test_parse_prints_canonical_form(capsys):
    assert main(["parse", "K_a (p and q)"]) == 0
    assert capsys.readouterr().out == "K[a] (p & q)\n"


def test_parse_unicode(capsys):
    assert main(["parse", "--unicode", "~p -> q"]) == 0
    assert capsys.readouterr().out == "¬p → q\n"


def test_parse_json(capsys):
    assert main(["parse", "--json", "K[a] B[b] status(u, 1) | [!p] q"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data == {
        "canonical": "K[a] B[b] status(u, 1) | [!p] q",
        "unicode": "K[a] B[b] status(u, 1) ∨ [!p] q",
        "atoms": ["p", "q", "status(u, 1)"],
        "agents": ["a", "b"],
        "size": 7,
        "modal_depth": 2,
    }


def test_bad_formula_exits_2_with_a_clear_message(capsys):
    assert main(["parse", "K[a p"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert "line 1, column 5" in captured.err and "expected ']'" in captured.err
    assert "Traceback" not in captured.err


def test_usage_error_exits_2(capsys):
    assert main(["parse"]) == 2
    assert main(["no-such-command"]) == 2
    assert main([]) == 2


def test_python_dash_m_del_core():
    done = subprocess.run([sys.executable, "-m", "epiplan", "parse", "p & "], capture_output=True, text=True)
    assert done.returncode == 2
    assert "unexpected end of input" in done.stderr and "Traceback" not in done.stderr
