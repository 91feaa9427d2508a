"""Reduction stage: verification cases (coarse gmsh cage), bad input, I/O, cache, selection."""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
import pytest

from workbench.config.model import brass_paper
from workbench.config.reduction import ReductionOptions
from workbench.errors import CacheError, ConfigError, MeshError, SolverError
from workbench.fe import FEModel
from workbench.reduction import ReducedCage, reduce_cached, reduce_cage
from workbench.testing import synthetic_cage
from workbench.verify.core import assert_case, run_case

QUICK_CASES = [
    "reduction.rigid_modes",
    "reduction.mass_properties",
    "reduction.orthonormality",
    "reduction.frequencies_vs_full",
    "reduction.static_vs_full",
    "reduction.static_vs_full_rbe2",
    "reduction.stress_modes",
    "reduction.spinning_ring",
    "reduction.static_correction_pocket",
    "reduction.static_correction_guide",
    "reduction.centrifugal_vs_full",
    "reduction.guide_pressure_vs_full",
]


@pytest.mark.parametrize("name", QUICK_CASES)
def test_verification_case(name):
    assert_case(name)


def test_mass_case_can_fail():
    res = run_case("reduction.mass_properties", density_scale=1.001)
    assert not all(r.passed for r in res)


@pytest.mark.parametrize(
    "name",
    [
        "reduction.static_correction_pocket",
        "reduction.static_correction_guide",
        "reduction.centrifugal_vs_full",
    ],
)
def test_static_correction_cases_can_fail(name):
    # without S_res f / Omega^2 sigma_cf,res (Psi q alone) the truncated bases miss the root stress
    res = run_case(name, static_correction=False)
    assert not all(r.passed for r in res)
    worst = max(r.computed for r in res if "30 modes" in r.quantity)
    assert worst > 1e-3  # vs the 1e-8 the corrected form reaches


def test_guide_pressure_case_fails_with_coarse_patches():
    # 8 patches (45 deg sectors) spread the land pressure too coarsely near the crack
    res = run_case("reduction.guide_pressure_vs_full", n_guide_patches=8)
    assert not any(r.passed for r in res)


def test_guide_patch_forces_of_a_uniform_pressure(small):
    *_, red = small
    g = red.guide_patch_index
    f = red.guide_patch_forces(lambda th: np.full_like(th, 2.0e5))
    # each sector: p A_k sin(pi/g)/(pi/g) along its centre direction; zero net force
    dth = 2 * np.pi / len(g)
    mag = 2.0e5 * red.guide_patch_areas * np.sin(dth / 2) / (dth / 2)
    centres = dth * np.arange(len(g))
    np.testing.assert_allclose(
        f[g, :2],
        mag[:, None] * np.column_stack([np.cos(centres), np.sin(centres)]),
        rtol=1e-12,
        atol=1e-12 * mag.max(),
    )
    assert not np.any(np.delete(f, g, axis=0))
    assert not np.any(f[:, 2])


@pytest.mark.slow
def test_front_elements_hold_the_max():
    assert_case("reduction.front_elements_hold_the_max")
    res = run_case("reduction.front_elements_hold_the_max", subset="half")
    assert not all(r.passed for r in res)


def test_spinning_ring_needs_residual_vectors():
    # plain Craig-Bampton (no residual vectors): the hoop stress is about 2 % low
    res = run_case("reduction.spinning_ring", residual_vectors=False)
    assert not all(r.passed for r in res)


@pytest.mark.slow
def test_frequencies_baseline():
    assert_case("reduction.frequencies_vs_full_baseline")


# ------------------------------------------------------------------ small synthetic cage
@pytest.fixture(scope="module")
def small():
    mesh = synthetic_cage(n_pockets=6)
    fe = FEModel(mesh, brass_paper())
    opts = ReductionOptions(n_modes=8, n_guide_patches=4, modes_cutoff_hz=None)
    return mesh, fe, opts, reduce_cage(mesh, fe, opts)


