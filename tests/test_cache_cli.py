"""``workbench cache info|prune`` on a temporary cache root: what is listed, what is removed, what never is."""

from __future__ import annotations

import json
import os
import time

import pytest

from workbench.commands.main import main
from workbench.storage.caches import cache_folders, cache_info, prune_caches

DAY = 86400.0


def _put(path, size: int, age_days: float, now: float):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"x" * size)
    t = now - age_days * DAY
    os.utime(path, (t, t))
    return path


@pytest.fixture()
def root(tmp_path, monkeypatch):
    """A cache base with entries of every stage; returns (base, now, {name: path})."""
    base = tmp_path / "cache"
    monkeypatch.setenv("WORKBENCH_CACHE", str(base))
    now = time.time()
    files = {
        "mesh_old": _put(base / "meshes" / "aaaa.npz", 1000, 40, now),
        "mesh_new": _put(base / "meshes" / "bbbb.npz", 2000, 1, now),
        "red_old": _put(base / "reduced" / "m1-o1.npz", 3000, 30, now),
        "red_old_basis": _put(base / "reduced" / "m1-o1.basis.npy", 50_000, 30, now),
        "red_mid": _put(base / "reduced" / "m2-o1.npz", 3000, 5, now),
        "red_mid_basis": _put(base / "reduced" / "m2-o1.basis.npy", 40_000, 5, now),
        "dyn": _put(base / "study" / "dynamics" / "dddd.nc", 10_000, 20, now),
        "post_json": _put(base / "study" / "post" / "pppp.json", 100, 3, now),
        "post_npz": _put(base / "study" / "post" / "pppp.npz", 900, 3, now),
        # being written right now: an entry and the temp file of an atomic write
        "fresh": _put(base / "study" / "dynamics" / "ffff.nc", 5000, 60, now),
        "fresh_tmp": _put(base / "reduced" / ".m3-o1.npz.abc123.tmp", 700, 0, now),
        "stale_tmp": _put(base / "meshes" / ".cccc.npz.zz9.tmp", 96, 2, now),
    }
    os.utime(files["fresh"], (now - 60 * DAY, now - 30.0))  # modified 30 s ago, read long ago
    return base, now, files


def test_info_lists_every_stage_folder_with_entries_size_and_age(root):
    base, now, files = root
    info = cache_info(now=now)
    by = {f["name"]: f for f in info["folders"]}
    assert list(by)[:4] == ["mesh", "reduction", "study/dynamics", "study/post"]
    assert by["mesh"]["entries"] == 2 and by["mesh"]["size_bytes"] == 3000
    assert by["mesh"]["temporaries"] == 1
    assert by["reduction"]["entries"] == 2  # the .npz and its .basis.npy are one entry
    assert by["reduction"]["size_bytes"] == 96_000
    assert by["reduction"]["oldest_days"] == pytest.approx(30, abs=1e-3)
    assert by["study/post"]["entries"] == 1 and by["study/post"]["size_bytes"] == 1000
    assert by["study/dynamics"]["newest_days"] == pytest.approx(30 / DAY, abs=1e-3)
    assert info["size_bytes"] == 3000 + 96_000 + 15_000 + 1000
    assert by["mesh"]["path"] == str((base / "meshes").absolute())


def test_info_without_the_variable_uses_the_stage_defaults(tmp_path, monkeypatch):
    monkeypatch.delenv("WORKBENCH_CACHE", raising=False)
    monkeypatch.chdir(tmp_path)
    _put(tmp_path / "meshes" / "cache" / "k1.npz", 10, 1, time.time())
    _put(tmp_path / "meshes" / "cache" / "reduced" / "k1-o.npz", 20, 1, time.time())
    folders = dict(cache_folders())
    assert folders["mesh"].resolve() == (tmp_path / "meshes" / "cache").resolve()
    assert folders["reduction"].resolve() == (tmp_path / "meshes" / "cache" / "reduced").resolve()
    assert folders["study/post"].resolve() == (tmp_path / ".cache" / "study" / "post").resolve()
    by = {f["name"]: f for f in cache_info()["folders"]}
    # the reduction cache nested inside the mesh cache is not counted as a mesh entry
    assert by["mesh"]["entries"] == 1 and by["mesh"]["size_bytes"] == 10
    assert by["reduction"]["entries"] == 1 and by["reduction"]["size_bytes"] == 20


def test_prune_older_than_removes_whole_entries_and_stale_temporaries_only(root):
    base, now, files = root
    out = prune_caches(older_than_days=10, now=now)
    removed = sorted(f"{e['folder']}/{e['key']}" for e in out["removed"])
    assert removed == ["mesh/aaaa", "reduction/m1-o1", "study/dynamics/dddd"]
    for k in ("mesh_old", "red_old", "red_old_basis", "dyn", "stale_tmp"):
        assert not files[k].exists(), k
    for k in (
        "mesh_new",
        "red_mid",
        "red_mid_basis",
        "post_json",
        "post_npz",
        "fresh",
        "fresh_tmp",
    ):
        assert files[k].exists(), k  # young, or written within the grace period
    assert out["freed_bytes"] == 1000 + 53_000 + 10_000
    assert not [p for p in base.rglob(".prune-*")]


