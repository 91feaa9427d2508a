"""Interaction (M-) integral: auxiliary fields, imposed Williams fields, handbook specimens.

The specimen cases live in workbench/verify/cases_fracture.py (``fracture.interaction_*``).
"""

from __future__ import annotations

import numpy as np
import pytest
from interaction_oracle import auxiliary_fields, m_integrand, station_sum

from workbench.errors import ConfigError
from workbench.fracture.interaction import (
    _tet_rule,
    interaction_integral,
    q_along,
    q_radial,
)
from workbench.verify.core import assert_case

E, NU = 210e9, 0.3


def test_auxiliary_stress_is_williams():
    """sigma^a = C : sym(grad u^a) reproduces Williams' stresses (Anderson 2017, Table 2.1)."""
    th = np.linspace(-3.1, 3.1, 13)
    r = np.full_like(th, 2e-4)
    _, s = auxiliary_fields(r * np.cos(th), r * np.sin(th), E, NU)
    c = 1 / np.sqrt(2 * np.pi * r)
    ch, sh, c3, s3 = np.cos(th / 2), np.sin(th / 2), np.cos(1.5 * th), np.sin(1.5 * th)
    np.testing.assert_allclose(s[:, 0, 0, 0], c * ch * (1 - sh * s3), atol=1e-9 * c.max())
    np.testing.assert_allclose(s[:, 0, 1, 1], c * ch * (1 + sh * s3), atol=1e-9 * c.max())
    np.testing.assert_allclose(s[:, 1, 0, 0], -c * sh * (2 + ch * c3), atol=1e-9 * c.max())
    np.testing.assert_allclose(s[:, 1, 0, 1], c * ch * (1 - sh * s3), atol=1e-9 * c.max())
    np.testing.assert_allclose(s[:, 2, 1, 2], c * ch, atol=1e-9 * c.max())
    np.testing.assert_allclose(s[:, 0, 2, 2], NU * (s[:, 0, 0, 0] + s[:, 0, 1, 1]), rtol=1e-12)


def test_fast_integrand_equals_tensor_form():
    """m_integrand (closed form) = sigma u^a_,1 . grad q + sigma^a : u_,1 (x) grad q - sigma^a : eps q_,1."""
    rng = np.random.default_rng(1)
    x1, x2 = rng.uniform(-1e-3, 1e-3, (2, 50))
    gu = rng.normal(size=(50, 3, 3)) * 1e-3
    eps = 0.5 * (gu + np.swapaxes(gu, 1, 2))
    lam, mu = E * NU / ((1 + NU) * (1 - 2 * NU)), E / (2 * (1 + NU))
    sig = 2 * mu * eps + lam * np.trace(eps, axis1=1, axis2=2)[:, None, None] * np.eye(3)
    gq = rng.normal(size=(50, 3))
    ga, sa = auxiliary_fields(x1, x2, E, NU)
    ref = np.einsum("mij,mni,mj->mn", sig, ga[..., 0], gq)
    ref += np.einsum("mnij,mi,mj->mn", sa, gu[:, :, 0], gq)
    ref -= np.einsum("mnik,mik->mn", sa, eps) * gq[:, 0, None]
    a = np.einsum("mij,mj->mi", sig, gq)
    C = 0.5 * (gu[:, :, 0, None] * gq[:, None, :])
    C = C + np.swapaxes(C, 1, 2) - eps * gq[:, 0, None, None]
    np.testing.assert_allclose(m_integrand(x1, x2, a, C, mu, NU), ref, rtol=1e-9, atol=1e-9)


def test_q_functions_are_smooth_weights():
    q, dq = q_radial(np.array([0.0, 1.0, 2.0, 3.0, 4.0]), 1.0, 3.0)
    np.testing.assert_allclose(q, [1, 1, 0.5, 0, 0], atol=1e-15)
    assert dq[1] == 0 and dq[3] == pytest.approx(0, abs=1e-15) and dq[2] < 0
    q, dq = q_along(np.array([-2.0, -1.0, 0.0, 0.5, 1.0]), 2.0, 1.0)
    np.testing.assert_allclose(q, [0, 0.5, 1, 0.5, 0], atol=1e-15)
    q, _ = q_along(np.array([-5.0, 0.5]), None, 1.0)  # plateau at a free end
    np.testing.assert_allclose(q, [1, 0.5])


def _imposed(K):
    """A coarse SENT mesh carrying the exact plane-strain Williams displacement of (K_I, K_II, K_III)."""
    from workbench.mesh.specimen_meshes import MeshSizes, sent_mesh

    mesh = sent_mesh(20.0, 40.0, 3.0, 6.0, MeshSizes(tip=0.2, far=1.5, radius=1.5))
    cf = mesh.crack_fronts[0]
    mu, kappa = E / (2 * (1 + NU)), 3 - 4 * NU
    x = mesh.points - cf.points[0] * np.array([1, 1, 0])
    r, t = np.hypot(x[:, 0], x[:, 1]), np.arctan2(x[:, 1], x[:, 0])
    t[mesh.nodes("crack_0_face_minus")] = -np.pi
    t[mesh.nodes("crack_0_face_plus")] = np.pi
    g = np.sqrt(r / (2 * np.pi)) / (2 * mu)
    u = np.zeros((mesh.n_nodes, 3))
    u[:, 0] = g * (
        K[0] * np.cos(t / 2) * (kappa - np.cos(t)) + K[1] * np.sin(t / 2) * (kappa + 2 + np.cos(t))
    )
    u[:, 1] = g * (
        K[0] * np.sin(t / 2) * (kappa - np.cos(t)) - K[1] * np.cos(t / 2) * (kappa - 2 + np.cos(t))
    )
    u[:, 2] = 4 * g * K[2] * np.sin(t / 2)
    return mesh, u.ravel()


