"""Every ``workbench`` command of the user guide runs as written.

The examples are read from the code blocks of ``docs/user-guide.md`` and
``docs/your_bearing.md`` (lines ``workbench ...`` or ``$ workbench ...``; synopsis lines with
``[options]``, ``A|B`` or placeholders such as ``FILE`` are not examples). Each one is parsed
by the real command line (default suite: an option the code no longer has fails here); the
fast ones (no mesh, no dynamics) also run in the default suite, the rest run in the slow test,
in the order of the guide, in one scratch folder with its own cache (the quick depth study
first writes the files the ``life`` examples read).
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
GUIDES = (REPO / "docs" / "user-guide.md", REPO / "docs" / "your_bearing.md")
PLACEHOLDER = re.compile(
    r"\[|\||\.\.\.|\$\(|\b(FILE|DIR|MM|DEG|NAME|ADDRESS|HOST|PORT|DAYS|GB|MIN|J|C|N|A0|A1|MPA)\b"
    r"|[A-Z]{3,}[A-Z_]*\.(toml|csv|vtu)"
)
# commands that need no mesh, FE solve or integration: they run in the default suite
FAST = (
    "life",
    "config",
    "verify --list",
    "verify --only life.units",
    "cache info",
    "cache prune",
    "--help",
)
# examples that cannot run on a test machine as written, and why
NOT_RUN = {
    "--scheduler": "needs a running dask.distributed cluster",
    "/data/results": "writes outside the scratch folder",
    "--write-docs": "rewrites the repository's documentation",
    "--write-parameters": "rewrites the repository's documentation",
}


def guide_commands() -> list[tuple[str, str]]:
    """(guide file name, command line) of every example, in the order of the guides."""
    out = []
    for guide in GUIDES:
        in_code = False
        for raw in guide.read_text(encoding="utf-8").splitlines():
            if raw.strip().startswith("```"):
                in_code = not in_code
                continue
            line = raw.strip()
            if line.startswith("$ "):
                line = line[2:]
            elif not in_code:
                continue
            if not line.startswith("workbench "):
                continue
            line = re.split(r"\s+#\s", line, maxsplit=1)[0].strip()
            if PLACEHOLDER.search(line.split(">")[0]):
                continue
            out.append((guide.name, line))
    return out


def _argv(line: str) -> list[str]:
    return shlex.split(line.split(" > ")[0])[1:]


def is_fast(line: str) -> bool:
    return "results/" not in line and any(f" {f}" in f" {line[10:]}" for f in FAST)


def _skip_reason(line: str) -> str:
    return next((why for key, why in NOT_RUN.items() if key in line), "")


def test_the_guides_have_examples():
    cmds = [c for _, c in guide_commands()]
    assert len(cmds) > 30
    for must in (
        "workbench study studies/crack_depth.toml --quick",
        "workbench config init > my.toml",
        "workbench life --a0 1.88 --history results/crack_depth_quick/cases/03_1_88_mm/root_stress.csv --ligament 2.35",
    ):
        assert must in cmds, must


@pytest.mark.parametrize("guide,line", guide_commands())
def test_every_example_parses(guide, line):
    """The command line accepts every example's options (a stale option fails here)."""
    from workbench.commands.main import build_parser

    args = build_parser().parse_args(_argv(line))
    assert callable(args.func), line


def _scratch(tmp_path: Path) -> dict:
    for name in ("studies", "tests"):
        (tmp_path / name).symlink_to(REPO / name)
    env = dict(os.environ, MPLBACKEND="Agg", WORKBENCH_CACHE=str(tmp_path / "cache"))
    env["PYTHONPATH"] = str(REPO) + os.pathsep + env.get("PYTHONPATH", "")
    return env


def _run(line: str, cwd: Path, env: dict, timeout: float) -> subprocess.CompletedProcess:
    if " study my.toml" in line and "[study]" not in (cwd / "my.toml").read_text():
        # the your_bearing.md walk-through: add its [study] and [quick] tables first
        text = (REPO / "docs" / "your_bearing.md").read_text(encoding="utf-8")
        block = re.search(r"```toml\n(.*?)```", text, re.S).group(1)
        with (cwd / "my.toml").open("a", encoding="utf-8") as fh:
            fh.write("\n" + block)
    cmd = line.replace("workbench ", f"{shlex.quote(sys.executable)} -m workbench.commands ", 1)
    return subprocess.run(
        ["bash", "-c", cmd], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )


def test_fast_examples_run_as_written(tmp_path, monkeypatch, capsys):
    """The fast examples, in process (``workbench.commands.main.main``), ``> FILE`` written as the shell
    would."""
    from workbench.commands.main import main

    _scratch(tmp_path)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path / "cache"))
    ran = 0
    for _, line in guide_commands():
        if not is_fast(line) or _skip_reason(line):
            continue
        capsys.readouterr()
        rc = main(_argv(line))
        out = capsys.readouterr()
        assert rc == 0, (line, out.err[-1500:])
        if " > " in line:
            (tmp_path / line.split(" > ")[1].strip()).write_text(out.out)
        ran += 1
    assert ran >= 10
    assert "ASSUMED" in (tmp_path / "my.toml").read_text()


@pytest.mark.slow
def test_slow_examples_run_as_written(tmp_path):
    """Every other example, in the order of the guides (hours on 2 shared cores)."""
    env = _scratch(tmp_path)
    (tmp_path / "my.toml").write_text("")
    for _, line in guide_commands():
        if _skip_reason(line):
            continue
        p = _run(line, tmp_path, env, timeout=6 * 3600)
        assert p.returncode == 0, (line, p.stderr[-1500:])
