"""The sizes that end a crack's growth: toughness, remaining ligament, net-section yield.

SI: sizes in m, stresses in Pa, K in Pa·√m.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import optimize

from workbench.errors import ConfigError
from workbench.fracture.geometry import (
    PAPER_EDGE_FACTOR,
    ConstantY,
    finite_positive,
    nominal_K,
)
from workbench.fracture.materials import FractureMaterial


def critical_crack_size(K_C: float, sigma_max: float, Y: float = PAPER_EDGE_FACTOR) -> float:
    """a_c = (1/π) (K_C / (Y σ_max))²  (m; K_C in Pa·√m, σ in Pa). Yang et al. 2025, fracture criterion."""
    finite_positive("K_C", K_C)
    finite_positive("sigma_max", sigma_max)
    return (K_C / (Y * sigma_max)) ** 2 / math.pi


def critical_crack_size_varying(
    K_C: float, sigma_max: float, geometry, a_lo: float, a_hi: float
) -> float:
    """Smallest a in (a_lo, a_hi] with Y(a) σ_max √(πa) = K_C (Brent's method); inf if none.

    A value <= a_lo means the crack is already critical at a_lo (returned as a_lo).
    """

    def g(a):
        return nominal_K(sigma_max, a, geometry(a)) - K_C

    if g(a_lo) >= 0:
        return a_lo
    grid = np.geomspace(a_lo, a_hi, 64)
    vals = [g(a) for a in grid]
    for x0, x1, v0, v1 in zip(grid[:-1], grid[1:], vals[:-1], vals[1:], strict=True):
        if v0 < 0 <= v1 or (v0 < 0 and not math.isfinite(v1)):
            if not math.isfinite(v1):  # singular Y at the end (strip breaks): bisect to it
                x1 = x1 * (1 - 1e-12)
                if g(x1) < 0:
                    continue
            return optimize.brentq(g, x0, x1, xtol=1e-15, rtol=1e-12)
    return math.inf


def net_section_yield_size(width: float, sigma_max: float, yield_strength: float) -> float:
    """Crack size at which the net ligament yields: σ_max W / (W - a) = σ_y ⇒ a = W (1 - σ_max/σ_y).

    Pure tension of the remaining ligament, the in-plane bending from its
    eccentricity neglected (plastic limit load of a SENT without rotation
    restraint is lower; Anderson, Fracture Mechanics, 3rd ed., App. 9).
    """
    return width * (1.0 - sigma_max / yield_strength)


def crack_ligament(cfg, crack_index: int = 0) -> float:
    """Length (m) along the crack direction from the pocket surface to the far face of its beam:
    beam thickness / cos(angle) (a crack inclined by θ to the through-thickness direction)."""
    crack = cfg.cracks[crack_index]
    t = crack.beam_thickness_mm(cfg.cage) * 1e-3
    return t / max(math.cos(math.radians(crack.angle_deg)), 1e-6)


def critical_size(
    mat: FractureMaterial,
    sigma_max: float,
    geometry,
    a0: float,
    ligament: float | None,
    yield_strength: float | None,
) -> tuple[float, str, float, float | None]:
    """(a_critical, governed_by, a_c_toughness, a_net_section)."""
    if isinstance(geometry, ConstantY):
        a_ct = critical_crack_size(mat.K_C, sigma_max, geometry.value)
    else:
        a_hi = ligament if ligament is not None else 1.0
        a_ct = critical_crack_size_varying(mat.K_C, sigma_max, geometry, a0, a_hi)
    candidates = [(a_ct, "toughness")]
    if ligament is not None:
        candidates.append((ligament, "ligament"))
    a_ns = None
    if yield_strength is not None:
        if ligament is None:
            raise ConfigError(
                "yield_strength",
                yield_strength,
                "the net-section check needs the ligament (beam thickness)",
            )
        a_ns = net_section_yield_size(ligament, sigma_max, yield_strength)
        candidates.append((a_ns, "net_section_yield"))
    a_c, governed = min(candidates, key=lambda t: t[0])
    return a_c, governed, a_ct, a_ns