def test_prune_max_size_removes_least_recently_used_first(root):
    base, now, files = root
    total = cache_info(now=now)["size_bytes"]
    assert total == 115_000
    out = prune_caches(max_size_gb=50_000 / 1e9, now=now)
    removed = [f"{e['folder']}/{e['key']}" for e in out["removed"]]
    # by last use: mesh/aaaa (40 d), reduction/m1-o1 (30 d) brings it to 61 kB, dddd (20 d) to 51 kB,
    # reduction/m2-o1 (5 d) to 8 kB; the fresh dynamics entry (60 d unused but just written) is kept
    assert sorted(removed) == [
        "mesh/aaaa",
        "reduction/m1-o1",
        "reduction/m2-o1",
        "study/dynamics/dddd",
    ]
    assert out["size_after_bytes"] <= 50_000
    assert files["fresh"].exists() and files["mesh_new"].exists() and files["post_npz"].exists()


def test_dry_run_removes_nothing_and_grace_period_protects_new_files(root):
    base, now, files = root
    before = sorted(p for p in base.rglob("*"))
    out = prune_caches(older_than_days=0, dry_run=True, now=now)
    assert out["dry_run"] and sorted(p for p in base.rglob("*")) == before
    assert "study/dynamics/ffff" not in {f"{e['folder']}/{e['key']}" for e in out["removed"]}
    assert [e["key"] for e in out["kept_recent"]] == ["ffff"]  # and it is said why
    # without grace the entry being written would go: the grace period is what keeps it
    out = prune_caches(older_than_days=0, dry_run=True, grace_minutes=0, now=now)
    assert "study/dynamics/ffff" in {f"{e['folder']}/{e['key']}" for e in out["removed"]}


def test_prune_never_follows_links_or_leaves_the_cache(root, tmp_path):
    base, now, files = root
    outside = _put(tmp_path / "precious" / "results.nc", 123, 400, now)
    link = base / "study" / "dynamics" / "llll.nc"
    link.symlink_to(outside)
    os.utime(link, (now - 400 * DAY, now - 400 * DAY), follow_symlinks=False)
    folder_outside = base / "study" / "post" / "subdir"
    inner = _put(folder_outside / "old.npz", 10, 400, now)
    prune_caches(older_than_days=0, now=now)
    assert outside.exists() and link.is_symlink() and inner.exists()


def test_a_file_rewritten_after_the_scan_is_kept(root, monkeypatch):
    """A writer that replaces an entry between the scan and the removal wins."""
    import workbench.storage.caches as caches

    base, now, files = root
    real_select = caches.select_for_pruning

    def select_then_rewrite(*a, **kw):
        chosen = real_select(*a, **kw)
        os.utime(files["dyn"], None)  # a concurrent writer replaces the dynamics entry now
        return chosen

    monkeypatch.setattr(caches, "select_for_pruning", select_then_rewrite)
    out = prune_caches(older_than_days=10, now=time.time())
    assert files["dyn"].exists()
    assert [e["key"] for e in out["kept_in_use"]] == ["dddd"]


def test_cli_info_and_prune_json_and_refusals(root, capsys):
    base, now, files = root
    assert main(["cache", "info", "--json"]) == 0
    info = json.loads(capsys.readouterr().out)
    assert info["entries"] == 7
    assert main(["cache", "info"]) == 0
    text = capsys.readouterr().out
    assert "reduction" in text and "96.0 kB" in text
    assert main(["cache", "prune", "--older-than", "10", "--dry-run", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["dry_run"] and len(out["removed"]) == 3 and files["mesh_old"].exists()
    assert main(["cache", "prune", "--older-than", "10"]) == 0
    assert "removed 3 entries" in capsys.readouterr().out and not files["mesh_old"].exists()
    for bad in (["--older-than", "-1"], ["--max-size", "nan"], []):
        assert main(["cache", "prune", *bad]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and ("--older-than" in err or "--max-size" in err)
    other = base.parent / "other"
    assert main(["cache", "info", "--json", "--cache", str(other)]) == 0
    assert json.loads(capsys.readouterr().out)["entries"] == 0


def test_a_folder_that_refuses_removal_is_reported_and_the_others_pruned(root, monkeypatch, capsys):
    import workbench.storage.caches as caches

    base, now, files = root
    real = caches.tempfile.mkdtemp

    def mkdtemp(dir, prefix):
        if "reduced" in str(dir):
            raise PermissionError(13, "Permission denied", str(dir))
        return real(dir=dir, prefix=prefix)

    monkeypatch.setattr(caches.tempfile, "mkdtemp", mkdtemp)
    assert main(["cache", "prune", "--older-than", "10"]) == 1
    captured = capsys.readouterr()
    assert "could not remove reduction/m1-o1: Permission denied" in captured.err
    assert "removed 2 entries" in captured.out
    assert (
        files["red_old"].exists() and not files["mesh_old"].exists() and not files["dyn"].exists()
    )


def test_an_unlistable_folder_is_one_line(root, monkeypatch, capsys):
    from pathlib import Path

    base, now, files = root
    real = Path.iterdir

    def iterdir(self):
        if self.name == "meshes":
            raise PermissionError(13, "Permission denied")
        return real(self)

    monkeypatch.setattr(Path, "iterdir", iterdir)
    assert main(["cache", "info"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "meshes cannot be listed: Permission denied" in err
