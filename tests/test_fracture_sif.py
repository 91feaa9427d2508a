"""Stress intensity by displacement extrapolation: handbook specimens (cases in workbench/verify/cases_fracture.py)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench.errors import ConfigError
from workbench.fracture.sif import jump_coefficients, kolosov_kappa, stress_intensity
from workbench.verify.core import assert_case


def test_jump_coefficient_is_plane_strain_irwin():
    # K_I = E / (8 (1 - nu^2)) sqrt(2 pi / r) Delta u for the jump (plane strain)
    E, nu = 200e9, 0.3
    c = jump_coefficients(E, nu, "strain")
    assert c[1] == pytest.approx(E / (8 * (1 - nu**2)), rel=1e-12)
    assert c[2] == pytest.approx(E / (2 * (1 + nu)) / 4, rel=1e-12)
    assert jump_coefficients(E, nu, "stress")[1] == pytest.approx(E / 8, rel=1e-12)
    # the one-face formula applied to the jump doubles K
    assert jump_coefficients(E, nu, jump_factor=1.0)[1] == pytest.approx(2 * c[1])
    assert kolosov_kappa(0.25, "strain") == pytest.approx(2.0)


def test_bad_options_are_named():
    with pytest.raises(ConfigError, match="jump_factor"):
        jump_coefficients(1e9, 0.3, jump_factor=0.0)
    with pytest.raises(ConfigError, match="plane"):
        kolosov_kappa(0.3, "axisymmetric")


def test_sent_matches_tada():
    assert_case("fracture.sent")


def test_pure_mode_one_has_no_sliding_or_tearing():
    assert_case("fracture.pure_mode_I")


def test_face_displacement_factor_makes_the_case_fail():
    """The suite can fail: the one-face factor applied to the jump doubles K."""
    with pytest.raises(AssertionError, match="fracture.sent"):
        assert_case("fracture.sent", a_over_w=(0.3,), jump_factor=1.0)


def test_inclined_crack_mixed_mode_with_signs():
    assert_case("fracture.inclined")


def test_mirrored_crack_flips_k_two():
    assert_case("fracture.inclined_mirror")


def test_shallow_edge_crack():
    assert_case("fracture.edge_shallow")


def test_compliance_agrees_with_extrapolation():
    assert_case("fracture.compliance_vs_extrapolation")


@pytest.mark.slow
def test_penny_uniform_k():
    assert_case("fracture.penny")


@pytest.mark.slow
def test_mesh_halving():
    assert_case("fracture.mesh_halving")


def _known_field(K):
    """A coarse SENT mesh with the plane-strain near-tip jump of (K_I, K_II, K_III) imposed on its faces."""
    from workbench.mesh.specimen_meshes import MeshSizes, sent_mesh

    mesh = sent_mesh(20.0, 40.0, 1.0, 6.0, MeshSizes(tip=0.3, far=1.0, radius=1.5))
    E, nu = 210e9, 0.3
    mu = E / (2 * (1 + nu))
    kappa = 3 - 4 * nu
    cf = mesh.crack_fronts[0]
    u = np.zeros((mesh.n_nodes, 3))
    for sign, name in ((0.5, "crack_0_face_plus"), (-0.5, "crack_0_face_minus")):
        n = mesh.nodes(name)
        r = np.maximum(cf.points[0, 0] - mesh.points[n, 0], 0.0)
        g = np.sqrt(r / (2 * math.pi))
        u[n, 1] += sign * (kappa + 1) / mu * K[0] * g
        u[n, 0] += sign * (kappa + 1) / mu * K[1] * g
        u[n, 2] += sign * 4 / mu * K[2] * g
    return mesh, u.ravel(), E, nu


def test_known_opening_field_is_recovered_exactly():
    """Impose the plane-strain near-tip jump on a specimen mesh: K is recovered for every mode."""
    K = np.array([2.0e6, 1.0e6, 0.5e6])  # K_I, K_II, K_III (Pa sqrt m)
    mesh, u, E, nu = _known_field(K)
    res = stress_intensity(mesh, u, 0, E=E, nu=nu, window=(0.5e-3, 2.0e-3), fit="linear")
    # linear interpolation of sqrt(r) between face nodes: within 2 % on this coarse mesh
    np.testing.assert_allclose(res.at(0.5), K, rtol=0.02)
    # the plus/minus faces are named consistently with e2: swapping them flips every K
    mesh.facet_sets["crack_0_face_plus"], mesh.facet_sets["crack_0_face_minus"] = (
        mesh.facet_sets["crack_0_face_minus"],
        mesh.facet_sets["crack_0_face_plus"],
    )
    flipped = stress_intensity(mesh, u, 0, E=E, nu=nu, window=(0.5e-3, 2.0e-3), fit="linear")
    np.testing.assert_allclose(flipped.at(0.5), -res.at(0.5), rtol=1e-9)


def test_result_round_trip_plot_and_registry(tmp_path):
    from workbench.fracture.sif import SIFResult, sif_method

    K = np.array([1.0e6, 0.0, 0.0])
    mesh, u, E, nu = _known_field(K)
    res = sif_method("displacement_extrapolation")(mesh, u, 0, E=E, nu=nu, window=(0.5e-3, 2.0e-3))
    path = tmp_path / "k.npz"
    res.save(path)
    back = SIFResult.load(path)
    np.testing.assert_array_equal(back.K_I, res.K_I)
    assert back.as_dict()["mid"] == res.as_dict()["mid"]
    assert res.as_dict()["units"] == "MPa*sqrt(m)"
    assert res.plot_front().get_xlabel().startswith("position")
    with pytest.raises(ConfigError, match="sif"):
        sif_method("j_integral")
    with pytest.raises(ConfigError, match="window"):
        stress_intensity(mesh, u, 0, E=E, nu=nu, window=(2e-3, 1e-3))
    with pytest.raises(ConfigError, match="front_index"):
        stress_intensity(mesh, u, 3, E=E, nu=nu)


@pytest.mark.slow
def test_surface_crack_newman_raju():
    assert_case("fracture.surface_newman_raju")


def test_closure_on_one_mesh_agrees_with_extrapolation():
    assert_case("fracture.closure_vs_extrapolation")


def test_graded_front_mesh_is_flagged():
    """A front refined without a constant-size tube (like the cage mesh) gets a warning in meta."""
    from workbench.fracture import specimen_solutions as S
    from workbench.mesh.specimen_meshes import MeshSizes, sent_mesh

    out = {}
    for radius in (1.5, 0.15):  # tube of 5 elements vs one element growing to 1 mm at 5h
        m = sent_mesh(20.0, 40.0, 1.0, 6.0, MeshSizes(tip=0.3, far=1.0, radius=radius))
        f = S.traction_loads(m, {"y_max": np.array([0, 1e8, 0]), "y_min": np.array([0, -1e8, 0])})
        u = S.solve_linear_static(
            m, S.SPECIMEN_E, S.SPECIMEN_NU, f, S._through_crack_fixed("plane_strain")
        )
        out[radius] = stress_intensity(m, u, 0, E=S.SPECIMEN_E, nu=S.SPECIMEN_NU, window=10).meta
    assert "warning" not in out[1.5]
    assert "warning" in out[0.15] and out[0.15]["r_over_h_at_window_end"] < 4.0


def test_front_ligament_is_the_distance_ahead_to_the_surface():
    """SENT a/W = 0.5, W = 20 mm: the ligament ahead of every interior station is W - a = 10 mm."""
    from workbench.fracture.sif import front_ligament
    from workbench.verify.cases_fracture import _sent

    r = _sent(0.5, 1 / 40)
    lig = front_ligament(r.mesh, 0)
    W = r.params.get("width_mm", 20.0) * 1e-3
    assert np.all(np.isfinite(lig))
    np.testing.assert_allclose(lig[1:-1], W - 0.5 * W, rtol=1e-6)
    # a reach shorter than the ligament finds no surface
    assert np.all(np.isinf(front_ligament(r.mesh, 0, reach=0.5 * (W - 0.5 * W))[1:-1]))


def test_ligament_fraction_bounds_the_window_and_changes_K():
    """On the SENT a/W = 0.5 (h = a/40 = 0.25 mm, ligament 10 mm) the window [h, 20 h] ends at
    half the ligament, so the default bound leaves it as it is; a quarter of the ligament ends
    it at 10 h: another window, another K."""
    from workbench.fracture.specimen_solutions import SPECIMEN_E, SPECIMEN_NU
    from workbench.verify.cases_fracture import _sent

    r = _sent(0.5, 1 / 40)
    kw = dict(E=SPECIMEN_E, nu=SPECIMEN_NU, window=20)
    full = stress_intensity(r.mesh, r.u, 0, ligament_fraction=None, **kw)
    half = stress_intensity(r.mesh, r.u, 0, ligament_fraction=0.5, **kw)
    quarter = stress_intensity(r.mesh, r.u, 0, ligament_fraction=0.25, **kw)
    mid = len(full.s) // 2
    assert quarter.window[mid, 1] < 0.6 * full.window[mid, 1]
    assert half.window[mid, 1] == pytest.approx(full.window[mid, 1], rel=0.05)
    assert abs(quarter.K_I[mid] / full.K_I[mid] - 1) > 1e-4
    # the default starts the window at one element on a sharp front, at two with exclude_first
    excl = stress_intensity(r.mesh, r.u, 0, exclude_first=True, **kw)
    assert excl.window[mid, 0] == pytest.approx(2 * full.window[mid, 0], rel=0.05)
    with pytest.raises(ConfigError, match="ligament_fraction"):
        stress_intensity(r.mesh, r.u, 0, ligament_fraction=-1.0, **kw)
