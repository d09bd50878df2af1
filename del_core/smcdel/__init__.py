# ruff: noqa: F401 - the imports under TYPE_CHECKING name the lazy exports for type checkers
"""SMCDEL's input format: parse ``.smcdel.txt`` files, translate them to epiplan, answer their queries.

`SMCDEL <https://github.com/jrclogic/SMCDEL>`_ (Gattinger) is the reference symbolic model checker for
Dynamic Epistemic Logic; its example files describe a knowledge structure (``VARS`` integer atoms, a
boolean ``LAW``, what each agent ``OBS``\\ erves) and ask ``TRUE?``, ``VALID?`` and ``WHERE?``. This
package reads them unchanged and answers the way the ``smcdel`` program does:

>>> from del_core.smcdel import parse_smcdel, run_smcdel
>>> lines = run_smcdel(parse_smcdel('''
... -- two children, each sees the other
... VARS 1,2
... LAW  Top
... OBS  alice: 2
...      bob:   1
... TRUE? {1,2} alice knows that 2
... WHERE? ~ alice knows whether 1
... '''))
>>> print("\\n".join(lines))
Is K alice 2 true at [1,2]?
True
<BLANKLINE>
At which states is ~Kw alice 1 true?
[]
[2]
[1]
[1,2]
<BLANKLINE>

What is read: everything SMCDEL's ``Lex.x``/``Parse.y`` accept (``VARS``, ``LAW``, ``OBS``, ``TRUE? {..}``,
``VALID?``, ``WHERE?``; ``Top``, ``Bot``, ``~``/``Not``/``not``/``¬``, ``&``/``∧``, ``|``/``∨``, ``->``/``→``,
``iff``, ``AND``/``OR``/``XOR``/``ONEOF (..)``, ``Forall``/``ForAll``/``Exists``, ``K i f``, ``Kw i f``,
``i knows that/whether f``, ``i knows whether (f, g)``, ``i,j comknow that/whether f`` with or without
brackets, ``[! f]``, ``[?! f]``, ``<! f>``, ``<?! f>``, the group announcements ``[i,j ! f]``,
``[i,j ?! f]``, ``<i,j ! f>``, ``<i,j ?! f>``, ``--`` comments), and from newer SMCDEL releases
``i,j distknow that/whether f`` and ``UPDATE! f``. Also accepted, where SMCDEL would stop: an agent
that observes nothing (``bob:``) and any white space inside ``knows that`` and the other two-word
keywords. Refused with a clear error where SMCDEL answers anyway: a ``TRUE?`` state outside the law,
an agent declared twice, and a modality under ``Forall``/``Exists`` (SMCDEL quantifies the BDD there,
which no epiplan formula says). Not reproduced: the ``-tex``/``-show`` outputs and the banner lines.

Modules: :mod:`~del_core.smcdel.syntax` (SMCDEL's formulas and printer), :mod:`~del_core.smcdel.parsing`
(the file grammar ``grammars/smcdel.lark``, errors with line and column), :mod:`~del_core.smcdel.translate`
(to epiplan formulas: SMCDEL's atom ``n`` is epiplan's ``p<n>``), :mod:`~del_core.smcdel.run` (the
queries) and :mod:`~del_core.smcdel.convert` (epiplan's knowledge-structure file).
"""

from typing import TYPE_CHECKING

from del_core.lazy import lazy_names

if TYPE_CHECKING:  # what the lazy names are, for type checkers
    from del_core.smcdel.convert import convert_smcdel_file, structure_document, to_structure_file
    from del_core.smcdel.detect import looks_like_smcdel
    from del_core.smcdel.parsing import (
        Query,
        SmcdelFile,
        SmcdelFileError,
        SmcdelSyntaxError,
        load_smcdel,
        parse_smcdel,
        parse_smcdel_formula,
    )
    from del_core.smcdel.run import load_smcdel_structure, run_smcdel, run_smcdel_file, smcdel_state_order
    from del_core.smcdel.syntax import pp_form
    from del_core.smcdel.translate import (
        EpiplanStructure,
        Translator,
        UnsupportedSmcdelError,
        atom_name,
        atom_number,
        to_epiplan,
        translate_file,
    )

# imported on first use: telling an SMCDEL file from a model loads neither the runner nor the BDDs
__all__, __getattr__, __dir__ = lazy_names(__name__, {
    "del_core.smcdel.parsing": ("SmcdelFile", "Query", "SmcdelSyntaxError", "SmcdelFileError", "parse_smcdel",
                                "load_smcdel", "parse_smcdel_formula"),
    "del_core.smcdel.detect": ("looks_like_smcdel",),
    "del_core.smcdel.syntax": ("pp_form",),
    "del_core.smcdel.translate": ("Translator", "to_epiplan", "translate_file", "EpiplanStructure", "atom_name",
                                  "atom_number", "UnsupportedSmcdelError"),
    "del_core.smcdel.run": ("run_smcdel", "run_smcdel_file", "smcdel_state_order", "load_smcdel_structure"),
    "del_core.smcdel.convert": ("to_structure_file", "convert_smcdel_file", "structure_document"),
})
