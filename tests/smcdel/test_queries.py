"""Answering SMCDEL files: SMCDEL's questions, answers and order, for every example file, with the
symbolic backend and with an explicit Kripke model built state by state."""

from __future__ import annotations

from pathlib import Path

import pytest

from del_core.smcdel import parse_smcdel, run_smcdel, run_smcdel_file, smcdel_state_order
from tests.smcdel.explicit import ExplicitStructure

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "smcdel"

try:
    import del_core.symbolic  # noqa: F401

    ENGINES = [None, ExplicitStructure]  # None: the default, del_core.symbolic.KnowledgeStructure
except ImportError:  # pragma: no cover - the symbolic backend is built alongside
    ENGINES = [ExplicitStructure]
ENGINE_IDS = ["symbolic", "explicit"][-len(ENGINES):]

# The answers below were worked out by hand from the stories (the README example's are SMCDEL's README's).
EXPECTED: dict[str, str] = {
    "muddy_readme": """\
At which states is [! ((1 | 2) | 3)] Kw alice 1 true?
[]
[1]

Is [! ((1 | 2) | 3)] [! ((~Kw alice 1 & ~Kw bob 2) & ~Kw carol 3)] [! ((~Kw alice 1 & ~Kw bob 2) & ~Kw carol 3)] \
Ck "alice","bob","carol" ((1 & 2) & 3) valid on F?
True
""",
    "muddy_children": """\
Is ((~Kw alice 1 & ~Kw bob 2) & ~Kw carol 3) true at [1,2,3]?
True

Is Kw alice 1 valid on F?
False

At which states is ~[! ((1 | 2) | 3)] ~((Kw alice 1 | Kw bob 2) | Kw carol 3) true?
[1]
[2]
[3]

At which states is ~[! ((1 | 2) | 3)] ~~[! ((~Kw alice 1 & ~Kw bob 2) & ~Kw carol 3)] ~(Kw alice 1 & Kw bob 2) true?
[1,2]

Is [! ((1 | 2) | 3)] [! ((~Kw alice 1 & ~Kw bob 2) & ~Kw carol 3)] [! ((~Kw alice 1 & ~Kw bob 2) & ~Kw carol 3)] \
((K alice 1 & K bob 2) & K carol 3) true at [1,2,3]?
True
""",
    "connectives": """\
Is (T & ~F) true at [1]?
True

Is ((~2 & ~3) & ~F) true at [1]?
True

Is ((1->2)->3) true at []?
False

Is ((1 | 2) & 3) true at [1]?
False

Is (1=2->3) true at [3]?
True

Is XOR{"1","2","3"} true at [1,3]?
False

At which states is ((1 | 2 | 3) & (~(1 & 2) & ~(1 & 3) & ~(2 & 1) & ~(2 & 3) & ~(3 & 1) & ~(3 & 2))) true?
[1]
[2]
[3]

Is (((1->2) & (2->3))->(1->3)) valid on F?
True

Is (1 | ~1) valid on F?
True

At which states is (((1 & 2) | 3)->1) true?
[1]
[1,3]
[1,2]
[1,2,3]
[]
[2]
""",
    "knowledge": """\
Is (K alice 1 & ~Kw alice 2) true at [1,2]?
True

Is K alice (1 & 2) true at [1,2]?
False

Is Kw bob (1 & 2) true at [1,2]?
True

Is (Kw bob 1 & Kw bob 2) valid on F?
True

Is (Kw alice 1 & Kw alice 2) valid on F?
False

Is Ckw "alice","bob" 1 valid on F?
True

At which states is Ck "bob","carol" (1 | 3) true?

At which states is Dk "alice","bob" 2 true?
[2]
[2,3]
[1,2]
[1,2,3]

Is Dkw "alice","carol" (1 & 3) valid on F?
True

Is K Kwame 2 true at [2]?
True
""",
    "announcements": """\
Is [! 1] K bob 1 valid on F?
True

At which states is ~[! 1] ~K bob 1 true?
[1]
[1,3]
[1,2]
[1,2,3]

Is [?! 1] Kw bob 1 valid on F?
True

At which states is ~[?! 2] ~K alice 2 true?
[2]
[2,3]
[1,2]
[1,2,3]

Is [bob ?! 1](Kw bob 1 & K alice Kw bob 1) valid on F?
True

Is [bob ! 1](K bob 1 & ~K carol K bob 1) true at [1]?
True

At which states is ~[alice ! 2]~K alice 2 true?
[2]
[2,3]
[1,2]
[1,2,3]

Is ~[carol ?! 1]~Kw carol 1 valid on F?
True

Is K bob 1 valid on F?
True

At which states is T true?
[1]
[1,3]
[1,2]
[1,2,3]
""",
    "quantifiers": """\
At which states is T true?
[1]
[1,3]
[1,2]
[1,2,3]
[2]
[2,3]

Is Forall {P 1,P 2}: ((1 | 2)->3) valid on F?
False

At which states is Forall {P 1,P 2}: ((1 | 2)->3) true?
[1,3]
[1,2,3]
[2,3]

Is Exists {P 1}: (1 & 2) true at [2,3]?
True
""",
    "dining_cryptographers": """\
Is Ckw "anna","bert","cleo" 0 valid on F?
False

Is [?! XOR{"1","4","5"}] [?! XOR{"2","4","6"}] [?! XOR{"3","5","6"}] \
((0->Ck "anna","bert","cleo" 0) & (1->(~Kw bert 1 & ~Kw cleo 1))) valid on F?
True

Is [?! XOR{"1","4","5"}] [?! XOR{"2","4","6"}] [?! XOR{"3","5","6"}] Ck "anna","bert","cleo" ~0 true at [1,4]?
True
""",
    "drinking_logicians": """\
At which states is ~[! ~Kw first ((1 & 2) & 3)] ~~[! ~Kw second ((1 & 2) & 3)] ~~[! K third ((1 & 2) & 3)] ~T true?
[1,2,3]

Is [! ~Kw first ((1 & 2) & 3)] [! ~Kw second ((1 & 2) & 3)] Kw third ((1 & 2) & 3) valid on F?
True

Is K first ~((1 & 2) & 3) true at []?
True
""",
    "layout": """\
Is Kw a 0 valid on F?
True

Is (~0->~0) true at [0]?
True

Is K b 7 true at [7]?
True
""",
}


