"""The package's top-level surface: every re-exported name resolves, and import stays light."""

import subprocess
import sys

import workbench


def test_every_export_resolves():
    for name in workbench.__all__:
        assert getattr(workbench, name) is not None, name


def test_unknown_attribute_is_an_attribute_error():
    try:
        workbench.no_such_thing  # noqa: B018
    except AttributeError as err:
        assert "no_such_thing" in str(err)
    else:
        raise AssertionError("expected AttributeError")


def test_import_does_not_pull_heavy_stages():
    code = (
        "import sys, workbench; print(any(m in sys.modules for m in ('gmsh', 'pyvista', 'skfem')))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def _imports_of_each_module() -> dict[str, set[str]]:
    """{module: the workbench modules it imports}, module level and inside functions alike."""
    import ast
    from pathlib import Path

    root = Path(workbench.__file__).parent
    out = {}
    for path in root.rglob("*.py"):
        parts = path.relative_to(root.parent).with_suffix("").parts
        module = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        names = set()
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
                names.add(node.module)
                names.update(f"{node.module}.{a.name}" for a in node.names)
            elif isinstance(node, ast.Import):
                names.update(a.name for a in node.names)
        out[module] = {n for n in names if n == "workbench" or n.startswith("workbench.")}
    return out


def _reaches(imported: set[str], target: str) -> bool:
    return any(n == target or n.startswith(target + ".") for n in imported)


def test_imports_flow_one_way_where_modules_used_to_import_each_other():
    """The pairs that imported each other (docs/architecture.md): only the upper one imports now."""
    imports = _imports_of_each_module()
    for lower, upper in [
        ("workbench.fracture.sif", "workbench.fracture.interaction"),
        ("workbench.fracture.spectrum_life", "workbench.fracture.life"),
        ("workbench.interop.exudyn", "workbench.reduction"),
        ("workbench.interop.paraview", "workbench.reduction"),
    ]:
        assert not _reaches(imports[lower], upper), f"{lower} imports {upper}"
    # no stage reaching back to the commands wing: tests/test_layering_commands.py


def test_the_sif_registry_is_complete_whichever_fracture_module_comes_first():
    """sif.py imports no method module; the package registers them (a fresh interpreter)."""
    code = (
        "from workbench.fracture.sif import sif_method; "
        "f = sif_method('interaction_integral'); print(f.__module__, f.__name__)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["workbench.fracture.interaction", "interaction_integral"]
