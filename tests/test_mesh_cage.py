"""Cage mesher: volumes, named groups, slot and sharp cracks, several cracks (coarse meshes)."""

from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from workbench.config.model import CrackSpec, MeshOptions, n1013
from workbench.mesh.cage import crack_frame, mesh_cage
from workbench.verify.core import assert_case

COARSE = MeshOptions(size_mm=2.0, crack_front_size_mm=0.1, refinement_radius_mm=1.0)


def _cfg(*cracks, **cage):
    cfg = replace(n1013(), cracks=list(cracks), mesh=COARSE)
    if cage:
        cfg.cage = replace(cfg.cage, **cage)
    return cfg.validate()


@pytest.fixture(scope="module")
def slot_mesh():
    cfg = _cfg(CrackSpec(depth_mm=1.88, width_mm=0.1))
    return cfg, mesh_cage(cfg)


@pytest.fixture(scope="module")
def sharp_mesh():
    cfg = _cfg(CrackSpec(depth_mm=1.88, width_mm=0.0))
    return cfg, mesh_cage(cfg)


def test_uncracked_cage_and_ring_volumes_match_closed_form():
    assert_case("mesh.cage_volume")


def test_volume_case_can_fail():
    from workbench.verify.core import run_case

    # parallel walls against their own closed form pass ...
    assert all(r.passed for r in run_case("mesh.cage_volume", walls="parallel"))
    # ... a reference missing one pocket (4 % of the volume) fails the cage check only
    res = run_case("mesh.cage_volume", reference_n_pockets=24)
    assert [r.passed for r in res] == [False, True]


def test_every_named_group_exists_and_is_not_empty():
    cfg = _cfg()
    mesh = mesh_cage(cfg)
    names = ["guide", "outer", "end_minus", "end_plus"]
    for j in range(cfg.cage.n_pockets):
        names += [f"pocket_{j}_{k}" for k in ("wall_minus", "wall_plus", "end_minus", "end_plus")]
    assert sorted(mesh.facet_sets) == sorted(names)
    for n in names:
        assert len(mesh.facets(n)) > 0 and len(mesh.nodes(n)) > 0
    p = mesh.points * 1e3
    r = np.hypot(p[:, 0], p[:, 1])
    np.testing.assert_allclose(r[mesh.nodes("guide")], cfg.cage.inner_diameter_mm / 2, atol=1e-6)
    np.testing.assert_allclose(r[mesh.nodes("outer")], cfg.cage.outer_diameter_mm / 2, atol=1e-6)
    np.testing.assert_allclose(p[mesh.nodes("end_plus"), 2], cfg.cage.width_mm / 2, atol=1e-9)
    # pocket 3's minus wall lies at angle 2 pi 3/Z - alpha
    ang = np.arctan2(
        p[mesh.nodes("pocket_3_wall_minus"), 1], p[mesh.nodes("pocket_3_wall_minus"), 0]
    )
    np.testing.assert_allclose(ang, 2 * np.pi * 3 / 25 - cfg.cage.pocket_half_angle(), atol=1e-6)
    assert np.all(mesh.element_volumes() > 0)


