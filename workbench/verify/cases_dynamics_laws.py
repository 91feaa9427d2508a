"""Verification cases of the dynamics force laws and of the quasi-static reference.

Each case compares a law with an independent closed form or quadrature.
"""

from __future__ import annotations

import numpy as np

from workbench.verify.core import Check, case


@case("dynamics.hertz_vs_palmgren", stage="dynamics", quick=True)
def hertz_vs_palmgren(length_mm: float = 6.368, exponent: float = 10.0 / 9.0, **_) -> list[Check]:
    """Q = K delta^(10/9) with the Palmgren K reproduces delta = 3.84e-5 Q^0.9 / l^0.8 (mm, N)."""
    from workbench.dynamics.laws import hertz_line_contact, line_contact_stiffness_palmgren

    K = line_contact_stiffness_palmgren(length_mm * 1e-3)
    Q_ref = np.geomspace(1.0, 2e4, 40)  # N
    delta_mm = 3.84e-5 * Q_ref**0.9 / length_mm**0.8
    Q = hertz_line_contact(delta_mm * 1e-3, K, exponent)
    err = float(np.max(np.abs(Q - Q_ref) / Q_ref))
    return [
        Check(
            "max |Q - Q_palmgren| / Q over 1 N..20 kN",
            err,
            0.0,
            "Palmgren 1959; Harris & Kotzalas 2007 eq. (6.54)",
            1e-12,
            "abs",
        )
    ]


@case("dynamics.ocvirk_short_bearing", stage="dynamics", quick=True)
def ocvirk_short_bearing(
    eps: float = 0.6, eps_dot: float = 0.8, omega: float = 700.0, **_
) -> list[Check]:
    """Closed-form short-bearing forces vs quadrature of the pi-film Reynolds pressure.

    Short-bearing Reynolds: d/dz(h^3 dp/dz) = 6 eta U dh/dx + 12 eta dh/dt gives
    int p dz = -G L^3 / (12 h^3) with G = 6 eta (e w sin b - 2 e_dot cos b),
    h = C (1 - eps cos b); integrated over the film half with w sin b < 0.
    """
    from scipy.integrate import quad

    from workbench.dynamics.laws import short_bearing_guide

    eta, L, C, R = 0.02, 4.7e-3, 0.25e-3, 39.2e-3
    e, e_dot = eps * C, eps_dot * C * omega / 10.0

    def dens(b, comp):
        G = 6 * eta * (e * omega * np.sin(b) - 2 * e_dot * np.cos(b))
        h = C * (1 - eps * np.cos(b))
        n = np.cos(b) if comp == 0 else np.sin(b)
        return G * L**3 * R / (12 * h**3) * n

    lo, hi = (-np.pi, 0.0) if omega > 0 else (0.0, np.pi)
    F_r_q = quad(dens, lo, hi, args=(0,), epsabs=0, epsrel=1e-12, limit=200)[0]
    F_t_q = quad(dens, lo, hi, args=(1,), epsabs=0, epsrel=1e-12, limit=200)[0]
    F_r, F_t = short_bearing_guide(e, e_dot, omega, eta, L, C, R)
    src = "quadrature of the short-bearing (Ocvirk 1952) pi-film pressure"
    return [
        Check("radial force F_r (N)", float(F_r), F_r_q, src, 1e-8),
        Check("tangential force F_t (N)", float(F_t), F_t_q, src, 1e-8),
    ]


