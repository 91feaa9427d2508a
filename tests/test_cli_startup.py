"""The command line starts lazily and its parsers are those of the full registration."""

import argparse
import ast
import json
import subprocess
import sys
from pathlib import Path

import pytest

import workbench
from workbench.commands.main import COMMANDS, build_parser, command_of

ROOT = Path(workbench.__file__).parent
# modules a command's ``--help`` must not need (the stages' numerical work)
HEAVY = (
    "scipy.sparse",
    "xarray",
    "numba",
    "gmsh",
    "skfem",
    "matplotlib",
    "workbench.dynamics.model",
    "workbench.fe.assembly",
    "workbench.reduction.reduced",
    "workbench.study.pipeline",
)


def _subparsers(parser: argparse.ArgumentParser) -> argparse._SubParsersAction:
    return next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))


def _all_helps(parser: argparse.ArgumentParser, prefix=()) -> dict[tuple, str]:
    """{command path: its formatted help}, nested sub-commands included."""
    out = {prefix: parser.format_help()}
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                out.update(_all_helps(sub, (*prefix, name)))
    return out


def test_the_lazy_top_level_help_is_that_of_the_full_parser():
    assert build_parser(None).format_help() == build_parser().format_help()


@pytest.mark.parametrize("name", [c.name for c in COMMANDS])
def test_a_command_built_alone_has_the_parser_of_the_full_registration(name):
    full = _all_helps(_subparsers(build_parser()).choices[name], (name,))
    alone = _all_helps(_subparsers(build_parser(name)).choices[name], (name,))
    assert alone == full
    assert build_parser(name).format_help() == build_parser().format_help()


def test_the_table_help_lines_are_the_modules_own():
    full = _subparsers(build_parser())
    lines = {a.dest: a.help for a in full._choices_actions}
    assert list(lines) == [c.name for c in COMMANDS]  # every command listed, in the table's order
    for c in COMMANDS:
        assert lines[c.name] == c.help, c.name


def test_command_of_finds_the_first_word():
    assert command_of(["-v", "study", "x.toml"]) == "study"
    assert command_of(["--help"]) is None
    assert command_of(["nosuch", "--help"]) is None
    assert command_of([]) is None


def test_version(capsys):
    from workbench.commands.main import main

    with pytest.raises(SystemExit) as err:
        main(["--version"])
    assert err.value.code == 0
    assert capsys.readouterr().out.strip() == f"workbench {workbench.__version__}"


def test_an_unknown_command_is_still_refused_with_the_choices(capsys):
    from workbench.commands.main import main

    with pytest.raises(SystemExit) as err:
        main(["nosuch"])
    assert err.value.code == 2
    message = capsys.readouterr().err
    assert "invalid choice: 'nosuch'" in message and "'simulate'" in message


def _modules_after(argv: list[str]) -> set[str]:
    code = (
        "import sys, json\n"
        "from workbench.commands.main import main\n"
        "try:\n"
        f"    main({argv!r})\n"
        "except SystemExit:\n"
        "    pass\n"
        "print(json.dumps(sorted(sys.modules)))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return set(json.loads(out.stdout.strip().splitlines()[-1]))


def test_top_level_help_imports_no_stage():
    loaded = _modules_after(["--help"])
    stages = sorted(
        m
        for m in loaded
        if m.startswith("workbench.")
        and m.count(".") >= 2
        and not m.startswith("workbench.commands.")
    )
    assert stages == [], stages
    # of the commands wing, only the dispatcher and the runner: no command module
    wing = sorted(m for m in loaded if m.startswith("workbench.commands."))
    assert wing == ["workbench.commands.main", "workbench.commands.run"], wing
    assert "numpy" not in loaded


@pytest.mark.parametrize("name", [c.name for c in COMMANDS])
def test_a_command_help_imports_no_heavy_module(name):
    loaded = _modules_after([name, "--help"])
    heavy = sorted(m for m in HEAVY if m in loaded)
    assert heavy == [], heavy


def test_no_module_is_loaded_by_string():
    """No ``import_module``, ``__import__`` or skipped ModuleNotFoundError in workbench/."""
    bad = []
    for path in ROOT.rglob("*.py"):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in ast.walk(tree):
            if isinstance(node, ast.Attribute) and node.attr == "import_module":
                bad.append(f"{path}:{node.lineno} import_module")
            elif isinstance(node, ast.Name) and node.id == "__import__":
                bad.append(f"{path}:{node.lineno} __import__")
            elif isinstance(node, ast.ExceptHandler) and "ModuleNotFoundError" in ast.unparse(
                node.type or ast.Constant(None)
            ):
                bad.append(f"{path}:{node.lineno} except ModuleNotFoundError")
            elif isinstance(node, ast.Try) and _catches_import_error(node):
                # an optional third-party library may be caught; a module of this package not
                own = [
                    n.module
                    for stmt in node.body
                    for n in ast.walk(stmt)
                    if isinstance(n, ast.ImportFrom) and (n.module or "").startswith("workbench")
                ]
                own += [
                    a.name
                    for stmt in node.body
                    for n in ast.walk(stmt)
                    if isinstance(n, ast.Import)
                    for a in n.names
                    if a.name.startswith("workbench")
                ]
                if own:
                    bad.append(f"{path}:{node.lineno} ImportError of {own} caught")
    assert bad == []


def _catches_import_error(node: ast.Try) -> bool:
    names = " ".join(ast.unparse(h.type) for h in node.handlers if h.type is not None)
    return "ImportError" in names or "ModuleNotFoundError" in names
