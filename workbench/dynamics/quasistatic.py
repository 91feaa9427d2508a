"""Quasi-static radial load distribution of a cylindrical roller bearing (Stribeck / Harris).

An independent reference for the dynamic model: rigid rings, the inner ring
displaced by delta_r along the load, Z rollers at the angles psi_j measured
from the load line. The roller at psi_j is squeezed by the interference

    I_j = delta_r cos(psi_j) - Pd/2            (Pd: diametral clearance)

shared by its inner and outer line contacts Q = K delta^(10/9) in series. With
no centrifugal force both carry the same load and Q_j = K_n <I_j>^(10/9) with
K_n = (K_i^(-9/10) + K_o^(-9/10))^(-10/9); with a roller centrifugal force F_c
the outer contact carries Q_o = Q_i + F_c and Q_i solves

    (Q_i/K_i)^(9/10) + ((Q_i + F_c)/K_o)^(9/10) = I_j   (Q_i = 0 if I_j <= (F_c/K_o)^(9/10)).

Equilibrium Fr = sum_j Q_i,j cos(psi_j) is solved for delta_r with Brent's
method. The radial stiffness is k_r = dFr/ddelta_r = sum_j cos^2(psi_j) dQ_i/dI_j.
Sources: Harris & Kotzalas, Rolling Bearing Analysis, 5th ed., 2007, Vol. 1
ch. 7 (load distribution, the integral J_r and Stribeck's Q_max = 4.08 Fr/Z for
line contact with zero clearance, ~5 Fr/Z with the usual clearance), Vol. 2
ch. 1 (centrifugal roller load); Stribeck, Z. VDI 45 (1901).
SI units: m, N, N/m.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq
from scipy.special import gamma

from workbench.dynamics.laws.contact import (
    HERTZ_LINE_EXPONENT,
    bearing_contact_stiffnesses,
    series_stiffness,
)
from workbench.errors import ConfigError, SolverError


def static_load_rating_c0r(n_rollers: int, length_mm: float, dw_mm: float, dm_mm: float) -> float:
    """ISO 76:2006 basic static radial load rating of a radial roller bearing [N].

    C0r = 44 (1 - Dwe cos(alpha) / Dpw) i Z Lwe Dwe cos(alpha), alpha = 0, i = 1 row
    (lengths in mm). N1013: 63.3 kN (the SKF catalogue lists C0 = 64 kN for N 1013 ECP).
    """
    return 44.0 * (1.0 - dw_mm / dm_mm) * n_rollers * length_mm * dw_mm


def stribeck_line_contact_factor(exponent: float = HERTZ_LINE_EXPONENT) -> float:
    """Q_max Z / Fr for zero clearance and Z -> infinity: 1 / J_r(0.5) (Harris & Kotzalas 2007, Vol. 1 ch. 7).

    J_r(0.5) = (1/2pi) int_{-pi/2}^{pi/2} cos^(1+n) psi dpsi
             = Gamma((n+2)/2) / (2 sqrt(pi) Gamma((n+3)/2)); n = 10/9 gives 1/J_r = 4.08.
    """
    J = harris_radial_integral(0.5, exponent)
    return 1.0 / J


def harris_radial_integral(eps: float, exponent: float = HERTZ_LINE_EXPONENT) -> float:
    """Harris' J_r(eps) = (1/2pi) int_{-psi_l}^{psi_l} [1 - (1 - cos psi)/(2 eps)]^n cos psi dpsi.

    Fr = Z Q_max J_r(eps) for Z -> infinity, eps = (1 - Pd/(2 delta_r))/2, cos psi_l = 1 - 2 eps
    (Harris & Kotzalas 2007, Vol. 1 ch. 7, eq. 7.27 and Table 7.1: J_r(0.5) = 0.2453 for
    line contact). Closed form for eps = 0.5, quadrature otherwise.
    """
    n = exponent
    if eps == 0.5:
        return gamma((n + 2) / 2) / (2.0 * math.sqrt(math.pi) * gamma((n + 3) / 2))
    from scipy.integrate import quad

    psi_l = math.acos(1.0 - 2.0 * eps) if eps < 1 else math.pi

    def f(psi):
        base = 1.0 - (1.0 - math.cos(psi)) / (2.0 * eps)
        return max(base, 0.0) ** n * math.cos(psi)

    return quad(f, -psi_l, psi_l, epsabs=0, epsrel=1e-12, limit=200)[0] / (2.0 * math.pi)


@dataclass
class LoadDistribution:
    """Quasi-static solution: every roller's loads, the ring displacement, the radial stiffness."""

    radial_load: float  # Fr [N]
    delta_r: float  # inner-ring displacement along the load [m]
    psi: np.ndarray  # roller angles from the load line [rad]
    interference: np.ndarray  # I_j [m]
    Q_inner: np.ndarray  # [N]
    Q_outer: np.ndarray  # [N]
    stiffness: float  # dFr/ddelta_r [N/m], analytic
    n_rollers: int
    clearance: float  # Pd [m]
    delta_lateral: float = 0.0  # ring displacement perpendicular to the load [m]
    stiffness_matrix: np.ndarray | None = (
        None  # d(F_along, F_lateral)/d(delta_r, delta_lateral) [N/m]
    )

    @property
    def Q_max(self) -> float:
        return float(np.max(self.Q_inner))

    @property
    def stribeck_factor(self) -> float:
        """Q_max Z / Fr (4.08 for zero clearance, ~5 with clearance: Stribeck, Harris)."""
        return self.Q_max * self.n_rollers / self.radial_load

    @property
    def loaded(self) -> np.ndarray:
        """Mask of the rollers that carry an inner-race load (the load zone)."""
        return self.Q_inner > 0.0

    @property
    def load_zone_half_angle(self) -> float:
        """psi_l with delta_r cos(psi_l) = Pd/2 [rad] (Harris eq. 7.21; pi/2 for Pd = 0)."""
        if self.delta_r <= 0:
            return 0.0
        return float(math.acos(min(1.0, self.clearance / (2.0 * self.delta_r))))

    @property
    def load_distribution_factor(self) -> float:
        """Harris' epsilon = (1 - Pd / (2 delta_r)) / 2."""
        return 0.5 * (1.0 - self.clearance / (2.0 * self.delta_r))