def test_imposed_williams_field_is_recovered():
    """Each mode of an exactly imposed near-tip field comes back at the interior stations.

    The end stations lie on the free faces z = +-B/2, where the imposed 2D field
    is not traction free (no r^-1/2 front there either): they are not checked.
    """
    K = np.array([2.0e6, 1.0e6, 0.5e6])
    mesh, u = _imposed(K)
    res = interaction_integral(mesh, u, 0, E=E, nu=NU)
    interior = slice(3, -3)
    # measured on this coarse mesh (tip 0.2 mm): K_I, K_II within 1.5 %, K_III within 2.9 %
    for name, k, tol in zip(("K_I", "K_II", "K_III"), K, (0.015, 0.015, 0.035), strict=True):
        np.testing.assert_allclose(getattr(res, name)[interior], k, rtol=tol, err_msg=name)
    assert res.meta["method"] == "interaction_integral"
    assert res.as_dict()["method"] == "interaction_integral"


def test_bad_options_are_named():
    mesh, u = _imposed(np.array([1e6, 0, 0]))
    with pytest.raises(ConfigError, match="tube"):
        interaction_integral(mesh, u, 0, E=E, nu=NU, tube=(3.0, 2.0))
    with pytest.raises(ConfigError, match="quadrature"):
        interaction_integral(mesh, u, 0, E=E, nu=NU, quadrature=7)
    with pytest.raises(ConfigError, match="E/nu"):
        interaction_integral(mesh, u, 0)
    with pytest.raises(ConfigError, match="front_index"):
        interaction_integral(mesh, u, 2, E=E, nu=NU)


def test_interaction_sent_matches_tada():
    assert_case("fracture.interaction_sent")


def test_interaction_sent_wrong_plane_fails():
    """The case can fail: plane stress on the plane-strain SENT changes E* by 1/(1 - nu^2)."""
    with pytest.raises(AssertionError, match="interaction_sent"):
        assert_case("fracture.interaction_sent", a_over_w=(0.3,), plane="stress")


def test_interaction_inclined_ratio():
    assert_case("fracture.interaction_inclined")


def test_interaction_domain_independence():
    assert_case("fracture.interaction_domain")


def test_interaction_agrees_with_extrapolation():
    assert_case("fracture.interaction_vs_extrapolation")


@pytest.mark.slow
def test_interaction_sent_deep():
    assert_case("fracture.interaction_sent_deep")


@pytest.mark.slow
def test_interaction_penny():
    assert_case("fracture.interaction_penny")


@pytest.mark.slow
def test_interaction_surface():
    assert_case("fracture.interaction_surface")


def test_interaction_is_registered():
    from workbench.fracture.sif import sif_method

    assert sif_method("interaction_integral") is interaction_integral


def test_compiled_kernel_equals_the_numpy_oracle():
    """The compiled station kernel (the package's one integrand) equals the numpy statement of
    the same sum (tests/interaction_oracle.py) on random element data around a station: near
    and far rules, both q bells and a plateau, plane strain and plane stress."""
    from workbench.fe.assembly import lame_parameters
    from workbench.fracture.interaction_kernel import station_integral
    from workbench.fracture.sif import kolosov_kappa

    rng = np.random.default_rng(7)
    m = 60
    X = rng.uniform(-1e-3, 1e-3, (m, 4, 3))
    gu = rng.normal(size=(m, 3, 3)) * 1e-3
    eps = 0.5 * (gu + np.swapaxes(gu, 1, 2))
    lam, mu = lame_parameters(E, NU)
    sig = 2 * mu * eps + lam * np.trace(eps, axis1=1, axis2=2)[:, None, None] * np.eye(3)
    du1 = np.ascontiguousarray(gu[:, :, 0])
    V = rng.uniform(1e-12, 2e-12, m)
    near = rng.uniform(size=m) < 0.3
    far, close = _tet_rule(2), _tet_rule(3)
    for qpar in ([2e-4, 8e-4, 5e-4, 6e-4], [1e-4, 6e-4, -1.0, 4e-4]):
        for plane in ("strain", "stress"):
            nu33 = NU if plane == "strain" else 0.0
            kappa = kolosov_kappa(NU, plane)
            q = np.array(qpar)
            got = station_integral(X, sig, eps, du1, V, near, *far, *close, q, mu, NU, kappa, nu33)
            ref = station_sum(X, sig, eps, du1, V, near, far, close, qpar, mu, NU, plane)
            np.testing.assert_allclose(got, ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
            assert np.abs(ref).max() > 0
