"""The study-file example of docs/studies.md is a real, current study file.

It must be ``studies/crack_depth.toml`` with its comments left out, load as a study (full and
``--quick``), and its case tables must pass ``workbench config check``. So the manual cannot
drift from the file it shows. The manual also carries no commit hashes (issue 24: dated logs
with hashes live in docs/notes/).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import tomllib

REPO = Path(__file__).resolve().parents[1]
MANUAL = REPO / "docs" / "studies.md"
EXAMPLE_FILE = REPO / "studies" / "crack_depth.toml"
MARKER = "<!-- example: studies/crack_depth.toml"


def example_block(text: str) -> str:
    """The ```toml block that follows the example marker."""
    start = text.index(MARKER)
    m = re.compile(r"```toml\n(.*?)```", re.S).search(text, start)
    assert m, "no ```toml block after the example marker"
    return m.group(1)


def without_comments(toml_text: str) -> str:
    """The file with comment lines and trailing comments dropped, blank lines squeezed."""
    out = []
    for line in toml_text.splitlines():
        if line.lstrip().startswith("#"):
            continue
        line = re.sub(r"\s+#[^\"]*$", "", line)  # a trailing comment (no quote in it)
        if line.strip() or (out and out[-1].strip()):
            out.append(line.rstrip())
    return "\n".join(out).strip() + "\n"


def test_the_example_is_the_study_file_without_comments():
    shown = example_block(MANUAL.read_text(encoding="utf-8"))
    assert shown.strip() + "\n" == without_comments(EXAMPLE_FILE.read_text(encoding="utf-8"))
    assert tomllib.loads(shown) == tomllib.loads(EXAMPLE_FILE.read_text(encoding="utf-8"))


def test_the_example_loads_as_a_study_full_and_quick(tmp_path):
    from workbench.study import load_study

    path = tmp_path / "example.toml"
    path.write_text(example_block(MANUAL.read_text(encoding="utf-8")), encoding="utf-8")
    full = load_study(path, quick=False)
    quick = load_study(path, quick=True)
    cases = [c for c in full.cases if c.realisation_of is None]
    assert [c.params["cracks[0].depth_mm"] for c in cases] == [0.47, 0.94, 1.41, 1.88]
    assert len(full.cases) == 3 * len(cases) and full.settings.realisations == 3
    assert len(quick.cases) == 4  # one run per case in the quick table
    assert full.settings.statistic == "median_per_revolution_max"
    assert quick.settings.statistic == "p90"
    assert quick.cases[0].config.mesh.size_mm == 1.5
    assert full.cases[0].config.mesh.size_mm == 0.5


def test_the_example_case_tables_pass_config_check(tmp_path):
    data = example_block(MANUAL.read_text(encoding="utf-8"))
    # the case tables only: `config check` reads case files ([study] / [quick] are a study's)
    blocks = re.split(r"\n(?=\[)", data)
    case = "\n".join(b for b in blocks if not re.match(r"\[(study|quick)[.\]]", b))
    assert "[study" not in case and "[quick" not in case and "[[cracks]]" in case
    path = tmp_path / "case.toml"
    path.write_text(case, encoding="utf-8")
    run = subprocess.run(
        [sys.executable, "-m", "workbench.commands", "config", "check", str(path)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr
    assert "valid" in run.stdout


def test_the_manuals_carry_no_commit_hashes():
    for name in ("studies.md", "results.md"):
        text = (REPO / "docs" / name).read_text(encoding="utf-8")
        hashes = re.findall(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*[0-9])[0-9a-f]{7,40}\b", text)
        assert not hashes, f"docs/{name}: commit hashes {hashes} (dated logs go to docs/notes/)"
