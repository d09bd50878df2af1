"""The formula language: immutable formula nodes, their parser and their printers.

Knows nothing of models. :mod:`~del_core.language.syntax` holds the nodes and their constructors,
:mod:`~del_core.language.parsing` reads text (LALR tables generated into
:mod:`~del_core.language.parser_tables` by ``tools/generate_parsers.py``),
:mod:`~del_core.language.printing` writes text, Unicode and LaTeX.
"""
