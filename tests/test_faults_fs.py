"""Fault injection, file system (class 4): every output path is checked before the work, and an
OS error after it (ENOSPC, EACCES, ENOTDIR) is one line naming the path, with the finished result
kept. See docs/reliability.md."""

from __future__ import annotations

import errno
import os
import subprocess
from pathlib import Path

import pytest

from workbench.commands.main import main

COARSE = ["--size", "3", "--front-size", "0.3"]


@pytest.fixture(autouse=True)
def _own_cache(tmp_path_factory, monkeypatch):
    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path_factory.getbasetemp() / "faults_fs_cache"))


@pytest.fixture
def no_simulation(monkeypatch):
    """The dynamics must not start when the output path is refused."""
    import importlib

    simulate = importlib.import_module("workbench.dynamics.simulate")

    def fail(*a, **k):
        raise AssertionError("simulated although the output path is bad")

    monkeypatch.setattr(simulate, "simulate", fail)


def one_line(rc, err, *words):
    lines = err.strip().splitlines()
    assert rc == 2 and len(lines) == 1 and "Traceback" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def paths(tmp_path: Path) -> dict:
    f = tmp_path / "a_file"
    f.write_text("x")
    return {"dir": str(tmp_path), "slash": str(tmp_path / "new") + "/", "file": str(f)}


@pytest.mark.parametrize(
    "kind, words",
    [
        ("dir", ["is a folder"]),
        ("slash", ["is a folder"]),
        ("under_file", ["is a file"]),
        ("ext", ["unknown extension"]),
    ],
)
def test_mesh_export_path_refused_before_meshing(tmp_path, capsys, kind, words, monkeypatch):
    from workbench.mesh import cache

    monkeypatch.setattr(cache, "mesh_cage", lambda *a, **k: pytest.fail("meshed"))
    p = paths(tmp_path)
    target = {
        "dir": p["dir"],
        "slash": p["slash"],
        "under_file": p["file"] + "/m.vtu",
        "ext": str(tmp_path / "m.foo"),
    }[kind]
    rc = main(["mesh", "--size", "2.7", "--front-size", "0.3", "--export", target])
    one_line(rc, capsys.readouterr().err, "--export", *words)


@pytest.mark.parametrize(
    "kind, words",
    [("dir", ["is a folder"]), ("under_file", ["is a file"]), ("ext", ["unknown extension"])],
)
def test_simulate_output_refused_before_simulating(tmp_path, capsys, kind, words, no_simulation):
    p = paths(tmp_path)
    target = {"dir": p["dir"], "under_file": p["file"] + "/r.nc", "ext": str(tmp_path / "r.csv")}
    argv = ["simulate", "--rigid-cage", "--duration", "0.002", "--output", target[kind]]
    one_line(main(argv), capsys.readouterr().err, "--output", *words)


def test_read_only_folder_is_refused_before_the_work(tmp_path, capsys, monkeypatch, no_simulation):
    # running as root, chmod does not stop writes: the access check is what is tested
    real = os.access
    monkeypatch.setattr(os, "access", lambda p, m: False if str(p) == str(tmp_path) else real(p, m))
    argv = ["simulate", "--rigid-cage", "--duration", "0.002", "-o", str(tmp_path / "r.nc")]
    one_line(main(argv), capsys.readouterr().err, "--output", "not writable")


@pytest.mark.parametrize("kind", ["file", "under_file"])
def test_study_results_folder_refused(tmp_path, capsys, kind):
    p = paths(tmp_path)
    target = p["file"] if kind == "file" else p["file"] + "/results"
    rc = main(["study", "studies/crack_depth.toml", "--quick", "--results", target])
    one_line(rc, capsys.readouterr().err, "--results")


@pytest.mark.parametrize("kind", ["dir", "ext"])
def test_verify_write_docs_refused_before_running(tmp_path, capsys, kind):
    target = str(tmp_path) if kind == "dir" else str(tmp_path / "v.txt")
    rc = main(["verify", "--only", "life.units", "--no-progress", "--write-docs", target])
    one_line(rc, capsys.readouterr().err, "--write-docs")


def test_cache_folder_that_is_a_file(tmp_path, capsys, monkeypatch):
    f = tmp_path / "cache_is_a_file"
    f.write_text("x")
    monkeypatch.setenv("WORKBENCH_CACHE", str(f))
    line = one_line(main(["mesh", "--size", "2.8", "--front-size", "0.3"]), capsys.readouterr().err)
    assert str(f) in line


def test_enospc_in_a_cache_write_names_the_file(tmp_path, capsys, monkeypatch):
    from workbench.storage import atomic as core

    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path))

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(core.os, "fsync", full)
    line = one_line(
        main(["mesh", "--size", "2.9", "--front-size", "0.3"]), capsys.readouterr().err, "ENOSPC"
    )
    assert str(tmp_path) in line and ".npz" in line
    assert not list(tmp_path.rglob("*.tmp"))