@case("dynamics.stribeck_zero_clearance", stage="dynamics", quick=True)
def stribeck_zero_clearance(n_rollers: int = 25, exponent: float = 10.0 / 9.0, **_) -> list[Check]:
    """Q_max Z / Fr with Pd = 0: the solver vs the direct sum and vs Harris' integral (4.08)."""
    from workbench.dynamics.quasistatic import load_distribution, stribeck_line_contact_factor

    sol = load_distribution(3000.0, n_rollers, 0.0, 9.0e8, exponent=exponent)
    # Pd = 0: Q_j = Q_max cos^n psi_j, Fr = Q_max sum_{cos > 0} cos^(n+1) psi_j (roller 0 on the load line)
    psi = 2 * np.pi * np.arange(n_rollers) / n_rollers
    c = np.cos(psi)
    ref_sum = n_rollers / np.sum(np.where(c > 0, c, 0.0) ** (1 + 10.0 / 9.0))
    harris = stribeck_line_contact_factor()
    return [
        Check(
            f"Q_max Z / Fr, Z = {n_rollers} (direct sum)",
            sol.stribeck_factor,
            float(ref_sum),
            "Stribeck 1901; Harris & Kotzalas 2007 Vol. 1 ch. 7 (sum over the rollers)",
            1e-9,
        ),
        Check(
            "Q_max Z / Fr vs Harris' integral 1/J_r(0.5)",
            sol.stribeck_factor,
            harris,
            "Harris & Kotzalas 2007 Vol. 1 Table 7.1 (J_r = 0.2453, line contact)",
            0.01,
        ),
        Check("1/J_r(0.5) for n = 10/9", harris, 4.08, "Stribeck's 4.08 for line contact", 0.002),
    ]


@case("dynamics.stribeck_clearance", stage="dynamics", quick=True)
def stribeck_clearance(clearance_um: float = 10.0, **_) -> list[Check]:
    """With clearance: Q_max Z / Fr vs Harris' J_r(eps) at the solved eps, and inside Stribeck's 4.08-5+ band."""
    from workbench.dynamics.quasistatic import harris_radial_integral, load_distribution

    sol = load_distribution(3000.0, 25, clearance_um * 1e-6, 9.0e8)
    eps = sol.load_distribution_factor
    ref = 1.0 / harris_radial_integral(eps)
    return [
        Check(
            f"Q_max Z / Fr at eps = {eps:.3f} vs 1/J_r(eps)",
            sol.stribeck_factor,
            ref,
            "Harris & Kotzalas 2007 Vol. 1 eq. 7.27 (continuum of rollers; Z = 25 discrete)",
            0.03,
        ),
        Check(
            "Q_max Z / Fr >= Stribeck's zero-clearance 4.08",
            sol.stribeck_factor,
            4.08,
            "Stribeck 1901 (clearance only raises the factor)",
            0.0,
            "ge",
        ),
    ]


@case("dynamics.radial_stiffness", stage="dynamics", quick=True)
def radial_stiffness(
    centrifugal_force: float = 10.4, clearance_um: float = 40.0, perturb: float = 0.0, **_
) -> list[Check]:
    """Analytic radial stiffness dFr/ddelta_r of the load distribution vs a central difference."""
    from workbench.dynamics.quasistatic import load_distribution, radial_load_of

    args = (25, clearance_um * 1e-6, 9.0e8, 9.0e8, centrifugal_force)
    checks = []
    for Fr in (500.0, 3000.0, 20000.0):
        sol = load_distribution(Fr, *args)
        h = sol.delta_r * 1e-6
        fd = (radial_load_of(sol.delta_r + h, *args) - radial_load_of(sol.delta_r - h, *args)) / (
            2 * h
        )
        checks.append(
            Check(
                f"k_r at Fr = {Fr:g} N (N/m)",
                sol.stiffness * (1 + perturb),
                fd,
                "central difference of Fr(delta_r)",
                1e-6,
            )
        )
        checks.append(
            Check(
                f"equilibrium residual at Fr = {Fr:g} N (relative)",
                abs(radial_load_of(sol.delta_r, *args) - Fr) / Fr,
                0.0,
                "sum Q cos psi = Fr",
                1e-10,
                "abs",
            )
        )
    return checks


