"""Nodal-averaged root stress: the patch average on closed-form fields, and on a cracked cage."""

from dataclasses import replace

import numpy as np
import pytest

from workbench.errors import ConfigError
from workbench.post.nodal import nodal_averaged_root_stress, patch_average

# Kuhn (Freudenthal) split of the unit cube into 6 tetrahedra along the main diagonal: the
# triangulation of a box by it is point-symmetric about every interior vertex
_KUHN = [
    (0, 1, 3, 7),
    (0, 1, 5, 7),
    (0, 2, 3, 7),
    (0, 2, 6, 7),
    (0, 4, 5, 7),
    (0, 4, 6, 7),
]


def kuhn_box(n: int, h=(1.0, 0.7, 1.3)):
    """Points (N, 3) and tets (6 n^3, 4) of an n x n x n box of Kuhn-split cubes."""
    g = np.arange(n + 1)
    idx = lambda i, j, k: (i * (n + 1) + j) * (n + 1) + k  # noqa: E731
    pts = np.array([(i * h[0], j * h[1], k * h[2]) for i in g for j in g for k in g], dtype=float)
    tets = []
    for i in range(n):
        for j in range(n):
            for k in range(n):
                corner = [idx(i + (c >> 2 & 1), j + (c >> 1 & 1), k + (c & 1)) for c in range(8)]
                tets += [[corner[a] for a in t] for t in _KUHN]
    return pts, np.array(tets)


def volumes(p, t):
    q = p[t]
    d = np.einsum("ij,ij->i", np.cross(q[:, 1] - q[:, 0], q[:, 2] - q[:, 0]), q[:, 3] - q[:, 0])
    return np.abs(d) / 6


def linear_field(x):
    """A linear stress field (k, 6) Pa: sigma_c(x) = a_c + b_c . x."""
    a = np.array([1.0, -2.0, 0.5, 3.0, -1.0, 2.0]) * 1e6
    b = np.arange(18, dtype=float).reshape(6, 3) * 1e5 - 8e5
    return a + x @ b.T


def test_linear_field_reproduced_exactly_at_interior_nodes():
    pts, tets = kuhn_box(4)
    V = volumes(pts, tets)
    centroids = pts[tets].mean(axis=1)
    avg = patch_average(linear_field(centroids), tets, V, len(pts))
    interior = np.all((pts > 1e-9) & (pts < pts.max(axis=0) - 1e-9), axis=1)
    assert interior.sum() == 27
    np.testing.assert_allclose(avg[interior], linear_field(pts[interior]), rtol=0, atol=1e-6)
    # at the box corners the patch is one-sided: the average is not the nodal value
    corner = np.all((pts < 1e-9) | (pts > pts.max(axis=0) - 1e-9), axis=1)
    err = np.abs(avg[corner] - linear_field(pts[corner])).max()
    assert err > 1e4
    # a constant field is reproduced at every node, by both weightings
    const = np.tile(np.array([5.0, 1, 2, 3, 4, 6]), (len(tets), 1))
    for w in ("volume", "count"):
        avg_c = patch_average(const, tets, V, len(pts), weighting=w)
        np.testing.assert_allclose(avg_c, np.broadcast_to(const[0], avg_c.shape))


def test_distorted_patch_is_not_exact_and_volume_weights_matter():
    """On a mesh with unequal element volumes around a node the weighting changes the answer
    (and the volume-weighted average is exact only where the patch centroid is the node)."""
    pts, tets = kuhn_box(3)
    rng = np.random.default_rng(3)
    inner = np.all((pts > 1e-9) & (pts < pts.max(axis=0) - 1e-9), axis=1)
    pts = pts.copy()
    pts[inner] += rng.uniform(-0.15, 0.15, (inner.sum(), 3))
    V = volumes(pts, tets)
    c = pts[tets].mean(axis=1)
    f = linear_field(c)
    vol, cnt = (patch_average(f, tets, V, len(pts), weighting=w) for w in ("volume", "count"))
    assert np.abs(vol[inner] - cnt[inner]).max() > 1e3
    # the volume average equals the field at the patch's volume-weighted centroid
    for n in np.flatnonzero(inner):
        e = np.flatnonzero((tets == n).any(axis=1))
        xc = (V[e, None] * c[e]).sum(axis=0) / V[e].sum()
        np.testing.assert_allclose(vol[n], linear_field(xc[None])[0], atol=1e-6)
    with pytest.raises(ConfigError) as info:
        patch_average(f, tets, V, len(pts), weighting="max")
    assert info.value.field == "weighting"


@pytest.fixture(scope="module")
def cage_static():
    from workbench.config.model import CrackSpec, MeshOptions, n1013
    from workbench.fe import FEModel
    from workbench.fe.load_cases import pocket_load_case
    from workbench.mesh.cage import mesh_cage

    cfg = replace(
        n1013(),
        cracks=[CrackSpec(depth_mm=1.88, width_mm=0.1)],
        mesh=MeshOptions(size_mm=2.0, crack_front_size_mm=0.1, refinement_radius_mm=1.0),
    ).validate()
    mesh = mesh_cage(cfg)
    fe = FEModel(mesh, cfg.cage_material)
    _, s = pocket_load_case(mesh, fe, cfg.cracks[0], 100.0, cfg.cage.n_pockets)
    return mesh, s


def test_cage_root_nodal_average_lies_below_the_element_max(cage_static):
    from workbench.post.loading import static_crack_loading

    mesh, s = cage_static
    for measure in ("von_mises", "max_principal"):
        r = nodal_averaged_root_stress(mesh, s, measure)
        # von Mises and the largest eigenvalue are convex: the average of a patch lies below
        # its largest element value
        assert 0 < r.nodal_max_pa < r.element_max_pa
        assert r.element_max_pa == pytest.approx(
            static_crack_loading(mesh, np.zeros(3 * mesh.n_nodes), s, measure).sigma_ref_pa,
            rel=1e-12,
        )
    vol = nodal_averaged_root_stress(mesh, s, "von_mises", weighting="volume")
    cnt = nodal_averaged_root_stress(mesh, s, "von_mises", weighting="count")
    assert vol.nodal_max_pa != pytest.approx(cnt.nodal_max_pa, rel=1e-3)
    # the averaged value at the reported node is the patch average, recomputed by hand
    e = np.flatnonzero((mesh.tets == vol.node).any(axis=1))
    V = mesh.element_volumes()[e]
    from workbench.fe.stress import von_mises

    by_hand = von_mises((V[:, None] * s[e]).sum(axis=0) / V.sum())
    assert vol.nodal_max_pa == pytest.approx(float(by_hand), rel=1e-12)
    with pytest.raises(ConfigError):
        nodal_averaged_root_stress(mesh, s[:-1], "von_mises")
