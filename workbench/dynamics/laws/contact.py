"""Normal contact laws: Hertz line contact, its stiffness, contact damping.

Every force function is vectorised over contacts (numpy arrays of any shape)
and returns its value only: the model's Jacobian is a finite difference of the
compiled kernel (``compiled.py``), which needs no analytic derivatives.

SI units throughout: deflection in m, force in N, stiffness K of
Q = K delta^n in N/m^n, velocity in m/s.

Sources
-------
* Yang et al., Lubricants 2025, 13(1), 25, section 2.2.1-2.2.2: Q = K delta^(10/9)
  for roller-race and roller-pocket contacts.
* Palmgren, A., Ball and Roller Bearing Engineering, 3rd ed., Burbank, 1959;
  Harris & Kotzalas, Rolling Bearing Analysis, 5th ed., 2007, Vol. 1, eq. (6.54):
  delta = 3.84e-5 Q^0.9 / l^0.8 (delta in mm, Q in N, l in mm), steel on steel.
* ISO/TS 16281:2008, roller-slice stiffness c = 35948 l^(8/9) N/mm^(10/9) for
  the inner and outer contacts of a steel roller taken together (as recalled;
  see docs/theory/dynamics-laws.md).
* Hunt, K.H., Crossley, F.R.E., "Coefficient of restitution interpreted as
  damping in vibroimpact", J. Appl. Mech. 42 (1975) 440-445.
"""

from __future__ import annotations

import numpy as np

HERTZ_LINE_EXPONENT = 10.0 / 9.0

# Palmgren's line-contact constant: delta[mm] = PALMGREN_C * Q[N]^0.9 / l[mm]^0.8
PALMGREN_C_MM = 3.84e-5
# ISO/TS 16281 slice stiffness constant (N/mm^(10/9) per mm^(8/9) of length),
# both contacts of a steel roller in series.
ISO_TS16281_C = 35948.0


def hertz_line_contact(delta, K, exponent: float = HERTZ_LINE_EXPONENT):
    """Hertz-type normal force Q = K <delta>^n.

    Q = K delta^n for delta > 0, Q = 0 for delta <= 0 (no tension), n = 10/9
    for a line contact (Palmgren 1959; Yang et al. 2025, eq. for Q_ij).
    delta [m], K [N/m^n] -> Q [N]. Q is zero at and below zero deflection and
    continuous there (for n > 1 so is its slope n K delta^(n-1)).
    """
    delta = np.asarray(delta, dtype=float)
    pos = np.maximum(delta, 0.0)
    return K * pos**exponent


def line_contact_stiffness_palmgren(length, exponent: float = HERTZ_LINE_EXPONENT):
    """Stiffness K [N/m^(10/9)] of one steel-on-steel line contact of length l [m].

    Palmgren (1959), Harris & Kotzalas (2007) eq. (6.54):
        delta_mm = 3.84e-5 Q^0.9 / l_mm^0.8.
    Inverting, Q = K_mm delta_mm^(10/9) with K_mm = (l_mm^0.8 / 3.84e-5)^(1/0.9)
    [N/mm^(10/9)]. With delta_mm = 1e3 delta_m, the SI stiffness is
        K = K_mm * (1e3)^(10/9)  [N/m^(10/9)].
    (Q = K delta^(10/9) reproduces Palmgren exactly only for n = 10/9.)
    """
    l_mm = np.asarray(length, dtype=float) * 1e3
    K_mm = (l_mm**0.8 / PALMGREN_C_MM) ** (1.0 / 0.9)
    return K_mm * 1e3**exponent


def line_contact_stiffness_iso_ts16281(length, exponent: float = HERTZ_LINE_EXPONENT):
    """Stiffness K [N/m^(10/9)] of ONE steel line contact of length l [m] after ISO/TS 16281.

    ISO/TS 16281 gives, for a roller (or slice) of length l_mm between two steel
    raceways, Q = c delta_tot^(10/9) with c = 35948 l_mm^(8/9) N/mm^(10/9), where
    delta_tot is the sum of the inner and outer deflections. Taking the two
    contacts as equal springs in series (delta_tot = 2 delta), one contact has
    K_mm = 2^(10/9) c. In SI, K = K_mm (1e3)^(10/9).
    """
    l_mm = np.asarray(length, dtype=float) * 1e3
    c = ISO_TS16281_C * l_mm ** (8.0 / 9.0)
    return 2.0**exponent * c * 1e3**exponent


def reduced_modulus(E1: float, nu1: float, E2: float, nu2: float) -> float:
    """Contact modulus E* = 1 / ((1 - nu1^2)/E1 + (1 - nu2^2)/E2)  [Pa] (Johnson 1985, eq. 4.21)."""
    return 1.0 / ((1.0 - nu1**2) / E1 + (1.0 - nu2**2) / E2)


