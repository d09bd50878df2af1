"""Epistemic task allocation and gossip (genetic algorithm, exact solver, evaluator)."""

__all__: list[str] = []