def test_every_example_file_has_its_expected_answers():
    assert sorted(EXPECTED) == sorted(p.name.removesuffix(".smcdel.txt") for p in EXAMPLES.glob("*.smcdel.txt"))


@pytest.mark.parametrize("engine", ENGINES, ids=ENGINE_IDS)
@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_example_file_answers(name, engine):
    lines = run_smcdel_file(EXAMPLES / f"{name}.smcdel.txt", engine=engine)
    assert "\n".join(lines) == EXPECTED[name]


@pytest.mark.parametrize("engine", ENGINES, ids=ENGINE_IDS)
def test_the_readme_example_gives_the_readmes_answers(engine):
    lines = run_smcdel_file(EXAMPLES / "muddy_readme.smcdel.txt", engine=engine)
    # SMCDEL's README prints "At which states is ... true?", [], [1], then "Is ... valid ...?", True
    where, states, valid = lines[0], lines[1:3], lines[4:6]
    assert where.startswith("At which states is ") and where.endswith(" true?")
    assert states == ["[]", "[1]"]
    assert valid[0].startswith("Is ") and valid[0].endswith(" valid on F?") and valid[1] == "True"
    assert lines[3] == lines[6] == ""


def test_where_lists_states_in_smcdels_order_and_every_state_once():
    # the function 2 | 3 over VARS 3,1,2: BDD paths 2 (then 3) by number; completion in VARS order (3 first)
    order = smcdel_state_order([3, 1, 2], [{2}, {3}, {1, 2}, {2, 3}, {1, 3}, {1, 2, 3}])
    assert order == [[2], [1, 2], [2, 3], [1, 2, 3], [3], [1, 3]]
    assert smcdel_state_order([1, 2], []) == []
    assert smcdel_state_order([1, 2], [set(), {1}, {2}, {1, 2}]) == [[], [2], [1], [1, 2]]


def test_a_file_without_queries_prints_nothing():
    assert run_smcdel(parse_smcdel("VARS 1 LAW Top OBS a: 1"), engine=ExplicitStructure) == []


def test_deep_query_formulas_are_answered():
    depth = 3_000
    text = f"VARS 1 LAW Top OBS a: 1\nVALID? {'~ ' * depth}(1 | ~1)\nWHERE? {'[! 1] ' * 200}a knows that 1"
    lines = run_smcdel(parse_smcdel(text))
    assert lines[1] == "True" and lines[-3:] == ["[]", "[1]", ""]