def test_interface_layout(small):
    mesh, _, opts, red = small
    assert red.interface_names[:2] == ["pocket_0_wall_minus", "pocket_0_wall_plus"]
    assert red.interface_names[-1] == "guide_3"
    assert red.interface_modes.shape == (6 * 2 + 4, 3, red.n_modes)
    # coordinates: interface translations + fixed-interface modes + 7 residual vectors
    # (6 inertia-relief loads, 1 centrifugal) - six rigid modes
    assert red.n_modes == 3 * (12 + 4) + 8 + 7 - 6
    assert red.meta["n_residual_vectors"] == 7
    # the pocket-1 minus patch centre lies on that wall, at the pitch radius and mid-plane
    # (pocket 0 has the notch, whose nodes are left out of its patches)
    p = red.interface_positions[2]
    assert abs(np.hypot(p[0], p[1]) - 0.5 * (39.2e-3 + 43.26e-3)) < 1e-4
    assert abs(p[2]) < 1e-9
    assert np.arctan2(p[1], p[0]) < np.pi / 3  # the -theta side of pocket 1 (centred at 60 deg)


def test_damping_and_stiffness(small):
    *_, red = small
    w = 2 * np.pi * red.frequencies_hz
    np.testing.assert_allclose(red.modal_stiffness, w**2, rtol=1e-12)
    # the reduction is undamped: the dynamics sets 2 zeta omega (dynamics.modal_damping_ratio)
    assert np.all(red.modal_damping == 0.0) and red.damping_ratio == 0.0
    assert np.all(np.diff(red.frequencies_hz) >= 0)


def test_full_dofs_adds_rotations():
    mesh = synthetic_cage(n_pockets=4, notch=False)
    fe = FEModel(mesh, brass_paper())
    opts = ReductionOptions(n_modes=4, n_guide_patches=4, dofs="full", patch_radial_fraction=1.0)
    red = reduce_cage(mesh, fe, replace(opts, modes_cutoff_hz=None, residual_vectors=False))
    assert red.interface_rotation_modes.shape == (12, 3, red.n_modes)
    assert red.n_modes == 6 * 12 + 4 - 6


def test_save_load_roundtrip(small, tmp_path):
    *_, red = small
    path = red.save(tmp_path / "r.npz")
    t0 = time.perf_counter()
    back = ReducedCage.load(path)
    assert time.perf_counter() - t0 < 1.0
    np.testing.assert_array_equal(back.frequencies_hz, red.frequencies_hz)
    np.testing.assert_array_equal(back.root_stress_modes, red.root_stress_modes)
    np.testing.assert_array_equal(np.asarray(back.basis), red.basis)
    assert back.interface_names == red.interface_names
    assert sorted(back.recovery_sets) == sorted(red.recovery_sets)
    q = np.linspace(-1, 1, red.n_modes) * 1e-6
    np.testing.assert_array_equal(back.root_stress(q), red.root_stress(q))
    np.testing.assert_array_equal(back.stress_modes([0, 5]), red.stress_modes([0, 5]))
    sub = red.select(count=20)
    back = ReducedCage.load(sub.save(tmp_path / "s.npz"))
    for name in (
        "root_stress_residual",
        "root_stress_centrifugal",
        "root_stress_centrifugal_residual",
        "recovery_residual",
        "recovery_centrifugal_residual",
        "crack_normal",
        "interface_areas",
        "guide_patch_angles",
        "guide_patch_areas",
    ):
        np.testing.assert_array_equal(getattr(back, name), getattr(sub, name))
    f = np.ones((len(sub.interface_names), 3))
    np.testing.assert_array_equal(
        back.root_stress(q[:20], f, omega=100.0), sub.root_stress(q[:20], f, omega=100.0)
    )


def test_basis_write_follows_the_umask_and_a_full_disk_names_the_basis_file(
    small, tmp_path, monkeypatch
):
    import errno
    import os

    from workbench.reduction.reduced import basis_path

    *_, red = small
    umask = os.umask(0o027)
    try:
        path = red.save(tmp_path / "r.npz")
    finally:
        os.umask(umask)
    assert basis_path(path).stat().st_mode & 0o777 == 0o640  # not mkstemp's 0600

    def full(fd):  # np.save streams into the file: ENOSPC comes without a file name
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError) as err:
        red.save(tmp_path / "full" / "r.npz")
    assert err.value.errno == errno.ENOSPC
    assert err.value.filename == str(basis_path(tmp_path / "full" / "r.npz"))
    assert list((tmp_path / "full").iterdir()) == []  # no temp file left


