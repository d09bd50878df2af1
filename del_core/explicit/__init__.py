"""The explicit backend: Kripke and plausibility models as arrays, action models, product updates,
upgrades, the vectorised checker, explanations and bisimulation.

Beside it, :mod:`del_core.symbolic` answers the same formulas on BDDs; both meet
:class:`del_core.backend.EpistemicModel`.
"""
