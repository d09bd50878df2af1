"""The shape of del_core: its modules import one another in layers, never in a circle.

The imports are read with ``ast`` (nothing is executed). Every module-level import between del_core's
modules counts, those under ``if TYPE_CHECKING:`` too, and together they must form a directed acyclic
graph. The modules of the subpackages (``del_core.symbolic.structure``, ``del_core.smcdel.run``...) are
nodes of their own, and a subpackage's ``__init__`` is the node ``del_core.symbolic``: so the graph
holds the layers inside each subpackage as well as those between it and the rest of del_core. (Loading
``del_core.symbolic.bdd`` runs ``del_core/symbolic/__init__.py`` first, as every module runs
``del_core/__init__.py``; that parent import is not an edge, or every package would be a circle.)

Imports made inside functions are few and each gives its reason on its line: in del_core's own
modules those of del_core's modules; in the subpackages every one, and there only lazy imports of
the third-party packages listed below.
"""

from __future__ import annotations

import ast
import functools
from pathlib import Path

import networkx as nx
import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "del_core"
SUBPACKAGES = sorted(path.parent.name for path in PACKAGE.glob("*/__init__.py"))
MAX_FUNCTION_LOCAL = 6  # imports of del_core's modules inside functions, in all of del_core
MAX_SUBPACKAGE_LOCAL = 6  # imports of anything inside functions, in the subpackages
GENERATED = "parser_tables.py"  # Lark's standalone runtime (a node importing only the standard library)
LAYERS = ("language", "explicit", "io")  # the explicit engine's folders: their modules are named alone below
BACKENDS = ("symbolic", "smcdel")  # inside these, a function imports only the heavy packages below
LAZY_THIRD_PARTY = {"dd.cudd", "dd.autoref", "tomli_w"}  # what a subpackage may import inside a function


def _node(path: Path) -> str:
    """``del_core``, ``del_core.language.syntax``..., ``del_core.symbolic`` (its ``__init__``)..."""
    parts = path.relative_to(PACKAGE).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(("del_core", *parts))


def _names(node: ast.Import | ast.ImportFrom, nodes: set[str]) -> list[str]:
    """The dotted names an import statement reaches (``from del_core import syntax`` is the module)."""
    if isinstance(node, ast.Import):
        return [alias.name for alias in node.names]
    if node.level:  # pragma: no cover - del_core uses absolute imports
        raise AssertionError(f"relative import at line {node.lineno}: use absolute del_core imports")
    base = node.module or ""
    return [f"{base}.{alias.name}" if f"{base}.{alias.name}" in nodes else base for alias in node.names]


def _targets(node: ast.Import | ast.ImportFrom, nodes: set[str]) -> list[str]:
    """The del_core nodes an import statement reaches: for each name, the longest prefix that is a node."""
    found = []
    for name in _names(node, nodes):
        parts = name.split(".")
        for end in range(len(parts), 0, -1):
            if ".".join(parts[:end]) in nodes:
                found.append(".".join(parts[:end]))
                break
    return found


def _imports(tree: ast.Module) -> tuple[list[ast.Import | ast.ImportFrom], list[ast.Import | ast.ImportFrom]]:
    """The module-level imports (class bodies and ``if`` blocks included) and those inside functions."""
    top: list[ast.Import | ast.ImportFrom] = []
    local: list[ast.Import | ast.ImportFrom] = []
    stack: list[tuple[ast.AST, bool]] = [(tree, False)]
    while stack:
        item, in_function = stack.pop()
        if isinstance(item, ast.Import | ast.ImportFrom):
            (local if in_function else top).append(item)
        inside = in_function or isinstance(item, ast.FunctionDef | ast.AsyncFunctionDef)
        stack.extend((child, inside) for child in ast.iter_child_nodes(item))
    return top, local


Local = tuple[str, int, str, str]  # (file, line, what it imports, the source line)