def test_corrupt_file_raises_and_cache_rebuilds(small, tmp_path):
    mesh, fe, opts, _ = small
    red, hit = reduce_cached(mesh, fe, opts, cache_dir=tmp_path)
    assert not hit
    red2, hit2 = reduce_cached(mesh, fe.material, opts, cache_dir=tmp_path)
    assert hit2 and red2.n_modes == red.n_modes
    path = tmp_path / f"{red.meta['key']}.npz"
    path.write_bytes(b"not a zip file")
    with pytest.raises(CacheError):
        ReducedCage.load(path)
    red3, hit3 = reduce_cached(mesh, fe, opts, cache_dir=tmp_path)
    assert not hit3
    np.testing.assert_allclose(red3.frequencies_hz, red.frequencies_hz, rtol=1e-9)
    # other options: another key
    _, hit4 = reduce_cached(mesh, fe, replace(opts, patch_axial_fraction=0.7), cache_dir=tmp_path)
    assert not hit4


def test_select_keeps_static_response_exact(small):
    """Selection moves the dropped modes into S_res: the free-body static root stress and
    crack-node displacement of any interface load and of the spin equal the full-FE solve."""
    from workbench.reduction.interfaces import find_interfaces
    from workbench.reduction.statics import FreeBodyStatics, patch_load_vector

    mesh, fe, opts, red = small
    patches = find_interfaces(mesh, opts)
    rng = np.random.default_rng(3)
    f = rng.uniform(-1.0, 1.0, (len(patches), 3))
    W = 1500.0
    fb = FreeBodyStatics(fe.K, fe.M, mesh.points)
    u = fb.solve(np.stack([patch_load_vector(patches, f, fe.n_dofs), fe.centrifugal_load(W)], 1))
    s_full = fe.element_stress(u[:, 0])[red.root_element_ids]
    s_cf = fe.element_stress(u[:, 1])[red.root_element_ids]
    d_full = u[:, 0].reshape(-1, 3)[red.recovery_nodes]
    d_cf = u[:, 1].reshape(-1, 3)[red.recovery_nodes]
    rel = lambda a, b: np.linalg.norm(a - b) / np.linalg.norm(b)  # noqa: E731
    for sub in (red, red.select(count=25), red.select(count=25).select(count=5)):
        assert sub.meta.get("n_modes_dropped", 0) == red.n_modes - sub.n_modes
        q = np.einsum("pdk,pd->k", sub.interface_modes, f) / sub.modal_stiffness
        q_cf = W**2 * sub.centrifugal_modal_force / sub.modal_stiffness
        assert rel(sub.root_stress(q, f), s_full) < 1e-9
        assert rel(sub.root_stress(q_cf, omega=W), s_cf) < 1e-9
        assert rel(sub.recover_displacement(q, interface_forces=f), d_full) < 1e-9
        assert rel(sub.recover_displacement(q_cf, omega=W), d_cf) < 1e-9
    # without the correction the 5-mode basis misses most of it
    sub = red.select(count=5)
    q = np.einsum("pdk,pd->k", sub.interface_modes, f) / sub.modal_stiffness
    assert rel(sub.root_stress(q), s_full) > 0.1
    # the residual accumulates: selecting in two steps equals one step
    np.testing.assert_allclose(
        red.select(count=25).select(count=5).root_stress_residual,
        sub.root_stress_residual,
        rtol=1e-12,
        atol=1e-12 * np.abs(sub.root_stress_residual).max(),
    )
    assert not np.any(red.root_stress_residual)


