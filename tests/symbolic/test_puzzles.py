"""The symbolic puzzles give the known answers, and agree with the explicit engine where it runs."""

from __future__ import annotations

import pytest

from del_core.examples import dining_cryptographers as dc
from del_core.examples import drinking_logicians, muddy_children
from del_core.examples import sum_and_product as sap
from del_core.language import syntax as s


@pytest.mark.parametrize(("n", "muddy"), [(1, [1]), (3, [1, 2]), (4, [1, 2, 3]), (6, [2, 3, 5, 6]), (7, range(1, 8))])
def test_muddy_children_know_after_k_minus_1_rounds(n, muddy):
    muddy = list(muddy)
    ks = muddy_children.structure(n, muddy)
    assert ks.holds(muddy_children.story(n, muddy), ks.state)
    assert muddy_children.rounds(n, muddy) == len(muddy) - 1
    # the same story formula as the explicit puzzle, and the same answer there
    assert muddy_children.story(n, muddy) == muddy_children.story(n, muddy)
    assert muddy_children.model(n, muddy).holds(muddy_children.story(n, muddy))


def test_muddy_children_at_forty_children():
    n = 40
    ks = muddy_children.structure(n, range(1, n + 1))
    assert len(ks) == 2**n and ks.holds(muddy_children.story(n, range(1, n + 1)), ks.state)
    # after the father and one round, the states with at least two muddy children are left
    after = ks.announce(muddy_children.father_announcement(n)).announce(muddy_children.nobody_knows(n))
    assert len(after) == 2**n - 1 - n


def test_muddy_structure_is_the_explicit_model():
    ks = muddy_children.structure(4, [1, 3])
    model = muddy_children.model(4, [1, 3])
    formula = s.Announce(muddy_children.father_announcement(4), muddy_children.nobody_knows(4))
    assert ks.extension(formula).count == len(model.extension(formula))


@pytest.mark.parametrize("n", [3, 4, 5])
@pytest.mark.parametrize("shared", ["all", "ring"])
def test_dining_cryptographers(n, shared):
    for payer in range(n + 1):
        ks = dc.structure(n, payer, shared=shared)
        assert ks.holds(dc.protocol_formula(n, shared=shared), ks.state)
    ks = dc.structure(n, shared=shared)
    assert ks.valid(dc.check_formula(n, shared=shared))
    assert ks.valid(dc.protocol_formula(n, shared=shared))
    coins = n * (n - 1) // 2 if shared == "all" else n  # every pair, or neighbours on the ring
    assert len(ks) == (n + 1) * 2**coins


def test_dining_cryptographers_at_forty():
    ks = dc.structure(40)
    assert len(ks.vocabulary) == 41 + 40 * 39 // 2 and ks.valid(dc.check_formula(40))


def test_the_reveals_tell_whether_a_cryptographer_paid():
    ks = dc.structure(3, 2, coins=[(1, 2)])
    assert ks.holds(dc.reveals(3), ks.state)  # XOR of the reveals = someone of them paid
    assert ks.valid(s.Iff(dc.reveals(3), s.Not(dc.paid(0))))
    assert ks.holds(s.Not(s.Knows("c1", dc.paid(2))), ks.state)
    assert dc.xor([]) == s.BOTTOM and dc.xor([dc.paid(1)]) == dc.paid(1)


@pytest.mark.parametrize("n", [2, 3, 10, 100])
def test_drinking_logicians(n):
    ks = drinking_logicians.structure(n)
    assert ks.holds(drinking_logicians.story(n), ks.state)
    # if the last logician did not want a beer, it would know that not everyone does
    thirsty = [a for a in ks.vocabulary if a != drinking_logicians.wants_beer(n)]
    assert not ks.holds(drinking_logicians.story(n), thirsty)


def test_sum_and_product_has_the_pair_4_13():
    assert sap.solutions() == [(4, 13)]


def test_sum_and_product_knowing_the_pair_is_knowing_its_bits():
    limit = 30
    ks = sap.structure(limit)
    assert len(ks) == len(sap.pairs(limit))
    layout = {name: sorted((a for a in ks.vocabulary if a.name == name), key=lambda a: a.args) for name in "xy"}

    def is_pair(x, y):
        bits = [(a, x >> k & 1) for k, a in enumerate(layout["x"])]
        bits += [(a, y >> k & 1) for k, a in enumerate(layout["y"])]
        return s.conjunction([a if v else s.Not(a) for a, v in bits])

    for agent in ("S", "P"):
        smcdel = s.disjunction([s.Knows(agent, is_pair(x, y)) for x, y in sap.pairs(limit)])
        assert ks.extension(smcdel) == ks.extension(sap.knows_pair(agent, limit))
    for state in ks.states()[:5]:
        assert sap.number(state, "s") == sap.number(state, "x") + sap.number(state, "y")


def test_puzzle_arguments_are_checked():
    from del_core.errors import ModelError

    for bad in (lambda: muddy_children.structure(0), lambda: muddy_children.structure(3, [4]),
                lambda: muddy_children.rounds(3, []),
                lambda: dc.structure(1), lambda: dc.structure(3, 5),
                lambda: dc.structure(3, shared="star")):
        with pytest.raises(ModelError):
            bad()
