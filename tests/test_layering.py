"""The layering of ``workbench/``, read from the source (AST), nothing imported.

Four rules (docs/architecture.md, "Layers and the import rules"):

1. **Stage order.** A module imports only modules of its own layer or of earlier layers
   (``LAYERS`` below, the one table of the order). Imports inside functions count.
2. **Commands on top.** No module outside the command layer imports a command module.
3. **No circle.** No two modules reach each other through imports (module level or inside
   functions: a deferred import hides a circle from the interpreter, not from a reader).
4. **The verify catalogue is true.** Every module that ``workbench/verify/core.py``
   ``CASE_IMPORTS`` lists exists, and every ``cases_*.py`` is listed.

A known violation would be listed in ``KNOWN_TODAY`` (empty now), so that any *new* violation
fails; an entry that no longer
occurs fails too (``test_known_today_entries_still_occur``), so the list only shrinks. The
scanner itself is tested on a tiny synthetic package (``test_scanner_*``), and once on a copy
of the real tree with one bad import added, to show the rules can fail.
"""

from __future__ import annotations

import ast
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1] / "workbench"

# The order of the layers, earliest first. A layer names the top-level modules and
# subpackages of ``workbench`` that belong to it. Modules of one layer may import each other
# (rule 3 still forbids circles); a module may import any earlier layer.
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    # errors, contracts, and the files and checksums (storage) that the config writes through
    ("base", ("errors", "values", "contracts", "lazy", "threads", "storage")),
    ("config", ("config",)),
    ("support", ("guards",)),  # the guard mechanics (reads its limits through the config)
    ("mesh", ("mesh",)),
    ("fe", ("fe",)),
    ("reduction", ("reduction",)),
    ("dynamics", ("dynamics",)),
    ("post", ("post",)),  # the stress / K history of a run -> statistics, cycles, loading
    ("fracture", ("fracture",)),
    ("interop", ("interop",)),  # beside the chain: handed FE / reduced objects, writes files
    ("study", ("study",)),
    ("tools", ("verify", "testing")),  # call every stage
    ("commands", ("commands",)),  # on top: parse, call the public API, print
)

# Layers that may import less than every earlier layer: interop is handed the FE model and
# the reduced cage and imports no stage after ``fe`` (docs/architecture.md).
IMPORTS_AT_MOST = {"interop": "fe"}

# The root package: ``__version__`` and a lazy facade (its imports run at attribute access).
# Any module may import it; its own deferred imports are not edges of the graph.
ROOT_PACKAGE = "workbench"

# Known violations, each to be removed by later work (empty since the issue-24 moves merged:
# the commands wing, the storage layer, the stage size estimates and both circles); any other
# violation fails now. The verify registry (``verify.core`` imports the case modules inside the
# ``CASE_IMPORTS`` functions, the case modules import ``verify.core`` for ``case`` / ``Check``)
# closes a circle that is left out of rule 3 (below).
KNOWN_TODAY: frozenset[tuple] = frozenset()

# The verify registry's edges, ``verify.core`` -> each module ``CASE_IMPORTS`` lists: left out
# of rule 3 only (any other import closing a circle through ``verify`` is still found). To
# open it, ``case`` / ``Check`` would move to a module that does not also list the cases.
REGISTRY = ("workbench.verify.core", "verify/core.py")

# --------------------------------------------------------------------------- the scanner


@dataclass(frozen=True)
class Edge:
    importer: str
    imported: str
    line: int


def module_names(root: Path) -> dict[str, Path]:
    """{dotted module name: file} of every ``.py`` file under the package directory ``root``."""
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = path.relative_to(root.parent).with_suffix("").parts
        out[".".join(parts[:-1] if parts[-1] == "__init__" else parts)] = path
    return out


def import_edges(root: Path) -> list[Edge]:
    """Every import of a module of the package by another, module level and inside functions.

    ``from a.b import c`` is an edge to ``a.b.c`` when that is a module, else to ``a.b``;
    relative imports are resolved against the importer's package.
    """
    package = root.name
    modules = module_names(root)
    edges = []
    for name, path in modules.items():
        is_package = path.name == "__init__.py"
        here = name if is_package else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    base = here.split(".")[: len(here.split(".")) - node.level + 1]
                    source = ".".join(base + ([node.module] if node.module else []))
                else:
                    source = node.module or ""
                targets = [
                    f"{source}.{a.name}" if f"{source}.{a.name}" in modules else source
                    for a in node.names
                ]
            for target in targets:
                if target == package or target.startswith(package + "."):
                    while target not in modules and "." in target:  # import a.b.c -> module a.b
                        target = target.rpartition(".")[0]
                    if target != name:
                        edges.append(Edge(name, target, node.lineno))
    return edges