def test_root_stress_history_shapes(small):
    *_, red = small
    sub = red.select(count=10)
    rng = np.random.default_rng(4)
    t = 4
    q = rng.standard_normal((10, t)) * 1e-6
    f = rng.standard_normal((len(sub.interface_names), 3, t))
    w = np.linspace(0.0, 2000.0, t)
    hist = sub.root_stress(q, f, omega=w)
    assert hist.shape == sub.root_stress_modes.shape[:2] + (t,)
    for i in range(t):
        np.testing.assert_allclose(hist[..., i], sub.root_stress(q[:, i], f[..., i], w[i]))
    d = sub.recover_displacement(q, interface_forces=f, omega=w)
    np.testing.assert_allclose(
        d[..., 1], sub.recover_displacement(q[:, 1], interface_forces=f[..., 1], omega=w[1])
    )
    with pytest.raises(ConfigError, match="interface_forces"):
        sub.root_stress(q[:, 0], f[:-1, :, 0])
    with pytest.raises(ConfigError, match="omega"):
        sub.root_stress(q[:, 0], f[..., 0], omega=w)
    # the stacked operator: one product per step, on all root elements or a subset
    C = sub.root_stress_operator()
    z = np.concatenate([q[:, 2], f[..., 2].ravel(), [w[2] ** 2]])
    full = sub.root_stress(q[:, 2], f[..., 2], w[2])
    np.testing.assert_allclose((C @ z).reshape(-1, 6), full, rtol=1e-12)
    assert sub.root_front_mask.dtype == bool and sub.root_front_mask.any()
    mask = np.arange(len(sub.root_element_ids)) % 2 == 0  # any subset
    C_front = sub.root_stress_operator(mask, dtype=np.float32)
    assert C_front.dtype == np.float32 and C_front.shape == (6 * mask.sum(), C.shape[1])
    np.testing.assert_allclose(
        (C_front @ z).reshape(-1, 6), full[mask], rtol=1e-5, atol=1e-5 * np.abs(full).max()
    )
    with pytest.raises(ConfigError, match="residual"):
        sub.recover_displacement(q[:, 0], np.array([0, 1]), interface_forces=f[..., 0])


def test_crack_normal_and_guide_patches(small):
    mesh, _, _, red = small
    e2 = np.asarray(mesh.crack_fronts[0].e2).mean(axis=0)
    np.testing.assert_allclose(red.crack_normal, e2 / np.linalg.norm(e2), atol=1e-12)
    assert red.guide_patch_index.tolist() == [12, 13, 14, 15]
    # sector k spans 2 pi k / 4 +- pi / 4; its reference node (area-weighted centroid) lies at
    # the sector centre, except in sector 0, whose notch nodes are left out of the patch
    d = np.angle(np.exp(1j * (red.guide_patch_angles - np.pi / 2 * np.arange(4))))
    np.testing.assert_allclose(d[1:], 0.0, atol=1e-9)
    assert 1e-3 < abs(d[0]) < np.pi / 4
    # the four sectors tile the bore of the two side beams (axially outside the pockets):
    # their areas sum to at most 2 pi r_in (width - pocket length)
    areas = red.guide_patch_areas
    assert np.all(areas > 0)
    assert areas.sum() <= 2 * np.pi * 39.2e-3 * (13.26e-3 - 8.56e-3) * (1 + 1e-9)
    assert areas.sum() > 0.9 * 2 * np.pi * 39.2e-3 * (13.26e-3 - 8.56e-3)
    np.testing.assert_array_equal(areas, red.interface_areas[red.guide_patch_index])


def test_modes_cutoff_option_changes_the_model(caplog):
    mesh = synthetic_cage(n_pockets=6)
    fe = FEModel(mesh, brass_paper())
    opts = ReductionOptions(n_modes=8, n_guide_patches=4, modes_cutoff_hz=None)
    full = reduce_cage(mesh, fe, opts)
    cut_hz = float(full.frequencies_hz[19]) * 1.0001
    cut = reduce_cage(mesh, fe, replace(opts, modes_cutoff_hz=cut_hz))
    assert cut.n_modes == 20 and cut.meta["n_modes_full"] == full.n_modes
    with caplog.at_level("WARNING", logger="workbench.reduction.reduced"):
        assert cut.select(max_hz=2 * cut_hz).n_modes == 20
    assert "own cutoff" in caplog.text
    assert np.abs(cut.root_stress_residual).max() > 0
    plain = reduce_cage(mesh, fe, replace(opts, residual_vectors=False))
    assert plain.n_modes == full.n_modes - 7
    assert not np.allclose(plain.root_stress_centrifugal, full.root_stress_centrifugal, rtol=1e-3)


