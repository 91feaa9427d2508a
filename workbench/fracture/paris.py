"""Growth laws: the Paris law integrated in closed form and numerically; mixed-mode equivalents.

SI: sizes in m, stresses in Pa, K in Pa·√m, C in m/cycle/(Pa·√m)^m (``ParisLaw.C_si``).
"""

from __future__ import annotations

import math

from scipy import integrate

from workbench.errors import ConfigError
from workbench.fracture.geometry import PAPER_EDGE_FACTOR, as_geometry, nominal_K
from workbench.fracture.materials import ParisLaw


def paris_life_closed_form(
    a0: float, a_c: float, delta_sigma: float, C: float, m: float, Y: float = PAPER_EDGE_FACTOR
) -> float:
    """Cycles from a0 to a_c at constant Y and Δσ (SI; C in m/cycle/(Pa·√m)^m).

    N = [a0^(1-m/2) - a_c^(1-m/2)] / [C (Y Δσ √π)^m (m/2 - 1)]   for m ≠ 2,
    N = ln(a_c/a0) / [C (Y Δσ √π)²]                              for m = 2
    (Yang et al. 2025, "for constant amplitude load, it can be obtained by integration").
    """
    if m <= 0:
        raise ConfigError("m", m, "the Paris exponent must be positive")
    k = C * (Y * delta_sigma * math.sqrt(math.pi)) ** m
    if a_c == math.inf:
        if m <= 2:
            return math.inf
        return a0 ** (1 - m / 2) / (k * (m / 2 - 1))
    if abs(m - 2.0) < 1e-12:
        return math.log(a_c / a0) / k
    return (a0 ** (1 - m / 2) - a_c ** (1 - m / 2)) / (k * (m / 2 - 1))


def paris_life_numeric(
    a0: float, a_c: float, delta_sigma: float, paris: ParisLaw, geometry=None, rtol: float = 1e-10
) -> float:
    """N = ∫_{a0}^{a_c} da / (C (Y(a) Δσ √(πa))^m), by adaptive Gauss–Kronrod quadrature in u = ln a.

    da = a du makes the integrand smooth over decades of crack size; the
    table nodes of a tabulated Y(a) are passed as break points.
    """
    geometry = as_geometry(geometry)
    C, m = paris.C_si, paris.m

    def integrand(u):
        a = math.exp(u)
        dK = nominal_K(delta_sigma, a, geometry(a))
        return a / (C * dK**m)

    u0, u1 = math.log(a0), math.log(a_c)
    pts = [math.log(x) for x in getattr(geometry, "nodes", ()) if a0 < x < a_c]
    val, _err = integrate.quad(
        integrand, u0, u1, points=pts or None, epsrel=rtol, epsabs=0.0, limit=500
    )
    return float(val)


def tanaka_equivalent_delta_K(
    dK_I: float, dK_II: float = 0.0, dK_III: float = 0.0, nu: float = 0.3
) -> float:
    """ΔK_eq = (ΔK_I⁴ + 8 ΔK_II⁴ + 8 ΔK_III⁴ / (1 - ν))^(1/4).

    Tanaka, Eng. Fract. Mech. 6 (1974) 493-507, from the sum of the mode
    contributions to the crack-tip sliding displacement.
    """
    return (dK_I**4 + 8 * dK_II**4 + 8 * dK_III**4 / (1 - nu)) ** 0.25


def mts_kink_angle(K_I: float, K_II: float) -> float:
    """Kink angle θ_0 (rad) of the maximum tangential stress criterion.

    θ_0 = 2 atan[(K_I - √(K_I² + 8 K_II²)) / (4 K_II)]  (Erdogan & Sih, J. Basic
    Eng. 85 (1963) 519-527); θ_0 = 0 for K_II = 0; pure mode II: -70.53°.
    The kink is opposite in sign to K_II.
    """
    if K_II == 0:
        return 0.0
    return 2.0 * math.atan((K_I - math.sqrt(K_I**2 + 8 * K_II**2)) / (4 * K_II))


def mts_equivalent_K(K_I: float, K_II: float) -> float:
    """K_eq = cos(θ/2) [K_I cos²(θ/2) - (3/2) K_II sin θ] at the MTS angle (Erdogan & Sih 1963)."""
    t = mts_kink_angle(K_I, K_II)
    return math.cos(t / 2) * (K_I * math.cos(t / 2) ** 2 - 1.5 * K_II * math.sin(t))
