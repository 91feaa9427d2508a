"""Fault injection, caches and processes: corrupt cache entries (class 1), orphan workers,
signals and stale temp files (class 3), reproducible meshes and a killed-and-resumed study
(class 7). See docs/reliability.md."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from workbench.config.model import n1013
from workbench.errors import CacheError
from workbench.storage import (
    broken_case_files,
    checksum_path,
    clean_stale_temp_files,
    file_checksums,
    verify_checksums,
    write_checksums,
)

ROOT = Path(__file__).resolve().parents[1]


def coarse_cfg(size=3.0):
    cfg = n1013()
    return replace(cfg, mesh=replace(cfg.mesh, size_mm=size, crack_front_size_mm=0.3))


@pytest.fixture(scope="module")
def mesh_cache(tmp_path_factory):
    """A cache folder holding one coarse mesh entry."""
    from workbench.mesh.cache import build_cage_mesh

    d = tmp_path_factory.mktemp("mesh_cache")
    mesh, hit = build_cage_mesh(coarse_cfg(), cache_dir=d)
    assert not hit
    return d, mesh


@pytest.fixture(scope="module")
def reduced_cache(tmp_path_factory, mesh_cache):
    from workbench.reduction.cache import reduce_cached

    d = tmp_path_factory.mktemp("reduced_cache")
    cfg = coarse_cfg()
    red, hit = reduce_cached(mesh_cache[1], cfg.cage_material, replace(cfg.reduction, n_modes=4), d)
    assert not hit and red.basis is not None
    return d, red


def _copy(src: Path, dst: Path) -> Path:
    shutil.copytree(src, dst)
    return dst


def _overwrite_same_length(path: Path, keep_head: int = 0) -> None:
    """Random bytes over the file's content (same size; the first ``keep_head`` bytes kept)."""
    raw = bytearray(path.read_bytes())
    rng = np.random.default_rng(1)
    raw[keep_head:] = rng.integers(0, 256, len(raw) - keep_head, dtype=np.uint8).tobytes()
    path.write_bytes(bytes(raw))


