"""The symbolic puzzles give the known answers, and agree with the explicit engine where it runs."""

from __future__ import annotations

import pytest

from del_core import puzzles as explicit
from del_core import syntax as s
from del_core.symbolic import puzzles as P


@pytest.mark.parametrize(("n", "muddy"), [(1, [1]), (3, [1, 2]), (4, [1, 2, 3]), (6, [2, 3, 5, 6]), (7, range(1, 8))])
def test_muddy_children_know_after_k_minus_1_rounds(n, muddy):
    muddy = list(muddy)
    ks = P.muddy_children(n, muddy)
    assert ks.holds(P.muddy_story(n, muddy), ks.state)
    assert P.muddy_rounds(n, muddy) == len(muddy) - 1
    # the same story formula as the explicit puzzle, and the same answer there
    assert P.muddy_story(n, muddy) == explicit.muddy_story(n, muddy)
    assert explicit.muddy_children(n, muddy).holds(explicit.muddy_story(n, muddy))


def test_muddy_children_at_forty_children():
    n = 40
    ks = P.muddy_children(n, range(1, n + 1))
    assert len(ks) == 2**n and ks.holds(P.muddy_story(n, range(1, n + 1)), ks.state)
    # after the father and one round, the states with at least two muddy children are left
    after = ks.announce(P.father_announcement(n)).announce(P.nobody_knows(n))
    assert len(after) == 2**n - 1 - n


def test_muddy_structure_is_the_explicit_model():
    ks = P.muddy_children(4, [1, 3])
    model = explicit.muddy_children(4, [1, 3])
    formula = s.Announce(P.father_announcement(4), P.nobody_knows(4))
    assert ks.extension(formula).count == len(model.extension(formula))


@pytest.mark.parametrize("n", [3, 4, 5])
@pytest.mark.parametrize("shared", ["all", "ring"])
def test_dining_cryptographers(n, shared):
    for payer in range(n + 1):
        ks = P.dining_cryptographers(n, payer, shared=shared)
        assert ks.holds(P.dc_protocol_formula(n, shared=shared), ks.state)
    ks = P.dining_cryptographers(n, shared=shared)
    assert ks.valid(P.dc_check_formula(n, shared=shared))
    assert ks.valid(P.dc_protocol_formula(n, shared=shared))
    coins = len(P._pairs(n, shared))
    assert len(ks) == (n + 1) * 2**coins


def test_dining_cryptographers_at_forty():
    ks = P.dining_cryptographers(40)
    assert len(ks.vocabulary) == 41 + 40 * 39 // 2 and ks.valid(P.dc_check_formula(40))


def test_the_reveals_tell_whether_a_cryptographer_paid():
    ks = P.dining_cryptographers(3, 2, coins=[(1, 2)])
    assert ks.holds(P.dc_reveals(3), ks.state)  # XOR of the reveals = someone of them paid
    assert ks.valid(s.Iff(P.dc_reveals(3), s.Not(P.paid(0))))
    assert ks.holds(s.Not(s.Knows("c1", P.paid(2))), ks.state)
    assert P.xor([]) == s.BOTTOM and P.xor([P.paid(1)]) == P.paid(1)


@pytest.mark.parametrize("n", [2, 3, 10, 100])
def test_drinking_logicians(n):
    ks = P.drinking_logicians(n)
    assert ks.holds(P.drinking_formula(n), ks.state)
    # if the last logician did not want a beer, it would know that not everyone does
    thirsty = [a for a in ks.vocabulary if a != P.wants_beer(n)]
    assert not ks.holds(P.drinking_formula(n), thirsty)


def test_sum_and_product_has_the_pair_4_13():
    assert P.sap_solutions() == [(4, 13)]


def test_sum_and_product_knowing_the_pair_is_knowing_its_bits():
    limit = 30
    ks = P.sum_and_product(limit)
    assert len(ks) == len(P.sap_pairs(limit))
    layout = P._sap_layout(limit)

    def is_pair(x, y):
        bits = [(a, x >> k & 1) for k, a in enumerate(layout["x"])]
        bits += [(a, y >> k & 1) for k, a in enumerate(layout["y"])]
        return s.conjunction([a if v else s.Not(a) for a, v in bits])

    for agent in ("S", "P"):
        smcdel = s.disjunction([s.Knows(agent, is_pair(x, y)) for x, y in P.sap_pairs(limit)])
        assert ks.extension(smcdel) == ks.extension(P.sap_knows_pair(agent, limit))
    for state in ks.states()[:5]:
        assert P.sap_number(state, "s") == P.sap_number(state, "x") + P.sap_number(state, "y")


def test_puzzle_arguments_are_checked():
    from del_core.errors import ModelError

    for bad in (lambda: P.muddy_children(0), lambda: P.muddy_children(3, [4]), lambda: P.muddy_rounds(3, []),
                lambda: P.dining_cryptographers(1), lambda: P.dining_cryptographers(3, 5),
                lambda: P.dining_cryptographers(3, shared="star")):
        with pytest.raises(ModelError):
            bad()