def is_command(module: str) -> bool:
    """A command module: under ``<pkg>.commands``, the top ``cli`` / ``command`` modules, or
    (today, before the move) a stage's ``cli.py`` / ``cli_*.py``."""
    parts = module.split(".")
    if len(parts) >= 2 and parts[1] in ("commands", "cli", "command"):
        return True
    return parts[-1] == "cli" or parts[-1].startswith("cli_")


def layer_of(module: str, layers=LAYERS) -> int:
    """The index in ``layers`` of a module's layer: that of its top-level name under the root
    package. A stage's own ``cli.py`` has its stage's layer for the order (it sits in the stage
    until it moves to ``commands/``); for rule 2 it is a command (``is_command``)."""
    top = module.split(".")[1]
    for index, (_, members) in enumerate(layers):
        if top in members:
            return index
    raise AssertionError(
        f"{module}: its top-level name {top!r} is in no layer of LAYERS (tests/test_layering.py);"
        " add it to the layer it belongs to"
    )


def order_violations(edges, root_package: str, layers=LAYERS, at_most=None) -> set[tuple]:
    """Imports of a later layer, or beyond the ceiling ``at_most`` gives a layer."""
    at_most = IMPORTS_AT_MOST if at_most is None else at_most
    names = [name for name, _ in layers]
    out = set()
    for e in edges:
        if root_package in (e.importer, e.imported) or is_command(e.imported):
            continue  # an import of a command is rule 2's (command_violations)
        mine, theirs = layer_of(e.importer, layers), layer_of(e.imported, layers)
        ceiling = names.index(at_most[names[mine]]) if names[mine] in at_most else mine
        if theirs > mine or (theirs != mine and theirs > ceiling):
            out.add(("order", e.importer, e.imported))
    return out


def command_violations(edges) -> set[tuple]:
    return {
        ("command", e.importer, e.imported)
        for e in edges
        if is_command(e.imported) and not is_command(e.importer)
    }


