"""The reduction cache key holds the reduction/FE source fingerprint: edited code never reuses a model."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from workbench.config import n1013
from workbench.reduction import cache
from workbench.storage import source_digest


def _mesh():
    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1.0]])
    return SimpleNamespace(
        points=pts, tets=np.array([[0, 1, 2, 3]]), facet_sets={"a": np.array([[0, 1, 2]])}
    )


def test_reduction_key_moves_with_the_source_fingerprint(monkeypatch):
    cfg = n1013()
    mesh = _mesh()
    monkeypatch.setattr(cache, "code_fingerprint", lambda *names: "v1")
    k1 = cache.reduced_key(mesh, cfg.cage_material, cfg.reduction)
    assert cache.reduced_key(mesh, cfg.cage_material, cfg.reduction) == k1
    monkeypatch.setattr(cache, "code_fingerprint", lambda *names: "v2")
    assert cache.reduced_key(mesh, cfg.cage_material, cfg.reduction) != k1


def test_source_digest_changes_when_a_file_changes(tmp_path):
    (tmp_path / "reduction").mkdir()
    f = tmp_path / "reduction" / "a.py"
    f.write_text("x = 1\n")
    before = source_digest(tmp_path, ("reduction",))
    assert source_digest(tmp_path, ("reduction",)) == before
    f.write_text("x = 2\n")
    assert source_digest(tmp_path, ("reduction",)) != before
