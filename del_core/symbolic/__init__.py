"""The symbolic backend: knowledge structures on BDDs (SMCDEL's semantics), for S5 models with
billions of worlds, and belief structures (relations as BDDs) for any Kripke model.

>>> from del_core.symbolic import BeliefStructure, KnowledgeStructure
>>> ks = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"], "b": ["q"]})
>>> ks.holds("K[a] p | M[a] ~q", {"p", "q"}), ks.holds("[!p] K[a] p"), len(ks)
(True, True, 3)
>>> BeliefStructure(["p"], "true", {"a": "p_"}, state=[]).holds("B[a] p & ~p")
True
"""

from del_core.symbolic.belief import BeliefParts, BeliefStructure, primed
from del_core.symbolic.bisimulation import bisimilar, bisimulation_blocks, disjoint_union, minimise
from del_core.symbolic.errors import (
    LawError,
    NonS5ActionError,
    PlausibilityError,
    StateError,
    StructureSizeError,
    SymbolicError,
    UnsupportedOperatorError,
    VocabularyError,
)
from del_core.symbolic.factored import product_structure, product_structure_states
from del_core.symbolic.files import (
    check_structure_file,
    is_structure_file,
    load_any_structure,
    load_structure,
    save_structure,
)
from del_core.symbolic.structure import Extension, KnowledgeStructure
from del_core.symbolic.transformers import KnowledgeTransformer, from_action

__all__ = [
    "KnowledgeStructure", "Extension", "KnowledgeTransformer", "from_action",
    "load_structure", "load_any_structure", "save_structure", "is_structure_file", "check_structure_file",
    "SymbolicError", "VocabularyError", "LawError", "UnsupportedOperatorError", "NonS5ActionError", "StateError",
    "StructureSizeError", "PlausibilityError",
    "BeliefStructure", "BeliefParts", "primed", "bisimilar", "bisimulation_blocks", "minimise", "disjoint_union",
    "product_structure", "product_structure_states",
]
