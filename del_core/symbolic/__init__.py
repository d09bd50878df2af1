"""The symbolic backend: knowledge structures on BDDs (SMCDEL's semantics), for S5 models with
billions of worlds.

>>> from del_core.symbolic import KnowledgeStructure
>>> ks = KnowledgeStructure(["p", "q"], "p | q", {"a": ["p"], "b": ["q"]})
>>> ks.holds("K[a] p | M[a] ~q", {"p", "q"}), ks.holds("[!p] K[a] p"), len(ks)
(True, True, 3)
"""

from del_core.symbolic.errors import (
    LawError,
    NonS5ActionError,
    StateError,
    StructureSizeError,
    SymbolicError,
    UnsupportedOperatorError,
    VocabularyError,
)
from del_core.symbolic.files import check_structure_file, is_structure_file, load_structure, save_structure
from del_core.symbolic.structure import Extension, KnowledgeStructure
from del_core.symbolic.transformers import KnowledgeTransformer, from_action

__all__ = [
    "KnowledgeStructure", "Extension", "KnowledgeTransformer", "from_action",
    "load_structure", "save_structure", "is_structure_file", "check_structure_file",
    "SymbolicError", "VocabularyError", "LawError", "UnsupportedOperatorError", "NonS5ActionError", "StateError",
    "StructureSizeError",
]