# ------------------------------------------------------------------ class 1: checksums
@pytest.mark.parametrize("damage", ["random_bytes", "flip_one_byte", "no_checksum", "bad_sidecar"])
def test_damaged_mesh_entry_is_rebuilt(mesh_cache, tmp_path, damage, caplog, monkeypatch):
    import copy

    from workbench.mesh import cache as mesh_cache_module
    from workbench.mesh.cache import build_cage_mesh, cache_file

    built = []  # gmsh replaced by the fixture's mesh: the test is about the cache's decision
    monkeypatch.setattr(
        mesh_cache_module,
        "mesh_cage",
        lambda cfg, progress=False: built.append(1) or copy.deepcopy(mesh_cache[1]),
    )

    d = _copy(mesh_cache[0], tmp_path / "c")
    path = cache_file(coarse_cfg(), d)
    if damage == "random_bytes":
        _overwrite_same_length(path)
    elif damage == "flip_one_byte":
        raw = bytearray(path.read_bytes())
        raw[len(raw) // 2] ^= 0x01
        path.write_bytes(bytes(raw))
    elif damage == "no_checksum":
        checksum_path(path).unlink()
    else:
        checksum_path(path).write_text("{not json")
    mesh, hit = build_cage_mesh(coarse_cfg(), cache_dir=d)
    assert not hit and built == [1] and "rebuilding" in caplog.text
    np.testing.assert_array_equal(mesh.tets, mesh_cache[1].tets)
    assert build_cage_mesh(coarse_cfg(), cache_dir=d)[1]  # the rebuilt entry is a hit
    assert built == [1]


def test_intact_mesh_entry_is_a_hit(mesh_cache):
    from workbench.mesh.cache import build_cage_mesh

    assert build_cage_mesh(coarse_cfg(), cache_dir=mesh_cache[0])[1]


@pytest.mark.parametrize("target", ["basis_random", "basis_truncated", "npz_random"])
def test_damaged_reduction_entry_is_not_a_hit(reduced_cache, mesh_cache, tmp_path, target):
    from workbench.reduction.cache import reduce_cached, reduced_key
    from workbench.reduction.reduced import basis_path

    d = _copy(reduced_cache[0], tmp_path / "r")
    cfg = coarse_cfg()
    opts = replace(cfg.reduction, n_modes=4)
    npz = d / f"{reduced_key(mesh_cache[1], cfg.cage_material, opts)}.npz"
    if target == "basis_random":  # the .npy header kept: loads fine, holds garbage
        _overwrite_same_length(basis_path(npz), keep_head=128)
    elif target == "basis_truncated":
        raw = basis_path(npz).read_bytes()
        basis_path(npz).write_bytes(raw[: len(raw) // 2])
    else:
        _overwrite_same_length(npz)
    red, hit = reduce_cached(mesh_cache[1], cfg.cage_material, opts, d)
    assert not hit
    assert np.all(np.isfinite(red.basis))
    np.testing.assert_allclose(red.frequencies_hz, reduced_cache[1].frequencies_hz, rtol=1e-9)


def test_verify_checksums_names_the_file(tmp_path):
    a, b = tmp_path / "a.npz", tmp_path / "a.basis.npy"
    a.write_bytes(b"x" * 100)
    b.write_bytes(b"y" * 100)
    write_checksums(a, [a, b])
    verify_checksums(a)
    b.write_bytes(b"z" * 100)
    with pytest.raises(CacheError, match="a.basis.npy"):
        verify_checksums(a)


def test_broken_case_files(tmp_path):
    (tmp_path / "fields.npz").write_bytes(b"1234")
    (tmp_path / "dataset.nc").write_bytes(b"abcd")
    files = {"fields": "fields.npz", "dataset": "dataset.nc"}
    result = {"files": files, "checksums": file_checksums(tmp_path, files.values())}
    assert broken_case_files(tmp_path, result) == []
    (tmp_path / "dataset.nc").write_bytes(b"ab")  # truncated
    assert broken_case_files(tmp_path, result) == ["dataset.nc"]
    (tmp_path / "fields.npz").unlink()
    assert broken_case_files(tmp_path, result) == ["dataset.nc", "fields.npz"]
    # a result of before the checksums: existence is checked
    assert broken_case_files(tmp_path, {"files": files}) == ["fields.npz"]


def test_resume_recomputes_a_case_whose_file_is_damaged(tmp_path, monkeypatch):
    """run_case on a finished case: intact -> resumed; a damaged results file -> recomputed."""
    from workbench.study import pipeline
    from workbench.study.study import study_from_dict

    calls = []

    def fake_compute(result, ctx, case_dir):
        calls.append(result.case_id)
        case_dir.mkdir(parents=True, exist_ok=True)
        pipeline.save_npz(case_dir / "fields.npz", x=np.arange(5.0))
        result.files = {"fields": "fields.npz"}
        return result

    monkeypatch.setattr(pipeline, "_compute", fake_compute)
    study = study_from_dict(
        {"study": {"name": "r", "parameter": "cracks[0].depth_mm", "values": [1.0]}}
    )
    case, settings = study.cases[0], study.settings
    first = pipeline.run_case(case, settings, tmp_path / "c")
    assert first.status == "ok" and "fields.npz" in first.checksums
    assert pipeline.run_case(case, settings, tmp_path / "c").resumed
    assert len(calls) == 1
    f = tmp_path / "c" / "fields.npz"
    f.write_bytes(f.read_bytes()[:-10])  # truncated in place
    again = pipeline.run_case(case, settings, tmp_path / "c")
    assert not again.resumed and len(calls) == 2
    assert broken_case_files(tmp_path / "c", again) == []


# ------------------------------------------------------------------ class 3: temp files
def test_stale_temp_files_are_removed_young_ones_kept(tmp_path):
    old = tmp_path / "sub" / ".mesh.npz.abc123.tmp"
    young = tmp_path / ".dataset.nc.42.tmp"
    keep = tmp_path / "mesh.npz"
    old.parent.mkdir()
    for p in (old, young, keep):
        p.write_bytes(b"96 bytes")
    t = time.time() - 7200
    os.utime(old, (t, t))
    os.utime(keep, (t, t))
    assert clean_stale_temp_files(tmp_path, older_than_s=3600) == 1
    assert not old.exists() and young.exists() and keep.exists()


def test_failed_atomic_write_leaves_no_temp_file(tmp_path, monkeypatch):
    from workbench.storage import atomic as core

    def boom(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(core.os, "fsync", boom)
    with pytest.raises(OSError):
        core.atomic_write_bytes(tmp_path / "x.bin", b"data")
    assert list(tmp_path.iterdir()) == []


# ------------------------------------------------------------------ class 3: workers and signals
WORKER_SCRIPT = textwrap.dedent(
    """
    import os, sys, time
    sys.path.insert(0, {root!r})
    from workbench.study.parallel import map_unordered

    def task(i, folder):
        open(os.path.join(folder, f"worker{{i}}.pid"), "w").write(str(os.getpid()))
        time.sleep(120)
        return i

    if __name__ == "__main__":
        folder = sys.argv[1]
        for _ in map_unordered(task, [(0, folder), (1, folder)], jobs=2):
            pass
    """
)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is dead for our purpose
    try:
        with open(f"/proc/{pid}/stat") as fh:
            return fh.read().split()[2] != "Z"
    except OSError:
        return False


def _start_workers(tmp_path):
    script = tmp_path / "study_like.py"
    script.write_text(WORKER_SCRIPT.format(root=str(ROOT)))
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    parent = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path)], env=env, stderr=subprocess.PIPE
    )
    deadline = time.monotonic() + 60
    pids = []
    while time.monotonic() < deadline and len(pids) < 2:
        pids = [int(p.read_text()) for p in tmp_path.glob("worker*.pid") if p.read_text()]
        time.sleep(0.2)
    assert len(pids) == 2, parent.stderr.read() if parent.poll() is not None else "no workers"
    return parent, pids


@pytest.mark.parametrize(
    "sig", [signal.SIGKILL, signal.SIGTERM, pytest.param(signal.SIGINT, marks=pytest.mark.slow)]
)
def test_workers_die_with_the_parent(tmp_path, sig):
    parent, pids = _start_workers(tmp_path)
    parent.send_signal(sig)
    parent.wait(30)
    deadline = time.monotonic() + 15
    while time.monotonic() < deadline and any(_alive(p) for p in pids):
        time.sleep(0.2)
    assert not any(_alive(p) for p in pids), f"orphan workers {pids} after {sig!r}"


def test_die_with_parent_is_set_on_linux():
    from workbench.study.parallel import die_with_parent

    if not sys.platform.startswith("linux"):
        pytest.skip("prctl is Linux-only")
    code = (
        f"import os, signal, sys; sys.path.insert(0, {str(ROOT)!r});"
        "from workbench.study.parallel import die_with_parent;"
        "print(die_with_parent(os.getppid(), signal.SIGTERM))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert out.stdout.strip() == "True"
    assert callable(die_with_parent)


def test_sigterm_ends_a_command_with_one_line(tmp_path):
    env = dict(os.environ, PYTHONPATH=str(ROOT), WORKBENCH_CACHE=str(tmp_path))
    proc = subprocess.Popen(
        [sys.executable, "-m", "workbench.commands", "simulate", "--rigid-cage", "--duration", "5"],
        env=env,
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
        cwd=tmp_path,
    )
    time.sleep(3)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 143, err
    assert "Traceback" not in err and "terminated" in err.strip().splitlines()[-1]


# ------------------------------------------------------------------ class 7: identical results
def test_mesh_defaults_to_one_thread_and_is_reproducible(tmp_path):
    from workbench.mesh.cache import build_cage_mesh, mesh_key

    assert n1013().mesh.threads == 1
    cfg = coarse_cfg(size=3.2)
    a, _ = build_cage_mesh(cfg, cache_dir=tmp_path / "a")
    b, _ = build_cage_mesh(cfg, cache_dir=tmp_path / "b")
    np.testing.assert_array_equal(a.points, b.points)
    np.testing.assert_array_equal(a.tets, b.tets)
    two = replace(cfg, mesh=replace(cfg.mesh, threads=2))
    assert mesh_key(two) != mesh_key(cfg)  # a 2-thread (non-reproducible) mesh is another entry


QUICK_STUDY = """
[study]
name = "resume_check"
parameter = "cracks[0].depth_mm"
values = [0.94, 1.41, 1.88]
render = false

[mesh]
size_mm = 3.0
crack_front_size_mm = 0.3
refinement_radius_mm = 1.0

[reduction]
n_modes = 6

[dynamics]
duration_s = 0.001
"""


def _run_study(toml, results, cache, background=False):
    env = dict(os.environ, PYTHONPATH=str(ROOT), WORKBENCH_CACHE=str(cache), MPLBACKEND="Agg")
    argv = [
        sys.executable,
        "-m",
        "workbench.commands",
        "study",
        str(toml),
        "--results",
        str(results),
    ]
    argv += ["--no-progress"]
    if background:
        return subprocess.Popen(argv, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    out = subprocess.run(argv, env=env, capture_output=True, text=True, timeout=1800)
    assert out.returncode == 0, out.stderr[-2000:]
    return out


def _result_arrays(folder: Path) -> dict:
    """Every array of every case (fields.npz bytes and the dataset variables) and the table."""
    from workbench.dynamics.results import SimulationResult

    out = {}
    for case in sorted((folder / "cases").iterdir()):
        out[f"{case.name}/fields.npz"] = (case / "fields.npz").read_bytes()
        ds = SimulationResult.load(case / "dataset.nc").dataset
        for k in sorted(ds.variables):
            out[f"{case.name}/dataset/{k}"] = np.asarray(ds[k].values).tobytes()
        r = json.loads((case / "result.json").read_text())
        for k in ("sigma_max_mpa", "cycles", "stage_keys"):
            out[f"{case.name}/{k}"] = r.get(k)
    out["table.csv"] = (folder / "table.csv").read_bytes()
    return out


@pytest.mark.slow
def test_killed_and_resumed_study_is_bit_identical(tmp_path):
    toml = tmp_path / "resume_check.toml"
    toml.write_text(QUICK_STUDY)
    _run_study(toml, tmp_path / "A", tmp_path / "cacheA")
    proc = _run_study(toml, tmp_path / "B", tmp_path / "cacheB", background=True)
    cases = tmp_path / "B" / "resume_check" / "cases"
    deadline = time.monotonic() + 1200
    while time.monotonic() < deadline and not list(cases.glob("*/result.json")):
        time.sleep(0.5)
    proc.send_signal(signal.SIGKILL)  # mid-way: one case done, the next one running
    proc.wait(30)
    done = list(cases.glob("*/result.json"))
    assert 1 <= len(done) < 3, "the kill came too late to interrupt the study"
    _run_study(toml, tmp_path / "B", tmp_path / "cacheB")
    a = _result_arrays(tmp_path / "A" / "resume_check")
    b = _result_arrays(tmp_path / "B" / "resume_check")
    assert a.keys() == b.keys()
    different = [k for k in a if a[k] != b[k]]
    assert not different, different
    # a finished case's dataset truncated in place is repaired on the next resume
    first = sorted(cases.iterdir())[0] / "dataset.nc"
    first.write_bytes(first.read_bytes()[:1000])
    _run_study(toml, tmp_path / "B", tmp_path / "cacheB")
    b = _result_arrays(tmp_path / "B" / "resume_check")
    assert not [k for k in a if a[k] != b[k]]
    # the study's own stage caches: every dynamics and post entry overwritten (same size) and the
    # case results removed: nothing is a hit, all is recomputed, and equal again
    for entry in (tmp_path / "cacheB" / "study").rglob("*"):
        if entry.suffix in (".nc", ".npz"):
            _overwrite_same_length(entry, keep_head=512)
    for r in cases.glob("*/result.json"):
        r.unlink()
    out = _run_study(toml, tmp_path / "B", tmp_path / "cacheB")
    b = _result_arrays(tmp_path / "B" / "resume_check")
    assert not [k for k in a if a[k] != b[k]]
    for r in cases.glob("*/result.json"):
        hits = json.loads(r.read_text())["cache_hits"]
        assert hits.get("dynamics") is False and hits.get("post") is False, (
            hits,
            out.stderr[-500:],
        )


def _os_catches(sig: int) -> bool:
    """Whether the process has a handler for ``sig`` at the OS level (/proc SigCgt)."""
    with open("/proc/self/status") as fh:
        mask = next(int(line.split()[1], 16) for line in fh if line.startswith("SigCgt"))
    return bool(mask >> (sig - 1) & 1)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs /proc")
def test_gmsh_does_not_take_sigterm_away(tmp_path):
    from workbench.mesh.cache import build_cage_mesh

    previous = signal.signal(signal.SIGTERM, lambda *a: None)
    try:
        build_cage_mesh(coarse_cfg(size=3.6), cache_dir=tmp_path)
        assert _os_catches(signal.SIGTERM)  # gmsh.initialize had reset it to the default
    finally:
        signal.signal(signal.SIGTERM, previous)


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGINT])
@pytest.mark.parametrize("jobs", ["1", "2"])
@pytest.mark.parametrize("delay_s", [5.0, 12.0, 20.0])
def test_signal_ends_a_study_cleanly_at_any_stage(tmp_path, sig, jobs, delay_s):
    """Whatever stage the study is in: one line, exit 128 + signal, no worker left, no temp file,
    and a resumed run completes."""
    toml = tmp_path / "resume_check.toml"
    toml.write_text(QUICK_STUDY)
    env = dict(os.environ, PYTHONPATH=str(ROOT), WORKBENCH_CACHE=str(tmp_path / "c"))
    argv = [sys.executable, "-m", "workbench.commands", "study", str(toml), "--jobs", jobs]
    argv += ["--results", str(tmp_path / "r"), "--no-progress"]
    proc = subprocess.Popen(
        argv, env=env, stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True
    )
    time.sleep(delay_s)
    kids = subprocess.run(["pgrep", "-P", str(proc.pid)], capture_output=True, text=True).stdout
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    if proc.returncode == 0:
        pytest.skip("the study finished before the signal")
    assert proc.returncode == 128 + sig, err[-1000:]
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err[-1000:]
    time.sleep(2)
    assert not [k for k in kids.split() if _alive(int(k))]
    # a worker still inside a C call after the 10 s grace is SIGKILLed and may leave a temp
    # file: the next run removes it once stale (threshold 0 here; 1 h by default)
    os.environ["WORKBENCH_STALE_TMP_S"] = "0"
    try:
        _run_study(toml, tmp_path / "r", tmp_path / "c")
    finally:
        del os.environ["WORKBENCH_STALE_TMP_S"]
    assert len(list((tmp_path / "r" / "resume_check" / "cases").glob("*/result.json"))) == 3
    assert not [p for p in tmp_path.rglob("*") if ".tmp" in p.name]
