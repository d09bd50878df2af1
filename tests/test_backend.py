"""The three backends satisfy :class:`del_core.backend.EpistemicModel` and answer the same formula
sequences alike through it: muddy children (n = 3) on all three, a KD45 private announcement on the
explicit model and the belief structure (a knowledge structure refuses it). ``mypy tests/test_backend.py``
checks the same statically (the lists of backends are typed ``list[EpistemicModel]``)."""

from __future__ import annotations

import pytest

from del_core.backend import EpistemicModel
from del_core.examples import muddy_children
from del_core.explicit.actions import announce_whether, private_announcement, public_announcement, public_assignment
from del_core.explicit.events import ActionStructure
from del_core.explicit.models import KripkeModel
from del_core.symbolic.belief import BeliefStructure
from del_core.symbolic.errors import NonS5ActionError
from del_core.symbolic.structure import KnowledgeStructure

FATHER = "m1 | m2 | m3"
NOBODY = "~Kw[c1] m1 & ~Kw[c2] m2 & ~Kw[c3] m3"
QUESTIONS = ["m1 & ~m3", "K[c1] m2", "Kw[c1] m1", "K[c3] (m1 & m2)", "C[c1,c2,c3] (m1 | m2 | m3)",
             "E[c1,c2] ~m3", "D[c1,c2] m1", "M[c2] ~m2", "B[c1] m2", "[!m3] K[c1] m3", f"[!{FATHER}] ~Kw[c1] m1",
             "[father] C[c1,c2,c3] (m1 | m2 | m3)"]


def muddy_backends() -> list[EpistemicModel]:
    explicit = muddy_children.model(3, [1, 2])
    ks = muddy_children.structure(3, [1, 2])
    return [explicit, ks, BeliefStructure.from_knowledge(ks)]


def trace(model: EpistemicModel, steps: list[tuple[str, object]], questions: list[str],
          actions: dict[str, ActionStructure]) -> list[tuple[str, tuple[int, int, bool, bool] | None, list[bool]]]:
    """The answers of every question after each step, through the protocol only, and until the first
    update the sizes and global answers too (an explicit update keeps what the designated pairs reach,
    a structure the whole product: the point answers alike, the rest of the model need not)."""
    found = []
    updated = False
    for kind, what in steps:
        if kind == "announce":
            model = model.announce(str(what))
        elif kind == "update":
            assert isinstance(what, ActionStructure)
            model = model.update(what)
            updated = True
        whole = None if updated else (len(model), len(model.extension("m1 | m2")), model.valid("m1 | m2 | m3"),
                                      model.satisfiable("~m1 & K[c2] m1"))
        found.append((kind, whole, [model.holds(q, actions=actions) for q in questions]))
    return found


def test_every_backend_is_an_epistemic_model():
    for model in muddy_backends():
        assert isinstance(model, EpistemicModel), type(model).__name__
        assert model.agents == ("c1", "c2", "c3")
    assert not isinstance(public_announcement("p"), EpistemicModel)  # an action model answers no formula
    assert {KripkeModel, KnowledgeStructure, BeliefStructure} <= {type(m) for m in muddy_backends()}


def test_muddy_children_answer_alike_through_the_protocol():
    actions: dict[str, ActionStructure] = {"father": public_announcement(FATHER, "father")}
    steps: list[tuple[str, object]] = [("start", None), ("announce", FATHER), ("announce", NOBODY),
                                       ("update", announce_whether("m3")), ("update", public_assignment({"m3": "m1"})),
                                       ("announce", "K[c1] m1")]
    explicit, *symbolic = (trace(m, steps, QUESTIONS, actions) for m in muddy_backends())
    for found in symbolic:
        assert found == explicit
    assert explicit[2][2][2] and explicit[1][1] == (7, 6, True, False)  # after one round c1 knows whether


def peek_backends() -> list[EpistemicModel]:
    ks = muddy_children.structure(3, [1, 2])
    return [muddy_children.model(3, [1, 2]), BeliefStructure.from_knowledge(ks)]


def test_a_kd45_private_announcement_answers_alike_on_the_model_and_the_belief_structure():
    peek = private_announcement("m1", ["c1"], "peek")
    questions = ["K[c1] m1", "B[c2] ~K[c1] m1", "K[c2] ~K[c1] m1", "CB[c2,c3] ~K[c1] m1", "B[c1] B[c2] ~K[c1] m1",
                 "Bd[c2] K[c1] m1", f"[!{FATHER}] (K[c1] m1 & ~Kw[c2] m2)"]
    steps: list[tuple[str, object]] = [("update", peek), ("announce", FATHER)]
    explicit, belief = (trace(m, steps, questions, {}) for m in peek_backends())
    assert belief == explicit
    # c1 knows; c2 believes it does not, and K reads the same KD45 relation (one relation per agent)
    assert explicit[0][2][:3] == [True, True, True]
    before = [m.holds("[peek] (K[c1] m1 & B[c2] ~K[c1] m1)", actions={"peek": peek}) for m in peek_backends()]
    assert before == [True, True]
    with pytest.raises(NonS5ActionError):
        muddy_children.structure(3, [1, 2]).update(peek)


def test_an_action_that_cannot_happen_at_the_point():
    tell = public_announcement("m3", "tell")
    for model in muddy_backends()[1:]:  # a structure has one actual state, and the action must happen there
        with pytest.raises(Exception, match="cannot happen"):
            model.update(tell)
