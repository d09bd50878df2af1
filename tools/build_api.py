"""Build the API reference (HTML, from the docstrings) with pdoc: ``python tools/build_api.py [OUT]``.

OUT defaults to ``docs/api`` (not checked in). The reference covers every module of ``del_core`` and
``robotics_adapter`` and the program's modules (``epiplan.cli``, ``epiplan.commands``...); the ``epiplan``
package itself only re-exports ``del_core`` lazily, so it is left out (pdoc would read its lazy names as
missing submodules). Exits 1, listing them, if pdoc warns about anything (a broken cross-reference, a name
in ``__all__`` that does not resolve).
"""

from __future__ import annotations

import importlib
import pkgutil
import sys
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def modules() -> list[str]:
    """What the reference documents: every module of the two libraries (their packages re-export a chosen
    few, and pdoc follows ``__all__``, so each module is named) and the program's modules. Lark's generated
    parser tables are left out (pdoc walks their package: excluded by name)."""
    import del_core
    import epiplan
    import robotics_adapter

    found = []
    for package in (del_core, robotics_adapter):
        found.append(package.__name__)
        found += [m.name for m in pkgutil.walk_packages(package.__path__, f"{package.__name__}.")
                  if not m.name.endswith("parser_tables")]
    found += [f"epiplan.{m.name}" for m in pkgutil.iter_modules(epiplan.__path__) if m.name != "__main__"]
    # pdoc documents the submodules a package names in its __all__ with the package: not named twice
    shown = {f"{name}.{key}" for name in found for key in getattr(importlib.import_module(name), "__all__", ())}
    # and it walks the submodules of a package without __all__ itself
    walked = {name for name in found if not hasattr(importlib.import_module(name.rpartition(".")[0] or name), "__all__")
              and name.rpartition(".")[0] in found}
    return sorted(set(found) - shown - walked)


def build(out: Path, *, search: bool = True) -> list[str]:
    """Write the reference to ``out``; the warnings pdoc gave, one line each. ``search=False`` leaves out
    the search index (the pages and their warnings are the same)."""
    import pdoc
    import pdoc.render

    pdoc.render.configure(docformat="numpy", search=search, show_source=False)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        pdoc.pdoc(*modules(), "!del_core.language.parser_tables", output_directory=out)
    return [str(w.message).splitlines()[0] for w in caught]


def main(argv: list[str]) -> int:
    out = Path(argv[0]) if argv else ROOT / "docs" / "api"
    found = build(out)
    for line in found:
        print(f"warning: {line}", file=sys.stderr)
    print(f"wrote {out / 'index.html'}" + (f" ({len(found)} warnings)" if found else ""))
    return 1 if found else 0


if __name__ == "__main__":
    sys.path.insert(0, str(ROOT))
    sys.exit(main(sys.argv[1:]))