def _inner_load(I, K_i: float, K_o: float, F_c: float, n: float):
    """Q_i of one roller for interference I and its derivative dQ_i/dI (see module docstring)."""
    a = 1.0 / n
    if F_c == 0.0:
        K = float(series_stiffness(K_i, K_o, n))
        if I <= 0.0:
            return 0.0, 0.0
        return K * I**n, n * K * I ** (n - 1.0)
    I0 = (F_c / K_o) ** a
    if I <= I0:
        return 0.0, 0.0

    def g(Q):
        return (Q / K_i) ** a + ((Q + F_c) / K_o) ** a - I

    hi = K_i * I**n + 1.0
    Q = brentq(g, 0.0, hi, xtol=1e-14 * hi, rtol=4 * np.finfo(float).eps, maxiter=200)
    dg = a * (Q / K_i) ** a / Q + a * ((Q + F_c) / K_o) ** a / (Q + F_c) if Q > 0 else math.inf
    return Q, 1.0 / dg


def load_distribution(
    radial_load: float,
    n_rollers: int,
    clearance: float,
    K_inner: float,
    K_outer: float | None = None,
    centrifugal_force: float = 0.0,
    phase: float = 0.0,
    exponent: float = HERTZ_LINE_EXPONENT,
    lateral: bool = True,
) -> LoadDistribution:
    """Solve Fr = sum Q_i cos(psi) for the inner-ring displacement delta_r.

    radial_load Fr [N] (> 0), diametral clearance Pd [m] (>= 0), contact
    stiffnesses [N/m^n], roller centrifugal force F_c [N], ``phase`` the angle
    of roller 0 from the load line [rad] (rollers at phase + 2 pi j / Z).
    ``lateral``: when the rollers are not symmetric about the load line, also let
    the ring move perpendicular to the load (delta_lateral) so that
    sum Q_i sin(psi) = 0; the interference is then I_j = delta . u_j - Pd/2 with
    u_j = (cos psi_j, sin psi_j) (Newton with the analytic Jacobian
    J = sum dQ_j/dI_j u_j u_j^T, started from the symmetric solution).
    """
    if not (math.isfinite(radial_load) and radial_load > 0):
        raise ConfigError(
            "operating.radial_load_n", radial_load, "must be positive for a load distribution"
        )
    if not (math.isfinite(clearance) and clearance >= 0):
        raise ConfigError("bearing.radial_clearance_mm", clearance * 1e3, "must be non-negative")
    if centrifugal_force < 0:
        raise ConfigError("centrifugal_force", centrifugal_force, "must be non-negative")
    K_outer = K_inner if K_outer is None else K_outer
    psi = phase + 2.0 * math.pi * np.arange(n_rollers) / n_rollers
    psi = (psi + math.pi) % (2.0 * math.pi) - math.pi
    cos = np.cos(psi)

    def loads(dr):
        I = dr * cos - 0.5 * clearance
        out = [_inner_load(x, K_inner, K_outer, centrifugal_force, exponent) for x in I]
        return I, np.array([o[0] for o in out]), np.array([o[1] for o in out])

    def residual(dr):
        return float(np.sum(loads(dr)[1] * cos)) - radial_load

    lo = 0.5 * clearance
    hi = max(lo, 1e-9) * 2.0 + (radial_load / K_inner) ** (1.0 / exponent)
    for _ in range(200):
        if residual(hi) > 0:
            break
        hi *= 2.0
    else:  # pragma: no cover
        raise SolverError(f"load distribution: no bracket for delta_r up to {hi:.3g} m")
    dr = brentq(residual, lo, hi, xtol=1e-18, rtol=4 * np.finfo(float).eps, maxiter=500)
    I, Q, dQ = loads(dr)
    dl = 0.0
    sin = np.sin(psi)
    if lateral and abs(float(np.sum(Q * sin))) > 1e-12 * radial_load:
        dr, dl = _solve_lateral(
            dr, psi, clearance, radial_load, K_inner, K_outer, centrifugal_force, exponent
        )
        I = dr * cos + dl * sin - 0.5 * clearance
        out = [_inner_load(x, K_inner, K_outer, centrifugal_force, exponent) for x in I]
        Q, dQ = np.array([o[0] for o in out]), np.array([o[1] for o in out])
    k = float(np.sum(dQ * cos**2))
    J = np.array(
        [
            [np.sum(dQ * cos * cos), np.sum(dQ * cos * sin)],
            [np.sum(dQ * sin * cos), np.sum(dQ * sin * sin)],
        ]
    )
    return LoadDistribution(
        radial_load=float(radial_load),
        delta_r=float(dr),
        delta_lateral=float(dl),
        stiffness_matrix=J,
        psi=psi,
        interference=I,
        Q_inner=Q,
        Q_outer=Q + centrifugal_force,
        stiffness=k,
        n_rollers=n_rollers,
        clearance=float(clearance),
    )