@case("dynamics.guide_film_on_the_bore", stage="dynamics", quick=True)
def guide_film_on_the_bore(n_guide: int = 64, lumping: str = "pressure", **_) -> list[Check]:
    """Modal force of the guide film on a ring: patch lumping vs the continuous pressure.

    The thin-ring cage (``SyntheticRingCage``, 8 modes) with ``n_guide`` bore patches; the
    film at eps = 0.7 with whirl and squeeze. Reference: the modal force of the continuous
    short-bearing pressure, Q_k = int P g(theta) e(alpha) . phi_k(alpha) dtheta over the
    active half-film (scipy quad; ``short_bearing_angular_pressure``, Ocvirk 1952), with
    phi_k the ring mode at the bore angle alpha = psi + theta. Computed: the patch forces of
    ``guide_patch_forces`` projected on the modes at the patch centres, sum_b phi_k,b . f_b.
    Also the patch forces' sum against the closed-form film force. ``lumping="uniform"``
    (the resultant split equally over the patches) must fail.
    """
    import math

    from scipy.integrate import quad

    from workbench.config import n1013
    from workbench.dynamics.laws.guidance import (
        guide_patch_forces,
        short_bearing_angular_pressure,
        short_bearing_guide,
    )
    from workbench.testing import SyntheticRingCage

    cfg = n1013()
    ring = SyntheticRingCage(cfg, n_pairs=4, n_guide=n_guide)
    C, L, R, eta = 2.5e-4, 2.35e-3, 0.039, 0.0136
    eps, eps_dot, w, psi, theta_c = 0.7, 30.0, 900.0, -1.2, 0.4
    P = 2 * eta * R * L**3 / (2 * C**2)  # two lands
    Fr, Ft = (2 * float(v) for v in short_bearing_guide(eps * C, eps_dot * C, w, eta, L, C, R))
    F = np.array([Fr * math.cos(psi) - Ft * math.sin(psi), Fr * math.sin(psi) + Ft * math.cos(psi)])
    angles = 2 * math.pi * np.arange(n_guide) / n_guide
    out = np.zeros((n_guide, 2))
    if lumping == "uniform":
        ct, st = math.cos(theta_c), math.sin(theta_c)
        out[:] = np.array([ct * F[0] + st * F[1], -st * F[0] + ct * F[1]]) / n_guide
    else:
        guide_patch_forces(F[0], F[1], psi, eps, eps_dot, w, P, 0.0, theta_c, angles, out)
    modes = ring._modes_at(angles)[:, :2, :]  # (G, 2, n), cage frame
    Q = np.einsum("gcn,gc->n", modes, out)

    def density(th, k):
        a = psi + th - theta_c  # bore angle in the cage frame
        phi = ring._modes_at(np.array([a]))[0, :2, k]
        return (
            P
            * short_bearing_angular_pressure(th, eps, eps_dot, w)
            * (math.cos(a) * phi[0] + math.sin(a) * phi[1])
        )

    Q_ref = np.array(
        [quad(density, 0.0, math.pi, args=(k,), epsrel=1e-10, limit=200)[0] for k in range(4)]
    )
    ct, st = math.cos(theta_c), math.sin(theta_c)
    total = np.array(
        [ct * out[:, 0].sum() - st * out[:, 1].sum(), st * out[:, 0].sum() + ct * out[:, 1].sum()]
    )
    src = "modal force of the continuous short-bearing pressure (quad) on the thin-ring modes"
    scale = float(np.max(np.abs(Q_ref)))
    return [
        Check(
            "max |Q_k - Q_k,ref| / max |Q_ref|, lowest 4 ring modes",
            float(np.max(np.abs(Q[:4] - Q_ref))) / scale,
            0.0,
            src,
            0.02,
            "abs",
        ),
        Check(
            "|sum of patch forces - film force| / |film force|",
            float(np.linalg.norm(total - F) / np.linalg.norm(F)),
            0.0,
            "closed-form short-bearing force (Ocvirk 1952), both lands",
            1e-12,
            "abs",
        ),
    ]
