"""The Exudyn export of the reduced cage and the verify case ``interop.exudyn``."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

from workbench.commands.main import main
from workbench.interop.exudyn import (
    EXPORT_FORMAT,
    boundary_triangles,
    export_reduced_cage,
    load_export,
)
from workbench.verify.cases_interop import model_for
from workbench.verify.core import assert_case, run_case


@pytest.fixture(scope="module")
def synthetic():
    return model_for("synthetic")


def test_export_holds_the_model_as_plain_arrays(tmp_path, synthetic):
    mesh, fe, opts, red = synthetic
    files = export_reduced_cage(red, mesh, fe, opts, tmp_path / "exp")
    assert sorted(p.name for p in (tmp_path / "exp").iterdir()) == ["cage_fem.npz", "manifest.json"]
    assert files["manifest"].endswith("manifest.json")
    # the export follows the umask like every other output (mkstemp alone gives 0600)
    umask = os.umask(0)
    os.umask(umask)
    for name in ("cage_fem.npz", "manifest.json"):
        assert (tmp_path / "exp" / name).stat().st_mode & 0o777 == 0o666 & ~umask
    ex = load_export(tmp_path / "exp")  # allow_pickle=False inside
    assert ex.manifest["format"] == EXPORT_FORMAT
    assert ex.manifest["interfaces"] == list(red.interface_names)
    assert ex.manifest["n_modes"] == red.n_modes
    assert abs(ex.matrix("mass") - fe.M).max() == 0
    assert abs(ex.matrix("stiffness") - fe.K).max() == 0
    Phi = ex.arrays["mode_basis"]
    np.testing.assert_array_equal(Phi, np.asarray(red.basis))
    # the exported basis is what the manifest says: M-orthonormal, K-diagonal with omega^2
    n = red.n_modes
    np.testing.assert_allclose(Phi.T @ (fe.M @ Phi), np.eye(n), atol=1e-10)
    lam = ex.arrays["eigenvalues"]
    np.testing.assert_allclose(Phi.T @ (fe.K @ Phi), np.diag(lam), atol=1e-9 * lam.max())
    for p, name in enumerate(red.interface_names):
        nodes, w = ex.interface(name)
        assert w.sum() == pytest.approx(1.0, rel=1e-14)
        # RBE3: the reference point is the weighted mean of the patch nodes, and the patch's mode
        # shapes are the weighted means of the node mode shapes
        np.testing.assert_allclose(
            (w[:, None] * mesh.points[nodes]).sum(axis=0), red.interface_positions[p], atol=1e-15
        )
        u_nodes = Phi.reshape(mesh.n_nodes, 3, n)[nodes]
        np.testing.assert_allclose(
            np.einsum("i,iak->ak", w, u_nodes), red.interface_modes[p], atol=1e-9
        )


def test_a_full_disk_during_the_export_names_the_file(tmp_path, synthetic, monkeypatch):
    import errno

    mesh, fe, opts, red = synthetic

    def full(fd):  # np.savez streams into the file: ENOSPC comes without a file name
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError) as err:
        export_reduced_cage(red, mesh, fe, opts, tmp_path / "exp")
    assert err.value.errno == errno.ENOSPC
    assert err.value.filename == str(tmp_path / "exp" / "cage_fem.npz")
    assert list((tmp_path / "exp").iterdir()) == []  # no temp file, no manifest


def test_boundary_triangles_close_the_volume_outward(synthetic):
    mesh = synthetic[0]
    tri = boundary_triangles(mesh.tets)
    p = mesh.points[tri]
    area_normals = 0.5 * np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])
    # divergence theorem: a closed surface has zero vector area; V = 1/3 sum (centroid . n dA)
    assert np.abs(area_normals.sum(axis=0)).max() < 1e-12 * np.abs(area_normals).sum()
    volume = np.einsum("ij,ij->", p.mean(axis=1), area_normals) / 3.0
    assert volume == pytest.approx(mesh.volume(), rel=1e-12)
    one = boundary_triangles(np.array([[0, 1, 2, 3]]))
    assert sorted(map(sorted, one.tolist())) == [[0, 1, 2], [0, 1, 3], [0, 2, 3], [1, 2, 3]]


def test_exudyn_rebuilds_the_synthetic_cage():
    pytest.importorskip("exudyn")
    results = assert_case("interop.exudyn", mesh="synthetic")
    assert len(results) == 7


def test_the_case_fails_on_a_wrong_export():
    pytest.importorskip("exudyn")
    with pytest.raises(AssertionError, match="f_Exudyn"):
        assert_case("interop.exudyn", mesh="synthetic", stiffness_scale=1.02)


def test_without_exudyn_the_case_is_skipped_with_the_install_hint(monkeypatch):
    import workbench.interop.exudyn as ex

    monkeypatch.setattr(
        ex, "exudyn_available", lambda: (False, "exudyn is not installed; pip install exudyn")
    )
    (r,) = run_case("interop.exudyn", mesh="synthetic")
    assert r.quantity == "(skipped)" and r.passed
    assert r.message == "skipped: exudyn is not installed; pip install exudyn"


def test_reduce_export_cli(tmp_path, monkeypatch, capsys, synthetic):
    import workbench.mesh.cache as mesh_cache
    import workbench.reduction.cache as red_cache

    mesh, fe, opts, red = synthetic
    calls = []
    monkeypatch.setattr(
        mesh_cache, "build_cage_mesh", lambda cfg, **kw: (calls.append(1), (mesh, True))[1]
    )
    monkeypatch.setattr(red_cache, "reduce_cached", lambda *a, **kw: (red, True))
    args = ["reduce", "--json"]
    assert main([*args, "--export", str(tmp_path / "exp")]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["export"]["manifest"] == str(tmp_path / "exp" / "manifest.json")
    assert load_export(tmp_path / "exp").manifest["n_nodes"] == mesh.n_nodes
    # an export path that is a file is refused before any mesh is built
    (tmp_path / "afile").write_text("x")
    calls.clear()
    assert main([*args, "--export", str(tmp_path / "afile" / "sub")]) == 2
    err = capsys.readouterr().err
    assert "--export" in err and "is a file" in err and err.count("\n") == 1
    assert not calls


@pytest.mark.slow
def test_exudyn_rebuilds_the_coarse_cage():
    pytest.importorskip("exudyn")
    assert_case("interop.exudyn")