def circles(edges, root_package: str, ignore=frozenset()) -> set[tuple]:
    """The strongly connected components of more than one module (Tarjan), as sorted tuples;
    ``ignore``: (importer, imported) pairs left out of the graph."""
    graph: dict[str, set[str]] = {}
    for e in edges:
        if (e.importer, e.imported) in ignore:
            continue
        if root_package not in (e.importer, e.imported):
            graph.setdefault(e.importer, set()).add(e.imported)
            graph.setdefault(e.imported, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out = set()

    def visit(v: str) -> None:  # recursion depth <= number of modules (a few hundred)
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                out.add(("circle", tuple(sorted(component))))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return out


def verify_catalogue(core: Path) -> list[str]:
    """The module names ``CASE_IMPORTS`` of ``core`` lists: the modules its entries import
    (entries are functions doing ``from pkg.verify import m``), or its string entries."""
    tree = ast.parse(core.read_text(encoding="utf-8"))
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    entries = None
    for node in tree.body:
        target = node.targets[0] if isinstance(node, ast.Assign) else getattr(node, "target", None)
        if isinstance(target, ast.Name) and target.id == "CASE_IMPORTS":
            entries = node.value.elts
    assert entries is not None, f"{core}: no CASE_IMPORTS tuple"
    listed = []
    for entry in entries:
        if isinstance(entry, ast.Constant) and isinstance(entry.value, str):
            listed.append(entry.value)
            continue
        assert isinstance(entry, ast.Name) and entry.id in functions, ast.dump(entry)
        for node in ast.walk(functions[entry.id]):
            if isinstance(node, ast.ImportFrom):
                listed += [f"{node.module}.{a.name}" for a in node.names]
            elif isinstance(node, ast.Import):
                listed += [a.name for a in node.names]
    return listed


def violations(root: Path, layers=LAYERS, registry=None, at_most=None) -> set[tuple]:
    """Every violation of rules 1-3 in the package at ``root``; ``registry`` = (module, file
    relative to ``root``) of a ``CASE_IMPORTS`` catalogue whose edges rule 3 leaves out."""
    edges = import_edges(root)
    ignore = frozenset()
    if registry is not None and (root / registry[1]).is_file():
        ignore = frozenset((registry[0], m) for m in verify_catalogue(root / registry[1]))
    found = order_violations(edges, root.name, layers, at_most) | command_violations(edges)
    return found | circles(edges, root.name, ignore)


# --------------------------------------------------------------------------- today's tree


@pytest.fixture(scope="module")
def found() -> set[tuple]:
    return violations(ROOT, registry=REGISTRY)


def test_no_new_violation_of_the_layering(found):
    new = found - KNOWN_TODAY
    assert not new, "imports against the layering (docs/architecture.md):\n" + "\n".join(
        map(str, sorted(new, key=str))
    )


def test_known_today_entries_still_occur(found):
    """An entry that was fixed must leave ``KNOWN_TODAY``: the allow-list only shrinks."""
    gone = KNOWN_TODAY - found
    assert not gone, "fixed, remove from KNOWN_TODAY:\n" + "\n".join(
        map(str, sorted(gone, key=str))
    )


def catalogue_problems(root: Path) -> tuple[list[str], list[str]]:
    """(listed modules that do not exist, case modules that are not listed) of the package's
    ``verify/core.py`` catalogue."""
    modules = module_names(root)
    listed = verify_catalogue(root / "verify" / "core.py")
    missing = [m for m in listed if m not in modules]
    prefix = f"{root.name}.verify.cases_"
    unlisted = sorted(m for m in modules if m.startswith(prefix) and m not in listed)
    return missing, unlisted


def test_every_listed_verify_module_exists_and_every_case_module_is_listed():
    missing, unlisted = catalogue_problems(ROOT)
    assert not missing, f"CASE_IMPORTS lists modules that do not exist: {missing}"
    assert not unlisted, f"case modules not in CASE_IMPORTS (never loaded): {unlisted}"


def test_every_module_has_a_layer():
    for module in module_names(ROOT):
        if module != ROOT.name:
            layer_of(module)


def test_a_bad_import_in_a_copy_of_the_tree_fails(tmp_path, found):
    """Deliberately wrong imports added to a copy of the real tree are found, by each rule."""
    copy = tmp_path / "workbench"
    shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    (copy / "mesh" / "_bad.py").write_text(
        "from workbench.mesh.model import Mesh\n\n\n"
        "def _late():\n    from workbench.study import pipeline\n    from workbench.commands import mesh\n",
        encoding="utf-8",
    )
    (copy / "fracture" / "_bad_a.py").write_text("from workbench.fracture import _bad_b\n")
    (copy / "fracture" / "_bad_b.py").write_text(
        "def f():\n    from workbench.fracture._bad_a import x\n"
    )
    new = violations(copy, registry=REGISTRY) - found
    assert new == {
        ("order", "workbench.mesh._bad", "workbench.study.pipeline"),
        ("command", "workbench.mesh._bad", "workbench.commands.mesh"),
        ("circle", ("workbench.fracture._bad_a", "workbench.fracture._bad_b")),
    }


# --------------------------------------------------------------------------- the scanner


def _package(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "pkg"
    for rel, text in {"__init__.py": "", **files}.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    return root


TOY_LAYERS = (
    ("base", ("errors",)),
    ("low", ("low",)),
    ("high", ("high",)),
    ("tools", ("verify",)),
    ("commands", ("commands", "cli")),
)


def test_scanner_resolves_absolute_relative_and_deferred_imports(tmp_path):
    root = _package(
        tmp_path,
        {
            "errors.py": "",
            "low/__init__.py": "from .a import x\n",
            "low/a.py": "import pkg.errors\nx = 1\n",
            "low/b.py": "from . import a\nfrom ..errors import E\n",
            "high/__init__.py": "",
            "high/c.py": "def f():\n    from pkg.low.a import x\n    import pkg.low.b as b\n",
        },
    )
    pairs = {(e.importer, e.imported) for e in import_edges(root)}
    assert pairs == {
        ("pkg.low", "pkg.low.a"),
        ("pkg.low.a", "pkg.errors"),
        ("pkg.low.b", "pkg.low.a"),
        ("pkg.low.b", "pkg.errors"),
        ("pkg.high.c", "pkg.low.a"),
        ("pkg.high.c", "pkg.low.b"),
    }
    assert violations(root, TOY_LAYERS) == set()


def test_scanner_finds_an_import_against_the_order(tmp_path):
    root = _package(
        tmp_path,
        {"low/__init__.py": "", "low/a.py": "def f():\n    from pkg.high import c\n"}
        | {"high/__init__.py": "", "high/c.py": ""},
    )
    assert violations(root, TOY_LAYERS) == {("order", "pkg.low.a", "pkg.high.c")}


def test_scanner_keeps_a_layer_under_its_ceiling(tmp_path):
    root = _package(
        tmp_path,
        {
            "low/__init__.py": "",
            "high/__init__.py": "",
            "verify/__init__.py": "",
            "verify/a.py": "import pkg.low\n",
            "verify/b.py": "import pkg.high\n",
        },
    )
    assert violations(root, TOY_LAYERS, at_most={"tools": "low"}) == {
        ("order", "pkg.verify.b", "pkg.high")
    }
    assert violations(root, TOY_LAYERS, at_most={}) == set()


def test_scanner_finds_a_base_module_reaching_a_stage(tmp_path):
    root = _package(tmp_path, {"errors.py": "import pkg.low\n", "low/__init__.py": ""})
    assert ("order", "pkg.errors", "pkg.low") in violations(root, TOY_LAYERS)


def test_scanner_finds_a_stage_importing_a_command(tmp_path):
    root = _package(
        tmp_path,
        {
            "low/__init__.py": "",
            "low/cli.py": "",  # today's layout: a stage's cli.py is a command
            "low/a.py": "from pkg.low.cli import parser\n",
            "commands/__init__.py": "",
            "commands/run.py": "from pkg.low import a\n",  # a command may import a stage
            "verify/__init__.py": "",
            "verify/core.py": "from pkg.commands import run\n",
        },
    )
    assert violations(root, TOY_LAYERS) == {
        ("command", "pkg.low.a", "pkg.low.cli"),
        ("command", "pkg.verify.core", "pkg.commands.run"),
    }


def test_scanner_finds_a_circle_through_a_deferred_import(tmp_path):
    root = _package(
        tmp_path,
        {
            "low/__init__.py": "",
            "low/a.py": "from pkg.low.b import y\nx = 1\n",
            "low/b.py": "y = 2\ndef f():\n    from pkg.low.c import z\n",
            "low/c.py": "from pkg.low import a\nz = 3\n",
            "low/d.py": "from pkg.low import a\n",  # reaches the circle, is not in it
        },
    )
    assert violations(root, TOY_LAYERS) == {
        ("circle", ("pkg.low.a", "pkg.low.b", "pkg.low.c")),
    }


def test_scanner_refuses_a_module_outside_every_layer(tmp_path):
    root = _package(tmp_path, {"stray.py": "import pkg.errors\n", "errors.py": ""})
    with pytest.raises(AssertionError, match="stray"):
        violations(root, TOY_LAYERS)


def test_verify_catalogue_reads_functions_and_strings(tmp_path):
    core = tmp_path / "core.py"
    core.write_text(
        "def _a():\n    from pkg.verify import cases_a as m\n    return m\n"
        "CASE_IMPORTS = (_a, 'pkg.verify.cases_gone')\n",
        encoding="utf-8",
    )
    assert verify_catalogue(core) == ["pkg.verify.cases_a", "pkg.verify.cases_gone"]


def test_catalogue_check_finds_a_missing_and_an_unlisted_module(tmp_path):
    root = _package(
        tmp_path,
        {
            "verify/__init__.py": "",
            "verify/core.py": "def _a():\n    from pkg.verify import cases_a as m\n    return m\n"
            "def _b():\n    from pkg.verify import cases_gone as m\n    return m\n"
            "CASE_IMPORTS = (_a, _b)\n",
            "verify/cases_a.py": "",
            "verify/cases_new.py": "",  # exists, never listed: its cases would never run
        },
    )
    assert catalogue_problems(root) == (["pkg.verify.cases_gone"], ["pkg.verify.cases_new"])
