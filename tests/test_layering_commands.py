"""The commands wing sits on top: no module outside ``workbench/commands`` imports it, and every
command of the table is a module of the wing that registers the command of its name."""

import argparse
import ast
from pathlib import Path

import pytest

import workbench
from workbench.commands.main import COMMANDS

ROOT = Path(workbench.__file__).parent
WING = ROOT / "commands"


def _imported_modules(path: Path) -> set[str]:
    """Every module an import statement of ``path`` names (``from a import b``: a and a.b)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
            names.update(f"{node.module}.{a.name}" for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.level:
            names.add("." * node.level + (node.module or ""))
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return names


def _reaches_wing(names: set[str]) -> list[str]:
    return sorted(
        n for n in names if n == "workbench.commands" or n.startswith("workbench.commands.")
    )


def test_no_module_outside_the_wing_imports_it():
    outside = [p for p in ROOT.rglob("*.py") if WING not in p.parents]
    assert len(outside) > 100  # the whole package is scanned, not an empty folder
    back = {
        str(p.relative_to(ROOT)): _reaches_wing(_imported_modules(p))
        for p in outside
        if _reaches_wing(_imported_modules(p))
    }
    assert back == {}, back


def test_no_stage_imports_a_relative_path_into_the_wing():
    # relative imports would escape the absolute-name check above; the package uses none
    rel = {
        str(p.relative_to(ROOT)): sorted(n for n in _imported_modules(p) if n.startswith("."))
        for p in ROOT.rglob("*.py")
    }
    assert {k: v for k, v in rel.items() if v} == {}


def test_the_check_sees_an_import_of_the_wing(tmp_path):
    """The scan is able to fail: a stage-like module importing a command is caught."""
    bad = tmp_path / "stage.py"
    bad.write_text(
        "def f():\n    from workbench.commands.options import config_from_args\n"
        "import workbench.commands.main\n"
    )
    assert _reaches_wing(_imported_modules(bad)) == [
        "workbench.commands.main",
        "workbench.commands.options",
        "workbench.commands.options.config_from_args",
    ]


def test_no_command_module_is_left_in_a_stage():
    left = sorted(
        str(p.relative_to(ROOT))
        for p in ROOT.rglob("*.py")
        if WING not in p.parents and (p.name.startswith("cli") or p.name == "command.py")
    )
    assert left == [], left


@pytest.mark.parametrize("cmd", COMMANDS, ids=lambda c: c.name)
def test_every_command_of_the_table_is_a_wing_module_that_registers_it(cmd):
    assert (WING / f"{cmd.name}.py").is_file(), f"workbench/commands/{cmd.name}.py"
    register = cmd.load()
    assert register.__module__ == f"workbench.commands.{cmd.name}"
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers(dest="command")
    register(sub)
    assert list(sub.choices) == [cmd.name]
    assert callable(sub.choices[cmd.name].get_default("func")) or any(
        isinstance(a, argparse._SubParsersAction) for a in sub.choices[cmd.name]._actions
    )


def test_every_wing_module_is_a_command_of_the_table_or_a_named_helper():
    helpers = {"__init__", "__main__", "main", "run", "options", "life_actions"}
    modules = {p.stem for p in WING.glob("*.py")}
    assert modules - helpers == {c.name for c in COMMANDS}


def test_command_defaults_agree_with_the_fracture_stage():
    """``workbench grow cage --help`` shows the stage's defaults without importing the fracture
    stage (its package imports the interaction integral): the two copies must agree."""
    from workbench.commands import grow
    from workbench.fracture import cage_growth

    assert grow.CAGE_FORCE_N == cage_growth.CAGE_FORCE_N
    assert grow.GROWTH_FRONT_ZONE_FACTOR == cage_growth.GROWTH_FRONT_ZONE_FACTOR


def test_the_console_script_is_the_wings_main():
    import tomllib

    from workbench.commands import main as dispatcher

    scripts = tomllib.loads((ROOT.parent / "pyproject.toml").read_text())["project"]["scripts"]
    module, _, name = scripts["workbench"].partition(":")
    assert (module, name) == ("workbench.commands.main", "main")
    assert getattr(dispatcher, name) is dispatcher.main