def _read() -> tuple[nx.DiGraph, list[Local], list[Local]]:
    files = sorted(PACKAGE.rglob("*.py"))
    nodes = {_node(path) for path in files}
    graph = nx.DiGraph()
    graph.add_nodes_from(nodes)
    local: list[Local] = []
    in_subpackages: list[Local] = []
    for path in files:
        if path.name == GENERATED:
            continue
        source = path.read_text(encoding="utf-8")
        lines = source.splitlines()
        here = _node(path)
        where = str(path.relative_to(PACKAGE.parent))
        top, inner = _imports(ast.parse(source, str(path)))
        for statement in top:
            graph.add_edges_from((here, target) for target in _targets(statement, nodes) if target != here)
        for statement in inner:
            text = lines[statement.lineno - 1]
            local.extend((where, statement.lineno, target, text)
                         for target in _targets(statement, nodes) if target != here)
            if path.parent.name in BACKENDS:
                in_subpackages.extend((where, statement.lineno, name, text) for name in _names(statement, nodes))
    return graph, local, in_subpackages


@functools.cache
def _graph() -> tuple[nx.DiGraph, list[Local], list[Local]]:
    """:func:`_read` once per process, when a test first asks (not while the tests are collected)."""
    return _read()


def graph() -> nx.DiGraph:
    return _graph()[0]


def _q(name: str) -> str:
    """The node a short name means: ``syntax`` is ``del_core.language.syntax``, ``symbolic.bdd`` itself."""
    for layer in LAYERS:
        if f"del_core.{layer}.{name}" in graph():
            return f"del_core.{layer}.{name}"
    return f"del_core.{name}"


def test_subpackage_modules_are_nodes_of_their_own():
    for sub in ("symbolic", "smcdel"):
        assert sub in SUBPACKAGES
        assert {f"del_core.{sub}", f"del_core.{sub}.syntax" if sub == "smcdel" else f"del_core.{sub}.bdd"} \
            <= set(graph())


def test_the_module_level_imports_of_del_core_form_no_circle():
    if not nx.is_directed_acyclic_graph(graph()):
        circle = [source for source, _ in nx.find_cycle(graph())]
        pytest.fail("an import circle: " + " -> ".join([*circle, circle[0]]))


def test_function_local_imports_are_few_and_give_their_reason():
    assert len(_graph()[1]) <= MAX_FUNCTION_LOCAL, _graph()[1]
    for path, line, target, text in _graph()[1]:
        assert "#" in text, f"{path}:{line} imports {target} inside a function without saying why"


def test_subpackages_import_inside_functions_only_heavy_third_party_packages_and_say_why():
    assert len(_graph()[2]) <= MAX_SUBPACKAGE_LOCAL, _graph()[2]
    for path, line, name, text in _graph()[2]:
        assert name in LAZY_THIRD_PARTY, f"{path}:{line} imports {name} inside a function: import it at the top"
        assert "#" in text, f"{path}:{line} imports {name} inside a function without saying why"


def _reaches(module: str) -> set[str]:
    return nx.descendants(graph(), _q(module))


@pytest.mark.parametrize(("module", "allowed"), [
    ("errors", set()),
    ("nodes", set()),
    ("parser_tables", set()),  # generated: Lark's runtime and the grammars' tables
    ("syntax_errors", {"parser_tables"}),
    ("relations", set()),
    ("syntax", {"nodes", "errors"}),  # syntax knows nothing of semantics (nor of its notations)
    ("printing", {"syntax", "nodes", "errors"}),
    ("parsing", {"syntax", "nodes", "errors", "syntax_errors", "parser_tables"}),
])
def test_the_language_and_the_relations_are_the_bottom_layers(module, allowed):
    assert _reaches(module) == {_q(name) for name in allowed}


@pytest.mark.parametrize("module", ["kripke", "events", "product", "upgrades", "checking", "bisimulation",
                                    "update", "explain", "render"])
def test_the_logic_works_on_the_data_classes_below_the_facade(module):
    above = {"models", "actions", "files"}
    assert not _reaches(module) & ({_q(name) for name in above} | _inside("examples"))


def _imported(package: str) -> set[str]:
    """Every top-level package any import statement of ``package`` names (inside functions too)."""
    found = set()
    for path in (PACKAGE.parent / package).rglob("*.py"):
        for statement in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            if isinstance(statement, ast.Import):
                found.update(alias.name.split(".")[0] for alias in statement.names)
            elif isinstance(statement, ast.ImportFrom) and statement.module:
                found.add(statement.module.split(".")[0])
    return found