def scale_stiffness_to_materials(
    K_steel,
    E1: float,
    nu1: float,
    E2: float,
    nu2: float,
    E_ref: float = 2.07e11,
    nu_ref: float = 0.3,
):
    """Rescale a steel-on-steel line-contact stiffness to another pair of materials.

    Palmgren's formula is dimensionally delta = c (Q / (l E*))^0.9 l^0.1, so at a
    given deflection Q is proportional to E*: K = K_steel * E*(1,2) / E*(steel,steel).
    Used for the roller-pocket contact (brass cage vs steel roller).
    E_ref = 207 GPa, nu = 0.3: the bearing steel Palmgren's constant refers to
    (Harris & Kotzalas 2007, Vol. 1 ch. 6; assumed).
    """
    return (
        K_steel * reduced_modulus(E1, nu1, E2, nu2) / reduced_modulus(E_ref, nu_ref, E_ref, nu_ref)
    )


def series_stiffness(K1, K2, exponent: float = HERTZ_LINE_EXPONENT):
    """Combined stiffness of two Hertz springs Q = K_i delta_i^n carrying the same load.

    delta = delta_1 + delta_2 = (Q/K1)^(1/n) + (Q/K2)^(1/n), so
        K = (K1^(-1/n) + K2^(-1/n))^(-n)  (Harris & Kotzalas 2007, eq. 7.5).
    """
    K1 = np.asarray(K1, dtype=float)
    K2 = np.asarray(K2, dtype=float)
    return (K1 ** (-1.0 / exponent) + K2 ** (-1.0 / exponent)) ** (-exponent)


def hunt_crossley_contact(delta, delta_dot, K, alpha, exponent: float = HERTZ_LINE_EXPONENT):
    """Hertz force with Hunt-Crossley damping, clipped at zero (no adhesion).

    Q = max(0, K delta^n (1 + 1.5 alpha delta_dot)) for delta > 0, else 0
    (Hunt & Crossley 1975; the 3/2 factor as in Lankarani & Nikravesh,
    J. Mech. Des. 112 (1990) 369). delta [m], delta_dot [m/s] (positive when
    the bodies approach), alpha [s/m]. The damping term vanishes with delta,
    so the force stays continuous at first contact.
    Returns Q [N].
    """
    delta = np.asarray(delta, dtype=float)
    delta_dot = np.asarray(delta_dot, dtype=float)
    Q = hertz_line_contact(delta, K, exponent) * (1.0 + 1.5 * alpha * delta_dot)
    return np.maximum(Q, 0.0)


def linear_ramp_damping(delta, delta_dot, c_max, ramp_depth):
    """Viscous contact damping ramped in with the deflection (Adams IMPACT style).

    F_d = c(delta) delta_dot with c = c_max * STEP(delta, 0, 0, d_max, 1),
    the cubic STEP h = x^2 (3 - 2 x), x = delta / d_max clipped to [0, 1]
    (MSC Adams/Solver IMPACT function; the paper uses Adams). c_max [N s/m],
    d_max [m]. Zero at and below zero deflection, C1-continuous.
    Returns F_d [N].
    """
    delta = np.asarray(delta, dtype=float)
    delta_dot = np.asarray(delta_dot, dtype=float)
    x = np.clip(delta / ramp_depth, 0.0, 1.0)
    return c_max * x * x * (3.0 - 2.0 * x) * delta_dot


CONTACT_STIFFNESS = {
    "palmgren": line_contact_stiffness_palmgren,
    "iso_ts16281": line_contact_stiffness_iso_ts16281,
}


def bearing_contact_stiffnesses(
    law: str,
    roller_length: float,
    effective_length_ratio: float,
    E_ring: float,
    nu_ring: float,
    E_cage: float,
    nu_cage: float,
) -> dict[str, float]:
    """Contact stiffnesses [N/m^(10/9)] of a bearing: inner, outer, pocket, series.

    Roller-race K from the law named ``law`` (``CONTACT_STIFFNESS``) for the effective
    length l_we = ``effective_length_ratio`` * ``roller_length`` [m] (Palmgren's and
    ISO/TS 16281's K do not depend on the race curvature, so K_inner = K_outer);
    roller-pocket K: the same law scaled to the cage/roller materials' reduced modulus
    (``scale_stiffness_to_materials``; E [Pa], nu of the ring (roller) and the cage);
    ``series``: inner and outer in series (``series_stiffness``), the K_n of the
    quasi-static load distribution; ``length_m``: l_we.
    """
    length = roller_length * effective_length_ratio
    K_race = float(CONTACT_STIFFNESS[law](length))
    K_pocket = float(scale_stiffness_to_materials(K_race, E_ring, nu_ring, E_cage, nu_cage))
    return {
        "inner": K_race,
        "outer": K_race,
        "pocket": K_pocket,
        "series": float(series_stiffness(K_race, K_race)),
        "length_m": length,
    }
