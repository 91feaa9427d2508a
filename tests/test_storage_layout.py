"""The storage layer sits below the stages; the size guards live in their stages; the study
loader and the report do not import each other (issue 24 items 6 and 7)."""

from __future__ import annotations

import ast
from pathlib import Path

import workbench

ROOT = Path(workbench.__file__).parent


def _imports(path: Path) -> set[str]:
    """The workbench modules a file imports, module level and inside functions alike."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names.add(node.module)
        elif isinstance(node, ast.Import):
            names.update(a.name for a in node.names)
    return {n for n in names if n == "workbench" or n.startswith("workbench.")}


def _calls(path: Path, name: str) -> int:
    tree = ast.parse(path.read_text(encoding="utf-8"))
    return sum(
        1
        for node in ast.walk(tree)
        if isinstance(node, ast.Call)
        and (getattr(node.func, "id", None) == name or getattr(node.func, "attr", None) == name)
    )


def test_storage_imports_no_stage():
    """Every stage may use storage, so storage uses none of them, nor the config: only the
    error types and the base layer's value checks (``workbench.values``: the stale-temp-file
    threshold is read with its environment-number check)."""
    allowed = {"workbench.errors", "workbench.values"}
    for path in (ROOT / "storage").glob("*.py"):
        other = {n for n in _imports(path) if not n.startswith("workbench.storage")}
        assert other <= allowed, (path.name, other - allowed)


def test_the_guard_mechanics_import_no_stage_and_hold_no_estimate():
    assert _imports(ROOT / "guards.py") <= {"workbench.errors", "workbench.config.core"}
    text = (ROOT / "guards.py").read_text(encoding="utf-8")
    for estimate in (
        "def check_mesh_size",
        "def check_reduction_size",
        "def check_simulation_size",
    ):
        assert estimate not in text


def test_a_damaged_entry_is_judged_in_one_place():
    """Only ``storage.files.load_entry`` checks an entry's checksums before loading it."""
    callers = sorted(
        str(p.relative_to(ROOT))
        for p in ROOT.rglob("*.py")
        if _calls(p, "verify_checksums") and p.parent.name != "storage"
    )
    assert callers == []
    for stage_cache in ("mesh/cache.py", "reduction/cache.py", "study/pipeline.py"):
        assert _calls(ROOT / stage_cache, "load_entry") >= 1, stage_cache


def test_the_study_loader_and_the_report_do_not_import_each_other():
    assert "workbench.study.report" not in _imports(ROOT / "study" / "study.py")
    assert "workbench.study.study" in _imports(ROOT / "study" / "report.py")
    assert _imports(ROOT / "study" / "paper.py") == set()