def test_the_libraries_never_import_the_program():
    """``epiplan`` (the command line) sits on both libraries; ``del_core`` knows neither of the others."""
    assert not _imported("del_core") & {"epiplan", "robotics_adapter"}
    assert "epiplan" not in _imported("robotics_adapter")


def _inside(sub: str) -> set[str]:
    return {node for node in graph() if node.startswith(f"del_core.{sub}.")}


@pytest.mark.parametrize("sub", ["symbolic", "smcdel"])
def test_the_subpackages_sit_on_the_explicit_engine(sub):
    package = {f"del_core.{sub}", *_inside(sub)}
    users = {source for source in graph() if source not in package and set(graph().successors(source)) & package}
    # (the puzzles hold both forms of each)
    assert users <= {*_inside("examples"), "del_core.smcdel", *_inside("smcdel")}, users


def test_the_symbolic_backend_never_reaches_the_smcdel_reader():
    for module in {"symbolic", *(m.removeprefix("del_core.") for m in _inside("symbolic"))}:
        assert not _reaches(module) & {"del_core.smcdel", *_inside("smcdel")}, module


@pytest.mark.parametrize(("module", "allowed"), [
    # the bottom: BDDs and plain data over variable names, atoms and formulas
    ("symbolic.errors", {"errors"}),
    ("symbolic.bdd", {"symbolic.errors", "errors"}),
    ("symbolic.frames", {"symbolic.bdd", "symbolic.errors", "syntax", "nodes", "errors"}),
    ("symbolic.laws", {"symbolic.bdd", "symbolic.errors", "syntax", "nodes", "errors"}),
])
def test_the_bottom_of_the_symbolic_backend(module, allowed):
    assert _reaches(module) == {_q(name) for name in allowed}


@pytest.mark.parametrize("module", ["errors", "bdd", "frames", "laws", "transformers", "conversion", "product",
                                    "translate"])
def test_below_the_structure_nothing_knows_the_structure(module):
    above = {"symbolic", "symbolic.structure", "symbolic.files"}
    assert not _reaches(f"symbolic.{module}") & ({_q(name) for name in above} | _inside("examples"))


@pytest.mark.parametrize(("module", "below"), [
    ("symbolic.transformers", {"product", "translate"}),  # a transformer is data; the product is on BDDs
    ("symbolic.product", {"translate"}),  # the product takes the event law's BDD, the evaluator reads it
    ("symbolic.conversion", {"bdd", "frames", "transformers", "product", "translate"}),  # plain data
])
def test_the_symbolic_layers(module, below):
    assert not _reaches(module) & {f"del_core.symbolic.{name}" for name in below}


def test_the_double_vocabulary_sits_on_the_bdds_alone():
    assert _reaches("symbolic.doubling") == {"del_core.symbolic.bdd", "del_core.symbolic.errors", "del_core.errors"}


@pytest.mark.parametrize(("module", "above"), [
    # the product takes the conditions' BDDs, the evaluator reads formulas and calls it, the facade sits
    # on the evaluator, bisimulation on the facade
    ("symbolic.belief_product", {"belief_translate", "belief", "bisimulation", "structure", "translate"}),
    ("symbolic.belief_translate", {"belief", "bisimulation", "structure", "translate"}),
    ("symbolic.belief", {"bisimulation"}),
])
def test_the_belief_structure_layers(module, above):
    assert not _reaches(module) & {f"del_core.symbolic.{name}" for name in above}


@pytest.mark.parametrize(("module", "allowed"), [
    ("smcdel.syntax", {"nodes"}),
    ("smcdel.detect", set()),
    ("smcdel.parsing", {"smcdel.syntax", "nodes", "errors", "syntax_errors", "parser_tables"}),
])
def test_the_smcdel_reader_parses_below_what_it_translates_and_runs(module, allowed):
    assert _reaches(module) == {_q(name) for name in allowed}


def test_translating_smcdel_needs_no_runner_or_writer():
    assert not _reaches("smcdel.translate") & {"del_core.smcdel.run", "del_core.smcdel.convert",
                                                "del_core.symbolic", *_inside("symbolic")}