def _solve_lateral(dr, psi, clearance, Fr, K_i, K_o, F_c, n, tol: float = 1e-12):
    """Newton on (delta_r, delta_lateral) for sum Q u = (Fr, 0), with backtracking."""
    u = np.column_stack((np.cos(psi), np.sin(psi)))
    target = np.array([Fr, 0.0])

    def resid(d):
        I = u @ d - 0.5 * clearance
        out = [_inner_load(x, K_i, K_o, F_c, n) for x in I]
        Q = np.array([o[0] for o in out])
        dQ = np.array([o[1] for o in out])
        return Q @ u - target, (u * dQ[:, None]).T @ u

    d = np.array([dr, 0.0])
    R, J = resid(d)
    for _ in range(100):
        if np.linalg.norm(R) <= tol * Fr:
            return float(d[0]), float(d[1])
        try:
            step = np.linalg.solve(J, -R)
        except np.linalg.LinAlgError:
            step = np.array([-R[0] / max(J[0, 0], 1.0), -R[1] / max(J[1, 1], 1.0)])
        lam = 1.0
        for _ in range(40):
            Rn, Jn = resid(d + lam * step)
            if np.linalg.norm(Rn) < np.linalg.norm(R):
                break
            lam *= 0.5
        d, R, J = d + lam * step, Rn, Jn
    raise SolverError(
        f"load distribution with lateral freedom did not converge: residual {np.linalg.norm(R):.3g} N"
    )


