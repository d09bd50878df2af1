"""The classic puzzles, one module each, with both forms: an explicit model and a knowledge structure,
and the formulas that tell the story.

* :mod:`~del_core.examples.muddy_children` -- n children, some muddy; the father's announcement and
  rounds of "nobody knows whether they are muddy" (van Ditmarsch, van der Hoek and Kooi, ch. 4);
* :mod:`~del_core.examples.three_cards` -- cards 0, 1, 2 dealt to a, b, c (the "hexa" model);
* :mod:`~del_core.examples.consecutive_numbers` -- a and b are told consecutive numbers, each its own;
* :mod:`~del_core.examples.dining_cryptographers` -- Chaum's protocol with n cryptographers;
* :mod:`~del_core.examples.drinking_logicians` -- "Does everyone want a beer?";
* :mod:`~del_core.examples.sum_and_product` -- Freudenthal's puzzle.

Each module's ``model(...)`` is the explicit form (a :class:`~del_core.explicit.models.KripkeModel`)
and ``structure(...)`` the symbolic one (a :class:`~del_core.symbolic.structure.KnowledgeStructure`);
where one form is the natural one, the other is converted from it, so both answer the same formulas:

>>> from del_core.examples import muddy_children
>>> muddy_children.model(3, [1, 2]).holds(muddy_children.story(3, [1, 2]))
True
>>> kids = muddy_children.structure(30, range(1, 31))  # 2^30 states
>>> kids.holds(muddy_children.story(30, range(1, 31)))
True
"""

__all__ = ["muddy_children", "three_cards", "consecutive_numbers", "dining_cryptographers", "drinking_logicians",
           "sum_and_product"]
