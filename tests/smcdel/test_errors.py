"""Malformed SMCDEL input: every error is an EpiplanError that says where (line, column), what it found
and what it expected, or, for a file that parses but makes no sense, which section and why."""

from __future__ import annotations

import pytest

from del_core.errors import EpiplanError, FormulaSyntaxError, ModelFileError
from del_core.smcdel import (
    SmcdelFileError,
    SmcdelSyntaxError,
    UnsupportedSmcdelError,
    load_smcdel,
    parse_smcdel,
    parse_smcdel_formula,
    run_smcdel,
)

HEAD = "VARS 1,2\nLAW Top\nOBS a: 1\n    b: 2\n"


@pytest.mark.parametrize(("text", "line", "column", "found", "expected"), [
    ("VARS 1\nLAW Top\nVALID? 1", 3, 1, "'VALID?'", ("'OBS'",)),
    ("VARS 1\nLAW 1 $ 1\nOBS a: 1", 2, 7, "'$'", ("an operator (& | -> iff)", "'OBS'")),
    ("VARS 1 LAW", 1, 11, "end of input", ("a formula",)),
    ("LAW Top", 1, 1, "'LAW'", ("'VARS'",)),
    ("VARS LAW Top", 1, 6, "'LAW'", ("an atom (an integer)",)),
    ("VARS 1 LAW Top OBS a 1", 1, 22, "'1'", ("':'",)),
    (HEAD + "TRUE? [1] 1", 5, 7, "'['", ("'{'",)),
    (HEAD + "VALID? a knows 1", 5, 10, "'knows'",
     ("','", "'comknow that'", "'comknow whether'", "'distknow that'", "'distknow whether'", "'knows that'",
      "'knows whether'")),
    (HEAD + "VALID? [! 1 2", 5, 13, "'2'", ("an operator (& | -> iff)", "']'")),
    (HEAD + "VALID? 1 ->", 5, 12, "end of input", ("a formula",)),
    (HEAD + "VALID? a knows that 1 a knows that 1", 5, 23, "'a'",
     ("an operator (& | -> iff)", "a query (TRUE? VALID? WHERE? UPDATE!)", "end of input")),
    (HEAD + "VALID? (1, 2)", 5, 8, "a list of formulas", ("a formula",)),
    (HEAD + "VALID? a knows that (1, 2)", 5, 21, "a list of formulas", ("a formula",)),
])
def test_syntax_errors_say_where_what_was_found_and_what_was_expected(text, line, column, found, expected):
    with pytest.raises(SmcdelSyntaxError) as info:
        parse_smcdel(text, "bad.smcdel.txt")
    error = info.value
    assert (error.line, error.column, error.found, error.expected) == (line, column, found, expected)
    assert isinstance(error, FormulaSyntaxError) and isinstance(error, EpiplanError)
    message = str(error)
    assert message.startswith(f"bad.smcdel.txt: line {line}, column {column}: ")
    assert message.splitlines()[-1] == " " * (column - 1) + "^"  # the caret under the offending token


def test_a_message_names_the_expected_tokens_in_words():
    with pytest.raises(SmcdelSyntaxError) as info:
        parse_smcdel(HEAD + "VALID? a knows 1")
    assert "unexpected 'knows'; expected ',', 'comknow that', " in str(info.value)
    assert "'knows that' or 'knows whether'" in str(info.value)


def test_a_formula_alone_has_no_path_in_its_message():
    with pytest.raises(SmcdelSyntaxError, match=r"^line 1, column 4: unexpected end of input; expected a formula"):
        parse_smcdel_formula("1 &")
    with pytest.raises(SmcdelSyntaxError, match="can only follow 'knows whether'"):
        parse_smcdel_formula("(1, 2)")


@pytest.mark.parametrize(("text", "key", "line", "column", "problem"), [
    ("VARS 1,2 LAW 1 & 3 OBS a: 1", "LAW", 1, 18, "atom 3 is not in VARS 1,2"),
    ("VARS 1,2 LAW Forall 3 1 OBS a: 1", "LAW", 1, 14, "atom 3 is not in VARS 1,2"),
    ("VARS 1,2 LAW 1 | a knows that 2 OBS a: 1", "LAW", 1, 18,
     "the law must be a boolean formula, but it has 'knows that'"),
    ("VARS 1,2 LAW [! 1] 2 OBS a: 1", "LAW", 1, 14, "the law must be a boolean formula, but it has '[! f]'"),
    ("VARS 1,2 LAW Top OBS a: 1, 4", "OBS", 1, 28, "atom 4 observed by a is not in VARS 1,2"),
    ("VARS 1,2 LAW Top OBS a: 1 a: 2", "OBS", 1, 27, "agent 'a' is declared twice"),
    (HEAD + "VALID? 1 & 5", "VALID?", 5, 12, "atom 5 is not in VARS 1,2"),
    (HEAD + "WHERE? a knows that c knows that 2", "WHERE?", 5, 21, "agent 'c' is not in OBS (agents: a, b)"),
    (HEAD + "VALID? (a, c) comknow that 2", "VALID?", 5, 8, "agent 'c' is not in OBS (agents: a, b)"),
    (HEAD + "VALID? [c ! 1] 2", "VALID?", 5, 8, "agent 'c' is not in OBS (agents: a, b)"),
    (HEAD + "TRUE? {1, 9} 1", "TRUE?", 5, 11, "atom 9 of the state is not in VARS 1,2"),
    (HEAD + "UPDATE! 3", "UPDATE!", 5, 9, "atom 3 is not in VARS 1,2"),
])
def test_sanity_errors_name_the_section_the_place_and_the_problem(text, key, line, column, problem):
    with pytest.raises(SmcdelFileError) as info:
        parse_smcdel(text, "odd.smcdel.txt")
    error = info.value
    assert (error.key, error.line, error.column) == (key, line, column)
    assert isinstance(error, ModelFileError)
    assert str(error) == f"odd.smcdel.txt: key {key!r}: line {line}, column {column}: {problem}"


def test_a_true_query_at_a_state_outside_the_law_is_refused():
    parsed = parse_smcdel("VARS 1,2 LAW 1 | 2 OBS a: 1\nTRUE? {} a knows that 1")
    with pytest.raises(SmcdelFileError, match=r"key 'TRUE\?': line 2, column 1: the state \{\} breaks the LAW"):
        run_smcdel(parsed)
    updated = parse_smcdel("VARS 1,2 LAW Top OBS a: 1\nUPDATE! 1\nTRUE? {2} Top")
    with pytest.raises(SmcdelFileError, match=r"the state \{2\} breaks the LAW and the UPDATE!s before it"):
        run_smcdel(updated)


def test_a_modality_under_a_boolean_quantifier_is_refused_when_answering():
    parsed = parse_smcdel("VARS 1 LAW Top OBS a: 1\nVALID? Exists 1 a knows that 1")
    with pytest.raises(UnsupportedSmcdelError, match=r"Exists over a formula with modalities \(line 2, column 17\)"):
        run_smcdel(parsed)


def test_unreadable_files(tmp_path):
    binary = tmp_path / "binary.smcdel.txt"
    binary.write_bytes(b"VARS 1 \xff")
    with pytest.raises(SmcdelFileError, match="not UTF-8"):
        load_smcdel(binary)
    with pytest.raises(OSError):
        load_smcdel(tmp_path / "missing.smcdel.txt")