def test_slot_has_the_asked_width_and_depth(slot_mesh):
    cfg, mesh = slot_mesh
    crack = cfg.cracks[0]
    fr = crack_frame(cfg.cage, crack)
    s, t = fr.plane_coords(mesh.points[mesh.nodes("crack_0_faces")] * 1e3)
    flank = (s > 0.1) & (s < crack.depth_mm - 0.1)
    # flank nodes lie on t = +-w/2: flank-to-flank distance = width
    assert t[flank].max() - t[flank].min() == pytest.approx(crack.width_mm, abs=1e-6)
    assert np.all(np.abs(np.abs(t[flank]) - crack.width_mm / 2) < 1e-6)
    assert s.max() == pytest.approx(crack.depth_mm, abs=1e-6)
    sr, tr = fr.plane_coords(mesh.points[mesh.nodes("crack_0_root")] * 1e3)
    np.testing.assert_allclose(np.hypot(sr - crack.depth_mm, tr), crack.width_mm / 2, atol=1e-6)
    front = mesh.crack_fronts[0]
    assert not front.sharp and front.width == pytest.approx(1e-4)
    sf, tf = fr.plane_coords(front.points * 1e3)
    np.testing.assert_allclose(sf, crack.depth_mm + crack.width_mm / 2, atol=1e-6)
    np.testing.assert_allclose(tf, 0.0, atol=1e-6)
    # the front runs through the whole radial wall, e1 along the crack, e3 = e1 x e2
    r = np.hypot(front.points[:, 0], front.points[:, 1]) * 1e3
    assert r.min() == pytest.approx(cfg.cage.inner_diameter_mm / 2, abs=1e-3)
    assert r.max() == pytest.approx(cfg.cage.outer_diameter_mm / 2, abs=1e-3)
    np.testing.assert_allclose(front.e1, np.broadcast_to(fr.d, front.e1.shape), atol=1e-9)
    np.testing.assert_allclose(np.cross(front.e1, front.e2), front.e3, atol=1e-12)


def _pairs(mesh, a, b):
    """Index pairs (i in a, j in b) of nodes at identical coordinates."""
    pa, pb = mesh.points[a], mesh.points[b]
    ka = np.lexsort(pa.T[::-1])
    kb = np.lexsort(pb.T[::-1])
    np.testing.assert_array_equal(pa[ka], pb[kb])
    return a[ka], b[kb]


def test_sharp_crack_has_two_faces_shared_only_on_the_front(sharp_mesh):
    cfg, mesh = sharp_mesh
    plus, minus = mesh.nodes("crack_0_face_plus"), mesh.nodes("crack_0_face_minus")
    front = mesh.nodes("crack_0_front")
    assert len(mesh.facets("crack_0_face_plus")) == len(mesh.facets("crack_0_face_minus")) > 0
    shared = np.intersect1d(plus, minus)
    np.testing.assert_array_equal(shared, np.sort(front))
    ip, im = _pairs(mesh, np.setdiff1d(plus, shared), np.setdiff1d(minus, shared))
    assert len(ip) > 0 and not np.intersect1d(ip, im).size
    # the mouth (on the pocket surface) and the edges on bore / outer are open
    fr = crack_frame(cfg.cage, cfg.cracks[0])
    s, _ = fr.plane_coords(mesh.points[ip] * 1e3)
    assert s.min() == pytest.approx(0.0, abs=1e-6)
    r = np.hypot(*mesh.points[ip, :2].T) * 1e3
    assert r.min() == pytest.approx(cfg.cage.inner_diameter_mm / 2, abs=1e-3)
    cf = mesh.crack_fronts[0]
    assert cf.sharp
    np.testing.assert_allclose(
        fr.plane_coords(cf.points * 1e3)[0], cfg.cracks[0].depth_mm, atol=1e-6
    )
    # the plus face is on the +e2 side: its nodes belong to tets whose centroid is on +e2
    cent = mesh.points[mesh.tets].mean(axis=1) * 1e3
    users = np.isin(mesh.tets, ip).any(axis=1)
    side = (cent[users] - fr.origin) @ fr.normal
    assert np.all(side > 0)


