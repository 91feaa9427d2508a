"""A numpy form of the interaction integral's station sum: the oracle of the tests.

The package has one implementation of the M-integral's integrand and of the Williams
auxiliary fields, the compiled kernel ``workbench.fracture.interaction_kernel``. This module
writes the same quantities a second way, in numpy and in tensor form where it can, so that
the tests can check the kernel against an independent statement of the formulas (Moran &
Shih 1987; Williams fields of Anderson 2017, Tables 2.1-2.3). It is not imported by the
package.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.fracture.interaction import q_along, q_radial


def williams_displacement_gradient(
    x1: np.ndarray, x2: np.ndarray, mu: float, kappa: float
) -> np.ndarray:
    """Gradient d u^a_i / d x_j (..., 3 modes, 3, 3) of the unit-K near-tip fields.

    Modes I, II, III with K = 1 Pa sqrt m, local frame (x1 ahead, x2 normal,
    x3 along the front); u = sqrt(r) f(theta) with (Anderson 2017, Table 2.3)

        I:   f_1 = c cos(t/2) (kappa - cos t),       f_2 = c sin(t/2) (kappa - cos t)
        II:  f_1 = c sin(t/2) (kappa + 2 + cos t),   f_2 = -c cos(t/2) (kappa - 2 + cos t)
        III: f_3 = (2/mu) / sqrt(2 pi) sin(t/2),     c = 1 / (2 mu sqrt(2 pi)),

    and du/dx1 = r^-1/2 (cos t f/2 - sin t f'), du/dx2 = r^-1/2 (sin t f/2 + cos t f').
    theta = atan2(x2, x1) in (-pi, pi]: the faces are theta = +-pi.
    """
    r = np.hypot(x1, x2)
    t = np.arctan2(x2, x1)
    c = 1.0 / (2.0 * mu * math.sqrt(2.0 * math.pi))
    ch, sh, ct, st = np.cos(t / 2), np.sin(t / 2), np.cos(t), np.sin(t)
    f = np.zeros(x1.shape + (3, 3))  # mode, component
    fp = np.zeros_like(f)
    f[..., 0, 0] = c * ch * (kappa - ct)
    f[..., 0, 1] = c * sh * (kappa - ct)
    fp[..., 0, 0] = c * (-0.5 * sh * (kappa - ct) + ch * st)
    fp[..., 0, 1] = c * (0.5 * ch * (kappa - ct) + sh * st)
    f[..., 1, 0] = c * sh * (kappa + 2 + ct)
    f[..., 1, 1] = -c * ch * (kappa - 2 + ct)
    fp[..., 1, 0] = c * (0.5 * ch * (kappa + 2 + ct) - sh * st)
    fp[..., 1, 1] = c * (0.5 * sh * (kappa - 2 + ct) + ch * st)
    c3 = 2.0 / (mu * math.sqrt(2.0 * math.pi))
    f[..., 2, 2] = c3 * sh
    fp[..., 2, 2] = 0.5 * c3 * ch
    rs = 1.0 / np.sqrt(np.maximum(r, 1e-300))
    g = np.zeros(x1.shape + (3, 3, 3))
    g[..., 0] = rs[..., None, None] * (ct[..., None, None] * f / 2 - st[..., None, None] * fp)
    g[..., 1] = rs[..., None, None] * (st[..., None, None] * f / 2 + ct[..., None, None] * fp)
    return g


def auxiliary_fields(
    x1: np.ndarray, x2: np.ndarray, E: float, nu: float, plane: str = "strain"
) -> tuple[np.ndarray, np.ndarray]:
    """(du^a/dx (..., 3, 3, 3), sigma^a (..., 3, 3, 3)) of unit K_I, K_II, K_III.

    Plane strain: sigma^a = lambda tr(eps^a) I + 2 mu eps^a with eps^a the
    symmetric gradient (eps^a_33 = 0, so sigma^a_33 = nu (sigma^a_11 + sigma^a_22)).
    Plane stress: kappa = (3 - nu)/(1 + nu) and the in-plane stress of the 2D
    law, sigma^a_33 = 0. Either way sigma^a is the Williams stress field.
    """
    from workbench.fe.assembly import lame_parameters
    from workbench.fracture.sif import kolosov_kappa

    lam, mu = lame_parameters(E, nu)
    kappa = kolosov_kappa(nu, plane)
    g = williams_displacement_gradient(x1, x2, mu, kappa)
    eps = 0.5 * (g + np.swapaxes(g, -1, -2))
    if plane == "stress":
        lam = 2.0 * lam * mu / (lam + 2.0 * mu)  # lambda* of plane stress
    tr = eps[..., 0, 0] + eps[..., 1, 1] + eps[..., 2, 2]
    sig = 2.0 * mu * eps + lam * tr[..., None, None] * np.eye(3)
    if plane == "stress":
        sig[..., 2, 2] = 0.0
    return g, sig


def m_integrand(
    x1: np.ndarray,
    x2: np.ndarray,
    a: np.ndarray,
    C: np.ndarray,
    mu: float,
    nu: float,
    plane: str = "strain",
) -> np.ndarray:
    """Interaction-integral density P_1j q_,j (..., 3 modes) for unit K_I, K_II, K_III.

    P_1j q_,j = u^a_{i,1} a_i + sigma^a_ij C_ij with a = sigma grad q and
    C = sym(u_{.,1} (x) grad q) - eps q_,1 (actual fields, local frame). The
    auxiliary stresses are Williams' (Anderson 2017, Table 2.1; sigma^a_33 =
    nu (sigma^a_11 + sigma^a_22) in plane strain, 0 in plane stress) and
    u^a_{i,1} = r^-1/2 (cos t f_i / 2 - sin t f_i') as in
    ``williams_displacement_gradient``; the two agree (tests).
    """
    from workbench.fracture.sif import kolosov_kappa

    kappa = kolosov_kappa(nu, plane)
    r = np.maximum(np.hypot(x1, x2), 1e-300)
    t = np.arctan2(x2, x1)
    ch, sh, ct, st = np.cos(t / 2), np.sin(t / 2), np.cos(t), np.sin(t)
    c3, s3 = np.cos(1.5 * t), np.sin(1.5 * t)
    pref = 1.0 / np.sqrt(2.0 * math.pi * r)
    rs = 1.0 / np.sqrt(r)
    c = 1.0 / (2.0 * mu * math.sqrt(2.0 * math.pi))
    nu33 = nu if plane == "strain" else 0.0
    out = np.empty(x1.shape + (3,))
    C11, C22, C33 = C[..., 0, 0], C[..., 1, 1], C[..., 2, 2]
    C12, C13, C23 = C[..., 0, 1], C[..., 0, 2], C[..., 1, 2]
    # mode I
    s11 = pref * ch * (1 - sh * s3)
    s22 = pref * ch * (1 + sh * s3)
    s12 = pref * ch * sh * c3
    f1, f2 = c * ch * (kappa - ct), c * sh * (kappa - ct)
    g1 = c * (-0.5 * sh * (kappa - ct) + ch * st)
    g2 = c * (0.5 * ch * (kappa - ct) + sh * st)
    du1 = rs * (ct * f1 / 2 - st * g1)
    du2 = rs * (ct * f2 / 2 - st * g2)
    out[..., 0] = (
        du1 * a[..., 0]
        + du2 * a[..., 1]
        + s11 * C11
        + s22 * C22
        + nu33 * (s11 + s22) * C33
        + 2 * s12 * C12
    )
    # mode II
    s11 = -pref * sh * (2 + ch * c3)
    s22 = pref * sh * ch * c3
    s12 = pref * ch * (1 - sh * s3)
    f1, f2 = c * sh * (kappa + 2 + ct), -c * ch * (kappa - 2 + ct)
    g1 = c * (0.5 * ch * (kappa + 2 + ct) - sh * st)
    g2 = c * (0.5 * sh * (kappa - 2 + ct) + ch * st)
    du1 = rs * (ct * f1 / 2 - st * g1)
    du2 = rs * (ct * f2 / 2 - st * g2)
    out[..., 1] = (
        du1 * a[..., 0]
        + du2 * a[..., 1]
        + s11 * C11
        + s22 * C22
        + nu33 * (s11 + s22) * C33
        + 2 * s12 * C12
    )
    # mode III: u_3 = (2/mu) sqrt(r/2pi) sin(t/2)
    c3m = 2.0 / (mu * math.sqrt(2.0 * math.pi))
    du3 = rs * (ct * c3m * sh / 2 - st * 0.5 * c3m * ch)
    out[..., 2] = du3 * a[..., 2] + 2 * (-pref * sh) * C13 + 2 * (pref * ch) * C23
    return out


def station_sum(X, sig, eps, du1, V, near, rules_far, rules_near, qpar, mu, nu, plane="strain"):
    """M (3,) of one station from element data in the station frame (the kernel's
    ``station_integral`` inputs): X (m, 4, 3) node coordinates, sig / eps (m, 3, 3), du1
    (m, 3) = u_{i,1}, V (m,), near (m,) bool, (bary, w) rules, qpar = (r_in, r_out, left,
    right) with a negative left / right for none."""
    r_in, r_out, left, right = qpar
    left = None if left < 0 else left
    right = None if right < 0 else right
    M = np.zeros(3)
    for (bary, w), sel in ((rules_far, ~near), (rules_near, near)):
        if not sel.any():
            continue
        xg = np.einsum("ga,mak->mgk", bary, X[sel])
        rg = np.hypot(xg[..., 0], xg[..., 1])
        qr, dqr = q_radial(rg, r_in, r_out)
        qs, dqs = q_along(xg[..., 2], left, right)
        grad_q = np.stack(
            [
                qs * dqr * xg[..., 0] / np.maximum(rg, 1e-300),
                qs * dqr * xg[..., 1] / np.maximum(rg, 1e-300),
                qr * dqs,
            ],
            axis=-1,
        )
        a_vec = np.einsum("mij,mgj->mgi", sig[sel], grad_q)
        C = 0.5 * (du1[sel][:, None, :, None] * grad_q[:, :, None, :])
        C = C + np.swapaxes(C, -1, -2) - eps[sel][:, None] * grad_q[..., 0, None, None]
        dens = m_integrand(xg[..., 0], xg[..., 1], a_vec, C, mu, nu, plane)
        M += np.einsum("g,m,mgn->n", w, V[sel], dens)
    return M