def radial_load_of(
    delta_r: float,
    n_rollers: int,
    clearance: float,
    K_inner: float,
    K_outer: float | None = None,
    centrifugal_force: float = 0.0,
    phase: float = 0.0,
    exponent: float = HERTZ_LINE_EXPONENT,
    delta_lateral: float = 0.0,
) -> float:
    """Fr(delta_r) = sum_j Q_i,j cos(psi_j) [N], the forward map (for finite differences)."""
    K_outer = K_inner if K_outer is None else K_outer
    psi = phase + 2.0 * math.pi * np.arange(n_rollers) / n_rollers
    I = delta_r * np.cos(psi) + delta_lateral * np.sin(psi) - 0.5 * clearance
    Q = np.array([_inner_load(x, K_inner, K_outer, centrifugal_force, exponent)[0] for x in I])
    return float(np.sum(Q * np.cos(psi)))


def roller_centrifugal_force(cfg) -> float:
    """F_c = m_r omega_c^2 d_m / 2 [N] at the epicyclic cage speed (Harris & Kotzalas 2007, Vol. 2 ch. 1)."""
    b, op = cfg.bearing, cfg.operating
    Dw, L, dm = b.roller_diameter_mm * 1e-3, b.roller_length_mm * 1e-3, b.pitch_diameter_mm * 1e-3
    m = cfg.ring_material.rho * math.pi / 4.0 * Dw**2 * L
    gam = Dw / dm
    w_c = 0.5 * (op.inner_speed_rpm * (1 - gam) + op.outer_speed_rpm * (1 + gam)) * 2 * math.pi / 60
    return m * w_c**2 * dm / 2.0


def check_static_capacity(cfg) -> float:
    """Raise ConfigError if the radial load exceeds C0r (ISO 76); returns C0r [N]."""
    b = cfg.bearing
    C0 = static_load_rating_c0r(
        b.n_rollers, b.roller_length_mm, b.roller_diameter_mm, b.pitch_diameter_mm
    )
    if cfg.operating.radial_load_n > C0:
        raise ConfigError(
            "operating.radial_load_n",
            cfg.operating.radial_load_n,
            f"exceeds the basic static load rating C0r = {C0:.0f} N (ISO 76:2006) of this bearing",
        )
    return C0


def load_distribution_from_config(
    cfg, centrifugal: bool = False, phase: float = 0.0
) -> LoadDistribution:
    """Quasi-static load distribution of a WorkbenchConfig (stiffnesses from its contact law).

    ``centrifugal``: include the rollers' centrifugal force at the epicyclic
    cage speed. ``phase``: angle of roller 0 from the load line [rad].
    """
    check_static_capacity(cfg)
    b, opts, ring, cage = cfg.bearing, cfg.dynamics, cfg.ring_material, cfg.cage_material
    K = bearing_contact_stiffnesses(
        opts.contact_stiffness,
        b.roller_length_mm * 1e-3,
        opts.effective_length_ratio,
        ring.E,
        ring.nu,
        cage.E,
        cage.nu,
    )
    Fc = roller_centrifugal_force(cfg) if centrifugal else 0.0
    return load_distribution(
        cfg.operating.radial_load_n,
        cfg.bearing.n_rollers,
        cfg.bearing.radial_clearance_mm * 1e-3,
        K["inner"],
        K["outer"],
        centrifugal_force=Fc,
        phase=phase,
    )


def check_operating_for_dynamics(cfg) -> None:
    """Bad operating points for the dynamics: load beyond C0r, zero epicyclic cage speed.

    The cage slip 1 - n_c / n_c,epi and the drag and guidance laws' reference
    speeds divide by the epicyclic cage speed; a run without it is rejected.
    """
    check_static_capacity(cfg)
    b, op = cfg.bearing, cfg.operating
    g = b.roller_diameter_mm / b.pitch_diameter_mm
    n_epi = 0.5 * (op.inner_speed_rpm * (1 - g) + op.outer_speed_rpm * (1 + g))
    if n_epi == 0.0:
        raise ConfigError(
            "operating.inner_speed_rpm",
            op.inner_speed_rpm,
            "gives a zero epicyclic cage speed (with outer_speed_rpm = "
            f"{op.outer_speed_rpm}): the cage slip 1 - n_c/n_epi divides by it; give a non-zero speed",
        )