def test_enospc_on_export_keeps_the_mesh(tmp_path, capsys, monkeypatch):
    import meshio

    def full(path, *a, **k):
        raise OSError(errno.ENOSPC, "No space left on device", str(path))

    monkeypatch.setattr(meshio, "write", full)
    line = one_line(
        main(["mesh", *COARSE, "--export", str(tmp_path / "m.vtu")]),
        capsys.readouterr().err,
        "ENOSPC",
        "the mesh is kept in",
    )
    kept = line.rsplit("kept in ", 1)[1].strip()
    assert Path(kept).is_file()


def test_eacces_on_write_docs_keeps_the_report(tmp_path, capsys, monkeypatch):
    from workbench.commands import verify as verify_cli

    target = tmp_path / "verification.md"
    real = verify_cli.atomic_write_text

    def denied(path, text):
        if Path(path) == target:
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        real(path, text)

    monkeypatch.setattr(verify_cli, "atomic_write_text", denied)
    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path / "cache"))
    rc = main(["verify", "--only", "life.units", "--no-progress", "--write-docs", str(target)])
    line = one_line(rc, capsys.readouterr().err, "EACCES", "kept in")
    kept = tmp_path / "cache" / "unsaved" / "verification.md"
    assert kept.is_file() and "life.units" in kept.read_text() and str(kept) in line


@pytest.fixture
def tmpfs(tmp_path):
    """Mount a small tmpfs (needs root and mount; skipped otherwise): ``tmpfs(options) -> Path``."""
    mounts = []

    def mount(options: str) -> Path:
        where = tmp_path / f"mnt{len(mounts)}"
        where.mkdir()
        done = subprocess.run(
            ["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(where)], capture_output=True
        )
        if done.returncode != 0:
            pytest.skip("cannot mount a tmpfs here")
        mounts.append(where)
        return where

    yield mount
    for where in mounts:
        subprocess.run(["umount", str(where)], capture_output=True)


def test_real_full_disk_on_export(tmpfs, capsys):
    """A 64 KiB tmpfs: the .vtu does not fit."""
    full = tmpfs("size=64k")
    rc = main(["mesh", *COARSE, "--export", str(full / "m.vtu")])
    one_line(rc, capsys.readouterr().err, "ENOSPC", "the mesh is kept in")
    assert not [p for p in full.iterdir() if ".tmp" in p.name]


def test_real_full_disk_on_simulate_output_keeps_the_result(tmpfs, capsys, tmp_path, monkeypatch):
    """HDF5 writing to a full disk segfaulted; now one line, and the result is kept and loads."""
    from workbench.dynamics.results import SimulationResult

    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path / "cache"))
    full = tmpfs("size=64k")
    argv = ["simulate", "--rigid-cage", "--duration", "0.002", "--no-progress"]
    line = one_line(
        main([*argv, "--output", str(full / "r.nc")]), capsys.readouterr().err, "ENOSPC", "kept in"
    )
    kept = tmp_path / "cache" / "unsaved" / "r.nc"
    assert str(kept) in line
    assert SimulationResult.load(kept).time.size > 2


def test_real_read_only_fs_is_refused_before_the_work(tmpfs, capsys, monkeypatch):
    from workbench.mesh import cache

    monkeypatch.setattr(cache, "mesh_cage", lambda *a, **k: pytest.fail("meshed"))
    ro = tmpfs("ro,size=64k")
    rc = main(["mesh", "--size", "2.6", "--front-size", "0.3", "--export", str(ro / "m.vtu")])
    one_line(rc, capsys.readouterr().err, "--export", "not writable")
    rc = main(["verify", "--write-parameters", str(ro / "theory.md")])
    one_line(rc, capsys.readouterr().err, "--write-parameters", "not writable")


def test_write_parameters_into_a_non_markdown_file_is_refused(tmp_path, capsys):
    f = tmp_path / "notes.txt"
    f.write_text("mine")
    rc = main(["verify", "--write-parameters", str(f)])
    one_line(rc, capsys.readouterr().err, "--write-parameters", "extension")
    assert f.read_text() == "mine"


def test_os_error_line_names_errno_and_path():
    from workbench.storage import os_error_line

    line = os_error_line(NotADirectoryError(errno.ENOTDIR, "Not a directory", "/a/file/x"))
    assert "ENOTDIR" in line and "/a/file/x" in line and "\n" not in line


def test_an_os_error_without_a_path_names_the_output_given(tmp_path, capsys, monkeypatch):
    from workbench.commands import main as cli

    def full(args):
        raise OSError(errno.ENOSPC, "No space left on device")  # no filename, as np.savez gives

    real = cli.build_parser

    def build(*args):
        parser = real(*args)
        sub = next(a for a in parser._actions if a.__class__.__name__ == "_SubParsersAction")
        sub.choices["reduce"].set_defaults(func=full)
        return parser

    monkeypatch.setattr(cli, "build_parser", build)
    rc = main(["reduce", "--export", str(tmp_path / "exudyn")])
    one_line(rc, capsys.readouterr().err, "ENOSPC", f"writing {tmp_path / 'exudyn'}")