def test_select(small):
    *_, red = small
    cut = float(red.frequencies_hz[10])
    sub = red.select(max_hz=cut)
    assert sub.n_modes == 11
    assert sub.interface_modes.shape[-1] == 11 and sub.modal_cross.shape == (3, 3, 11, 11)
    np.testing.assert_array_equal(sub.root_stress_modes, red.root_stress_modes[..., :11])
    assert red.select(count=5).n_modes == 5
    with pytest.raises(ConfigError):
        red.select(count=red.n_modes + 1)


def test_recover_displacement_nodes(small):
    *_, red = small
    q = np.ones(red.n_modes) * 1e-6
    nodes = red.nodes_of("crack_0_root")
    full = red.recover_displacement(q)
    np.testing.assert_allclose(
        red.recover_displacement(q, nodes), full[red.recovery_sets["crack_0_root"]]
    )
    other = np.array([0, 1, 2])  # not recovery nodes: from the basis
    np.testing.assert_allclose(
        red.recover_displacement(q, other), (red.basis @ q).reshape(-1, 3)[other], rtol=1e-12
    )
    with pytest.raises(ConfigError):
        red.root_stress(np.ones(red.n_modes + 1))


# ------------------------------------------------------------------ bad input
def test_missing_group_is_reported():
    mesh = synthetic_cage(n_pockets=4)
    del mesh.facet_sets["guide"]
    fe = FEModel(mesh, brass_paper())
    with pytest.raises(MeshError, match="guide"):
        reduce_cage(mesh, fe, ReductionOptions(n_modes=2))


def test_empty_patch_is_reported():
    mesh = synthetic_cage(n_pockets=4, n_radial=1)
    fe = FEModel(mesh, brass_paper())
    # a one-cell-high wall has no node inside a narrow central band
    with pytest.raises(MeshError, match="empty"):
        reduce_cage(mesh, fe, ReductionOptions(n_modes=2, patch_radial_fraction=0.1))


def test_too_many_modes():
    mesh = synthetic_cage(
        n_pockets=0, n_ring_theta=12, n_pocket_z=1, n_side=1, n_radial=1, notch=False
    )
    fe = FEModel(mesh, brass_paper())
    with pytest.raises(ConfigError, match="n_modes"):
        reduce_cage(mesh, fe, ReductionOptions(n_modes=2000, n_guide_patches=4))


def test_singular_factorisation_is_reported():
    # a plain ring held by one guide patch (3 translations) can still rotate: singular
    mesh = synthetic_cage(n_pockets=0, n_ring_theta=24, notch=False)
    fe = FEModel(mesh, brass_paper())
    with pytest.raises(SolverError, match="singular"):
        reduce_cage(mesh, fe, ReductionOptions(n_modes=2, n_guide_patches=1))


@pytest.mark.parametrize(
    "field,value",
    [
        ("interface", "rbe9"),
        ("dofs", "all"),
        ("n_guide_patches", -1),
        ("n_modes", 1.5),
        ("cutoff_hz", -3.0),
        ("modes_cutoff_hz", 0.0),
        ("modes_cutoff_hz", float("nan")),
        ("residual_vectors", 1),
        ("patch_axial_fraction", 0.0),
        ("root_radius_mm", -1.0),
    ],
)
def test_options_validation(field, value):
    with pytest.raises(ConfigError, match=field):
        replace(ReductionOptions(), **{field: value}).validate()


def test_cli_bad_option_exit_code(capsys):
    from workbench.commands.main import main

    assert main(["reduce", "--modes", "-3", "--size", "3"]) == 2
    assert "reduction.n_modes" in capsys.readouterr().err


def test_cli_options_map_to_reduction_options():
    import argparse

    from workbench.commands.reduce import register
    from workbench.config.model import n1013

    ap = argparse.ArgumentParser()
    register(ap.add_subparsers())
    cfg = n1013()
    opts = reduction_options(ap, cfg, ["reduce", "--cutoff-hz", "50000", "--modes", "12"])
    assert (opts.modes_cutoff_hz, opts.n_modes, opts.cutoff_hz) == (50000.0, 12, None)
    opts = reduction_options(ap, cfg, ["reduce", "--all-modes", "--no-residual-vectors"])
    assert opts.modes_cutoff_hz is None and opts.residual_vectors is False
    opts = reduction_options(ap, cfg, ["reduce", "--fixed-interface-cutoff-hz", "9e4"])
    assert opts.cutoff_hz == 9e4 and opts.modes_cutoff_hz == cfg.reduction.modes_cutoff_hz
    with pytest.raises(ConfigError, match="modes_cutoff_hz"):
        reduction_options(ap, cfg, ["reduce", "--cutoff-hz", "-1"])