def test_sharp_crack_opens_under_hoop_tension(sharp_mesh):
    """Pressure on the bore puts the side beam in hoop tension: the crack opens (u.e2 jump > 0)."""
    from skfem import Basis, ElementTetP1, ElementVector, FacetBasis, asm, mpc  # noqa: F401
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    cfg, mesh = sharp_mesh
    m = mesh.to_skfem()
    basis = Basis(m, ElementVector(ElementTetP1()))
    E, nu = cfg.cage_material.E, cfg.cage_material.nu
    K = asm(linear_elasticity(*lame_parameters(E, nu)), basis)
    # consistent nodal forces of a pressure p on the bore (outward radial traction)
    p = 1e6
    f = np.zeros(3 * mesh.n_nodes)
    tri = mesh.facets("guide")
    x = mesh.points[tri]
    n_area = np.cross(x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]) / 2
    c = x.mean(axis=1)
    radial = c[:, :2] / np.linalg.norm(c[:, :2], axis=1, keepdims=True)
    area = np.linalg.norm(n_area, axis=1)
    force = np.zeros((len(tri), 3))
    force[:, :2] = p * area[:, None] * radial / 3
    for k in range(3):
        np.add.at(f, (3 * tri[:, k, None] + np.arange(3)).ravel(), force.ravel())
    # free body, self-equilibrated load: tiny spring to ground removes the rigid modes
    import scipy.sparse as sp

    reg = 1e-8 * K.diagonal().mean()
    u = spla.spsolve((K + reg * sp.identity(K.shape[0])).tocsc(), f).reshape(-1, 3)
    plus, minus = mesh.nodes("crack_0_face_plus"), mesh.nodes("crack_0_face_minus")
    shared = np.intersect1d(plus, minus)
    ip, im = _pairs(mesh, np.setdiff1d(plus, shared), np.setdiff1d(minus, shared))
    e2 = crack_frame(cfg.cage, cfg.cracks[0]).normal
    opening = (u[ip] - u[im]) @ e2
    assert np.all(opening > 0)
    # and the jump is a real fraction of the ring's expansion, not round-off
    assert opening.max() > 1e-3 * np.abs(u).max()


def test_two_cracks_in_two_pockets():
    cfg = _cfg(
        CrackSpec(depth_mm=1.0, width_mm=0.1, pocket=0, corner=0),
        CrackSpec(
            depth_mm=1.0, angle_deg=15.0, width_mm=0.0, location="cross_beam", pocket=7, corner=3
        ),
    )
    mesh = mesh_cage(cfg)
    for name in ("crack_0_faces", "crack_0_root", "crack_1_face_plus", "crack_1_face_minus"):
        assert len(mesh.facets(name)) > 0
    assert len(mesh.crack_fronts) == 2
    assert not mesh.crack_fronts[0].sharp and mesh.crack_fronts[1].sharp
    fr = crack_frame(cfg.cage, cfg.cracks[1])
    s, t = fr.plane_coords(mesh.crack_fronts[1].points * 1e3)
    np.testing.assert_allclose(s, 1.0, atol=1e-6)
    np.testing.assert_allclose(t, 0.0, atol=1e-6)
    # crack 1 is at pocket 7's +theta wall, +z end
    ang = np.degrees(np.arctan2(*mesh.crack_fronts[1].points[0, 1::-1]))
    assert ang == pytest.approx(
        np.degrees(2 * np.pi * 7 / 25 + cfg.cage.pocket_half_angle()), abs=3.0
    )


def test_touching_cracks_are_refused():
    from workbench.errors import ConfigError
    from workbench.mesh.cage import check_cracks_apart

    cage = n1013().cage
    same = [CrackSpec(pocket=2, corner=1), CrackSpec(pocket=2, corner=1, angle_deg=10.0)]
    with pytest.raises(ConfigError, match=r"cracks\[1\].*within"):
        check_cracks_apart(cage, same)
    # two cross-beam cracks running into the same bar from both of its pockets
    head_on = [
        CrackSpec(depth_mm=1.0, location="cross_beam", pocket=2, corner=1),
        CrackSpec(depth_mm=1.0, location="cross_beam", pocket=3, corner=0),
    ]
    with pytest.raises(ConfigError, match="must not touch"):
        check_cracks_apart(cage, head_on)
    check_cracks_apart(cage, [CrackSpec(pocket=2, corner=1), CrackSpec(pocket=2, corner=3)])
    short = [replace(c, depth_mm=0.5) for c in head_on]
    check_cracks_apart(cage, short)