def reduction_options(parser, cfg, argv):
    from workbench.commands.reduce import reduction_options_from_args

    return reduction_options_from_args(cfg, parser.parse_args(argv))


@pytest.mark.slow
def test_cli_json(tmp_path, monkeypatch, capsys):
    import json

    from workbench.commands.main import main

    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path))
    base = ["reduce", "--size", "2.5", "--front-size", "0.5", "--modes", "10", "--json"]
    assert main(base + ["--all-modes"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) >= {"coordinates", "frequencies_hz", "seconds", "cache_hit"}
    # interface translations + fixed-interface modes + 7 residual vectors - 6 rigid modes
    assert out["coordinates"] == 3 * (50 + 24) + 10 + 7 - 6 and not out["cache_hit"]
    assert out["modes_dropped"] == 0 and out["residual_vectors"] == 7
    cut = out["frequencies_hz"][39] * 1.000001
    assert main(base + ["--cutoff-hz", str(cut)]) == 0
    sel = json.loads(capsys.readouterr().out)
    assert sel["coordinates"] == 40 and sel["modes_dropped"] == out["coordinates"] - 40
    assert sel["frequencies_hz"] == out["frequencies_hz"][:40]
    assert sel["max_root_stress_residual_mpa_per_n"] > 0 and sel["residual_mb"] > 0
    assert abs(np.linalg.norm(sel["crack_normal"]) - 1) < 1e-6
    assert len(sel["guide_patch_angles_deg"]) == 24
    assert main(base + ["--cutoff-hz", str(cut)]) == 0
    assert json.loads(capsys.readouterr().out)["cache_hit"]


def test_block_lanczos_equals_arpack():
    import importlib

    cbm = importlib.import_module("workbench.reduction.craig_bampton")
    from workbench.reduction.interfaces import build_constraints, find_interfaces

    mesh = synthetic_cage(n_pockets=6, n_radial=2, n_pocket_z=6)
    fe = FEModel(mesh, brass_paper())
    cons = build_constraints(
        mesh.points, find_interfaces(mesh, ReductionOptions()), "rbe3", "translations"
    )
    A, _ = cbm.saddle_interior(fe.K, cons, float(np.abs(fe.K.diagonal()).mean()))
    F = cbm.factorize(A)
    N = cons.n_dof
    n_free = N + cons.n_ref_dof - len(cons.boundary) - cons.G.shape[0]
    lam_b, phi_b = cbm.fixed_interface_modes(
        A, F, fe.M, 10, None, n_free, N, K=fe.K, method="block"
    )
    lam_a, _ = cbm.fixed_interface_modes(A, F, fe.M, 10, None, n_free, N, K=fe.K, method="arpack")
    np.testing.assert_allclose(lam_b, lam_a, rtol=1e-9)
    np.testing.assert_allclose(phi_b.T @ (fe.M @ phi_b), np.eye(10), atol=1e-10)


@pytest.mark.slow
def test_static_influence_on_the_1p5mm_mesh():
    # issue 11: 30 modes keep about half of the cracked wall's static root influence; the
    # corrected form keeps all of it, for the walls and for the guide patch next to the crack
    from workbench.verify.cases_reduction import static_influence

    out = static_influence(1.5, 0.05, counts=(30,), cutoffs_hz=(200e3,))
    for name, row in out["loads"].items():
        assert row["max_in_front_elements"], name
        for basis in ("30 modes", "200 kHz"):
            assert row[basis]["error_corrected"] < 1e-8, (name, basis)
    for kind, frac in out["max_in_front_elements"].items():
        hit, total = map(int, frac.split("/"))
        assert hit == total, kind
    wall = out["loads"]["pocket_0_wall_minus tangential"]
    assert wall["30 modes"]["von_mises_ratio"] < 0.8
    guide = [v for k, v in out["loads"].items() if k.startswith("guide")][0]
    # the bore patch next to the crack loads the root more per newton than the walls
    assert guide["max_von_mises_mpa_per_n"] > 2 * wall["max_von_mises_mpa_per_n"]