def test_angle_readings_give_three_crack_planes():
    """At 0 deg the side-beam readings coincide; at 30 deg each turns d in its own plane."""
    cage = n1013().cage
    frames = {
        r: crack_frame(cage, CrackSpec(angle_deg=30.0, angle_reading=r))
        for r in ("toward_cross_beam", "toward_pocket", "r_z_plane")
    }
    base = crack_frame(cage, CrackSpec(angle_deg=0.0))
    for r in ("toward_cross_beam", "toward_pocket"):
        zero = crack_frame(cage, CrackSpec(angle_deg=0.0, angle_reading=r))
        np.testing.assert_allclose(zero.d, base.d, atol=1e-15)
    c30 = np.cos(np.radians(30.0))
    for f in frames.values():
        assert f.d @ base.axial_out == pytest.approx(c30, abs=1e-12)  # 30 deg from the cage axis
    assert frames["toward_cross_beam"].d @ base.circ_away == pytest.approx(0.5, abs=1e-12)
    assert frames["toward_pocket"].d @ base.circ_away == pytest.approx(-0.5, abs=1e-12)
    assert frames["r_z_plane"].d @ base.radial == pytest.approx(0.5, abs=1e-12)
    # the r-z reading keeps the 0 deg crack plane, the other two tilt it by +-30 deg
    np.testing.assert_allclose(frames["r_z_plane"].normal, base.normal, atol=1e-12)
    tilt = {r: np.degrees(np.arccos(f.normal @ base.normal)) for r, f in frames.items()}
    assert tilt["toward_cross_beam"] == pytest.approx(30.0, abs=1e-9)
    assert tilt["toward_pocket"] == pytest.approx(30.0, abs=1e-9)
    n_cb, n_p = frames["toward_cross_beam"].normal, frames["toward_pocket"].normal
    assert np.degrees(np.arccos(abs(n_cb @ n_p))) == pytest.approx(60.0, abs=1e-9)


def test_angle_readings_mesh_their_fronts_and_change_the_root_stress():
    """The meshed slot roots follow each reading, and the static root stress of the pocket
    load case differs between them (coarse 2 mm mesh, 45 deg)."""
    from workbench.fe import FEModel
    from workbench.fe.load_cases import pocket_load_case
    from workbench.post.loading import static_crack_loading

    sigma, cage = {}, n1013().cage
    ri = cage.inner_diameter_mm / 2
    for reading in ("toward_cross_beam", "toward_pocket", "r_z_plane"):
        crack = CrackSpec(depth_mm=1.88, width_mm=0.1, angle_deg=45.0, angle_reading=reading)
        cfg = _cfg(crack)
        mesh = mesh_cage(cfg)
        fr = crack_frame(cfg.cage, crack)
        front = mesh.crack_fronts[0]
        sf, tf = fr.plane_coords(front.points * 1e3)
        np.testing.assert_allclose(sf, crack.depth_mm + crack.width_mm / 2, atol=1e-6)
        np.testing.assert_allclose(tf, 0.0, atol=1e-6)
        r = np.hypot(front.points[:, 0], front.points[:, 1]) * 1e3
        rise = 0.0
        if reading == "r_z_plane":  # the front starts (depth + w/2) sin(a) above the bore
            rise = (crack.depth_mm + crack.width_mm / 2) * np.sin(np.radians(45.0)) - 0.02
        assert r.min() == pytest.approx(ri + rise, abs=1e-3)
        fe = FEModel(mesh, cfg.cage_material)
        u, s = pocket_load_case(mesh, fe, crack, 100.0, cfg.cage.n_pockets)
        sigma[reading] = static_crack_loading(mesh, u, s, "von_mises").sigma_ref_pa
    values = sorted(sigma.values())
    assert all(b > 1.05 * a for a, b in zip(values, values[1:], strict=False)), sigma
